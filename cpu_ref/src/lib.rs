//! pbrcheck's reference: every WGSL shading function of shaders/ again, with the same name and
//! parameters, written from the mathematics and generic over [`Real`] (f64, f32, a tight f64
//! interval, and the WGSL f32 envelope). Ground-truth integrators live in [`truth`].

pub mod area;
pub mod area_sampling;
mod avx512;
pub mod brdf;
pub mod cubemap;
pub mod ibl;
pub mod ibl_bake;
pub mod lanes;
pub mod ltc;
pub mod punctual;
pub mod real;
pub mod sampling;
pub mod texture2d;
pub mod truth;
pub mod vec3;

pub use real::{Envelope, Interval, Real, Tri};
pub use vec3::Vec3;
