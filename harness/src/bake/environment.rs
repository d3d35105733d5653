//! An environment baked for image based lighting: what the split sum reads (the prefiltered
//! mips, cached, and the SH irradiance), baked on the GPU.

use super::cache::{cached, Hash};
use super::prefilter::prefilter_gpu;
use super::sh9::project_sh9_gpu;
use crate::environment::load;
use crate::gpu::Gpu;
use crate::shader::Program;
use crate::Error;
use wgsl_cpu::texture::cubemap::{Cubemap, Level};

/// An environment with everything the split sum reads, baked on the GPU.
pub struct Baked {
    pub name: String,
    pub cube: Cubemap,
    pub ld: Cubemap,
    pub sh: [[f64; 3]; 9],
    /// What loading the environment clamped (negative texels, ...).
    pub warnings: Vec<String>,
}

/// Bake an environment's prefiltered mips (`levels` levels of faces `face_width` wide, `samples`
/// GGX samples a texel; cached) and its SH on the GPU; and whether the mips came from the cache.
pub fn bake_environment(
    gpu: &Gpu,
    program: &Program,
    name: &str,
    face_width: usize,
    levels: usize,
    samples: u32,
) -> Result<(Baked, bool), Error> {
    let env = load(name, face_width)?;
    let (ld, hit) = prefilter_cached(gpu, program, &env.cube, levels, samples)?;
    let (sh, _) = project_sh9_gpu(gpu, program, &env.cube)?;
    Ok((
        Baked {
            name: env.name,
            cube: env.cube,
            ld,
            sh,
            warnings: env.warnings,
        },
        hit,
    ))
}

/// A cubemap's prefiltered mips (`levels` levels, `samples` GGX samples a texel), baked on the
/// GPU or read from the cache (keyed by the baking shader, the settings and every texel); and
/// whether they came from the cache.
pub fn prefilter_cached(
    gpu: &Gpu,
    program: &Program,
    cube: &Cubemap,
    levels: usize,
    samples: u32,
) -> Result<(Cubemap, bool), Error> {
    let face_width = cube.face_width();
    let mut key = Hash::new("ld");
    key.bytes(program.source.text.as_bytes())
        .bytes(&(levels as u64).to_le_bytes())
        .bytes(&samples.to_le_bytes())
        .cube(cube);
    let (flat, hit) = cached("ld", &key, flat_len(face_width, levels), || {
        let ld = prefilter_gpu(gpu, program, cube, levels, samples)?;
        Ok(flatten(&ld))
    })?;
    Ok((unflatten(&flat, face_width, levels), hit))
}

/// A cubemap's texels, level by level, face by face, as the cache keeps them.
pub fn flatten(c: &Cubemap) -> Vec<f32> {
    c.levels
        .iter()
        .flat_map(|l| l.faces.iter().flatten().flatten().copied())
        .collect()
}

/// How many f32s `flatten` makes of a cube of this level-0 width and these levels.
pub fn flat_len(width: usize, levels: usize) -> usize {
    (0..levels).map(|m| 18 * (width >> m).max(1).pow(2)).sum()
}

/// The cubemap `flatten` made, given its level-0 width and its levels.
pub fn unflatten(v: &[f32], width: usize, levels: usize) -> Cubemap {
    let mut at = 0;
    let mut out = Vec::new();
    let mut w = width;
    for _ in 0..levels {
        let faces = std::array::from_fn(|_| {
            let f: Vec<[f32; 3]> = v[at..at + 3 * w * w]
                .chunks(3)
                .map(|c| [c[0], c[1], c[2]])
                .collect();
            at += 3 * w * w;
            f
        });
        out.push(Level { width: w, faces });
        w = (w / 2).max(1);
    }
    Cubemap { levels: out }
}
