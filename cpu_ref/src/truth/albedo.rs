//! Directional albedo of the BRDF lobes by quadrature (the white furnace).
#![allow(non_snake_case)]

use super::quadrature::{integrate_unit_square, Estimate};
use crate::brdf::{Fd_Burley, V_SmithGGXCorrelated, D_GGX};
use std::f64::consts::PI;

/// E(μv) = ∫ D V ⟨n·l⟩ dl of the GGX specular lobe with F = 1, height-correlated V, α = r²,
/// over l in (⟨n·l⟩, φ) with dl = d⟨n·l⟩ dφ, so that D's normalization is part of what is checked.
pub fn specular_albedo(perceptual_roughness: f64, NoV: f64, n: usize) -> Estimate {
    let a = perceptual_roughness * perceptual_roughness;
    let v = [(1.0 - NoV * NoV).max(0.0).sqrt(), 0.0, NoV];
    integrate_unit_square(n, |NoL, w| {
        let phi = 2.0 * PI * w;
        let s = (1.0 - NoL * NoL).max(0.0).sqrt();
        let l = [s * phi.cos(), s * phi.sin(), NoL];
        let hs = [v[0] + l[0], v[1] + l[1], v[2] + l[2]];
        let len = (hs[0] * hs[0] + hs[1] * hs[1] + hs[2] * hs[2]).sqrt();
        let NoH = hs[2] / len;
        2.0 * PI * D_GGX(NoH, a) * V_SmithGGXCorrelated(NoV, NoL, a) * NoL
    })
}

/// ∫ Fd_Burley ⟨n·l⟩ dl for albedo 1, cosine-weighted: l = (√ξ cos φ, √ξ sin φ, √(1 − ξ)) has
/// pdf ⟨n·l⟩/π, so the integrand is π · Fd_Burley.
pub fn burley_albedo(perceptual_roughness: f64, NoV: f64, n: usize) -> Estimate {
    let v = [(1.0 - NoV * NoV).max(0.0).sqrt(), 0.0, NoV];
    integrate_unit_square(n, |xi, w| {
        let phi = 2.0 * PI * w;
        let s = xi.sqrt();
        let l = [s * phi.cos(), s * phi.sin(), (1.0 - xi).sqrt()];
        let hs = [v[0] + l[0], v[1] + l[1], v[2] + l[2]];
        let len = (hs[0] * hs[0] + hs[1] * hs[1] + hs[2] * hs[2]).sqrt();
        let LoH = (l[0] * hs[0] + l[1] * hs[1] + l[2] * hs[2]) / len;
        PI * Fd_Burley(NoV, l[2], LoH, perceptual_roughness)
    })
}
