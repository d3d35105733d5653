//! What image based lighting's accuracy costs: the split sum against the environment's MIS
//! ground truth, per environment, with and without the specular dominant direction; the
//! prefiltered radiance's error against its sample count, with the bake's time on the GPU and on
//! the CPU; and the DFG table's error against its resolution and parametrization.
#![allow(non_snake_case)]

use crate::bake::{
    bake_dfg, bake_environment, level_roughness, prefilter_cpu, prefilter_gpu, Baked, DfgAxis,
    DfgTable, DFG_BAKE_SAMPLES,
};
use crate::environment::load;
use crate::gpu::Gpu;
use crate::shader::Program;
use crate::study::lights::{beyond_noise, quantile, HeatMap};
use crate::Error;
use cpu_ref::ibl::{
    env_brdf_approx_scale_bias, ibl_diffuse_radiance, ibl_specular_radiance,
    ibl_specular_radiance_mirror, irradiance_sh9,
};
use cpu_ref::ibl_bake::{dfg_integrals, prefiltered_radiance};
use cpu_ref::truth::environment::{diffuse_radiance, specular_radiance, EnvironmentSampler};
use cpu_ref::truth::sampling::Rng;
use images::luminance;
use rayon::prelude::*;
use serde::Serialize;
use std::time::Instant;
use wgsl_cpu::texture::cubemap::normalize;
use wgsl_cpu::texture::texture2d::Texture2d;
use wgsl_cpu::Vec3;

/// The environments measured: the furnace, the sun (the hard case), the three real maps.
pub const ENVIRONMENTS: &[&str] = &["white", "sun", "courtyard", "interior", "sunset"];

/// The prefiltered levels of a cube `face_width` wide: down to 4 px faces, at most 6.
pub fn levels_for(face_width: usize) -> usize {
    (face_width.trailing_zeros() as usize)
        .saturating_sub(1)
        .clamp(1, 6)
}

/// What a run measures with (by default, `pbrcheck bench ibl`'s).
#[derive(Clone, Copy, Debug, Serialize)]
pub struct IblSettings {
    pub face_width: usize,
    pub levels: usize,
    pub ld_samples: u32,
    pub dfg_size: usize,
    pub dfg_samples: u32,
    pub truth_samples: usize,
    /// Roughness × ⟨n·v⟩ cells, and cases (random normals and view azimuths) per cell.
    pub cells: (usize, usize),
    pub cases_per_cell: usize,
    /// Random directions per prefiltered level where LD is compared with its reference, and
    /// random (⟨n·v⟩, r) where the DFG table is.
    pub ld_probes: usize,
    pub dfg_points: usize,
    /// Also bake with Khronos' glTF-IBL-Sampler when it is installed (`peer::find`).
    pub peer: bool,
}

impl Default for IblSettings {
    fn default() -> Self {
        IblSettings {
            face_width: 64,
            levels: levels_for(64),
            ld_samples: 1024,
            dfg_size: 128,
            dfg_samples: DFG_BAKE_SAMPLES,
            truth_samples: 4096,
            cells: (10, 8),
            cases_per_cell: 3,
            ld_probes: 200,
            dfg_points: 2000,
            peer: false,
        }
    }
}

/// The split sum's specular radiance as shaders/ibl.wgsl computes it, in f64 on the baked
/// textures (cpu_ref's twins of `ibl_specular_radiance` and `ibl_specular_radiance_mirror`).
#[allow(clippy::too_many_arguments)]
pub fn split_sum_specular(
    b: &Baked,
    dfg: &Texture2d,
    n: [f64; 3],
    v: [f64; 3],
    r: f64,
    f0: [f64; 3],
    f90: f64,
    dominant: bool,
) -> [f64; 3] {
    let v3 = |a: [f64; 3]| Vec3::new(a[0], a[1], a[2]);
    let f = if dominant {
        ibl_specular_radiance
    } else {
        ibl_specular_radiance_mirror
    };
    f(&b.ld, dfg, v3(n), v3(v), f0, f90, r)
}

