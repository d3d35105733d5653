//! The bakes checked: each GPU bake against its f64 twin, value by value, within the bound derived
//! from f32 arithmetic and the device's filtering precision.

use super::prefilter::*;
use crate::gpu::Gpu;
use crate::shader::Program;
use crate::Error;
use cpu_ref::ibl_bake::{prefiltered_radiance, prefiltered_radiance_error_bound};
use rayon::prelude::*;
use wgsl_cpu::texture::cubemap::Cubemap;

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
    /// The part as a picture, where it is one (a prefiltered level).
    #[serde(skip)]
    pub image: Option<BakeImage>,
}

/// A baked part as a picture: the GPU's values (a prefiltered level's six faces side by side, in
/// Vulkan's order +x, −x, +y, −y, +z, −z) and, per texel, its worst |GPU − CPU| / bound.
#[derive(Clone, Debug)]
pub struct BakeImage {
    pub width: usize,
    pub height: usize,
    pub gpu: Vec<[f32; 3]>,
    pub ratio: Vec<f32>,
}

impl BakeCheck {
    pub fn pass(&self) -> bool {
        self.outside == 0
    }
}

/// Tally (where, gpu, cpu, bound) comparisons into a check.
pub(super) fn tally(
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
        image: None,
        function: function.into(),
        environment: environment.into(),
        part,
        values: rows.len(),
        outside,
        worst_ratio: ratio(worst.1, worst.2, worst.3),
        worst,
    }
}

pub(super) fn filter_precision(gpu: &Gpu) -> Result<(u32, u32), Error> {
    gpu.filter_precision.ok_or_else(|| {
        Error::input(format!(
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
) -> Result<Vec<BakeCheck>, Error> {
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
            // rows are texel by texel, three channels each, face by face
            let mut image = BakeImage {
                width: 6 * w,
                height: w,
                gpu: vec![[0.0; 3]; 6 * w * w],
                ratio: vec![0.0; 6 * w * w],
            };
            for (k, texel) in rows.chunks(3).enumerate() {
                let (face, t) = (k / (w * w), k % (w * w));
                let at = (t / w) * 6 * w + face * w + t % w;
                image.gpu[at] = level.faces[face][t];
                image.ratio[at] = texel
                    .iter()
                    .map(|(_, g, c, b)| ((g - c).abs() / b.max(f64::MIN_POSITIVE)) as f32)
                    .fold(0.0, f32::max);
            }
            BakeCheck {
                image: Some(image),
                ..tally(
                    "prefiltered_radiance",
                    name,
                    format!("level {m} (r {r:.2})"),
                    rows,
                )
            }
        })
        .collect())
}
