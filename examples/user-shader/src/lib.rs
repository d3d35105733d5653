//! An engine's shading code: its BRDF in WGSL, as the engine would embed it. The functions carry
//! the names and signatures of pbrcheck's kernels (`pbrcheck kernels` lists them), so that
//! `tests/brdf.rs` can check them.

/// The BRDF the engine ships.
pub const BRDF: &str = include_str!("../shaders/brdf.wgsl");