/// Lambert's and Burley's diffuse radiance (albedo 1) from the SH irradiance: E(n)/π, and for
/// Burley times the table's third channel, its albedo at (⟨n·v⟩, r) (the twin of
/// `ibl_diffuse_radiance`).
pub fn split_sum_diffuse(
    b: &Baked,
    dfg: &Texture2d,
    n: [f64; 3],
    v: [f64; 3],
    r: f64,
    lambert: bool,
) -> [f64; 3] {
    let v3 = |a: [f64; 3]| Vec3::new(a[0], a[1], a[2]);
    let c = b.sh.map(v3);
    if lambert {
        let e = irradiance_sh9(v3(n), c[0], c[1], c[2], c[3], c[4], c[5], c[6], c[7], c[8]);
        e.scale(1.0 / std::f64::consts::PI).to_array()
    } else {
        ibl_diffuse_radiance(dfg, v3(n), v3(v), r, c)
    }
}

/// One case of the split sum's measurement: a world normal, a view at ⟨n·v⟩ from it, roughness.
#[derive(Clone, Copy, Debug)]
pub struct Case {
    pub n: [f64; 3],
    pub v: [f64; 3],
    pub r: f64,
    pub NoV: f64,
    pub cell: (usize, usize),
}

/// Cell centres: roughness from 0.05 to 1 across, ⟨n·v⟩ from 0.05 to 1 up.
pub fn cell_centres(nx: usize, ny: usize) -> (Vec<f64>, Vec<f64>) {
    let c = |i: usize, n: usize| 0.05 + 0.95 * (i as f64 + 0.5) / n as f64;
    (
        (0..nx).map(|i| c(i, nx)).collect(),
        (0..ny).map(|j| c(j, ny)).collect(),
    )
}

/// `per_cell` cases in each cell, with normals uniform over the sphere and view azimuths uniform.
pub fn cases(s: &IblSettings, seed: u64) -> Vec<Case> {
    let (rs, nvs) = cell_centres(s.cells.0, s.cells.1);
    let mut rng = Rng::new(seed);
    let mut out = Vec::new();
    for (j, &NoV) in nvs.iter().enumerate() {
        for (i, &r) in rs.iter().enumerate() {
            for _ in 0..s.cases_per_cell {
                let (n, _) = cpu_ref::truth::sampling::sample_sphere(rng.uniform(), rng.uniform());
                let (t1, t2) = cpu_ref::truth::sampling::frame(n);
                let phi = 2.0 * std::f64::consts::PI * rng.uniform();
                let st = (1.0 - NoV * NoV).sqrt();
                let v = t1.scale(st * phi.cos()) + t2.scale(st * phi.sin()) + n.scale(NoV);
                out.push(Case {
                    n: n.to_array(),
                    v: normalize(v.to_array()),
                    r,
                    NoV,
                    cell: (i, j),
                });
            }
        }
    }
    out
}

/// One row of the split sum's table.
#[derive(Clone, Debug, Serialize)]
pub struct SplitSumError {
    pub environment: String,
    pub method: String,
    pub cases: usize,
    pub mean_rel_error: f64,
    pub median_rel_error: f64,
    pub p95_rel_error: f64,
    /// The mean over cases with r ≥ 0.8, where the report saw the off-specular peak.
    pub mean_rel_error_rough: f64,
    pub truth_rel_std_error: f64,
}

fn summarize(environment: &str, method: &str, rows: &[(f64, f64, f64)]) -> SplitSumError {
    let mut errs: Vec<f64> = rows.iter().map(|r| r.0).collect();
    let mut ses: Vec<f64> = rows.iter().map(|r| r.1).collect();
    let rough: Vec<f64> = rows.iter().filter(|r| r.2 >= 0.8).map(|r| r.0).collect();
    // NaN for no cases (a grid without r ≥ 0.8 cells), not a mean of 0
    let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;
    SplitSumError {
        environment: environment.into(),
        method: method.into(),
        cases: rows.len(),
        mean_rel_error: mean(&errs),
        median_rel_error: quantile(&mut errs, 0.5),
        p95_rel_error: quantile(&mut errs, 0.95),
        mean_rel_error_rough: mean(&rough),
        truth_rel_std_error: quantile(&mut ses, 0.5),
    }
}

/// Prefiltered radiance against its sample count on one environment.
#[derive(Clone, Debug, Serialize)]
pub struct LdRow {
    pub environment: String,
    pub samples: u32,
    /// Mean relative error (luminance) over the directions probed, against the estimator at
    /// `reference_samples`, for the levels above 0.
    pub mean_rel_error: f64,
    pub p95_rel_error: f64,
    pub gpu_bake_ms: f64,
    pub cpu_bake_ms: f64,
}

