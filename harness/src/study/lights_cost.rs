//! What the area lights' approximations cost: each one's error against the truth (lights.rs)
//! beside the time of one evaluation, as the table and heat maps `pbrcheck bench lights` and the
//! report show.

use super::lights::*;
use crate::cases::Phys;
use crate::kernel::{find, Kernel};
use crate::Error;
use serde::Serialize;

/// One row of the cost table: a method's error and what one evaluation costs.
#[derive(Clone, Debug, Serialize)]
pub struct CostRow {
    #[serde(flatten)]
    pub error: MethodError,
    /// GPU time per evaluation of the kernel [ns], median of the repeats, wrapper I/O included.
    pub gpu_ns: Option<f64>,
    /// CPU time per evaluation [ns] on one thread (Monte Carlo, which has no GPU kernel).
    pub cpu_ns: Option<f64>,
}

/// The lights' cost tables and pictures, measured in one run.
#[derive(Clone, Debug, Serialize)]
pub struct LightsCost {
    pub cases_per_shape: usize,
    pub truth_samples: usize,
    pub distributions: Vec<(Shape, &'static str)>,
    pub rows: Vec<CostRow>,
    /// GPU time per evaluation of f0_from_reflectance (one f32 in, one out): the wrapper's own
    /// load, store and dispatch, the floor under every kernel's figure.
    pub gpu_floor_ns: f64,
    pub heat_maps: Vec<HeatMap>,
}

/// Sample counts of the Monte Carlo rows.
pub const MC_SAMPLES: &[usize] = &[4, 16, 64, 256];

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(|a, b| a.total_cmp(b));
    v[v.len() / 2]
}

/// GPU nanoseconds per evaluation of `kernel` on the arguments of `cases`, resident buffers,
/// median of `repeat` runs of 4 dispatches.
pub fn gpu_ns_per_eval(
    gpu: &crate::gpu::Gpu,
    program: &crate::shader::Program,
    kernel: Kernel,
    cases: &[Phys],
    repeat: usize,
) -> Result<f64, Error> {
    gpu_ns_per_eval_with(gpu, program, kernel, cases, repeat, &|_| {})
}

/// The same with each case's arguments edited first (a Monte Carlo kernel's sample count).
pub fn gpu_ns_per_eval_with(
    gpu: &crate::gpu::Gpu,
    program: &crate::shader::Program,
    kernel: Kernel,
    cases: &[Phys],
    repeat: usize,
    edit: &dyn Fn(&mut [f32]),
) -> Result<f64, Error> {
    let p = crate::check::prepare(kernel, program, gpu)?;
    let mut a = crate::check::arguments(&p.kernel, cases);
    for row in a.args.chunks_mut(p.kernel.in_stride()) {
        edit(row);
    }
    let n = a.kept.len().min(gpu.max_cases_per_dispatch(&p.gpu));
    // a sampling kernel's textures bound, as the checks bind them
    let bound = p.textures.as_ref().map(|(_, t)| t.bound());
    let none = crate::gpu::texture::Bound::NONE;
    let r = gpu.resident_with(
        &p.gpu,
        &a.args[..n * p.kernel.in_stride()],
        n,
        bound.as_ref().unwrap_or(&none),
    );
    gpu.dispatch_resident(&p.gpu, &r, 1);
    let times = (0..repeat.max(1))
        .map(|_| {
            let t = std::time::Instant::now();
            gpu.dispatch_resident(&p.gpu, &r, 4);
            t.elapsed().as_secs_f64() * 1e9 / (4 * n) as f64
        })
        .collect();
    Ok(median(times))
}

