//! The clear coat lobe of shaders/clear_coat.wgsl, from its papers.
#![allow(non_snake_case)]

use wgsl_cpu::Real;

/// Kelemen & Szirmay-Kalos 2001: V = 1 / (4 ⟨l·h⟩²).
pub fn V_Kelemen<R: Real>(LoH: R) -> R {
    R::c(0.25) / (LoH * LoH)
}
