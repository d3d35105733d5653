//! Every kernel of the registry passes every verdict over proptest-generated roughness, IoR,
//! metal f0, angles, materials and light geometry (distance, size, orientation, partly below the
//! horizon). One proptest case is one batch of up to 4096 parameter sets run in one dispatch;
//! shrinking removes sets until one failing set is left. Up to 40 batches of 1 to 4096 sets (82k
//! cases on average) are drawn, and a kernel keeps those where it is defined (the tube lights
//! 61%): each kernel runs batches until 4·10⁴ of its cases have run, twice the 2·10⁴ random cases
//! at which tests/mutants.rs's wrong functions fail, and that many is asserted; the batches after
//! it are drawn but not run (all are run while a failure shrinks). The main job runs 10⁷. One
//! test walks the registry and names every kernel that fails.

mod common;

use harness::cases::batch;
use harness::check::{prepare, run_batch, KernelStats};
use harness::kernel::{find, Kernel};
use harness::report::failed_verdicts;
use harness::KernelCheck;
use proptest::prelude::*;
use std::sync::atomic::{AtomicUsize, Ordering};

const BATCH: usize = 4096;
const MIN_CASES: usize = 40_000;

/// One kernel over 40 proptest batches: the cases that ran, or why it failed.
fn check_kernel(kernel: Kernel) -> Result<usize, String> {
    let name = kernel.name;
    let gpu = common::gpu();
    let program = common::shipped();
    let check =
        std::cell::RefCell::new(KernelCheck::new(kernel, program, gpu).map_err(|e| e.to_string())?);
    let ran = AtomicUsize::new(0);
    // A fixed seed (PROPTEST_RNG_SEED overrides it), so that a CI run tests the cases the last
    // run tested; the main job (`pbrcheck check`, 10⁷ cases per kernel) is where new cases come from.
    let seed = std::env::var("PROPTEST_RNG_SEED")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(1);
    let config = ProptestConfig {
        cases: 40,
        max_shrink_iters: 1_000_000,
        rng_seed: proptest::test_runner::RngSeed::Fixed(seed),
        ..ProptestConfig::default()
    };
    let mut runner = proptest::test_runner::TestRunner::new(ProptestConfig {
        failure_persistence: Some(Box::new(
            proptest::test_runner::FileFailurePersistence::Direct(
                "proptest-regressions/kernels.txt",
            ),
        )),
        source_file: Some("tests/kernels.rs"),
        ..config
    });
    let failing = std::cell::Cell::new(false);
    let result = runner.run(&batch(BATCH), |cases| {
        if ran.load(Ordering::Relaxed) >= MIN_CASES && !failing.get() {
            return Ok(());
        }
        let mut check = check.borrow_mut();
        // each batch judged on its own: the kept worst case is this batch's
        check.stats = KernelStats::default();
        let verdicts = check.batch(gpu, &cases).unwrap();
        ran.fetch_add(verdicts.len(), Ordering::Relaxed);
        if let Some(w) = check.stats.worst.as_ref().filter(|w| !w.verdict.pass()) {
            failing.set(true);
            return Err(TestCaseError::fail(format!(
                "args {:?}, gpu {:?}, envelope {:?}, reference {:?}: {}",
                w.args,
                w.gpu,
                w.envelope,
                w.reference,
                failed_verdicts(&w.verdict)
            )));
        }
        Ok(())
    });
    result.map_err(|e| format!("{name}: {e}"))?;
    let n = ran.load(Ordering::Relaxed);
    // Cases outside a kernel's defined domain are not run, so count what did run.
    if n < MIN_CASES {
        return Err(format!("{name}: only {n} cases ran"));
    }
    Ok(n)
}

/// Every kernel of the registry, each named where it fails.
#[test]
fn every_kernel_passes_every_verdict_on_proptest_cases() {
    let kernels = harness::kernel::registry();
    let failures: Vec<String> = kernels
        .iter()
        .filter_map(|&k| check_kernel(k).err())
        .collect();
    assert!(
        failures.is_empty(),
        "{} of {} kernels fail:\n{}",
        failures.len(),
        kernels.len(),
        failures.join("\n")
    );
}

/// The cases the statistics keep for the report carry their own results: each kept record's GPU
/// value, envelope and interval are what the GPU and the interpreter give its arguments alone.
/// run_batch takes them from the chunk that judged the case, so a record from a chunk past the
/// first is among those checked; the mutant (Fd_Burley given α) fills the kept failures.
#[test]
fn kept_cases_carry_their_own_results() {
    use harness::check::{arguments, interpret, CPU_CHUNK};
    use harness::shader::mutated_library;
    use wgsl_cpu::{Envelope, Interval};
    let gpu = common::gpu();
    let mutant = mutated_library(
        "brdf.wgsl",
        "let Fd = diffuse_color * Fd_Burley(NoV, NoL, LoH, r);",
        "let Fd = diffuse_color * Fd_Burley(NoV, NoL, LoH, a);",
    )
    .unwrap();
    let cases = harness::cases::sample(3 * CPU_CHUNK + 100, 11);
    let mut chunks = std::collections::BTreeSet::new();
    for program in [common::shipped(), &mutant] {
        let p = prepare(find("brdf_standard").unwrap(), program, gpu).unwrap();
        let args = arguments(&p.kernel, &cases).args;
        let s = p.kernel.in_stride();
        let mut stats = KernelStats::default();
        run_batch(&p, program, gpu, &cases, &mut stats).unwrap();
        let kept: Vec<_> = stats.worst.iter().chain(&stats.failures).collect();
        assert!(!kept.is_empty());
        for r in kept {
            let row = args.chunks(s).position(|a| a == &r.args[..]).unwrap();
            chunks.insert(row / CPU_CHUNK);
            let env = interpret::<Envelope>(program, &p.reflected, &r.args, 1).unwrap();
            let math = interpret::<Interval>(program, &p.reflected, &r.args, 1).unwrap();
            let bits = |v: &[(f64, f64)]| -> Vec<(u64, u64)> {
                v.iter().map(|e| (e.0.to_bits(), e.1.to_bits())).collect()
            };
            let env: Vec<_> = env.iter().map(|e| (e.lo, e.hi)).collect();
            let math: Vec<_> = math.iter().map(|e| (e.lo, e.hi)).collect();
            assert_eq!(bits(&r.envelope), bits(&env), "case {row}'s envelope");
            assert_eq!(bits(&r.math), bits(&math), "case {row}'s interval");
            let g = p.run_gpu(gpu, &r.args, 1);
            assert_eq!(
                r.gpu.iter().map(|x| x.to_bits()).collect::<Vec<_>>(),
                g.iter().map(|x| x.to_bits()).collect::<Vec<_>>(),
                "case {row}'s GPU value"
            );
        }
    }
    assert!(
        chunks.iter().any(|&c| c > 0),
        "every kept case came from the first chunk: {chunks:?}"
    );
}