/// The DFG table against its resolution and parametrization.
#[derive(Clone, Debug, Serialize)]
pub struct DfgRow {
    pub size: usize,
    pub axis: DfgAxis,
    /// Mean and largest absolute error of a bilinear fetch of (DFG1, DFG2, Burley albedo).
    pub mean_abs_error: [f64; 3],
    pub max_abs_error: [f64; 3],
    pub gpu_bake_ms: f64,
}

/// An analytic stand-in for the DFG table against the integrals `DfgRow` is measured against, and
/// the GPU time of one evaluation beside the table's bilinear fetch, measured side by side.
#[derive(Clone, Debug, Serialize)]
pub struct DfgApproxRow {
    pub method: &'static str,
    /// Mean and largest absolute error of (DFG1, DFG2).
    pub mean_abs_error: [f64; 2],
    pub max_abs_error: [f64; 2],
    /// GPU ns per evaluation of the method's kernel and of `dfg_lookup` (on the kernels' 16² DFG
    /// table), resident buffers, wrapper I/O included (median of 5).
    pub gpu_ns: f64,
    pub table_gpu_ns: f64,
}

/// The DFG table's lookup along one edge of its domain (⟨n·v⟩, r) ∈ [0, 1]²: its largest errors
/// against the integrals there, where the table spans the edge (both its coordinates, √⟨n·v⟩ and
/// r, at least 1/size: between its texels) and where the lookup clamps to its first row or
/// column (below).
#[derive(Clone, Debug, Serialize)]
pub struct DfgEdgeRow {
    pub size: usize,
    pub edge: &'static str,
    /// Largest absolute error of (DFG1, DFG2, Burley albedo) where the table spans the edge and
    /// where it clamps (`None` where no point of the edge falls there).
    pub spanned: Option<[f64; 3]>,
    pub clamped: Option<[f64; 3]>,
}

#[derive(Clone, Debug, Serialize)]
pub struct IblCost {
    pub settings: IblSettings,
    pub split_sum: Vec<SplitSumError>,
    pub ld: Vec<LdRow>,
    pub ld_reference_samples: u32,
    pub dfg: Vec<DfgRow>,
    pub dfg_approx: Vec<DfgApproxRow>,
    pub dfg_edges: Vec<DfgEdgeRow>,
    pub dfg_reference_samples: u32,
    pub heat_maps: Vec<HeatMap>,
    /// Per environment: whether the cache had its prefiltered mips.
    pub bakes: Vec<(String, bool)>,
    /// The peer's bakes beside pbrcheck's on the courtyard: its own lod (bias 0), and its lod
    /// biased to match pbrcheck's; or why there are none.
    pub peer: Vec<crate::study::peer::Comparison>,
    pub peer_status: String,
}

/// The prefiltering's reference sample count (its own error is then ~1/8 of 1024 samples').
pub const LD_REFERENCE_SAMPLES: u32 = 65536;
/// The DFG reference's Hammersley points per evaluation.
pub const DFG_REFERENCE_SAMPLES: u32 = 65536;

