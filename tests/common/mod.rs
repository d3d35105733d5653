//! What the integration tests share: one GPU and the shipped program.
#![allow(dead_code)]

pub mod schema;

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

/// Run the pbrcheck binary: its exit code (-1 for a signal), standard output and error.
pub fn pbrcheck(args: &[&str]) -> (i32, String, String) {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_pbrcheck"))
        .args(args)
        .output()
        .unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into(),
        String::from_utf8_lossy(&out.stderr).into(),
    )
}
