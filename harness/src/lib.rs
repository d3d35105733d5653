//! pbrcheck's machinery: the GPU device, shader sources and reflection, the kernel registry, the
//! naga interpreter, batched dispatch, verdicts, cases and reports.

pub mod approximation;
pub mod bake;
pub mod cases;
pub mod check;
pub mod dispatch;
pub mod environment;
pub mod gpu;
pub mod ibl_cost;
pub mod interp;
pub mod kernel;
pub mod peer;
pub mod report;
pub mod shader;
pub mod skybox;
pub mod texture;
pub mod verdict;