/// Measure everything; `progress` hears what is being done.
pub fn ibl_cost(
    gpu: &Gpu,
    program: &Program,
    s: &IblSettings,
    progress: &dyn Fn(&str),
) -> Result<IblCost, Error> {
    progress("DFG table");
    let (dfg, _) = bake_dfg(gpu, program, s.dfg_size, DfgAxis::Roughness, s.dfg_samples)?;
    let dfg = dfg.texture();
    let cs = cases(s, 7);
    let (rs, nvs) = cell_centres(s.cells.0, s.cells.1);
    let mut split_sum = Vec::new();
    let mut heat_maps = Vec::new();
    let mut bakes = Vec::new();
    for name in ENVIRONMENTS {
        progress(&format!("baking {name}"));
        let (b, hit) = bake_environment(gpu, program, name, s.face_width, s.levels, s.ld_samples)?;
        bakes.push((name.to_string(), hit));
        progress(&format!("ground truth for {name}"));
        let sampler = EnvironmentSampler::new(&b.cube);
        // (mirror error, dominant error, truth SE, Lambert error, Burley error, diffuse SE) per case
        let rows: Vec<Option<[f64; 6]>> = cs
            .par_iter()
            .enumerate()
            .map(|(k, c)| {
                let t = specular_radiance(
                    &b.cube,
                    &sampler,
                    c.n,
                    c.v,
                    [1.0; 3],
                    1.0,
                    c.r,
                    s.truth_samples,
                    100 + k as u64,
                );
                let (tv, tse) = (luminance(t.value), luminance(t.std_error));
                if tv <= 0.0 {
                    return None;
                }
                let m = luminance(split_sum_specular(
                    &b, &dfg, c.n, c.v, c.r, [1.0; 3], 1.0, false,
                ));
                let d = luminance(split_sum_specular(
                    &b, &dfg, c.n, c.v, c.r, [1.0; 3], 1.0, true,
                ));
                let tl = diffuse_radiance(
                    &b.cube,
                    &sampler,
                    c.n,
                    c.v,
                    c.r,
                    true,
                    s.truth_samples,
                    200 + k as u64,
                );
                let tb = diffuse_radiance(
                    &b.cube,
                    &sampler,
                    c.n,
                    c.v,
                    c.r,
                    false,
                    s.truth_samples,
                    300 + k as u64,
                );
                let l = luminance(split_sum_diffuse(&b, &dfg, c.n, c.v, c.r, true));
                let bu = luminance(split_sum_diffuse(&b, &dfg, c.n, c.v, c.r, false));
                let rel = |x: f64, t: [f64; 3], se: [f64; 3]| {
                    beyond_noise(x, luminance(t), luminance(se))
                };
                Some([
                    beyond_noise(m, tv, tse),
                    beyond_noise(d, tv, tse),
                    tse / tv,
                    rel(l, tl.value, tl.std_error),
                    rel(bu, tb.value, tb.std_error),
                    luminance(tl.std_error) / luminance(tl.value),
                ])
            })
            .collect();
        let pick = |e: usize, se: usize| -> Vec<(f64, f64, f64)> {
            cs.iter()
                .zip(&rows)
                .filter_map(|(c, r)| r.map(|r| (r[e], r[se], c.r)))
                .collect()
        };
        split_sum.push(summarize(
            &b.name,
            "split sum, mirror direction",
            &pick(0, 2),
        ));
        split_sum.push(summarize(
            &b.name,
            "split sum, dominant direction",
            &pick(1, 2),
        ));
        split_sum.push(summarize(&b.name, "SH irradiance, Lambert", &pick(3, 5)));
        split_sum.push(summarize(
            &b.name,
            "SH irradiance × DFG Burley",
            &pick(4, 5),
        ));
        for (e, label) in [(0, "mirror"), (1, "dominant")] {
            let mut values = vec![0.0; s.cells.0 * s.cells.1];
            let mut counts = vec![0usize; values.len()];
            for (c, r) in cs.iter().zip(&rows) {
                if let Some(r) = r {
                    let k = c.cell.1 * s.cells.0 + c.cell.0;
                    values[k] += r[e];
                    counts[k] += 1;
                }
            }
            let values = values
                .iter()
                .zip(&counts)
                .map(|(v, &n)| if n == 0 { f64::NAN } else { v / n as f64 })
                .collect();
            heat_maps.push(HeatMap {
                title: format!("{}: split sum, {label} direction", b.name),
                x_label: "perceptual roughness r".into(),
                y_label: "⟨n·v⟩".into(),
                x: rs.clone(),
                y: nvs.clone(),
                values,
            });
        }
    }
    let ld = ld_rows(gpu, program, s, progress)?;
    let (dfg_rows, dfg_approx) = dfg_rows(gpu, program, s, progress)?;
    let dfg_edges = dfg_edge_rows(gpu, program, s, progress)?;
    let (peer, peer_status) = peer_rows(gpu, program, s, progress);
    Ok(IblCost {
        settings: *s,
        split_sum,
        ld,
        ld_reference_samples: LD_REFERENCE_SAMPLES,
        dfg: dfg_rows,
        dfg_approx,
        dfg_edges,
        dfg_reference_samples: DFG_REFERENCE_SAMPLES,
        heat_maps,
        bakes,
        peer,
        peer_status,
    })
}

