//! pbrcheck as a library: check your own WGSL shading functions from your own `cargo test`.
//!
//! ```ignore
//! let gpu = pbrcheck::Gpu::open(None)?;
//! let program = pbrcheck::Program::from_files(&["shaders/my_brdf.wgsl"])?;
//! let report = pbrcheck::Check::new(&program)?.cases(20_000).run(&gpu)?;
//! assert!(report.passed(), "{}", report.table());
//! ```
//!
//! A function is checked when it has the name and signature of one of pbrcheck's kernels
//! (`pbrcheck kernels` lists them): on the GPU, against the f32 envelope of its own naga IR, and
//! against pbrcheck's independent reference. `examples/user-shader/` is a crate that does this.

pub use harness::{bake, cases, check, driver, environment, gpu, kernel, report, shader, study};
pub use harness::{Check, Error, Gpu, KernelCheck, Location, Program, Progress, Report, Source};
pub use {cpu_ref, wgsl_cpu};
