//! WGSL on the CPU: the semantics pbrcheck checks shaders against.
//!
//! - [`Real`]: the scalar the reference and the interpreter are generic over, with four
//!   implementations: `f64` and `f32` (points), [`Interval`] (a tight f64 interval: what an
//!   expression means mathematically) and [`Envelope`] (every value a conforming WGSL f32
//!   implementation may return, by the specification's accuracy table).
//! - [`rounding`]: directed rounding on f64 and the f32 grid, without branches.
//! - [`lanes`]: each operation over a column of lanes, compiled per instruction set (AVX-512
//!   and AVX2 kernels of their own in `avx512/` and `avx2/`, reached through `dispatch.rs`).
//! - [`texture`]: cube maps and 2D tables as Vulkan filters them, and the enclosure of a fetch.
//! - [`interp`]: an interpreter of naga IR over columns of any [`Real`].

// A negated comparison (`!(x >= 0.0)`) is true for NaN as well: that is how an undefined value
// becomes indeterminate here without a branch.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

mod avx2;
mod avx512;
mod dispatch;
pub mod envelope;
pub mod fetch;
pub mod interp;
pub mod interval;
pub mod lanes;
pub mod real;
pub mod rounding;
pub mod texture;
pub mod tri;
pub mod vec3;

pub use envelope::Envelope;
pub use interval::Interval;
pub use real::Real;
pub use tri::Tri;
pub use vec3::Vec3;
