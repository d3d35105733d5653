//! The kernels of shaders/ibl.wgsl and shaders/ibl_bake.wgsl.
#![allow(non_snake_case)]

use super::light_domains::U;
use super::{cat, v3, Domain, Kernel, F, V};
use crate::cases::Geometry;
use cpu_ref::ibl::*;
use cpu_ref::ibl_bake::*;
use std::sync::OnceLock;

const IBL: &[&str] = &["common.wgsl", "ibl.wgsl"];
const IBL_BAKE: &[&str] = &["common.wgsl", "brdf.wgsl", "sampling.wgsl", "ibl_bake.wgsl"];

/// Hammersley points per texel in the checks (the same loop runs at the bake's 1024 or more).
pub const DFG_CHECK_SAMPLES: f32 = 8.0;

/// The mirror direction r = 2 ⟨n·v⟩ n − v, rounded once to f32 from f64.
fn mirror(g: &Geometry) -> [f32; 3] {
    let NoV = (0..3).map(|i| g.n[i] as f64 * g.v[i] as f64).sum::<f64>();
    [0, 1, 2].map(|i| (2.0 * NoV * g.n[i] as f64 - g.v[i] as f64) as f32)
}

const VIEW_ABOVE: Domain = Domain {
    contains: |_, g| g.NoV > 0.0,
    describe: "⟨n·v⟩ > 0",
};

/// The nine spherical-harmonic coefficients of the shipped courtyard map (a real sky, bright
/// above and dark below), as f32: the irradiance kernel's environment.
fn courtyard_sh9() -> &'static [f32; 27] {
    static SH: OnceLock<[f32; 27]> = OnceLock::new();
    SH.get_or_init(|| {
        let env = crate::environment::load("courtyard", 32).expect("the shipped map decodes");
        let c = project_sh9(&env.cube);
        std::array::from_fn(|k| c[k / 3][k % 3] as f32)
    })
}

const SH9_PARAMS: [(&str, crate::shader::Ty); 10] = [
    ("n", V),
    ("c0", V),
    ("c1", V),
    ("c2", V),
    ("c3", V),
    ("c4", V),
    ("c5", V),
    ("c6", V),
    ("c7", V),
    ("c8", V),
];

/// Where the DFG quadrature's envelope stays within budget. ⟨v·h⟩ carries about 20u absolute (v
/// 3u; h, from two inverseSqrt normalizations and the disk's lift, 15u per component; the dot
/// 2u), so ⟨n·l⟩ = 2⟨v·h⟩⟨n·h⟩ − ⟨n·v⟩ about 70u; V ⟨n·l⟩ doubles that relative to ⟨n·l⟩
/// (interval arithmetic cannot cancel the ⟨n·l⟩ in V against the factor), and the envelope's
/// width doubles it again: 280u / ⟨n·l⟩ ≤ 2⁻¹¹ needs ⟨n·l⟩ ≥ 280u · 2¹¹ ≈ 0.034. The lobe's
/// normals spread by about α, so ⟨n·l⟩ ≳ max(⟨n·v⟩, α): the domain is max(⟨n·v⟩, α) ≥ 0.034.
/// Outside it (grazing views of mirror-like surfaces) the envelope reaches 6e-4.
const DFG_STABLE: Domain = Domain {
    contains: |_, g| (g.NoV as f64).max(g.a as f64) >= 280.0 * U * 2048.0,
    describe: "max(⟨n·v⟩, α) ≥ 280u·2¹¹ ≈ 0.034: not for grazing views of mirror-like surfaces, where ⟨n·l⟩ ≈ ⟨n·v⟩ is a difference of nearly equal terms",
};

/// Every kernel of ibl.wgsl and ibl_bake.wgsl.
pub fn ibl_kernels() -> Vec<Kernel> {
    vec![
        Kernel {
            name: "specular_dominant_direction",
            files: IBL,
            params: &[("n", V), ("r", V), ("a", F)],
            result: V,
            args: |g| cat(&[&g.n, &mirror(g), &[g.a]]),
            twin: twin!(|a| specular_dominant_direction(v3(a, 0), v3(a, 3), a[6])),
            relative_to_length: true,
            ..Kernel::DEFAULTS
        },
        Kernel {
            name: "prefiltered_lod",
            files: IBL,
            params: &[("perceptual_roughness", F), ("level_count", F)],
            result: F,
            // Chains of 1 to 8 levels (a 128-px cube's full chain), varied with the case.
            args: |g| vec![g.r, 1.0 + ((g.v[0].to_bits() >> 9) % 8) as f32],
            twin: twin!(|a| prefiltered_lod(a[0], a[1])),
            ..Kernel::DEFAULTS
        },
        Kernel {
            name: "ibl_specular",
            files: IBL,
            params: &[("ld", V), ("dfg1", F), ("dfg2", F), ("f0", V), ("f90", F)],
            result: V,
            // LD = the base colour (a radiance in [0, 1]); (DFG1, DFG2) = ((1 − Fc) E, Fc E) with
            // Fc = (1 − ⟨n·v⟩)⁵ and E = ⟨n·l⟩ standing for the albedo: any split of an albedo in
            // [0, 1] is a table entry.
            args: |g| {
                let Fc = (1.0 - g.NoV.max(0.0)).powi(5);
                cat(&[
                    &g.base_color,
                    &[(1.0 - Fc) * g.NoL.max(0.0), Fc * g.NoL.max(0.0)],
                    &g.f0,
                    &[g.f90],
                ])
            },
            twin: twin!(|a| ibl_specular(v3(a, 0), a[3], a[4], v3(a, 5), a[8])),
            ..Kernel::DEFAULTS
        },
        Kernel {
            name: "irradiance_sh9",
            files: IBL,
            params: &SH9_PARAMS,
            result: V,
            // The normal sweeps the case's light directions.
            args: |g| cat(&[&g.l, courtyard_sh9()]),
            twin: twin!(|a| irradiance_sh9(
                v3(a, 0),
                v3(a, 3),
                v3(a, 6),
                v3(a, 9),
                v3(a, 12),
                v3(a, 15),
                v3(a, 18),
                v3(a, 21),
                v3(a, 24),
                v3(a, 27)
            )),
            ..Kernel::DEFAULTS
        },
        Kernel {
            name: "dfg_integrals",
            files: IBL_BAKE,
            params: &[("NoV", F), ("perceptual_roughness", F), ("sample_count", F)],
            result: V,
            args: |g| vec![g.NoV, g.r, DFG_CHECK_SAMPLES],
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
