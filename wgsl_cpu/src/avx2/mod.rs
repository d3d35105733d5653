//! AVX2 column kernels for the sums and products of [`Envelope`](crate::Envelope) and
//! [`Interval`](crate::Interval), rounding with the processor's rounding mode.
//!
//! AVX2 has no per-instruction rounding (AVX-512's `{rd-sae}`), but every SSE and AVX operation
//! rounds as MXCSR's rounding-control field says. A kernel here sets it to round toward −∞ once
//! per column ([`Downward`]) and rounds the upper ends up by symmetry, RU(x ∘ y) = −RD(−x ∘ y):
//! in the kernels an interval lies in a vector as `[lo, −hi, lo, −hi, ...]`, so that a sum is one
//! `vaddpd` and each end of a product one `vmulpd`. The results are the portable operations'
//! bits, lane for lane (the tests in lanes.rs hold every instruction set to the scalar
//! operations), with avx512.rs's one exception: below 2⁻⁹⁰⁰ a product is rounded exactly here
//! where the portable one steps outward.
//!
//! LLVM assumes the default rounding mode and may move its own floating-point operations
//! anywhere, so nothing that rounds is left to it inside a kernel: every instruction whose
//! result depends on the rounding mode is an `asm!` block ([`rounding`]), and `asm!` blocks
//! without `pure` keep their program order, the mode's change and restoration among them. What
//! the compiler writes between them is exact whatever the mode (loads, stores, blends, sign
//! flips, comparisons, f32 → f64 conversion). A column function is never inlined, so that no
//! floating-point operation of its caller is scheduled inside it.

#![cfg(target_arch = "x86_64")]

mod ends4;
mod packed;
mod rounding;

pub use ends4::{div, envelope_product_chain, inverse_sqrt, sqrt};
pub use packed::{
    add, cross_term, dot2, dot3, dot4, mix, mul, sub, sum_of_squares1, sum_of_squares2,
    sum_of_squares3, sum_of_squares4,
};
#[cfg(test)]
pub use rounding::mxcsr;