/// Khronos' glTF-IBL-Sampler on the courtyard at the run's face width, when asked for and
/// installed, at pbrcheck's own sample counts.
fn peer_rows(
    gpu: &Gpu,
    program: &Program,
    s: &IblSettings,
    progress: &dyn Fn(&str),
) -> (Vec<crate::study::peer::Comparison>, String) {
    use crate::study::peer;
    if !s.peer {
        return (vec![], "not asked for".into());
    }
    let cli = match peer::locate() {
        Ok(c) => c,
        Err(why) => return (vec![], why.to_string()),
    };
    let work = std::env::temp_dir().join(format!("pbrcheck-peer-{}", std::process::id()));
    let mut out = Vec::new();
    for bias in [0.0, -peer::PEER_LOD_OFFSET] {
        match peer::compare(
            &cli,
            "courtyard",
            s.face_width,
            s.levels,
            &[16, 64, 256, 1024],
            bias,
            Some((gpu, program)),
            &work,
            progress,
        ) {
            Ok(c) => out.push(c),
            Err(e) => return (out, format!("the peer failed: {e}")),
        }
    }
    let _ = std::fs::remove_dir_all(&work);
    (out, format!("{}", cli.display()))
}

fn median_ms(times: &mut [f64]) -> f64 {
    times.sort_by(|a, b| a.total_cmp(b));
    times[times.len() / 2]
}

/// Prefiltered radiance at 16 to 1024 samples against the same estimator at 65536, on
/// `ld_probes` random directions per level, with the bakes timed (GPU: median of 3; CPU: one run, all cores).
fn ld_rows(
    gpu: &Gpu,
    program: &Program,
    s: &IblSettings,
    progress: &dyn Fn(&str),
) -> Result<Vec<LdRow>, Error> {
    let mut out = Vec::new();
    for name in ["sun", "courtyard"] {
        let env = load(name, s.face_width)?;
        let mut rng = Rng::new(5);
        let probes: Vec<([f64; 3], f64)> = (1..s.levels)
            .flat_map(|m| {
                (0..s.ld_probes)
                    .map(|_| {
                        let (d, _) =
                            cpu_ref::truth::sampling::sample_sphere(rng.uniform(), rng.uniform());
                        (d.to_array(), level_roughness(m, s.levels))
                    })
                    .collect::<Vec<_>>()
            })
            .collect();
        progress(&format!("LD reference for {name}"));
        let reference: Vec<f64> = probes
            .par_iter()
            .map(|&(d, r)| {
                luminance(prefiltered_radiance(
                    &env.cube,
                    d,
                    r,
                    LD_REFERENCE_SAMPLES as f64,
                ))
            })
            .collect();
        for samples in [16u32, 64, 256, 1024] {
            progress(&format!("LD {name} at {samples} samples"));
            let mut errs: Vec<f64> = probes
                .par_iter()
                .zip(&reference)
                .map(|(&(d, r), &t)| {
                    (luminance(prefiltered_radiance(&env.cube, d, r, samples as f64)) - t).abs() / t
                })
                .collect();
            let mut gpu_ms: Vec<f64> = (0..3)
                .map(|_| {
                    let t = Instant::now();
                    let _ = prefilter_gpu(gpu, program, &env.cube, s.levels, samples);
                    t.elapsed().as_secs_f64() * 1e3
                })
                .collect();
            let t = Instant::now();
            let _ = prefilter_cpu(&env.cube, s.levels, samples);
            let cpu_ms = t.elapsed().as_secs_f64() * 1e3;
            out.push(LdRow {
                environment: name.into(),
                samples,
                mean_rel_error: errs.iter().sum::<f64>() / errs.len() as f64,
                p95_rel_error: quantile(&mut errs, 0.95),
                gpu_bake_ms: median_ms(&mut gpu_ms),
                cpu_bake_ms: cpu_ms,
            });
        }
    }
    Ok(out)
}

/// The mean and largest absolute error of the first C channels of `f(⟨n·v⟩, r)` against the
/// reference at each point.
fn abs_errors<const C: usize>(
    points: &[(f64, f64)],
    reference: &[[f64; 3]],
    f: impl Fn(f64, f64) -> [f64; C],
) -> ([f64; C], [f64; C]) {
    let (mut sum, mut max) = ([0.0; C], [0f64; C]);
    for (&(NoV, r), t) in points.iter().zip(reference) {
        let v = f(NoV, r);
        for c in 0..C {
            let e = (v[c] - t[c]).abs();
            sum[c] += e / points.len() as f64;
            max[c] = max[c].max(e);
        }
    }
    (sum, max)
}

