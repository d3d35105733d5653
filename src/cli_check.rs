//! `pbrcheck check`: the driver's check, with progress bars and the report.

use crate::{load_program, open_gpu, GpuArgs, ShaderArgs, EXIT_FAIL};
use harness::report;
use harness::{Check, Error, Progress};
use indicatif::{ProgressBar, ProgressStyle};
use std::path::PathBuf;

#[derive(clap::Args)]
pub struct CheckArgs {
    /// Check only this kernel (repeatable; default: every kernel the shader defines).
    #[arg(long = "kernel", value_name = "NAME")]
    pub kernels: Vec<String>,
    /// Random cases per kernel, on top of the hard-case catalog: 0 to 10⁹ (batches stream, so
    /// memory does not grow with it; 10⁹ takes a day here).
    #[arg(long, default_value_t = harness::driver::MAIN_JOB_CASES,
          value_parser = crate::count(0, 1_000_000_000))]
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

pub fn run(a: CheckArgs) -> Result<u8, Error> {
    // a report that cannot be written is refused before the work, not after it
    if let Some(dir) = &a.report {
        report::check_writable(dir).map_err(|e| Error::output(dir, e))?;
    }
    let program = load_program(&a.shader)?;
    let with_report = a.report.is_some();
    let check = Check::new(&program)?
        .kernels(&a.kernels)?
        .cases(a.cases)
        .seed(a.seed)
        .bakes(!a.no_bakes)
        .studies(
            with_report && !a.no_lights_cost,
            with_report && !a.no_ibl_cost,
        )
        .command(std::env::args().collect::<Vec<_>>().join(" "));
    let gpu = open_gpu(&a.gpu)?;
    let adapter = gpu.report();
    eprintln!(
        "adapter: {} ({}, {})",
        adapter.name, adapter.driver, adapter.driver_info
    );
    let mut bar: Option<ProgressBar> = None;
    let spinner = ProgressBar::hidden();
    let result = check.run_with(&gpu, &mut |p| match p {
        Progress::Kernel { name, cases } => {
            let b = ProgressBar::new(cases as u64);
            b.set_style(
                ProgressStyle::with_template(
                    "{prefix:>24} [{bar:30}] {pos}/{len} cases {per_sec} eta {eta}",
                )
                .expect("a valid template")
                .progress_chars("=> "),
            );
            b.set_prefix(name.to_string());
            bar = Some(b);
        }
        Progress::Cases(n) => {
            if let Some(b) = &bar {
                b.inc(n as u64);
            }
        }
        Progress::KernelDone(stats) => {
            if let Some(b) = bar.take() {
                b.finish_and_clear();
            }
            eprintln!("{}", report::table_row(stats));
        }
        Progress::Bake(b) => eprintln!(
            "bake {} {:<10} {}: {} values, {} outside the bound, worst {:.2e} of it  {}",
            b.function,
            b.environment,
            b.part,
            b.values,
            b.outside,
            b.worst_ratio,
            if b.pass() { "PASS" } else { "FAIL" }
        ),
        Progress::Study(what) => {
            if spinner.is_hidden() {
                spinner.set_draw_target(indicatif::ProgressDrawTarget::stderr());
                spinner.enable_steady_tick(std::time::Duration::from_millis(200));
            }
            spinner.set_message(format!("what accuracy costs: {what}"));
        }
    });
    spinner.finish_and_clear();
    let report = result?;
    outln!("{}", report::table(&report.kernels));
    if let Some(dir) = &a.report {
        report.write(dir)?;
        eprintln!("report: {}", dir.join("index.html").display());
    }
    Ok(if report.passed() { 0 } else { EXIT_FAIL })
}
