#![allow(non_snake_case)]
//! The bakes of image based lighting, each the GPU running one function of ibl_bake.wgsl per
//! texel through the same generated wrapper as every kernel, with its CPU twin beside it: the DFG
//! table (`dfg_integrals`) and the prefiltered radiance mips (`prefiltered_radiance`); and the
//! diffuse irradiance as spherical harmonics. Each runs only when something asks for it, and
//! `cached` keeps its result on disk under a hash of everything it depends on.

use crate::check::{compile_wrapper, PrepareError};
use crate::gpu::Gpu;
use crate::shader::Program;
use crate::texture::Bound;
use cpu_ref::cubemap::{face_direction, normalize, Cubemap, Level};
use cpu_ref::ibl_bake::{
    dfg_integrals, prefiltered_radiance, prefiltered_radiance_error_bound, sh9_projection,
};
use cpu_ref::texture2d::{self, Texture2d};
use rayon::prelude::*;
use std::path::PathBuf;

/// What the DFG table's second coordinate is linear in.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
pub enum DfgAxis {
    /// Perceptual roughness r, as artists set it.
    Roughness,
    /// α = r², as the microfacet terms take it.
    Alpha,
}

/// The split sum's table: texel (i, j) holds (DFG1, DFG2, Burley albedo) at ⟨n·v⟩ and roughness
/// coordinates (i + ½)/size and (j + ½)/size (texel centres, where a bilinear fetch returns the
/// texel exactly).
#[derive(Clone, Debug)]
pub struct DfgTable {
    pub size: usize,
    pub axis: DfgAxis,
    pub samples: u32,
    pub texels: Vec<[f32; 3]>,
}

impl DfgTable {
    /// (⟨n·v⟩, r) at the centre of texel (i, j).
    pub fn texel_centre(size: usize, axis: DfgAxis, i: usize, j: usize) -> (f64, f64) {
        let c = |k: usize| (k as f64 + 0.5) / size as f64;
        let r = match axis {
            DfgAxis::Roughness => c(j),
            DfgAxis::Alpha => c(j).sqrt(),
        };
        (c(i), r)
    }

    /// The table's texture coordinates of (⟨n·v⟩, r).
    pub fn coordinates(axis: DfgAxis, NoV: f64, r: f64) -> (f64, f64) {
        match axis {
            DfgAxis::Roughness => (NoV, r),
            DfgAxis::Alpha => (NoV, r * r),
        }
    }

    /// A bilinear fetch at (⟨n·v⟩, r) with clamp-to-edge addressing, as a GPU sampler returns it.
    pub fn lookup(&self, NoV: f64, r: f64) -> [f64; 3] {
        let (u, v) = Self::coordinates(self.axis, NoV, r);
        texture2d::bilinear(self.size, self.size, &self.texels, u, v)
    }

    /// The table as the texture a shader samples (row j holds roughness coordinate j).
    pub fn texture(&self) -> Texture2d {
        Texture2d::new(self.size, self.size, self.texels.clone())
    }

    fn arguments(size: usize, axis: DfgAxis, samples: u32) -> Vec<[f64; 3]> {
        (0..size * size)
            .map(|k| {
                let (NoV, r) = Self::texel_centre(size, axis, k % size, k / size);
                [NoV, r, samples as f64]
            })
            .collect()
    }

    /// The table baked on the GPU: `dfg_integrals` at every texel centre.
    pub fn bake_gpu(
        gpu: &Gpu,
        program: &Program,
        size: usize,
        axis: DfgAxis,
        samples: u32,
    ) -> Result<DfgTable, PrepareError> {
        let k = compile(gpu, program, "dfg_integrals")?;
        let args: Vec<f32> = Self::arguments(size, axis, samples)
            .iter()
            .flat_map(|a| a.map(|x| x as f32))
            .collect();
        let out = gpu.run(&k, &args, size * size);
        let texels = out.chunks(3).map(|c| [c[0], c[1], c[2]]).collect();
        Ok(DfgTable {
            size,
            axis,
            samples,
            texels,
        })
    }

    /// The same table from the f64 twin, on the CPU's cores.
    pub fn bake_cpu(size: usize, axis: DfgAxis, samples: u32) -> DfgTable {
        let texels = Self::arguments(size, axis, samples)
            .par_iter()
            .map(|a| {
                // The GPU's arguments are f32: the twin gets the same values.
                let [NoV, r, n] = a.map(|x| x as f32 as f64);
                dfg_integrals(NoV, r, n).to_array().map(|x| x as f32)
            })
            .collect();
        DfgTable {
            size,
            axis,
            samples,
            texels,
        }
    }
}

