//! What the integration tests share: one GPU and the shipped program.
#![allow(dead_code)]

use harness::gpu::Gpu;
use harness::shader::{Program, Source};
use std::sync::OnceLock;

/// The allocator pbrcheck runs with (src/main.rs says why).
#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;

pub fn gpu() -> &'static Gpu {
    static GPU: OnceLock<Gpu> = OnceLock::new();
    GPU.get_or_init(|| match Gpu::open(None) {
        Ok(g) => g,
        Err(e) => panic!("the tests need a Vulkan adapter: {e}"),
    })
}

pub fn shipped() -> &'static Program {
    static P: OnceLock<Program> = OnceLock::new();
    P.get_or_init(|| Program::compile(Source::shipped()).expect("shipped shaders compile"))
}
