//! Evaluates a WGSL function's naga IR on the CPU with any [`Real`].
//!
//! The interpreter runs a whole batch at once: every value is a column per component over all
//! cases (lanes), and each IR operation is applied to the whole column before the next, so the
//! cost of walking the IR is paid once per batch rather than once per case. Control flow is
//! executed with per-lane masks, as a GPU runs a divergent branch. Where a branch condition is
//! ambiguous inside the envelope (a comparison that may go either way), both branches run and
//! their results are joined by the hull; if the two branches would leave the function or a loop
//! differently, that lane's result is indeterminate.
//!
//! Supported: f32 / i32 / u32 / bool scalars and vectors, constants, locals, calls, if, loop
//! (for and while lower to it), break, continue, return, the math built-ins shading code uses,
//! and cube textures: `textureSampleLevel` on a `texture_cube<f32>` argument with a trilinear
//! sampler, `textureDimensions` and `textureNumLevels` (see [`Resources`] and `sample_cube`).
//! Anything else is an [`InterpError`] naming the construct and its source location.

// lane loops index several parallel columns
#![allow(clippy::needless_range_loop)]

mod builtins;
mod error;
mod eval;
mod exec;
mod machine;
mod reassociation;
mod sampling;
mod val;

pub use error::InterpError;
pub use machine::Interp;
pub use val::{Filter, Resources, Val};
