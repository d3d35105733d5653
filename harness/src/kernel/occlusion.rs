//! The kernels of shaders/occlusion.wgsl.
#![allow(non_snake_case)]

use super::entry::{cat, twin, Domain, Kernel, F};
use cpu_ref::occlusion::*;

const OCCLUSION: &[&str] = &["occlusion.wgsl"];

/// The cases' visible fraction: their metallic, a value drawn in [0, 1].
fn ao(s: &crate::cases::Surface) -> f32 {
    s.metallic()
}

/// Where the fit is held to the budget. Its envelope's width, absolute, in s = p − 1 + ao with
/// p = x^k, x = ⟨n·v⟩ + ao ≤ 2, k = exp2(−16α − 1) ∈ [2⁻¹⁷, ½], by WGSL's rules: k carries
/// exp2's 3 + 2·17 ULP, 2^−18.8 relative; pow is exp2(k log₂ x), so where p is near 1 (|k log₂ x|
/// ≤ ½) that makes 2^−19.8 of p, log₂'s absolute 2⁻²¹ (x in [½, 2]) times k ≤ ½ adds 2⁻²², the
/// outer exp2's 4 ULP 2⁻²¹, the subtraction and the sum one ULP each: under 2⁻¹⁹ a side, 2⁻¹⁸ of
/// width. Where p is small (x < ½ and k near ½) s is below zero and saturate makes it exactly 0.
/// So the result is within 2⁻¹¹ of itself where |s| ≥ 2⁻⁷; nearer the edge where saturate cuts
/// in, the difference cancels.
const FIT_STABLE: Domain = Domain {
    contains: |s, _| {
        let (NoV, ao, a) = (s.NoV() as f64, ao(s) as f64, s.a() as f64);
        let k = (-16.0 * a - 1.0).exp2();
        ((NoV + ao).powf(k) - 1.0 + ao).abs() >= 1.0 / 128.0
    },
    describe: "|(⟨n·v⟩ + ao)^k − 1 + ao| ≥ 2⁻⁷: near where saturate cuts the fit to 0 the difference cancels",
};

/// The kernels of occlusion.wgsl.
pub fn occlusion_kernels() -> Vec<Kernel> {
    vec![Kernel {
        name: "specular_occlusion",
        files: OCCLUSION,
        params: &[("NoV", F), ("ao", F), ("a", F)],
        result: F,
        args: |s, _| cat(&[&[s.NoV(), ao(s), s.a()]]),
        twin: twin!(|a| specular_occlusion(a[0], a[1], a[2])),
        // pow(x, y) has no bound at x = 0 (WGSL inherits it from exp2(y log₂ x))
        defined: Domain {
            contains: |s, _| s.NoV() + ao(s) > 0.0,
            describe: "⟨n·v⟩ + ao > 0: WGSL's pow has no bound at 0",
        },
        domain: FIT_STABLE,
        ..Kernel::DEFAULTS
    }]
}
