//! pbrcheck's pipeline: cases, the kernel registry, the GPU, checks and their verdicts, the
//! bakes, the accuracy-cost studies and the reports. WGSL's semantics on the CPU are the
//! `wgsl_cpu` crate's; the reference is `cpu_ref`'s.

pub mod bake;
pub mod cases;
pub mod check;
pub mod driver;
pub mod environment;
pub mod error;
pub mod gpu;
pub mod kernel;
pub mod mutate;
pub mod report;
pub mod scene;
pub mod shader;
pub mod study;

pub use driver::{Check, KernelCheck, Progress, Report};
pub use error::{Error, Location};
pub use gpu::Gpu;
pub use shader::{Program, Source};
