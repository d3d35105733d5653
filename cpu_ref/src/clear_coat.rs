//! The clear coat lobe of shaders/clear_coat.wgsl, from its papers.
#![allow(non_snake_case)]

use crate::brdf::D_GGX_Lagrange;
use wgsl_cpu::{Real, Vec3};

/// Kelemen & Szirmay-Kalos 2001: V = 1 / (4 ⟨l·h⟩²).
pub fn V_Kelemen<R: Real>(LoH: R) -> R {
    R::c(0.25) / (LoH * LoH)
}

/// Schlick's Fresnel of the coat, a dielectric of IoR 1.5: f0 = ((1.5 − 1)/(1.5 + 1))² = 0.04,
/// f90 = 1 (Schlick 1994).
fn coat_fresnel<R: Real>(LoH: R) -> R {
    let m = R::one() - LoH;
    let m5 = m * m * m * m * m;
    R::c(0.04) + R::c(0.96) * m5
}

/// The coat's lobe: GGX (sin²θₕ = |n × h|²) · V_Kelemen · F_coat · clear_coat (Filament's clear
/// coat lobe).
pub fn clear_coat_specular<R: Real>(NoH: R, NxH: Vec3<R>, LoH: R, a: R, clear_coat: R) -> R {
    D_GGX_Lagrange(NoH, NxH, a) * V_Kelemen(LoH) * coat_fresnel(LoH) * clear_coat
}

/// What the coat leaves of the base: 1 − clear_coat · F_coat(⟨l·h⟩).
pub fn clear_coat_attenuation<R: Real>(LoH: R, clear_coat: R) -> R {
    R::one() - coat_fresnel(LoH) * clear_coat
}
