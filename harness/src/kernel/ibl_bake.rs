//! The kernels of shaders/ibl_bake.wgsl: the bakes' per-texel functions.

#![allow(non_snake_case)]

use super::entry::{cat, twin, Domain, Kernel, Sampled, F, V};
use super::ibl::*;
use cpu_ref::ibl_bake::*;

/// Every kernel of ibl_bake.wgsl.
pub fn ibl_bake_kernels() -> Vec<Kernel> {
    vec![
        Kernel {
            name: "prefiltered_radiance",
            files: IBL_BAKE,
            params: &[
                SAMPLED_PARAMS[0],
                SAMPLED_PARAMS[1],
                ("n", V),
                ("perceptual_roughness", F),
                ("sample_count", F),
            ],
            result: V,
            // The lobe's axis sweeps the case's light directions.
            args: |s, _| cat(&[&s.l(), &[s.r(), DFG_CHECK_SAMPLES]]),
            sampled: Some(Sampled {
                environment: COURTYARD_16.0,
                face_width: COURTYARD_16.1,
                table: None,
                twin: |r, a| {
                    prefiltered_radiance(r.cubes[0], [a[0], a[1], a[2]], a[3], a[4]).to_vec()
                },
            }),
            // log2 of the lod has no bound at r = 0 (there LD is the environment itself)
            defined: Domain {
                contains: |s, _| s.r() > 0.0,
                describe: "r > 0",
            },
            domain: FILTERED,
            ..Kernel::DEFAULTS
        },
        Kernel {
            name: "sh9_projection",
            files: IBL_BAKE,
            params: &[
                SAMPLED_PARAMS[0],
                SAMPLED_PARAMS[1],
                ("face", F),
                ("coefficient", F),
            ],
            result: V,
            args: |s, _| cat(&[&[pick(s.v(), s.l(), 6), pick(s.l(), s.v(), 9)]]),
            // Its loop runs over every texel of a face: checked at 4 px (the same code at any
            // width; `bake::check_sh9` checks the bake at its own).
            sampled: Some(Sampled {
                environment: COURTYARD_16.0,
                face_width: 4,
                table: None,
                twin: |r, a| sh9_projection(r.cubes[0], a[0] as usize, a[1] as usize).to_vec(),
            }),
            domain: FILTERED,
            signed: true,
            ..Kernel::DEFAULTS
        },
        Kernel {
            name: "dfg_integrals",
            files: IBL_BAKE,
            params: &[("NoV", F), ("perceptual_roughness", F), ("sample_count", F)],
            result: V,
            args: |s, _| cat(&[&[s.NoV(), s.r(), DFG_CHECK_SAMPLES]]),
            twin: twin!(|a| dfg_integrals(a[0], a[1], a[2])),
            defined: VIEW_ABOVE,
            domain: DFG_STABLE,
            // DFG1 and DFG2 are shares of one albedo, f0 DFG1 + f90 DFG2 (DFG1 + DFG2 for a white
            // metal): DFG2 (1e-4 as ⟨n·v⟩ → 1) has only its absolute error to give, which that sum
            // dilutes. Burley's albedo, the third, is of the same size.
            relative_to_length: true,
            ..Kernel::DEFAULTS
        },
    ]
}
