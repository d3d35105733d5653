//! The allocator settings the batch interpreter wants from glibc.
//!
//! The interpreter allocates a column per operation and frees it a few operations later, on
//! every thread, hundreds of times per batch. glibc's defaults give memory at the top of a heap
//! back to the kernel as soon as 128 KiB of it are free and map each large block afresh, so the
//! next batch pays a page fault and a zeroed page for memory it had just used: a quarter of the
//! envelope interpretation's time (`perf` on brdf_standard), and 15–20% of `bench throughput`'s
//! end-to-end rate. Keeping freed memory, and blocks up to 32 MiB in the heap, removes that.

/// Keep freed memory in the process (glibc on Linux; elsewhere nothing to do).
pub fn keep_freed_memory() {
    #[cfg(all(target_os = "linux", target_env = "gnu"))]
    {
        use std::ffi::c_int;
        // glibc's malloc.h
        const M_TRIM_THRESHOLD: c_int = -1;
        const M_MMAP_THRESHOLD: c_int = -3;
        extern "C" {
            fn mallopt(param: c_int, value: c_int) -> c_int;
        }
        // SAFETY: mallopt takes glibc's arena lock and only changes two thresholds, for which
        // any value is valid.
        unsafe {
            mallopt(M_TRIM_THRESHOLD, c_int::MAX);
            mallopt(M_MMAP_THRESHOLD, 32 << 20);
        }
    }
}
