//! The specular occlusion of shaders/occlusion.wgsl, from its paper.
#![allow(non_snake_case)]

use wgsl_cpu::Real;

/// Lagarde & de Rousiers 2014, listing 26: saturate((⟨n·v⟩ + ao)^(2^(−16α − 1)) − 1 + ao).
pub fn specular_occlusion<R: Real>(NoV: R, ao: R, a: R) -> R {
    let exponent = (R::c(-16.0) * a - R::one()).exp2();
    ((NoV + ao).pow(exponent) - R::one() + ao).saturate()
}
