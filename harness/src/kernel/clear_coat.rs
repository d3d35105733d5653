//! The kernels of shaders/clear_coat.wgsl.
#![allow(non_snake_case)]

use super::entry::{cat, twin, Kernel, F};
use cpu_ref::clear_coat::*;

const CLEAR_COAT: &[&str] = &["common.wgsl", "clear_coat.wgsl"];

/// The kernels of clear_coat.wgsl.
pub fn clear_coat_kernels() -> Vec<Kernel> {
    vec![Kernel {
        name: "V_Kelemen",
        files: CLEAR_COAT,
        params: &[("LoH", F)],
        result: F,
        args: |s, _| cat(&[&[s.LoH()]]),
        twin: twin!(|a| V_Kelemen(a[0])),
        ..Kernel::DEFAULTS
    }]
}