fn compile(
    gpu: &Gpu,
    program: &Program,
    name: &str,
) -> Result<crate::dispatch::GpuKernel, PrepareError> {
    let reflected = program
        .reflect(name)
        .ok_or_else(|| PrepareError(format!("the shader has no function {name}")))?;
    Ok(compile_wrapper(program, &reflected, name, gpu)?.0)
}

/// The perceptual roughness level m of `levels` prefiltered levels stands for: linear in r from 0
/// at level 0 to 1 at the last, so that the run-time lod is r (levels − 1).
pub fn level_roughness(m: usize, levels: usize) -> f64 {
    if levels <= 1 {
        0.0
    } else {
        m as f64 / (levels - 1) as f64
    }
}

/// Texel-centre directions of a face width × width level, face by face, row by row.
fn level_directions(width: usize) -> Vec<[f64; 3]> {
    (0..6 * width * width)
        .map(|k| {
            let (face, t) = (k / (width * width), k % (width * width));
            let c = |x: usize| (x as f64 + 0.5) / width as f64;
            normalize(face_direction(face, c(t % width), c(t / width)))
        })
        .collect()
}

fn level_from(width: usize, values: &[[f32; 3]]) -> Level {
    let per_face = width * width;
    Level {
        width,
        faces: std::array::from_fn(|f| values[f * per_face..(f + 1) * per_face].to_vec()),
    }
}

/// The prefiltered mips of an environment: level m of width w₀/2ᵐ holds LD at roughness
/// `level_roughness(m, levels)`, level 0 the environment's own (r = 0 is a plain copy).
pub fn prefilter_gpu(
    gpu: &Gpu,
    program: &Program,
    environment: &Cubemap,
    levels: usize,
    samples: u32,
) -> Result<Cubemap, PrepareError> {
    let k = compile(gpu, program, "prefiltered_radiance")?;
    let texture = gpu.upload_cube(environment).map_err(PrepareError)?;
    Ok(prefilter(environment, levels, |width, r| {
        let args: Vec<f32> = level_directions(width)
            .iter()
            .flat_map(|d| [d[0], d[1], d[2], r, samples as f64].map(|x| x as f32))
            .collect();
        let out = gpu.run_with(&k, &args, 6 * width * width, &Bound::cube(&texture));
        out.chunks(3).map(|c| [c[0], c[1], c[2]]).collect()
    }))
}

/// The same mips from the f64 twin, on the CPU's cores.
pub fn prefilter_cpu(environment: &Cubemap, levels: usize, samples: u32) -> Cubemap {
    prefilter(environment, levels, |width, r| {
        level_directions(width)
            .par_iter()
            .map(|d| {
                let d = d.map(|x| x as f32 as f64);
                prefiltered_radiance(environment, d, r as f32 as f64, samples as f64)
                    .map(|x| x as f32)
            })
            .collect()
    })
}

fn prefilter(
    environment: &Cubemap,
    levels: usize,
    mut level: impl FnMut(usize, f64) -> Vec<[f32; 3]>,
) -> Cubemap {
    let levels = levels.clamp(1, environment.levels.len());
    let mut out = vec![environment.levels[0].clone()];
    for m in 1..levels {
        let width = environment.levels[m].width;
        out.push(level_from(width, &level(width, level_roughness(m, levels))));
    }
    Cubemap { levels: out }
}

/// Where bakes are kept: $PBRCHECK_CACHE, else ~/.cache/pbrcheck, else the system's temp dir.
pub fn cache_dir() -> PathBuf {
    if let Some(d) = std::env::var_os("PBRCHECK_CACHE") {
        return PathBuf::from(d);
    }
    match std::env::var_os("HOME") {
        Some(h) => PathBuf::from(h).join(".cache").join("pbrcheck"),
        None => std::env::temp_dir().join("pbrcheck-cache"),
    }
}

/// FNV-1a, 64 bits, over everything a bake depends on.
pub struct Hash(u64);

impl Hash {
    pub fn new(kind: &str) -> Hash {
        let mut h = Hash(0xcbf2_9ce4_8422_2325);
        h.bytes(kind.as_bytes());
        h
    }
    pub fn bytes(&mut self, b: &[u8]) -> &mut Hash {
        for &x in b {
            self.0 = (self.0 ^ x as u64).wrapping_mul(0x0100_0000_01b3);
        }
        self
    }
    pub fn cube(&mut self, c: &Cubemap) -> &mut Hash {
        for l in &c.levels {
            self.bytes(&(l.width as u64).to_le_bytes());
            for f in &l.faces {
                self.bytes(bytemuck::cast_slice(f));
            }
        }
        self
    }
    pub fn hex(&self) -> String {
        format!("{:016x}", self.0)
    }
}

