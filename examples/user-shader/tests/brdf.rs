//! The engine's BRDF checked by pbrcheck on 20 000 random cases per function (and the hard-case
//! catalog): the shipped file passes every verdict, and a copy with one wrong term fails, in the
//! function that has it and in no other.

use pbrcheck::{Check, Gpu, Program, Report};
use std::sync::OnceLock;

fn gpu() -> &'static Gpu {
    static GPU: OnceLock<Gpu> = OnceLock::new();
    GPU.get_or_init(|| Gpu::open(None).unwrap_or_else(|e| panic!("{e}")))
}

fn check(file: &str) -> Report {
    let path = format!("{}/shaders/{file}", env!("CARGO_MANIFEST_DIR"));
    let program = Program::from_files(&[path]).unwrap_or_else(|e| panic!("{e}"));
    Check::new(&program)
        .and_then(|c| c.cases(20_000).run(gpu()))
        .unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn the_engines_brdf_passes_every_verdict() {
    let report = check("brdf.wgsl");
    let checked: Vec<&str> = report.kernels.iter().map(|s| s.kernel.as_str()).collect();
    assert_eq!(
        checked,
        ["D_GGX", "V_SmithGGXCorrelated", "F_Schlick", "Fd_Lambert"]
    );
    assert!(report.passed(), "{}", report.table());
}

#[test]
fn a_ggx_with_alpha_for_alpha_squared_fails_correctness_there_only() {
    let report = check("brdf_wrong_ggx.wgsl");
    assert_eq!(report.failed(), ["D_GGX"], "{}", report.table());
    let d = report.kernel("D_GGX").unwrap();
    // wrong wherever α ≠ α², that is for every roughness but 0 and 1 (a fifth of the cases)
    assert!(d.correctness < d.cases / 2, "{}", report.table());
}
