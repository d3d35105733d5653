//! What the integration tests share: one GPU and the shipped program.
#![allow(dead_code)]

use harness::gpu::Gpu;
use harness::shader::{Program, Source};
use std::sync::OnceLock;

pub fn gpu() -> &'static Gpu {
    static GPU: OnceLock<Gpu> = OnceLock::new();
    GPU.get_or_init(|| {
        harness::allocator::keep_freed_memory();
        match Gpu::open(None) {
            Ok(g) => g,
            Err(e) => panic!("the tests need a Vulkan adapter: {e}"),
        }
    })
}

pub fn shipped() -> &'static Program {
    static P: OnceLock<Program> = OnceLock::new();
    P.get_or_init(|| Program::compile(Source::shipped()).expect("shipped shaders compile"))
}
