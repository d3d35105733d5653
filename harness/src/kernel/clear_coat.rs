//! The kernels of shaders/clear_coat.wgsl.
#![allow(non_snake_case)]

use super::entry::{cat, twin, v3, Domain, Kernel, F, V};
use cpu_ref::brdf::MIN_PERCEPTUAL_ROUGHNESS;
use cpu_ref::clear_coat::*;

const CLEAR_COAT: &[&str] = &["common.wgsl", "brdf.wgsl", "clear_coat.wgsl"];

/// The coat's roughness is clamped as brdf_standard clamps r (Filament clamps it so too).
const ABOVE_FLOOR: Domain = Domain {
    contains: |s, _| s.phys().perceptual_roughness >= MIN_PERCEPTUAL_ROUGHNESS,
    describe:
        "r ≥ MIN_PERCEPTUAL_ROUGHNESS (0.045), the coat's roughness clamped as brdf_standard's",
};

/// Where the coat's attenuation 1 − c F is held to the budget. Each rounding in c F widens its
/// envelope by at most one f32 step of a value below 1, 2⁻²⁴ absolute: 1 − ⟨l·h⟩, pow5's
/// products with the slack of their reassociation (two ULPs each end), the product by 0.96 and
/// the sum with 0.04, each carrying its inputs' widths through factors ≤ 1: fewer than 32 steps
/// in all, 2⁻¹⁹ (the widest over the main job's 10⁷ cases is 17 steps, 1.01e-6), and the
/// subtraction from 1 is exact where c F ≥ ½ (Sterbenz). So 1 − c F is within 2⁻¹¹ of itself
/// where it is ≥ 2⁻⁸. Where the coat reflects nearly everything (c = 1 at grazing ⟨l·h⟩) the
/// difference cancels.
const ATTENUATION_STABLE: Domain = Domain {
    contains: |s, _| {
        let m = 1.0 - s.LoH() as f64;
        1.0 - s.f90() as f64 * (0.04 + 0.96 * m.powi(5)) >= 1.0 / 256.0
    },
    describe: "1 − clear_coat F_coat(⟨l·h⟩) ≥ 2⁻⁸: where the coat reflects nearly all the light, the difference cancels",
};

/// The kernels of clear_coat.wgsl.
pub fn clear_coat_kernels() -> Vec<Kernel> {
    vec![
        Kernel {
            name: "V_Kelemen",
            files: CLEAR_COAT,
            params: &[("LoH", F)],
            result: F,
            args: |s, _| cat(&[&[s.LoH()]]),
            twin: twin!(|a| V_Kelemen(a[0])),
            ..Kernel::DEFAULTS
        },
        // the coat's strength is the case's f90, a value drawn in [0, 1]
        Kernel {
            name: "clear_coat_specular",
            files: CLEAR_COAT,
            params: &[
                ("NoH", F),
                ("NxH", V),
                ("LoH", F),
                ("a", F),
                ("clear_coat", F),
            ],
            result: F,
            args: |s, _| cat(&[&[s.NoH()], &s.NxH(), &[s.LoH(), s.a(), s.f90()]]),
            twin: twin!(|a| clear_coat_specular(a[0], v3(a, 1), a[4], a[5], a[6])),
            domain: ABOVE_FLOOR,
            ..Kernel::DEFAULTS
        },
        Kernel {
            name: "clear_coat_attenuation",
            files: CLEAR_COAT,
            params: &[("LoH", F), ("clear_coat", F)],
            result: F,
            args: |s, _| cat(&[&[s.LoH(), s.f90()]]),
            twin: twin!(|a| clear_coat_attenuation(a[0], a[1])),
            domain: ATTENUATION_STABLE,
            ..Kernel::DEFAULTS
        },
    ]
}
