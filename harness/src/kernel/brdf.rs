//! The kernels of shaders/brdf.wgsl.
#![allow(non_snake_case)]

use super::entry::{cat, twin, v3, Args, Domain, Kernel, F, V};
use crate::cases::{Light, Surface};
use crate::shader::Ty;
use cpu_ref::brdf::*;

const BRDF: &[&str] = &["common.wgsl", "brdf.wgsl"];

/// The parameters of Burley's diffuse, renormalized or not, and their arguments in a case.
const BURLEY_PARAMS: &[(&str, Ty)] = &[
    ("NoV", F),
    ("NoL", F),
    ("LoH", F),
    ("perceptual_roughness", F),
];
const BURLEY_ARGS: fn(&Surface, &Light) -> Args =
    |s, _| cat(&[&[s.NoV_guarded(), s.NoL(), s.LoH(), s.r()]]);

const ABOVE_FLOOR: Domain = Domain {
    contains: |s, _| s.phys().perceptual_roughness >= MIN_PERCEPTUAL_ROUGHNESS,
    describe: "r ≥ MIN_PERCEPTUAL_ROUGHNESS (0.045), as brdf_standard calls it",
};

/// Where F_Schlick_F82 is held to the budget: its two terms, Schlick's S and the correction
/// c = a u (1 − u)⁶, carry about 11 and 19 f32 roundings of their own size (S: 1 − u and its
/// fifth power's products, 1 − f0, the blend; c: the 82° value's four, the tint's factor and the
/// constant, the sixth power's products with 1 − u's rounding six times over, the weights), so
/// the envelope lies within 2u (11S + 19|c|) ≤ 38u (S + |c|) of F = S − c, within 2⁻¹¹ |F|
/// wherever |F| ≥ 38 · 2⁻¹³ (S + |c|) ≈ 2⁻⁷·⁷⁵ (S + |c|): held at 2⁻⁷ in every channel. Where a low
/// tint takes F to 0 near 82° (a zero f0 channel, tint 0) the difference cancels.
const F82_STABLE: Domain = Domain {
    contains: |s, _| {
        let (f0, tint, u) = (s.f0(), s.base_color(), s.LoH() as f64);
        let v = 1.0 - u;
        (0..3).all(|c| {
            let f0 = f0[c] as f64;
            let schlick = f0 + (1.0 - f0) * v.powi(5);
            let schlick_82 = f0 + (1.0 - f0) * (6.0f64 / 7.0).powi(5);
            let a = schlick_82 * (1.0 - tint[c] as f64) / ((6.0f64 / 7.0).powi(6) / 7.0);
            let correction = a * u * v.powi(6);
            (schlick - correction).abs() >= (schlick + correction.abs()) / 128.0
        })
    },
    describe: "|F| ≥ 2⁻⁷ (S + |c|) in every channel, S Schlick's term and c the 82° correction: where a low tint takes F to 0 near 82° the difference cancels",
};

