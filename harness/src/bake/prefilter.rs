//! The prefiltered radiance mips (Karis 2013; Křivánek & Colbert 2008): `prefiltered_radiance`
//! per texel on the GPU, or its twin on the CPU.

use crate::gpu::texture::Bound;
use crate::gpu::wrapper::compile_function;
use crate::gpu::Gpu;
use crate::shader::Program;
use crate::Error;
use cpu_ref::ibl_bake::prefiltered_radiance;
use rayon::prelude::*;
use wgsl_cpu::texture::cubemap::{face_direction, normalize, Cubemap, Level};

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
pub(super) fn level_directions(width: usize) -> Vec<[f64; 3]> {
    (0..6 * width * width)
        .map(|k| {
            let (face, t) = (k / (width * width), k % (width * width));
            let c = |x: usize| (x as f64 + 0.5) / width as f64;
            normalize(face_direction(face, c(t % width), c(t / width)))
        })
        .collect()
}

pub(super) fn level_from(width: usize, values: &[[f32; 3]]) -> Level {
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
) -> Result<Cubemap, Error> {
    let k = compile_function(gpu, program, "prefiltered_radiance")?;
    let texture = gpu.upload_cube(environment)?;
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