/// One row of the lights' table: what is measured against the truth.
#[derive(Clone, Copy, Debug)]
pub enum Row {
    /// A real-time approximation.
    Method(&'static Method),
    /// The GPU's grid Monte Carlo (area_sampling.wgsl) at n samples.
    GpuMonteCarlo(Shape, usize),
    /// The CPU's MIS Monte Carlo at n samples, for an integral some method approximates.
    MonteCarlo(Shape, Lobe, usize),
}

const SHAPES: [Shape; 4] = [Shape::Sphere, Shape::Disk, Shape::Rectangle, Shape::Tube];

/// The table's rows, in its order: the methods, the GPU's Monte Carlo at MC_SAMPLES, and the
/// CPU's for every integral some method approximates.
pub fn rows() -> Vec<Row> {
    let mut out: Vec<Row> = METHODS.iter().map(Row::Method).collect();
    for shape in SHAPES {
        out.extend(MC_SAMPLES.iter().map(|&n| Row::GpuMonteCarlo(shape, n)));
    }
    for shape in SHAPES {
        for lobe in [Lobe::Illuminance, Lobe::Specular, Lobe::SpecularNoFresnel] {
            if METHODS.iter().any(|m| m.shape == shape && m.lobe == lobe) {
                out.extend(MC_SAMPLES.iter().map(|&n| Row::MonteCarlo(shape, lobe, n)));
            }
        }
    }
    out
}

impl Row {
    fn shape_and_lobe(&self) -> (Shape, Lobe) {
        match *self {
            Row::Method(m) => (m.shape, m.lobe),
            Row::GpuMonteCarlo(shape, _) => (shape, Lobe::Illuminance),
            Row::MonteCarlo(shape, lobe, _) => (shape, lobe),
        }
    }
}

/// Every row's error against the truth at `samples` samples over `cases` cases per shape (each
/// shape's cases drawn once, seed 11; each integral's truth computed once). Deterministic: the
/// same arguments give the same figures, which docs/FINDINGS.md publishes.
pub fn lights_errors(cases: usize, samples: usize, progress: &dyn Fn(&str)) -> Vec<MethodError> {
    let evaluation: Vec<Vec<Phys>> = SHAPES.iter().map(|&s| light_cases(s, cases, 11)).collect();
    let index = |s: Shape| SHAPES.iter().position(|&x| x == s).expect("a listed shape");
    let mut truth_of: std::collections::HashMap<(Shape, Lobe), Vec<(f64, f64)>> =
        Default::default();
    rows()
        .into_iter()
        .map(|row| {
            let (shape, lobe) = row.shape_and_lobe();
            let cs = &evaluation[index(shape)];
            let t = truth_of.entry((shape, lobe)).or_insert_with(|| {
                progress(&format!("ground truth {shape:?} {lobe:?}"));
                truths(shape, lobe, cs, samples)
            });
            match row {
                Row::Method(m) => {
                    progress(m.kernel);
                    method_error(m, cs, t)
                }
                Row::GpuMonteCarlo(shape, n) => {
                    let kernel = find(sampling_kernel(shape)).expect("registered");
                    let strata = (n as f64).sqrt().round() as f32;
                    gpu_monte_carlo_error(shape, &kernel, strata, cs, t)
                }
                Row::MonteCarlo(shape, lobe, n) => monte_carlo_error(shape, lobe, n, cs, t),
            }
        })
        .collect()
}

/// Measure every light method and Monte Carlo at MC_SAMPLES over `cases` cases per shape, the
/// truth at `samples` samples (`lights_errors`), and what each costs on the GPU (or, for the
/// CPU's Monte Carlo, on one thread); heat maps of nx × ny cells. `progress` hears what is
/// being done.
pub fn lights_cost(
    gpu: &crate::gpu::Gpu,
    program: &crate::shader::Program,
    cases: usize,
    samples: usize,
    heat: (usize, usize),
    progress: &dyn Fn(&str),
) -> Result<LightsCost, Error> {
    let timing_cases: Vec<Phys> = light_cases(Shape::Rectangle, 1 << 16, 99);
    progress("GPU floor");
    let floor = gpu_ns_per_eval(
        gpu,
        program,
        find("f0_from_reflectance").unwrap(),
        &timing_cases,
        5,
    )?;
    let errors = lights_errors(cases, samples, progress);
    // each shape's timing cases, drawn once for every row that uses them
    let timing: Vec<Vec<Phys>> = SHAPES
        .iter()
        .map(|&s| light_cases(s, 1 << 16, 99))
        .collect();
    let index = |s: Shape| SHAPES.iter().position(|&x| x == s).expect("a listed shape");
    let mut out = Vec::new();
    for (row, error) in rows().into_iter().zip(errors) {
        let (gpu_ns, cpu_ns) = match row {
            Row::Method(m) => {
                progress(&format!("timing {}", m.kernel));
                let tc = &timing[index(m.shape)];
                let ns = gpu_ns_per_eval(gpu, program, find(m.kernel).unwrap(), tc, 5)?;
                (Some(ns), None)
            }
            Row::GpuMonteCarlo(shape, n) => {
                progress(&format!("timing GPU Monte Carlo {shape:?} {n}"));
                let kernel = find(sampling_kernel(shape)).expect("registered");
                let strata = (n as f64).sqrt().round() as f32;
                let tc = &timing[index(shape)][..1 << 14];
                let ns = gpu_ns_per_eval_with(gpu, program, kernel, tc, 3, &|row| {
                    let k = row.len() - 3;
                    row[k] = strata;
                })?;
                (Some(ns), None)
            }
            Row::MonteCarlo(shape, lobe, n) => {
                progress(&format!("timing Monte Carlo {shape:?} {lobe:?} {n}"));
                let c = &light_cases(shape, 1, 11)[0];
                let (s, light) = (c.surface(), c.light());
                let reps = (200_000 / n).max(20);
                let t = std::time::Instant::now();
                for i in 0..reps {
                    std::hint::black_box(truth(shape, lobe, &s, &light, n, i as u64));
                }
                (None, Some(t.elapsed().as_secs_f64() * 1e9 / reps as f64))
            }
        };
        out.push(CostRow {
            error,
            gpu_ns,
            cpu_ns,
        });
    }
    let rows = out;
    let mut heat_maps = Vec::new();
    for m in METHODS {
        progress(&format!("heat map {}", m.kernel));
        heat_maps.push(heat_map(m, heat.0, heat.1, samples));
    }
    Ok(LightsCost {
        cases_per_shape: cases,
        truth_samples: samples,
        distributions: SHAPES.iter().map(|&s| (s, distribution(s))).collect(),
        rows,
        gpu_floor_ns: floor,
        heat_maps,
    })
}

/// The integral's name in the published table.
fn integral_name(lobe: Lobe) -> &'static str {
    match lobe {
        Lobe::Illuminance => "E",
        Lobe::Specular => "specular",
        Lobe::SpecularNoFresnel => "specular, F = 1",
    }
}

