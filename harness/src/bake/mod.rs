//! The bakes of image based lighting, each the GPU running one function of ibl_bake.wgsl per
//! texel through the same generated wrapper as every kernel, with its CPU twin beside it: the DFG
//! table, the prefiltered radiance mips and the SH irradiance; their checks against the twins;
//! the cache that keeps them; and the skybox view. Each runs only when something asks for it.

pub mod cache;
pub mod check;
pub mod dfg;
pub mod environment;
pub mod prefilter;
pub mod sh9;
pub mod skybox;

pub use cache::{cache_dir, cached, Hash};
pub use check::{check_prefilter, BakeCheck};
pub use dfg::{bake_dfg, DfgAxis, DfgTable, DFG_BAKE_SAMPLES};
pub use environment::{bake_environment, flatten, prefilter_cached, unflatten, Baked};
pub use prefilter::{level_roughness, prefilter_cpu, prefilter_gpu};
pub use sh9::{check_sh9, project_sh9_gpu, Sh9, SH9_NAMES};