/// The table at 16² to 256² in both parametrizations, and Karis's fit, against `dfg_integrals` at
/// 65536 points, over `dfg_points` random (⟨n·v⟩, r) in [0.02, 1] × [0.05, 1].
fn dfg_rows(
    gpu: &Gpu,
    program: &Program,
    s: &IblSettings,
    progress: &dyn Fn(&str),
) -> Result<(Vec<DfgRow>, Vec<DfgApproxRow>), Error> {
    progress("DFG reference");
    let mut rng = Rng::new(3);
    let points: Vec<(f64, f64)> = (0..s.dfg_points)
        .map(|_| (0.02 + 0.98 * rng.uniform(), 0.05 + 0.95 * rng.uniform()))
        .collect();
    let reference: Vec<[f64; 3]> = points
        .par_iter()
        .map(|&(NoV, r)| dfg_integrals(NoV, r, DFG_REFERENCE_SAMPLES as f64).to_array())
        .collect();
    let mut out = Vec::new();
    for size in [16usize, 32, 64, 128, 256] {
        for axis in [DfgAxis::Roughness, DfgAxis::Alpha] {
            progress(&format!("DFG {size}² {axis:?}"));
            let t = Instant::now();
            let table = DfgTable::bake_gpu(gpu, program, size, axis, s.dfg_samples)?;
            let ms = t.elapsed().as_secs_f64() * 1e3;
            let (sum, max) = abs_errors(&points, &reference, |NoV, r| table.lookup(NoV, r));
            out.push(DfgRow {
                size,
                axis,
                mean_abs_error: sum,
                max_abs_error: max,
                gpu_bake_ms: ms,
            });
        }
    }
    progress("EnvBRDFApprox");
    let (sum, max) = abs_errors(&points, &reference, |NoV, r| {
        let (scale, bias) = env_brdf_approx_scale_bias(r, NoV);
        [scale, bias]
    });
    // the same points as cases of the two kernels, timed one after the other
    let cases: Vec<crate::cases::Phys> = points
        .iter()
        .map(|&(NoV, r)| crate::cases::Phys {
            perceptual_roughness: r,
            theta_v: NoV.acos(),
            ..Default::default()
        })
        .collect();
    let ns = |name: &str| {
        let kernel = crate::kernel::find(name).expect("a shipped kernel");
        crate::study::lights_cost::gpu_ns_per_eval(gpu, program, kernel, &cases, 5)
    };
    let approx = DfgApproxRow {
        method: "EnvBRDFApprox (Karis 2014)",
        mean_abs_error: sum,
        max_abs_error: max,
        gpu_ns: ns("EnvBRDFApprox")?,
        table_gpu_ns: ns("dfg_lookup")?,
    };
    Ok((out, vec![approx]))
}

/// Points along the four edges of the table's domain, 65 on each: r = 1 and ⟨n·v⟩ = 1 (which its
/// last row and column hold), and r → 0 and ⟨n·v⟩ → 0, taken at 10⁻³ (the integrals' limit at 0
/// itself is a mirror and a view along the surface).
pub const DFG_EDGES: [&str; 4] = ["r = 1", "⟨n·v⟩ = 1", "r = 0.001", "⟨n·v⟩ = 0.001"];

fn dfg_edge_points(edge: &str) -> Vec<(f64, f64)> {
    let t = |k: usize| 0.001 + 0.999 * k as f64 / 64.0;
    (0..=64)
        .map(|k| match edge {
            "r = 1" => (t(k), 1.0),
            "⟨n·v⟩ = 1" => (1.0, t(k)),
            "r = 0.001" => (t(k), 0.001),
            _ => (0.001, t(k)),
        })
        .collect()
}

/// The shipped parametrization (linear in r) at 32² and 128², along each edge.
fn dfg_edge_rows(
    gpu: &Gpu,
    program: &Program,
    s: &IblSettings,
    progress: &dyn Fn(&str),
) -> Result<Vec<DfgEdgeRow>, Error> {
    let mut out = Vec::new();
    for size in [32usize, 128] {
        progress(&format!("DFG {size}² edges"));
        let table = DfgTable::bake_gpu(gpu, program, size, DfgAxis::Roughness, s.dfg_samples)?;
        for edge in DFG_EDGES {
            let points = dfg_edge_points(edge);
            let reference: Vec<[f64; 3]> = points
                .par_iter()
                .map(|&(NoV, r)| dfg_integrals(NoV, r, DFG_REFERENCE_SAMPLES as f64).to_array())
                .collect();
            let (mut spanned, mut clamped) = (None::<[f64; 3]>, None::<[f64; 3]>);
            let first = 1.0 / size as f64;
            for (&(NoV, r), t) in points.iter().zip(&reference) {
                let v = table.lookup(NoV, r);
                let (u, w) = DfgTable::coordinates(DfgAxis::Roughness, NoV, r);
                let part = if u >= first && w >= first {
                    &mut spanned
                } else {
                    &mut clamped
                };
                let m = part.get_or_insert([0.0; 3]);
                for c in 0..3 {
                    m[c] = m[c].max((v[c] - t[c]).abs());
                }
            }
            out.push(DfgEdgeRow {
                size,
                edge,
                spanned,
                clamped,
            });
        }
    }
    Ok(out)
}

