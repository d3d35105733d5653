//! `pbrcheck check`.

use crate::{load_program, open_gpu, with_spinner, Failure, GpuArgs, ShaderArgs, EXIT_FAIL};
use harness::cases;
use harness::check::{approximation_cost, prepare, run_batch};
use harness::kernel::{find, registry, Kernel};
use harness::report;
use harness::verdict::KernelStats;
use indicatif::{ProgressBar, ProgressStyle};
use std::path::PathBuf;

#[derive(clap::Args)]
pub struct CheckArgs {
    /// Check only this kernel (repeatable; default: every kernel the shader defines).
    #[arg(long = "kernel", value_name = "NAME")]
    pub kernels: Vec<String>,
    /// Random cases per kernel, on top of the hard-case catalog.
    #[arg(long, default_value_t = 10_000_000)]
    pub cases: usize,
    /// Seed of the random cases: the same seed gives the same cases.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Write index.html, summary.json and junit.xml into this folder.
    #[arg(long, value_name = "DIR")]
    pub report: Option<PathBuf>,
    /// With --report: leave out the area lights' error tables and heat maps.
    #[arg(long)]
    pub no_lights_cost: bool,
    /// With --report: leave out image based lighting's error tables and heat maps.
    #[arg(long)]
    pub no_ibl_cost: bool,
    /// Leave out the bakes' GPU-against-CPU check (run when no --kernel is named).
    #[arg(long)]
    pub no_bakes: bool,
    #[command(flatten)]
    pub shader: ShaderArgs,
    #[command(flatten)]
    pub gpu: GpuArgs,
}

/// Cases per batch (one dispatch, then the CPU verdicts).
const BATCH: usize = 1 << 16;

