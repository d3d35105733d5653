//! AVX-512 column kernels for the interval operations the interpreter runs most: the sums and
//! products of [`Envelope`] and [`Interval`].
//!
//! The portable operations (real.rs) round an f64 end toward −∞ or +∞ from an exact residual
//! (TwoSum, or an FMA) and one step of the bit pattern, and an f64 to the f32 grid by a nearest
//! conversion and one step: about fifteen instructions an end. AVX-512 rounds each instruction
//! the way it is told (embedded rounding, `{rd-sae}` and `{ru-sae}`), so here an end is one
//! instruction. The results are the portable operations' bits, lane for lane (the tests in
//! lanes.rs hold every instruction set to the scalar operations), with one exception, stated at
//! [`interval_mul`].
//!
//! A vector holds four intervals as they lie in memory, `[lo, hi, lo, hi, ...]` (eight envelopes,
//! as f32), and the even lanes are lower ends and round down, the odd lanes upper ends and round
//! up.

#![cfg(target_arch = "x86_64")]

mod ends8;
mod packed;

pub use ends8::{div, envelope_product_chain, inverse_sqrt, sqrt};
pub use packed::{
    add, cross_term, dot2, dot3, dot4, mix, mul, sub, sum_of_squares1, sum_of_squares2,
    sum_of_squares3, sum_of_squares4,
};