/// The kernels of brdf.wgsl.
pub fn brdf_kernels() -> Vec<Kernel> {
    vec![
        Kernel {
            name: "D_GGX",
            files: BRDF,
            params: &[("NoH", F), ("a", F)],
            result: F,
            args: |s, _| cat(&[&[s.NoH(), s.a()]]),
            twin: twin!(|a| D_GGX(a[0], a[1])),
            domain: Domain {
                contains: |s, _| s.phys().perceptual_roughness >= D_GGX_PLAIN_FLOOR,
                describe: "r ≥ 0.17783 (10^-0.75): below it 1 − ⟨n·h⟩² cancels at the peak (see D_GGX_Lagrange)",
            },
            ..Kernel::DEFAULTS
        },
        Kernel {
            name: "D_GGX_Lagrange",
            files: BRDF,
            params: &[("NoH", F), ("NxH", V), ("a", F)],
            result: F,
            args: |s, _| cat(&[&[s.NoH()], &s.NxH(), &[s.a()]]),
            twin: twin!(|a| D_GGX_Lagrange(a[0], v3(a, 1), a[4])),
            domain: ABOVE_FLOOR,
            ..Kernel::DEFAULTS
        },
        Kernel {
            name: "V_SmithGGXCorrelated",
            files: BRDF,
            params: &[("NoV", F), ("NoL", F), ("a", F)],
            result: F,
            args: |s, _| cat(&[&[s.NoV_guarded(), s.NoL(), s.a()]]),
            twin: twin!(|a| V_SmithGGXCorrelated(a[0], a[1], a[2])),
            domain: ABOVE_FLOOR,
            ..Kernel::DEFAULTS
        },
        Kernel {
            name: "V_SmithGGXCorrelatedFast",
            files: BRDF,
            params: &[("NoV", F), ("NoL", F), ("a", F)],
            result: F,
            args: |s, _| cat(&[&[s.NoV_guarded(), s.NoL(), s.a()]]),
            twin: twin!(|a| V_SmithGGXCorrelatedFast(a[0], a[1], a[2])),
            domain: ABOVE_FLOOR,
            approximates: Some("V_SmithGGXCorrelated"),
            ..Kernel::DEFAULTS
        },
        Kernel {
            name: "F_Schlick",
            files: BRDF,
            params: &[("f0", V), ("f90", F), ("u", F)],
            result: V,
            args: |s, _| cat(&[&s.f0(), &[s.f90(), s.LoH()]]),
            twin: twin!(|a| F_Schlick(v3(a, 0), a[3], a[4])),
            ..Kernel::DEFAULTS
        },
        Kernel {
            name: "F_Schlick_F82",
            files: BRDF,
            params: &[("f0", V), ("f82_tint", V), ("u", F)],
            result: V,
            args: |s, _| cat(&[&s.f0(), &s.base_color(), &[s.LoH()]]),
            twin: twin!(|a| F_Schlick_F82(v3(a, 0), v3(a, 3), a[6])),
            domain: F82_STABLE,
            // the formula itself goes below 0 near 82° for a low f0 with a low tint (f0 = tint
            // = 0: −0.0015 at ⟨l·h⟩ = 0.71), the reference with it: not a metal's parameters
            signed: true,
            ..Kernel::DEFAULTS
        },
        Kernel {
            name: "F_Schlick_pow",
            files: BRDF,
            params: &[("f0", V), ("f90", F), ("u", F)],
            result: V,
            args: |s, _| cat(&[&s.f0(), &[s.f90(), s.LoH()]]),
            twin: twin!(|a| F_Schlick_pow(v3(a, 0), a[3], a[4])),
            domain: Domain {
                contains: |s, _| s.LoH() < 1.0,
                describe: "u < 1: WGSL bounds pow(x, y) only for x > 0",
            },
            ..Kernel::DEFAULTS
        },
        Kernel {
            name: "Fd_Lambert",
            files: BRDF,
            params: &[],
            result: F,
            args: |_, _| cat(&[]),
            twin: twin!(|a| Fd_Lambert::<R>()),
            ..Kernel::DEFAULTS
        },
        Kernel {
            name: "Fd_Burley",
            files: BRDF,
            params: BURLEY_PARAMS,
            result: F,
            args: BURLEY_ARGS,
            twin: twin!(|a| Fd_Burley(a[0], a[1], a[2], a[3])),
            ..Kernel::DEFAULTS
        },
        Kernel {
            name: "Fd_Disney",
            files: BRDF,
            params: BURLEY_PARAMS,
            result: F,
            args: BURLEY_ARGS,
            twin: twin!(|a| Fd_Disney(a[0], a[1], a[2], a[3])),
            ..Kernel::DEFAULTS
        },
        Kernel {
            name: "f0_from_reflectance",
            files: BRDF,
            params: &[("reflectance", F)],
            result: F,
            args: |s, _| cat(&[&[s.reflectance()]]),
            twin: twin!(|a| f0_from_reflectance(a[0])),
            ..Kernel::DEFAULTS
        },
        Kernel {
            name: "f0_from_ior",
            files: BRDF,
            params: &[("ior", F)],
            result: F,
            args: |s, _| cat(&[&[s.ior()]]),
            twin: twin!(|a| f0_from_ior(a[0])),
            domain: Domain {
                contains: |s, _| s.phys().ior > 1.0,
                describe: "ior > 1: at ior = 1 f0 is 0 and (ior − 1) has no relative precision",
            },
            ..Kernel::DEFAULTS
        },
        Kernel {
            name: "f90_micro_occlusion",
            files: BRDF,
            params: &[("f0", V)],
            result: F,
            args: |s, _| cat(&[&s.f0()]),
            twin: twin!(|a| f90_micro_occlusion(v3(a, 0))),
            ..Kernel::DEFAULTS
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
            args: |s, _| {
                cat(&[
                    &s.n(),
                    &s.v(),
                    &s.l(),
                    &s.base_color(),
                    &[s.metallic(), s.r(), s.reflectance()],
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
            ..Kernel::DEFAULTS
        },
    ]
}

/// Where plain D_GGX keeps its envelope within budget at the peak (measured by the stability
/// test `plain_d_ggx_loses_precision_where_lagrange_does_not`).
pub const D_GGX_PLAIN_FLOOR: f64 = 0.17783;
