//! The split sum's DFG table (Karis 2013; Frostbite section 4.9.2), baked on the GPU by
//! `dfg_integrals` at every texel, or on the CPU by its twin; cached on disk.
#![allow(non_snake_case)]

use super::cache::{cached, Hash};
use crate::gpu::wrapper::compile_function;
use crate::gpu::Gpu;
use crate::shader::Program;
use crate::Error;
use cpu_ref::ibl_bake::dfg_integrals;
use rayon::prelude::*;
use wgsl_cpu::texture::texture2d::{self, Texture2d};

/// Hammersley points per texel of the DFG table `pbrcheck bake` writes and `bench ibl` measures
/// (its quadrature error is below 1e-3 at 1024: docs/FINDINGS.md).
pub const DFG_BAKE_SAMPLES: u32 = 1024;

/// What the DFG table's second coordinate is linear in.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
pub enum DfgAxis {
    /// Perceptual roughness r, as artists set it.
    Roughness,
    /// α = r², as the microfacet terms take it.
    Alpha,
}

/// The split sum's table: texel (i, j) holds (DFG1, DFG2, Burley albedo) at ⟨n·v⟩ = ((i + 1)/size)²
/// and roughness coordinate (j + 1)/size. Its coordinates are √⟨n·v⟩ and r, evenly spaced: √⟨n·v⟩
/// spends texels where the integrals change fastest, at grazing view, and the last row and column
/// hold r = 1 and ⟨n·v⟩ = 1 exactly, so a lookup there reads one texel, unblended. The first ones
/// hold the smallest coordinates, 1/size, that a lookup reads (below, it clamps to them).
/// `pbrcheck bench ibl` measures the error inside and along all four edges (docs/FINDINGS.md).
#[derive(Clone, Debug)]
pub struct DfgTable {
    pub size: usize,
    pub axis: DfgAxis,
    pub samples: u32,
    pub texels: Vec<[f32; 3]>,
}

impl DfgTable {
    /// The (⟨n·v⟩, r) texel (i, j) holds.
    pub fn texel_point(size: usize, axis: DfgAxis, i: usize, j: usize) -> (f64, f64) {
        let c = |k: usize| (k as f64 + 1.0) / size as f64;
        let r = match axis {
            DfgAxis::Roughness => c(j),
            DfgAxis::Alpha => c(j).sqrt(),
        };
        (c(i) * c(i), r)
    }

    /// The table's coordinates of (⟨n·v⟩, r): what its texels are spaced evenly in (√⟨n·v⟩, and
    /// r or α).
    pub fn coordinates(axis: DfgAxis, NoV: f64, r: f64) -> (f64, f64) {
        let u = NoV.max(0.0).sqrt();
        match axis {
            DfgAxis::Roughness => (u, r),
            DfgAxis::Alpha => (u, r * r),
        }
    }

    /// A bilinear fetch at (⟨n·v⟩, r) as `dfg_lookup` makes it (shaders/ibl.wgsl): the texture
    /// coordinate of coordinate c is c − 1/(2 size), so that c = (k + 1)/size falls on texel k's
    /// centre; clamp-to-edge beyond the outer texels.
    pub fn lookup(&self, NoV: f64, r: f64) -> [f64; 3] {
        let (u, v) = Self::coordinates(self.axis, NoV, r);
        let half = 0.5 / self.size as f64;
        texture2d::bilinear(self.size, self.size, &self.texels, u - half, v - half)
    }

    /// The table as the texture a shader samples (row j holds roughness coordinate j).
    pub fn texture(&self) -> Texture2d {
        Texture2d::new(self.size, self.size, self.texels.clone())
    }

    fn arguments(size: usize, axis: DfgAxis, samples: u32) -> Vec<[f64; 3]> {
        (0..size * size)
            .map(|k| {
                let (NoV, r) = Self::texel_point(size, axis, k % size, k / size);
                [NoV, r, samples as f64]
            })
            .collect()
    }

    /// The table baked on the GPU: `dfg_integrals` at every texel's point.
    pub fn bake_gpu(
        gpu: &Gpu,
        program: &Program,
        size: usize,
        axis: DfgAxis,
        samples: u32,
    ) -> Result<DfgTable, Error> {
        let k = compile_function(gpu, program, "dfg_integrals")?;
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

/// The DFG table, baked on the GPU (cached).
pub fn bake_dfg(
    gpu: &Gpu,
    program: &Program,
    size: usize,
    axis: DfgAxis,
    samples: u32,
) -> Result<(DfgTable, bool), Error> {
    let mut key = Hash::new("dfg");
    key.bytes(program.source.text.as_bytes())
        .bytes(&(size as u64).to_le_bytes())
        .bytes(format!("{axis:?}").as_bytes())
        .bytes(&samples.to_le_bytes());
    let (flat, hit) = cached("dfg", &key, size * size * 3, || {
        let t = DfgTable::bake_gpu(gpu, program, size, axis, samples)?;
        Ok(t.texels.iter().flatten().copied().collect())
    })?;
    let texels = flat.chunks(3).map(|c| [c[0], c[1], c[2]]).collect();
    Ok((
        DfgTable {
            size,
            axis,
            samples,
            texels,
        },
        hit,
    ))
}
