//! The kernels of shaders/brdf.wgsl.
#![allow(non_snake_case)]

use super::{cat, v3, Domain, Kernel, F, V};
use cpu_ref::brdf::*;

const BRDF: &[&str] = &["common.wgsl", "brdf.wgsl"];

const ABOVE_FLOOR: Domain = Domain {
    contains: |p, _| p.perceptual_roughness >= MIN_PERCEPTUAL_ROUGHNESS,
    describe: "r ≥ MIN_PERCEPTUAL_ROUGHNESS (0.045), as brdf_standard calls it",
};

/// The kernels of brdf.wgsl.
pub fn brdf_kernels() -> Vec<Kernel> {
    vec![
        Kernel {
            name: "D_GGX",
            files: BRDF,
            params: &[("NoH", F), ("a", F)],
            result: F,
            args: |g| cat(&[&[g.NoH, g.a]]),
            twin: twin!(|a| D_GGX(a[0], a[1])),
            domain: Domain {
                contains: |p, _| p.perceptual_roughness >= D_GGX_PLAIN_FLOOR,
                describe: "r ≥ 0.17783 (10^-0.75): below it 1 − ⟨n·h⟩² cancels at the peak (see D_GGX_Lagrange)",
            },
            ..Kernel::UNLIT
        },
        Kernel {
            name: "D_GGX_Lagrange",
            files: BRDF,
            params: &[("NoH", F), ("NxH", V), ("a", F)],
            result: F,
            args: |g| cat(&[&[g.NoH], &g.NxH, &[g.a]]),
            twin: twin!(|a| D_GGX_Lagrange(a[0], v3(a, 1), a[4])),
            domain: ABOVE_FLOOR,
            ..Kernel::UNLIT
        },
        Kernel {
            name: "V_SmithGGXCorrelated",
            files: BRDF,
            params: &[("NoV", F), ("NoL", F), ("a", F)],
            result: F,
            args: |g| cat(&[&[g.NoV_guarded, g.NoL, g.a]]),
            twin: twin!(|a| V_SmithGGXCorrelated(a[0], a[1], a[2])),
            domain: ABOVE_FLOOR,
            ..Kernel::UNLIT
        },
        Kernel {
            name: "V_SmithGGXCorrelatedFast",
            files: BRDF,
            params: &[("NoV", F), ("NoL", F), ("a", F)],
            result: F,
            args: |g| cat(&[&[g.NoV_guarded, g.NoL, g.a]]),
            twin: twin!(|a| V_SmithGGXCorrelatedFast(a[0], a[1], a[2])),
            domain: ABOVE_FLOOR,
            approximates: Some("V_SmithGGXCorrelated"),
            ..Kernel::UNLIT
        },
        Kernel {
            name: "F_Schlick",
            files: BRDF,
            params: &[("f0", V), ("f90", F), ("u", F)],
            result: V,
            args: |g| cat(&[&g.f0, &[g.f90, g.LoH]]),
            twin: twin!(|a| F_Schlick(v3(a, 0), a[3], a[4])),
            ..Kernel::UNLIT
        },
        Kernel {
            name: "F_Schlick_pow",
            files: BRDF,
            params: &[("f0", V), ("f90", F), ("u", F)],
            result: V,
            args: |g| cat(&[&g.f0, &[g.f90, g.LoH]]),
            twin: twin!(|a| F_Schlick_pow(v3(a, 0), a[3], a[4])),
            domain: Domain {
                contains: |_, g| g.LoH < 1.0,
                describe: "u < 1: WGSL bounds pow(x, y) only for x > 0",
            },
            ..Kernel::UNLIT
        },
        Kernel {
            name: "Fd_Lambert",
            files: BRDF,
            params: &[],
            result: F,
            args: |_| cat(&[]),
            twin: twin!(|a| Fd_Lambert::<R>()),
            ..Kernel::UNLIT
        },
        Kernel {
            name: "Fd_Burley",
            files: BRDF,
            params: &[
                ("NoV", F),
                ("NoL", F),
                ("LoH", F),
                ("perceptual_roughness", F),
            ],
            result: F,
            args: |g| cat(&[&[g.NoV_guarded, g.NoL, g.LoH, g.r]]),
            twin: twin!(|a| Fd_Burley(a[0], a[1], a[2], a[3])),
            ..Kernel::UNLIT
        },
        Kernel {
            name: "f0_from_reflectance",
            files: BRDF,
            params: &[("reflectance", F)],
            result: F,
            args: |g| cat(&[&[g.reflectance]]),
            twin: twin!(|a| f0_from_reflectance(a[0])),
            ..Kernel::UNLIT
        },
        Kernel {
            name: "f0_from_ior",
            files: BRDF,
            params: &[("ior", F)],
            result: F,
            args: |g| cat(&[&[g.ior]]),
            twin: twin!(|a| f0_from_ior(a[0])),
            domain: Domain {
                contains: |p, _| p.ior > 1.0,
                describe: "ior > 1: at ior = 1 f0 is 0 and (ior − 1) has no relative precision",
            },
            ..Kernel::UNLIT
        },
        Kernel {
            name: "f90_micro_occlusion",
            files: BRDF,
            params: &[("f0", V)],
            result: F,
            args: |g| cat(&[&g.f0]),
            twin: twin!(|a| f90_micro_occlusion(v3(a, 0))),
            ..Kernel::UNLIT
        },
        Kernel {
            name: "brdf_standard",
            files: BRDF,
            params: &[
                ("n", V),
                ("v", V),
                ("l", V),
                ("base_color", V),
                ("metallic", F),
                ("perceptual_roughness", F),
                ("reflectance", F),
            ],
            result: V,
            args: |g| {
                cat(&[
                    &g.n,
                    &g.v,
                    &g.l,
                    &g.base_color,
                    &[g.metallic, g.r, g.reflectance],
                ])
            },
            twin: twin!(|a| brdf_standard(
                v3(a, 0),
                v3(a, 3),
                v3(a, 6),
                v3(a, 9),
                a[12],
                a[13],
                a[14]
            )),
            ..Kernel::UNLIT
        },
    ]
}

/// Where plain D_GGX keeps its envelope within budget at the peak (measured by the stability
/// test `plain_d_ggx_loses_precision_where_lagrange_does_not`).
pub const D_GGX_PLAIN_FLOOR: f64 = 0.17783;