pub fn run(a: CheckArgs) -> Result<u8, Failure> {
    let program = load_program(&a.shader)?;
    let user_shader = !a.shader.shaders.is_empty();
    let kernels: Vec<Kernel> = if a.kernels.is_empty() {
        // With a user's file, the kernels it defines; with the shipped library, all of them.
        registry()
            .into_iter()
            .filter(|k| !user_shader || program.function(k.name).is_some())
            .collect()
    } else {
        let mut v = Vec::new();
        for n in &a.kernels {
            v.push(find(n).ok_or_else(|| {
                let names: Vec<&str> = registry().iter().map(|k| k.name).collect();
                Failure::usage(format!("no kernel {n:?}; kernels: {}", names.join(", ")))
            })?);
        }
        v
    };
    if kernels.is_empty() {
        let names: Vec<String> = registry().iter().map(|k| k.signature()).collect();
        return Err(Failure::usage(format!(
            "the shader defines none of pbrcheck's kernels:\n  {}",
            names.join("\n  ")
        )));
    }
    let gpu = open_gpu(&a.gpu)?;
    let adapter = gpu.report();
    eprintln!(
        "adapter: {} ({}, {})",
        adapter.name, adapter.driver, adapter.driver_info
    );
    let catalog = cases::catalog();
    let mut all = Vec::new();
    for k in kernels {
        let exact = k.approximates.and_then(find);
        let mut stats = KernelStats::new(k.name, k.signature(), k.domain.describe, k.budget);
        let p = prepare(k, &program, &gpu).map_err(|e| Failure::usage(e.0))?;
        let total = catalog.len() + a.cases;
        let bar = ProgressBar::new(total as u64);
        bar.set_style(
            ProgressStyle::with_template(
                "{prefix:>24} [{bar:30}] {pos}/{len} cases {per_sec} eta {eta}",
            )
            .unwrap()
            .progress_chars("=> "),
        );
        bar.set_prefix(p.kernel.name);
        run_batch(&p, &program, &gpu, &catalog, &mut stats).map_err(Failure::usage)?;
        bar.inc(catalog.len() as u64);
        let mut done = 0;
        let mut seed = a.seed;
        while done < a.cases {
            let n = BATCH.min(a.cases - done);
            let batch = cases::sample(n, seed);
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            run_batch(&p, &program, &gpu, &batch, &mut stats).map_err(Failure::usage)?;
            done += n;
            bar.inc(n as u64);
        }
        bar.finish_and_clear();
        stats.finish();
        if let Some(e) = exact {
            stats.approximation = Some(approximation_cost(
                &p.kernel,
                &e,
                &cases::sample(100_000, a.seed),
            ));
        }
        eprintln!("{}", report::table_row(&stats));
        all.push(stats);
    }
    println!("{}", report::table(&all));
    // The bakes, GPU against CPU, on the furnace, the sun and a real map (small: 32 px faces, 5
    // levels, 64 samples; the check is texel by texel, so size adds nothing but time).
    let mut bakes = Vec::new();
    if a.kernels.is_empty() && !a.no_bakes && program.function("prefiltered_radiance").is_some() {
        for name in ["white", "sun", "courtyard"] {
            let env = harness::environment::load(name, 32).map_err(Failure::usage)?;
            let mut checked =
                harness::bake::check_prefilter(&gpu, &program, name, &env.cube, 5, 64)
                    .map_err(|e| Failure::usage(e.0))?;
            if program.function("sh9_projection").is_some() {
                checked.push(
                    harness::bake::check_sh9(&gpu, &program, name, &env.cube)
                        .map_err(|e| Failure::usage(e.0))?,
                );
            }
            for b in &checked {
                eprintln!(
                    "bake {} {:<10} {}: {} values, {} outside the bound, worst {:.2e} of it  {}",
                    b.function,
                    b.environment,
                    b.part,
                    b.values,
                    b.outside,
                    b.worst_ratio,
                    if b.pass() { "PASS" } else { "FAIL" }
                );
            }
            bakes.extend(checked);
        }
    }
    if let Some(dir) = &a.report {
        let cmd = std::env::args().collect::<Vec<_>>().join(" ");
        // What the light approximations cost, when the program has them (smaller than `pbrcheck
        // bench lights`: 200 cases per shape, 4096-sample truth, 12 × 8 heat maps).
        let has_lights = harness::approximation::METHODS
            .iter()
            .all(|m| program.function(m.kernel).is_some());
        let lights = if has_lights && !a.no_lights_cost {
            let c = with_spinner("what accuracy costs: ", |progress| {
                harness::approximation::lights_cost(&gpu, &program, 200, 4096, (12, 8), progress)
            })
            .map_err(Failure::usage)?;
            Some(c)
        } else {
            None
        };
        // What image based lighting costs (smaller than `pbrcheck bench ibl`: 32 px faces,
        // 1024-sample truth, 8 × 6 cells of one case each, 50 LD probes, 500 DFG points).
        let ibl = if !a.no_ibl_cost && program.function("prefiltered_radiance").is_some() {
            let settings = harness::ibl_cost::IblSettings {
                face_width: 32,
                levels: 5,
                truth_samples: 1024,
                cells: (8, 6),
                cases_per_cell: 1,
                ld_probes: 50,
                dfg_points: 500,
                ..Default::default()
            };
            let c = with_spinner("what accuracy costs: ", |progress| {
                harness::ibl_cost::ibl_cost(&gpu, &program, &settings, progress)
            })
            .map_err(Failure::usage)?;
            Some(c)
        } else {
            None
        };
        let extras = report::Extras {
            bakes: &bakes,
            lights: lights.as_ref(),
            ibl: ibl.as_ref(),
        };
        report::write_check_report(dir, &all, &adapter, &cmd, a.seed, &extras).map_err(|e| {
            Failure {
                code: EXIT_FAIL,
                message: format!("{}: cannot write the report: {e}", dir.display()),
            }
        })?;
        eprintln!("report: {}", dir.join("index.html").display());
    }
    Ok(
        if all.iter().all(|s| s.pass()) && bakes.iter().all(|b| b.pass()) {
            0
        } else {
            EXIT_FAIL
        },
    )
}
