//! `pbrcheck check`: the driver's check, with progress bars and the report.

use crate::{load_program, open_gpu, GpuArgs, ShaderArgs, EXIT_FAIL};
use harness::report;
use harness::scene::{file::MAX_PIXELS, output, Scene};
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
    /// Render and check this scene too (repeatable; a folder means every .toml in it): the
    /// GPU's image, the CPU reference's with every pixel's verdicts and the Monte Carlo truth,
    /// under scenes/ in the report. A pixel failing conformance or correctness fails the check.
    #[arg(long = "scene", value_name = "SCENE.toml|DIR")]
    pub scenes: Vec<PathBuf>,
    /// The scenes at W × H pixels instead of their cameras' sizes (at most 4 Mpx).
    #[arg(long, num_args = 2, value_names = ["W", "H"], value_parser = crate::count(1, 1 << 16))]
    pub size: Option<Vec<usize>>,
    /// The truth's Monte Carlo iterations per area light and pixel of a scene (1 to 65536).
    #[arg(long, default_value_t = 256, value_parser = crate::count(1, 1 << 16))]
    pub samples: usize,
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
    let scenes = load_scenes(&a.scenes, a.size.as_deref())?;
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
        .scenes(scenes, a.samples)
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
        Progress::Scene(what) => {
            if spinner.is_hidden() {
                spinner.set_draw_target(indicatif::ProgressDrawTarget::stderr());
                spinner.enable_steady_tick(std::time::Duration::from_millis(200));
            }
            spinner.set_message(format!("scene {what}"));
        }
        Progress::SceneDone { name, render } => {
            spinner.suspend(|| {
                eprintln!(
                    "scene {name}: {}  {}",
                    output::line(render),
                    output::verdict(render)
                )
            });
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

/// The scenes named: each file, and every .toml of each folder in name order, loaded and checked
/// before any work; `size` overrides their cameras'.
pub fn load_scenes(paths: &[PathBuf], size: Option<&[usize]>) -> Result<Vec<Scene>, Error> {
    let mut files = Vec::new();
    for p in paths {
        if p.is_dir() {
            let mut in_dir: Vec<PathBuf> = std::fs::read_dir(p)
                .map_err(|e| Error::input(format!("{}: cannot read: {e}", p.display())))?
                .filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|f| f.extension().is_some_and(|x| x == "toml"))
                .collect();
            in_dir.sort();
            if in_dir.is_empty() {
                return Err(Error::input(format!(
                    "{}: no .toml scene in it",
                    p.display()
                )));
            }
            files.extend(in_dir);
        } else {
            files.push(p.clone());
        }
    }
    files
        .iter()
        .map(|f| {
            let mut scene = Scene::load(f)?;
            if let Some(&[w, h]) = size {
                if (w * h) as u64 > MAX_PIXELS {
                    return Err(Error::input(format!(
                        "--size {w} {h}: at most {MAX_PIXELS} pixels"
                    )));
                }
                scene.camera.size = [w as u32, h as u32];
            }
            for w in &scene.warnings {
                eprintln!("warning: {}: {w}", f.display());
            }
            Ok(scene)
        })
        .collect()
}
