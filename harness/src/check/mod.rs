//! Checking kernels: a kernel made ready, a batch's arguments, the CPU side, the verdicts, the
//! statistics, and the driver that runs a whole check.

pub mod arguments;
pub mod batch;
pub mod chunks;
pub mod cpu_side;
mod distinct;
pub mod prepare;
pub mod stats;
pub mod verdict;

pub use arguments::{arguments, Arguments};
pub use batch::{approximation_cost, check_cases, run_batch};
pub use chunks::CPU_CHUNK;
pub use cpu_side::{
    cpu_side, cpu_side_with, for_each_cpu_chunk, interpret, interpret_with, reference_interval,
    reference_value, where_unbounded, CpuResults,
};
pub use prepare::{filter_precision, prepare, reflect, Prepared, VULKAN_MINIMUM_FILTER_PRECISION};
pub use stats::{keep, ApproxCost, Candidates, CaseRecord, KernelStats, KEEP_FAILURES};
pub use verdict::{judge, relative_width, Verdict, F16_SUBNORMAL_SPACING};
