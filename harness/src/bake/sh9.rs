//! Diffuse irradiance as nine spherical-harmonic coefficients (Ramamoorthi & Hanrahan 2001),
//! projected on the GPU by `sh9_projection`.

use super::check::*;
use crate::gpu::texture::Bound;
use crate::gpu::wrapper::compile_function;
use crate::gpu::Gpu;
use crate::shader::Program;
use crate::Error;
use cpu_ref::ibl_bake::sh9_projection;
use rayon::prelude::*;
use wgsl_cpu::texture::cubemap::{face_direction, Cubemap};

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
) -> Result<(Sh9, Vec<[f32; 3]>), Error> {
    let k = compile_function(gpu, program, "sh9_projection")?;
    let texture = gpu.upload_cube(environment)?;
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
) -> Result<BakeCheck, Error> {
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
                    wgsl_cpu::Vec3::new(d[0], d[1], d[2]).scale(1.0 / len2.sqrt()),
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