impl IblCost {
    /// The tables as docs/FINDINGS.md publishes them: in each row the figures the code computes
    /// deterministically first, then the times it measures (which vary from run to run).
    pub fn markdown(&self) -> String {
        let mut out = String::from(
            "| environment | method | mean | median | p95 | mean, r ≥ 0.8 |\n\
             | --- | --- | ---: | ---: | ---: | ---: |\n",
        );
        for e in &self.split_sum {
            out.push_str(&format!(
                "| {} | {} | {:.2e} | {:.2e} | {:.2e} | {:.2e} |\n",
                e.environment,
                e.method,
                e.mean_rel_error,
                e.median_rel_error,
                e.p95_rel_error,
                e.mean_rel_error_rough
            ));
        }
        out.push_str(
            "\n| LD of | samples | mean | p95 | GPU bake ms | CPU bake ms |\n\
             | --- | ---: | ---: | ---: | ---: | ---: |\n",
        );
        for r in &self.ld {
            out.push_str(&format!(
                "| {} | {} | {:.2e} | {:.2e} | {:.1} | {:.1} |\n",
                r.environment,
                r.samples,
                r.mean_rel_error,
                r.p95_rel_error,
                r.gpu_bake_ms,
                r.cpu_bake_ms
            ));
        }
        let f = |a: [f64; 3]| format!("{:.1e} / {:.1e} / {:.1e}", a[0], a[1], a[2]);
        out.push_str(
            "\n| DFG | axis | mean abs. error DFG1 / DFG2 / Burley | max | GPU bake ms |\n\
             | --- | --- | --- | --- | ---: |\n",
        );
        for r in &self.dfg {
            out.push_str(&format!(
                "| {}² | {:?} | {} | {} | {:.1} |\n",
                r.size,
                r.axis,
                f(r.mean_abs_error),
                f(r.max_abs_error),
                r.gpu_bake_ms
            ));
        }
        out.push_str(
            "\n| DFG | edge | max abs. error DFG1 / DFG2 / Burley, between texels | where clamped |\n\
             | --- | --- | --- | --- |\n",
        );
        let g = |a: Option<[f64; 3]>| a.map(f).unwrap_or_else(|| "–".into());
        for r in &self.dfg_edges {
            out.push_str(&format!(
                "| {}² | {} | {} | {} |\n",
                r.size,
                r.edge,
                g(r.spanned),
                g(r.clamped)
            ));
        }
        out.push_str(
            "\n| without the table | mean abs. error DFG1 / DFG2 | max | GPU ns an evaluation | dfg_lookup's fetch, ns |\n\
             | --- | --- | --- | ---: | ---: |\n",
        );
        for r in &self.dfg_approx {
            out.push_str(&format!(
                "| {} | {:.1e} / {:.1e} | {:.1e} / {:.1e} | {:.2} | {:.2} |\n",
                r.method,
                r.mean_abs_error[0],
                r.mean_abs_error[1],
                r.max_abs_error[0],
                r.max_abs_error[1],
                r.gpu_ns,
                r.table_gpu_ns
            ));
        }
        out
    }

