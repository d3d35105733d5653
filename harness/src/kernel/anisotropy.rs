//! The kernels of shaders/anisotropy.wgsl.
#![allow(non_snake_case)]

use super::entry::{cat, twin, Kernel, F};
use cpu_ref::anisotropy::*;

const ANISOTROPY: &[&str] = &["common.wgsl", "anisotropy.wgsl"];

/// The kernels of anisotropy.wgsl, on the case's tangent frame and its two axes' α
/// (`Surface::at_ab`: down to the floor's α along one axis where the anisotropy is ±1).
pub fn anisotropy_kernels() -> Vec<Kernel> {
    vec![
        Kernel {
            name: "D_GGX_Anisotropic",
            files: ANISOTROPY,
            params: &[("NoH", F), ("ToH", F), ("BoH", F), ("at", F), ("ab", F)],
            result: F,
            args: |s, _| {
                let (at, ab) = s.at_ab();
                cat(&[&[s.NoH(), s.ToH(), s.BoH(), at, ab]])
            },
            twin: twin!(|a| D_GGX_Anisotropic(a[0], a[1], a[2], a[3], a[4])),
            ..Kernel::DEFAULTS
        },
        Kernel {
            name: "V_SmithGGXCorrelated_Anisotropic",
            files: ANISOTROPY,
            params: &[
                ("at", F),
                ("ab", F),
                ("ToV", F),
                ("BoV", F),
                ("ToL", F),
                ("BoL", F),
                ("NoV", F),
                ("NoL", F),
            ],
            result: F,
            args: |s, _| {
                let (at, ab) = s.at_ab();
                cat(&[&[
                    at,
                    ab,
                    s.ToV(),
                    s.BoV(),
                    s.ToL(),
                    s.BoL(),
                    s.NoV_guarded(),
                    s.NoL(),
                ]])
            },
            twin: twin!(|a| V_SmithGGXCorrelated_Anisotropic(
                a[0], a[1], a[2], a[3], a[4], a[5], a[6], a[7]
            )),
            ..Kernel::DEFAULTS
        },
    ]
}