/// A row's error cells in the published table (docs/FINDINGS.md): shape, integral, method, and
/// the relative error's mean, median and 95th percentile.
pub fn error_cells(e: &MethodError) -> String {
    format!(
        "| {:?} | {} | {} | {:.2e} | {:.2e} | {:.2e} |",
        e.shape,
        integral_name(e.lobe),
        e.label,
        e.mean_rel_error,
        e.median_rel_error,
        e.p95_rel_error
    )
}

impl LightsCost {
    /// The table as docs/FINDINGS.md publishes it: the error cells, then what one evaluation
    /// costs (measured, so it varies from run to run; the error cells do not).
    pub fn markdown(&self) -> String {
        let mut out = String::from(
            "| shape | integral | method | mean | median | p95 | GPU ns/eval | CPU ns/eval |\n\
             | --- | --- | --- | ---: | ---: | ---: | ---: | ---: |\n",
        );
        for r in &self.rows {
            let ns = |x: Option<f64>| x.map(|v| format!("{v:.1}")).unwrap_or_else(|| "–".into());
            out.push_str(&format!(
                "{} {} | {} |\n",
                error_cells(&r.error),
                ns(r.gpu_ns),
                ns(r.cpu_ns)
            ));
        }
        out
    }

    /// The table as text.
    pub fn table(&self) -> String {
        let mut out = format!(
            "{:<10} {:<12} {:<36} {:>10} {:>10} {:>10} {:>10} {:>6} {:>11} {:>11}\n",
            "shape",
            "integral",
            "method",
            "mean err",
            "median",
            "p95 err",
            "truth SE",
            "dark",
            "GPU ns/eval",
            "CPU ns/eval"
        );
        for r in &self.rows {
            let e = &r.error;
            let ns = |x: Option<f64>| x.map(|v| format!("{v:.1}")).unwrap_or_else(|| "–".into());
            out.push_str(&format!(
                "{:<10} {:<12} {:<36} {:>10.2e} {:>10.2e} {:>10.2e} {:>10.1e} {:>6} {:>11} {:>11}\n",
                format!("{:?}", e.shape),
                format!("{:?}", e.lobe),
                e.label,
                e.mean_rel_error,
                e.median_rel_error,
                e.p95_rel_error,
                e.truth_rel_std_error,
                e.dark,
                ns(r.gpu_ns),
                ns(r.cpu_ns),
            ));
        }
        out.push_str(&format!(
            "{} cases per shape, truth at {} samples (MIS); GPU floor (wrapper I/O, f0_from_reflectance) {:.1} ns/eval\n",
            self.cases_per_shape, self.truth_samples, self.gpu_floor_ns
        ));
        for (s, d) in &self.distributions {
            out.push_str(&format!("{s:?}: {d}\n"));
        }
        out
    }
}