    pub fn table(&self) -> String {
        let mut out = format!(
            "{:<12} {:<32} {:>6} {:>10} {:>10} {:>10} {:>12} {:>10}\n",
            "environment",
            "method",
            "cases",
            "mean err",
            "median",
            "p95 err",
            "mean r≥0.8",
            "truth SE"
        );
        for e in &self.split_sum {
            out.push_str(&format!(
                "{:<12} {:<32} {:>6} {:>10.2e} {:>10.2e} {:>10.2e} {:>12.2e} {:>10.1e}\n",
                e.environment,
                e.method,
                e.cases,
                e.mean_rel_error,
                e.median_rel_error,
                e.p95_rel_error,
                e.mean_rel_error_rough,
                e.truth_rel_std_error
            ));
        }
        let s = &self.settings;
        out.push_str(&format!(
            "white metal (f0 = f90 = 1); face {} px, {} prefiltered levels at {} samples, DFG {}² at {} samples; truth {} samples (MIS: environment by luminance, GGX visible normals); {} × {} cells (r × ⟨n·v⟩) × {} cases, normals uniform on the sphere\n\n",
            s.face_width, s.levels, s.ld_samples, s.dfg_size, s.dfg_samples, s.truth_samples, s.cells.0, s.cells.1, s.cases_per_cell
        ));
        out.push_str(&format!(
            "{:<12} {:>8} {:>10} {:>10} {:>12} {:>12}\n",
            "LD of", "samples", "mean err", "p95 err", "GPU bake ms", "CPU bake ms"
        ));
        for r in &self.ld {
            out.push_str(&format!(
                "{:<12} {:>8} {:>10.2e} {:>10.2e} {:>12.1} {:>12.1}\n",
                r.environment,
                r.samples,
                r.mean_rel_error,
                r.p95_rel_error,
                r.gpu_bake_ms,
                r.cpu_bake_ms
            ));
        }
        out.push_str(&format!(
            "against the same estimator at {} samples\n\n",
            self.ld_reference_samples
        ));
        out.push_str(&format!(
            "{:<6} {:<10} {:>28} {:>28} {:>12}\n",
            "DFG",
            "axis",
            "mean |err| DFG1/DFG2/Burley",
            "max |err| DFG1/DFG2/Burley",
            "GPU bake ms"
        ));
        for r in &self.dfg {
            let f = |a: [f64; 3]| format!("{:.1e}/{:.1e}/{:.1e}", a[0], a[1], a[2]);
            out.push_str(&format!(
                "{:<6} {:<10} {:>28} {:>28} {:>12.1}\n",
                format!("{}²", r.size),
                format!("{:?}", r.axis),
                f(r.mean_abs_error),
                f(r.max_abs_error),
                r.gpu_bake_ms
            ));
        }
        out.push_str(&format!(
            "bilinear fetches against dfg_integrals at {} points, {} random (⟨n·v⟩, r) in [0.02, 1] × [0.05, 1]\n\n",
            self.dfg_reference_samples, self.settings.dfg_points
        ));
        out.push_str(&format!(
            "{:<6} {:<14} {:>32} {:>28}\n",
            "DFG", "edge", "max |err| between texels", "where clamped"
        ));
        for r in &self.dfg_edges {
            let f = |a: Option<[f64; 3]>| {
                a.map(|a| format!("{:.1e}/{:.1e}/{:.1e}", a[0], a[1], a[2]))
                    .unwrap_or_else(|| "–".into())
            };
            out.push_str(&format!(
                "{:<6} {:<14} {:>32} {:>28}\n",
                format!("{}²", r.size),
                r.edge,
                f(r.spanned),
                f(r.clamped)
            ));
        }
        out.push_str(&format!(
            "\n{:<28} {:>22} {:>22} {:>10} {:>12}\n",
            "without the table",
            "mean |err| DFG1/DFG2",
            "max |err| DFG1/DFG2",
            "GPU ns",
            "table's ns"
        ));
        for r in &self.dfg_approx {
            out.push_str(&format!(
                "{:<28} {:>22} {:>22} {:>10.2} {:>12.2}\n",
                r.method,
                format!("{:.1e}/{:.1e}", r.mean_abs_error[0], r.mean_abs_error[1]),
                format!("{:.1e}/{:.1e}", r.max_abs_error[0], r.max_abs_error[1]),
                r.gpu_ns,
                r.table_gpu_ns
            ));
        }
        if self.peer.is_empty() {
            out.push_str(&format!(
                "\npeer (Khronos glTF-IBL-Sampler): {}\n",
                self.peer_status
            ));
        }
        for c in &self.peer {
            out.push_str(&format!(
                "\npeer (Khronos glTF-IBL-Sampler, {}), lodBias {:.3}:\n",
                self.peer_status, c.lod_bias
            ));
            out.push_str(&c.table());
        }
        out
    }
}
