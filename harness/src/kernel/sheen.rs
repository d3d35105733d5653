//! The kernels of shaders/sheen.wgsl.
#![allow(non_snake_case)]

use super::entry::{cat, twin, Domain, Kernel, F};
use cpu_ref::brdf::MIN_PERCEPTUAL_ROUGHNESS;
use cpu_ref::sheen::*;

const SHEEN: &[&str] = &["common.wgsl", "sheen.wgsl"];

/// Where D_Charlie is held to the budget. sin² = 1 − ⟨n·h⟩² is exact but for ⟨n·h⟩²'s rounding, at
/// most u = 2⁻²⁴ absolute (the subtraction is exact by Sterbenz's lemma where ⟨n·h⟩² ≥ ½, and
/// elsewhere sin² ≥ ½ holds the rounding to u relative): u / sin² relative. The power 1/(2a)
/// multiplies a relative error, and the envelope is two-sided, so the cancellation alone takes
/// u / (a sin²) of the relative width; held to half the budget (2⁻¹²; the other half for pow's
/// exp2 and log2 and the products): a sin² ≥ 2⁻²⁴ / 2⁻¹² = 2⁻¹². Nearer h = n the lobe is tiny
/// (sin^{1/a} with sin² < 2⁻¹² / a) but not below the white floor.
const CHARLIE_STABLE: Domain = Domain {
    contains: |s, _| {
        let c = s.NoH() as f64;
        (1.0 - c * c) * s.a() as f64 >= 1.0 / 4096.0
    },
    describe: "a (1 − ⟨n·h⟩²) ≥ 2⁻¹²: nearer h = n, ⟨n·h⟩²'s rounding is a large part of sin²θₕ, and the power 1/(2a) multiplies it",
};

/// The kernels of sheen.wgsl.
pub fn sheen_kernels() -> Vec<Kernel> {
    vec![
        Kernel {
            name: "D_Charlie",
            files: SHEEN,
            params: &[("NoH", F), ("a", F)],
            result: F,
            args: |s, _| cat(&[&[s.NoH(), s.a()]]),
            twin: twin!(|a| D_Charlie(a[0], a[1])),
            // 1/a: no distribution at a = 0; Filament clamps the sheen's perceptual roughness
            // to the standard lobe's floor
            defined: Domain {
                contains: |s, _| s.phys().perceptual_roughness >= MIN_PERCEPTUAL_ROUGHNESS,
                describe:
                    "r ≥ MIN_PERCEPTUAL_ROUGHNESS (0.045), as Filament clamps the sheen's roughness",
            },
            domain: CHARLIE_STABLE,
            ..Kernel::DEFAULTS
        },
        Kernel {
            name: "V_Neubelt",
            files: SHEEN,
            params: &[("NoV", F), ("NoL", F)],
            result: F,
            args: |s, _| cat(&[&[s.NoV_guarded(), s.NoL()]]),
            twin: twin!(|a| V_Neubelt(a[0], a[1])),
            ..Kernel::DEFAULTS
        },
    ]
}
