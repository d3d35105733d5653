//! The sheen lobe of shaders/sheen.wgsl, from its papers.
#![allow(non_snake_case)]

use std::f64::consts::PI;
use wgsl_cpu::Real;

/// Estevez & Kulla 2017, eq. 2: D(h) = (2 + 1/α) sin^{1/α} θₕ / (2π), with sin²θₕ = 1 − ⟨n·h⟩².
/// At ⟨n·h⟩ = 1 the power is 0 for every α > 0.
pub fn D_Charlie<R: Real>(NoH: R, a: R) -> R {
    let sin2 = (R::one() - NoH * NoH).max(R::zero());
    let inv_a = R::one() / a;
    (R::c(2.0) + inv_a) * sin2.pow(R::c(0.5) * inv_a) / R::c(2.0 * PI)
}

/// Neubelt & Pettineo 2013: V = 1 / (4 (⟨n·l⟩ + ⟨n·v⟩ − ⟨n·l⟩⟨n·v⟩)).
pub fn V_Neubelt<R: Real>(NoV: R, NoL: R) -> R {
    R::one() / (R::c(4.0) * (NoL + NoV - NoL * NoV))
}
