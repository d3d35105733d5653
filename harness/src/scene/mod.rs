//! Scenes: a camera, objects, materials and lights from a TOML file, rendered on the GPU through
//! a G-buffer and by the CPU reference, every pixel a case with the kernels' four verdicts.

pub mod area;
pub mod compose;
pub mod environment;
pub mod file;
pub mod flip;
pub mod gltf;
pub mod output;
pub mod raster;
pub mod render;
pub mod truth;
pub mod viewer;

pub use file::Scene;
pub use render::{compose, render, Composed, PixelCounts, SceneRender, Timings};
