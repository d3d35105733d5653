//! One batch of cases run three ways and judged, and a kernel checked over many batches.

use super::arguments::{arguments, Arguments};
use super::chunks::CPU_CHUNK;
use super::cpu_side::*;
use super::prepare::*;
use super::stats::*;
use super::verdict::*;
use crate::cases::Phys;
use crate::gpu::Gpu;
use crate::kernel::Kernel;
use crate::shader::Program;
use crate::Error;
use rayon::prelude::*;
use wgsl_cpu::{Envelope, Interval};

/// Run one batch and fold its verdicts into `stats`; returns the per-case verdicts.
pub fn run_batch(
    p: &Prepared,
    program: &Program,
    gpu: &Gpu,
    cases: &[Phys],
    stats: &mut KernelStats,
) -> Result<Vec<Verdict>, Error> {
    let Arguments {
        kept,
        args,
        in_domain,
        white,
    } = arguments(&p.kernel, cases);
    let n = kept.len();
    if n == 0 {
        return Ok(vec![]);
    }
    // The GPU first: the verdicts then judge each chunk of cases while the CPU side's results
    // are in the cache, and nothing of them is stored. (Beside the CPU side, on lavapipe, the
    // GPU only took the same cores.)
    let resources = p.resources(gpu);
    let out = p.run_gpu(gpu, &args, n);
    let (si, so) = (p.reflected.in_stride(), p.reflected.out_stride());
    if out.len() != n * so {
        return Err(Error::internal(
            "the GPU returned the wrong number of values",
        ));
    }
    // The verdicts and their counts in parallel, a chunk of cases at a time; the cases kept for
    // the report are chosen from each chunk's candidates, in case order, as one pass would.
    let mut verdicts: Vec<Verdict> = Vec::with_capacity(n);
    let parts = for_each_cpu_chunk(
        program,
        &p.reflected,
        &p.kernel,
        (&args, n),
        resources.as_ref(),
        verdicts.spare_capacity_mut()[..n].par_chunks_mut(CPU_CHUNK),
        |c, cpu, slots| {
            let (mut counts, mut candidates) = (stats.empty_like(), Candidates::default());
            for (k, slot) in slots.iter_mut().enumerate() {
                let i = c * CPU_CHUNK + k;
                let r = k * so..(k + 1) * so;
                let v = judge(
                    &out[i * so..(i + 1) * so],
                    &cpu.envelope[r.clone()],
                    &cpu.math[r.clone()],
                    &cpu.reference[r.clone()],
                    &cpu.reference_value[r.clone()],
                    p.kernel.budget,
                    in_domain[i],
                    white[i],
                    p.kernel.relative_to_length,
                );
                counts.count(&v);
                candidates.offer(i, &v, || {
                    let pairs = |x: &[Interval]| x.iter().map(|e| (e.lo, e.hi)).collect();
                    let ends = |x: &[Envelope]| x.iter().map(|e| (e.lo, e.hi)).collect();
                    (ends(&cpu.envelope[r.clone()]), pairs(&cpu.math[r.clone()]))
                });
                slot.write(v);
            }
            (counts, candidates)
        },
    )?;
    // SAFETY: the chunks cover 0..n (for_each_cpu_chunk ran every chunk, or failed the call
    // above), and each wrote every one of its slots.
    unsafe { verdicts.set_len(n) };
    for (counts, candidates) in parts {
        stats.merge_counts(&counts);
        for (i, v, (envelope, math)) in candidates.in_order() {
            let r = i * so..(i + 1) * so;
            let record = || CaseRecord {
                args: args[i * si..(i + 1) * si].to_vec(),
                gpu: out[r.clone()].to_vec(),
                envelope,
                math,
                // the whole interval, not the point that stood for it
                reference: reference_interval(
                    &p.kernel,
                    &args[i * si..(i + 1) * si],
                    resources.as_ref(),
                )
                .iter()
                .map(|e| (e.lo, e.hi))
                .collect(),
                verdict: v,
            };
            keep(
                &mut stats.worst,
                &mut stats.failures,
                |r| &r.verdict,
                &v,
                record,
            );
        }
    }
    Ok(verdicts)
}

/// What an approximation costs: its relative distance from the exact kernel on the same f32
/// arguments, both evaluated by the reference in f64.
pub fn approximation_cost(kernel: &Kernel, exact: &Kernel, cases: &[Phys]) -> ApproxCost {
    let args = arguments(kernel, cases).args;
    let s = kernel.in_stride().max(1);
    let mut errs: Vec<f64> = args
        .chunks(s)
        .flat_map(|a| {
            let a: Vec<f64> = a.iter().map(|&x| x as f64).collect();
            let x = (kernel.twin.f64)(&a);
            let y = (exact.twin.f64)(&a);
            x.iter()
                .zip(y.iter())
                .map(|(&x, &y)| {
                    if y == 0.0 {
                        (x - y).abs()
                    } else {
                        ((x - y) / y).abs()
                    }
                })
                .collect::<Vec<_>>()
        })
        .collect();
    errs.sort_by(|a, b| a.total_cmp(b));
    let q = |f: f64| {
        errs.get(((errs.len() as f64 - 1.0) * f) as usize)
            .cloned()
            .unwrap_or(0.0)
    };
    ApproxCost {
        exact: exact.name.into(),
        rel_error_max: q(1.0),
        rel_error_median: q(0.5),
        rel_error_p95: q(0.95),
    }
}

/// Check `cases` for one kernel of `program` in batches; the statistics of all of them.
pub fn check_cases(
    kernel: Kernel,
    program: &Program,
    gpu: &Gpu,
    cases: &[Phys],
) -> Result<KernelStats, Error> {
    let mut stats = KernelStats::new(
        kernel.name,
        kernel.signature(),
        kernel.domain.describe,
        kernel.budget,
    );
    let p = prepare(kernel, program, gpu)?;
    for chunk in cases.chunks(1 << 16) {
        run_batch(&p, program, gpu, chunk, &mut stats)?;
    }
    stats.finish();
    Ok(stats)
}