/// The f32s stored under `key`, or `compute`'s, stored there for next time (written to a
/// temporary name and renamed, so that an interrupted bake leaves nothing half-written). The
/// flag says whether the cache had it.
pub fn cached(
    kind: &str,
    key: &Hash,
    compute: impl FnOnce() -> Result<Vec<f32>, PrepareError>,
) -> Result<(Vec<f32>, bool), PrepareError> {
    let dir = cache_dir();
    let path = dir.join(format!("{kind}-{}.f32", key.hex()));
    if let Ok(bytes) = std::fs::read(&path) {
        if bytes.len() % 4 == 0 {
            return Ok((bytemuck::pod_collect_to_vec(&bytes), true));
        }
    }
    let values = compute()?;
    // A cache that cannot be written only costs the next run its time.
    if std::fs::create_dir_all(&dir).is_ok() {
        let tmp = path.with_extension(format!("tmp{}", std::process::id()));
        if std::fs::write(&tmp, bytemuck::cast_slice::<f32, u8>(&values)).is_ok() {
            let _ = std::fs::rename(&tmp, &path);
        }
    }
    Ok((values, false))
}

/// A bake's output on the GPU against its f64 twin: every value within the error bound derived
/// from f32 arithmetic and the device's filtering precision.
#[derive(Clone, Debug, serde::Serialize)]
pub struct BakeCheck {
    /// The WGSL function that baked it.
    pub function: String,
    pub environment: String,
    /// Which part: a prefiltered level and its roughness, or a spherical harmonic.
    pub part: String,
    /// Values compared (texel channels, or coefficient channels per face).
    pub values: usize,
    /// Values outside the bound.
    pub outside: usize,
    /// The largest |GPU − CPU| / bound.
    pub worst_ratio: f64,
    /// Where, and the GPU's and CPU's values there with the bound.
    pub worst: (String, f64, f64, f64),
}

impl BakeCheck {
    pub fn pass(&self) -> bool {
        self.outside == 0
    }
}

/// Tally (where, gpu, cpu, bound) comparisons into a check.
fn tally(
    function: &str,
    environment: &str,
    part: String,
    rows: Vec<(String, f64, f64, f64)>,
) -> BakeCheck {
    let ratio = |g: f64, c: f64, b: f64| {
        let e = (g - c).abs();
        if e == 0.0 {
            0.0
        } else if b > 0.0 {
            e / b
        } else {
            f64::INFINITY
        }
    };
    // NaN counts as outside
    let within = |r: &&(String, f64, f64, f64)| {
        matches!(
            (r.1 - r.2).abs().partial_cmp(&r.3),
            Some(std::cmp::Ordering::Less | std::cmp::Ordering::Equal)
        )
    };
    let outside = rows.iter().filter(|r| !within(r)).count();
    let worst = rows
        .iter()
        .max_by(|a, b| {
            let (x, y) = (ratio(a.1, a.2, a.3), ratio(b.1, b.2, b.3));
            x.partial_cmp(&y).unwrap_or(if x.is_nan() {
                std::cmp::Ordering::Greater
            } else {
                std::cmp::Ordering::Less
            })
        })
        .cloned()
        .unwrap_or((String::new(), 0.0, 0.0, 0.0));
    BakeCheck {
        function: function.into(),
        environment: environment.into(),
        part,
        values: rows.len(),
        outside,
        worst_ratio: ratio(worst.1, worst.2, worst.3),
        worst,
    }
}

fn filter_precision(gpu: &Gpu) -> Result<(u32, u32), PrepareError> {
    gpu.filter_precision.ok_or_else(|| {
        PrepareError(format!(
            "adapter {} does not report its filtering precision (a Vulkan adapter does)",
            gpu.info.name
        ))
    })
}

/// Check the GPU's prefiltered levels of `environment` against the CPU twin, texel by texel.
pub fn check_prefilter(
    gpu: &Gpu,
    program: &Program,
    name: &str,
    environment: &Cubemap,
    levels: usize,
    samples: u32,
) -> Result<Vec<BakeCheck>, PrepareError> {
    let (sub_texel, mipmap) = filter_precision(gpu)?;
    let baked = prefilter_gpu(gpu, program, environment, levels, samples)?;
    Ok((1..baked.levels.len())
        .map(|m| {
            let level = &baked.levels[m];
            let w = level.width;
            let r = level_roughness(m, baked.levels.len()) as f32 as f64;
            let rows: Vec<(String, f64, f64, f64)> = level_directions(w)
                .par_iter()
                .enumerate()
                .flat_map_iter(|(k, d)| {
                    let d = d.map(|x| x as f32 as f64);
                    let cpu = prefiltered_radiance(environment, d, r, samples as f64);
                    let bound = prefiltered_radiance_error_bound(
                        environment,
                        d,
                        r,
                        samples as f64,
                        sub_texel,
                        mipmap,
                    );
                    let g = level.faces[k / (w * w)][k % (w * w)];
                    let (face, t) = (k / (w * w), k % (w * w));
                    (0..3).map(move |c| {
                        (
                            format!("face {face}, texel ({}, {}), channel {c}", t % w, t / w),
                            g[c] as f64,
                            cpu[c],
                            bound[c],
                        )
                    })
                })
                .collect();
            tally(
                "prefiltered_radiance",
                name,
                format!("level {m} (r {r:.2})"),
                rows,
            )
        })
        .collect())
}

