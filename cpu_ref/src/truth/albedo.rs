//! Directional albedo of the BRDF lobes by quadrature (the white furnace).
#![allow(non_snake_case)]

use super::quadrature::{integrate_unit_square, Estimate};
use super::sampling::sample_ggx_visible;
use crate::brdf::{Fd_Burley, V_SmithGGXCorrelated, D_GGX};
use std::f64::consts::PI;
use wgsl_cpu::vec3::{normalize, Vec3};

/// E(μv) = ∫ D V ⟨n·l⟩ dl of the GGX specular lobe with F = 1, height-correlated V, α = r² (for
/// r > 0), over the unit square of GGX's visible-normal map (Heitz 2018): there the integrand is
/// D V ⟨n·l⟩ / pdf(l) = G2/G1 ∈ [0, 1], smooth but where the reflection meets the horizon, so a
/// tensor rule resolves the lobe at every roughness and view (a grid in (⟨n·l⟩, φ) misses a sharp
/// lobe at grazing view entirely). D and V are the reference's; the map and its density are the
/// sampler's own (`truth::sampling`), so D's normalization is still part of what is checked.
pub fn specular_albedo(perceptual_roughness: f64, NoV: f64, n: usize) -> Estimate {
    let a = perceptual_roughness * perceptual_roughness;
    let v = Vec3::new((1.0 - NoV * NoV).max(0.0).sqrt(), 0.0, NoV);
    integrate_unit_square(n, |u1, u2| match sample_ggx_visible(v, a, u1, u2) {
        Some((l, pdf)) if pdf > 0.0 => {
            let h = normalize(v + l);
            D_GGX(h.z, a) * V_SmithGGXCorrelated(NoV, l.z, a) * l.z / pdf
        }
        _ => 0.0,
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
