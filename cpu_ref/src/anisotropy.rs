//! Anisotropic GGX (Burley 2012, appendix B; Heitz 2014): the twin of shaders/anisotropy.wgsl.

#![allow(non_snake_case)]

use std::f64::consts::PI;
use wgsl_cpu::Real;

/// Burley 2012, eq. 13: D = 1 / (π αt αb ((t·h/αt)² + (b·h/αb)² + (n·h)²)²).
pub fn D_GGX_Anisotropic<R: Real>(NoH: R, ToH: R, BoH: R, at: R, ab: R) -> R {
    let x = ToH / at;
    let y = BoH / ab;
    let s = x * x + y * y + NoH * NoH;
    R::one() / (R::c(PI) * at * ab * s * s)
}

/// Height-correlated Smith G2 = 1 / (1 + Λ(v) + Λ(l)) (Heitz 2014, eq. 99), with anisotropic
/// GGX's Λ(ω) = (√(1 + (αt² (t·ω)² + αb² (b·ω)²) / (n·ω)²) − 1) / 2 (section 5.3), divided by
/// 4 μv μl. Multiplying through by μv μl: V = 1 / (2 (μl √(μv² + αt²(t·v)² + αb²(b·v)²) +
/// μv √(μl² + αt²(t·l)² + αb²(b·l)²))).
#[allow(clippy::too_many_arguments)]
pub fn V_SmithGGXCorrelated_Anisotropic<R: Real>(
    at: R,
    ab: R,
    ToV: R,
    BoV: R,
    ToL: R,
    BoL: R,
    NoV: R,
    NoL: R,
) -> R {
    let (at2, ab2) = (at * at, ab * ab);
    let view = (NoV * NoV + at2 * ToV * ToV + ab2 * BoV * BoV).sqrt();
    let light = (NoL * NoL + at2 * ToL * ToL + ab2 * BoL * BoL).sqrt();
    R::one() / (R::c(2.0) * (NoL * view + NoV * light))
}