/// Nine SH coefficients, RGB each, in irradiance_sh9's order.
pub type Sh9 = [[f64; 3]; 9];

/// The names of the nine spherical harmonics, in irradiance_sh9's order.
pub const SH9_NAMES: [&str; 9] = [
    "Y00", "Y1-1", "Y10", "Y11", "Y2-2", "Y2-1", "Y20", "Y21", "Y22",
];

/// The environment's nine SH coefficients projected on the GPU (`sh9_projection`, one dispatch of
/// 6 faces × 9 harmonics), and each face's share.
pub fn project_sh9_gpu(
    gpu: &Gpu,
    program: &Program,
    environment: &Cubemap,
) -> Result<(Sh9, Vec<[f32; 3]>), PrepareError> {
    let k = compile(gpu, program, "sh9_projection")?;
    let texture = gpu.upload_cube(environment).map_err(PrepareError)?;
    let args: Vec<f32> = (0..54)
        .flat_map(|i| [(i / 9) as f32, (i % 9) as f32])
        .collect();
    let out = gpu.run_with(&k, &args, 54, &Bound::cube(&texture));
    let shares: Vec<[f32; 3]> = out.chunks(3).map(|c| [c[0], c[1], c[2]]).collect();
    let mut c = [[0.0; 3]; 9];
    for (i, share) in shares.iter().enumerate() {
        (0..3).for_each(|ch| c[i % 9][ch] += share[ch] as f64);
    }
    Ok((c, shares))
}

/// Check each face's share of the GPU's SH projection against `sh9_projection` in f64. Each
/// term L Yₖ dω carries about 25u in f32 (the direction's squared length, two inverseSqrt, the
/// midpoint solid angle, the basis, the products), the running sum of w² terms w² u of the sum of
/// their magnitudes; and the fetch at a texel's centre may blend in its neighbours by the
/// device's weight precision, 2^-subTexelPrecisionBits times twice their range.
pub fn check_sh9(
    gpu: &Gpu,
    program: &Program,
    name: &str,
    environment: &Cubemap,
) -> Result<BakeCheck, PrepareError> {
    const U: f64 = f32::EPSILON as f64 / 2.0;
    let (sub_texel, _) = filter_precision(gpu)?;
    let (_, shares) = project_sh9_gpu(gpu, program, environment)?;
    let level = &environment.levels[0];
    let w = level.width;
    let rows: Vec<(String, f64, f64, f64)> = (0..54)
        .into_par_iter()
        .flat_map_iter(|i| {
            let (face, k) = (i / 9, i % 9);
            let cpu = sh9_projection(environment, face, k);
            // Σ |L Yₖ dω| and Σ |Yₖ dω| × the fetch's sensitivity, per channel
            let (mut magnitude, mut filtering) = ([0.0; 3], [0.0; 3]);
            for j in 0..w * w {
                let centre = |x: usize| (x as f64 + 0.5) / w as f64;
                let (s, t) = (centre(j % w), centre(j / w));
                let d = face_direction(face, s, t);
                let len2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
                let y = cpu_ref::ibl::sh9_basis(
                    cpu_ref::Vec3::new(d[0], d[1], d[2]).scale(1.0 / len2.sqrt()),
                )[k];
                let weight = (y * 4.0 / (w * w) as f64 / len2.powf(1.5)).abs();
                let texel = level.faces[face][j];
                let sensitivity = level.bilinear_sensitivity(d);
                for c in 0..3 {
                    magnitude[c] += weight * texel[c].abs() as f64;
                    filtering[c] += weight * sensitivity[c];
                }
            }
            let g = shares[i];
            (0..3).map(move |c| {
                let bound = magnitude[c] * (25.0 + (w * w) as f64) * U
                    + filtering[c] * 0.5f64.powi(sub_texel as i32);
                (
                    format!("face {face}, {}, channel {c}", SH9_NAMES[k]),
                    g[c] as f64,
                    cpu[c],
                    bound,
                )
            })
        })
        .collect();
    Ok(tally(
        "sh9_projection",
        name,
        "9 harmonics × 6 faces".into(),
        rows,
    ))
}
