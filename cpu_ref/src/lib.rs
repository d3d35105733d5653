//! pbrcheck's reference: every WGSL shading function of shaders/X.wgsl again in X.rs, with the same
//! name and parameters, written from the mathematics and generic over `wgsl_cpu::Real` (f64, f32,
//! a tight f64 interval, and the WGSL f32 envelope). Ground-truth integrators live in [`truth`].

pub mod anisotropy;
pub mod area;
pub mod area_sampling;
pub mod brdf;
pub mod clear_coat;
pub mod ibl;
pub mod ibl_bake;
pub mod ltc;
pub mod occlusion;
pub mod punctual;
pub mod sampling;
pub mod sheen;
pub mod truth;
