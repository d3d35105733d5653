//! The `Real` trait: the scalar every reference function and the naga interpreter are generic over.
//!
//! Four implementations:
//! - `f64` and `f32`: plain point evaluation.
//! - [`Interval`]: a tight f64 interval. Each operation is exact real arithmetic on the interval,
//!   rounded outward by f64 ULPs, so the result always contains the exact mathematical value.
//!   A WGSL f32 literal stands for the real number it was rounded from: its interval is the f32
//!   rounding cell around it (half an f32 ULP either side).
//! - [`Envelope`]: every value a conforming f32 implementation may return for the operation, by the
//!   accuracy table of the WGSL specification, section "Floating Point Accuracy". Inputs and
//!   literals are exact f32 values; each operation's exact result interval is rounded outward to
//!   the f32 grid and widened by the operation's stated error.
//!
//! Fused multiply-add: naga's SPIR-V backend never decorates NoContraction, so a Vulkan driver may
//! fuse `a * b + c`. Every envelope of a product contains the exact product as well as its rounding,
//! so the envelope of the sum covers the fused and the unfused evaluation alike.
//!
//! An interval is *indeterminate* when WGSL gives no bound for the operation (a division by a value
//! that may be 0, log of a value that may be ≤ 0, pow of a base that may be ≤ 0, acos outside
//! [-1, 1], an overflow, a NaN input). It is then `[-∞, +∞]`.

// A negated comparison (`!(x >= 0.0)`) is true for NaN as well: that is how an undefined value
// becomes indeterminate here without a branch.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use crate::lanes;
use std::fmt::Debug;
use std::ops::{Add, Div, Mul, Neg, Sub};

/// A comparison's truth over an interval: definitely true, definitely false, or either.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Tri {
    False,
    True,
    Both,
}

impl Tri {
    pub fn from_bool(b: bool) -> Tri {
        if b {
            Tri::True
        } else {
            Tri::False
        }
    }
    pub fn negate(self) -> Tri {
        match self {
            Tri::False => Tri::True,
            Tri::True => Tri::False,
            Tri::Both => Tri::Both,
        }
    }
    pub fn and(self, o: Tri) -> Tri {
        match (self, o) {
            (Tri::False, _) | (_, Tri::False) => Tri::False,
            (Tri::True, Tri::True) => Tri::True,
            _ => Tri::Both,
        }
    }
    pub fn or(self, o: Tri) -> Tri {
        self.negate().and(o.negate()).negate()
    }
    pub fn xor(self, o: Tri) -> Tri {
        match (self, o) {
            (Tri::Both, _) | (_, Tri::Both) => Tri::Both,
            (a, b) => Tri::from_bool(a != b),
        }
    }
    /// Whether the comparison may be true.
    pub fn may(self) -> bool {
        self != Tri::False
    }
    /// `True` where `t` holds, `False` where `f` does, `Both` where neither (never both), with no
    /// branch.
    #[inline(always)]
    pub fn of(t: bool, f: bool) -> Tri {
        match (t as u8) | ((f as u8) << 1) {
            1 => Tri::True,
            2 => Tri::False,
            _ => Tri::Both,
        }
    }
}

/// The scalar of the reference and of the interpreter.
pub trait Real:
    Copy
    + Debug
    + Send
    + Sync
    + 'static
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
{
    const NAME: &'static str;
    /// An exact f32 argument.
    fn from_f32(x: f32) -> Self;
    /// A real constant of the reference, known to f64 precision (π, 0.16, ...).
    fn c(x: f64) -> Self;
    /// A WGSL f32 literal.
    fn wgsl_literal(x: f32) -> Self;
    /// A value with no bound (NaN for points, [−∞, ∞] for intervals).
    fn nan() -> Self;

    fn sqrt(self) -> Self;
    fn inverse_sqrt(self) -> Self;
    fn exp(self) -> Self;
    fn exp2(self) -> Self;
    fn ln(self) -> Self;
    fn log2(self) -> Self;
    fn pow(self, y: Self) -> Self;
    fn sin(self) -> Self;
    fn cos(self) -> Self;
    fn tan(self) -> Self {
        self.sin() / self.cos()
    }
    fn acos(self) -> Self;
    fn asin(self) -> Self;
    fn atan(self) -> Self;
    fn atan2(self, x: Self) -> Self;
    fn abs(self) -> Self;
    fn min(self, o: Self) -> Self;
    fn max(self, o: Self) -> Self;
    fn floor(self) -> Self;
    fn ceil(self) -> Self;
    fn round(self) -> Self;
    fn trunc(self) -> Self;
    /// A sum of products, with the dot product's accuracy (WGSL: inherited from the sum of x[i]*y[i]).
    #[inline(always)]
    fn dot(x: &[Self], y: &[Self]) -> Self {
        let mut s = x[0] * y[0];
        for i in 1..x.len() {
            s = s + x[i] * y[i];
        }
        s
    }

    /// Σ x[i]², as dot(x, x): never below 0, since each term is one value times itself (f32
    /// rounds x·x to ≥ 0, and sums of non-negative terms stay non-negative). An interval that
    /// takes the two factors as independent may dip below 0; those override this.
    #[inline(always)]
    fn sum_of_squares(x: &[Self]) -> Self {
        Self::dot(x, x)
    }

    /// Whether this scalar bounds reassociated chains (`reassociated_sum`, `_product`).
    const REASSOCIATES: bool = false;
    /// For every lane i, the value of a chain of additions over `terms[j][i]` whose order an
    /// implementation may change (WGSL §"Reassociation and Fusion"), terms negated where `negate`
    /// says: every order's, the source order's among them. `None` when this scalar does not
    /// model reassociation (its source-order value stands).
    fn reassociated_sum(_terms: &[&[Self]], _negate: &[bool]) -> Option<Vec<Self>> {
        None
    }
    /// The same for a chain of multiplications and divisions (`inverse` marks divisors).
    fn reassociated_product(_factors: &[&[Self]], _inverse: &[bool]) -> Option<Vec<Self>> {
        None
    }

    fn lt(self, o: Self) -> Tri;
    fn le(self, o: Self) -> Tri;
    fn eq(self, o: Self) -> Tri;
    #[inline(always)]
    fn gt(self, o: Self) -> Tri {
        o.lt(self)
    }
    #[inline(always)]
    fn ge(self, o: Self) -> Tri {
        o.le(self)
    }
    #[inline(always)]
    fn ne(self, o: Self) -> Tri {
        self.eq(o).negate()
    }
    /// The smallest value of this type that contains both.
    fn hull(self, o: Self) -> Self;
    /// `a` where the condition holds, `b` where not, their hull where it may go either way.
    #[inline(always)]
    fn select(c: Tri, a: Self, b: Self) -> Self {
        match c {
            Tri::True => a,
            Tri::False => b,
            Tri::Both => a.hull(b),
        }
    }

    fn lo(self) -> f64;
    fn hi(self) -> f64;
    fn mid(self) -> f64 {
        0.5 * (self.lo() + self.hi())
    }
    /// No bound: a NaN, an overflow, or an operation WGSL leaves unbounded.
    fn indeterminate(self) -> bool {
        let (l, h) = (self.lo(), self.hi());
        !(l.is_finite() && h.is_finite())
    }

    // Derived operations, written once for every scalar.
    #[inline(always)]
    fn zero() -> Self {
        Self::c(0.0)
    }
    #[inline(always)]
    fn one() -> Self {
        Self::from_f32(1.0)
    }
    #[inline(always)]
    fn clamp(self, lo: Self, hi: Self) -> Self {
        self.max(lo).min(hi)
    }
    #[inline(always)]
    fn saturate(self) -> Self {
        self.clamp(Self::zero(), Self::one())
    }
    #[inline(always)]
    fn sqr(self) -> Self {
        self * self
    }
    /// x⁵ by multiplications: x·x·x·x·x has none of pow(0, 5)'s trouble.
    #[inline(always)]
    fn pow5(self) -> Self {
        let x2 = self * self;
        x2 * x2 * self
    }
    /// WGSL's mix: inherited from x·(1 − a) + y·a.
    #[inline(always)]
    fn mix(self, y: Self, a: Self) -> Self {
        self * (Self::one() - a) + y * a
    }
}

// ---------------------------------------------------------------- points

macro_rules! point_real {
    ($t:ty, $name:expr) => {
        impl Real for $t {
            const NAME: &'static str = $name;
            fn from_f32(x: f32) -> Self {
                x as $t
            }
            fn c(x: f64) -> Self {
                x as $t
            }
            fn wgsl_literal(x: f32) -> Self {
                x as $t
            }
            fn nan() -> Self {
                <$t>::NAN
            }
            fn sqrt(self) -> Self {
                <$t>::sqrt(self)
            }
            fn inverse_sqrt(self) -> Self {
                1.0 / <$t>::sqrt(self)
            }
            fn exp(self) -> Self {
                <$t>::exp(self)
            }
            fn exp2(self) -> Self {
                <$t>::exp2(self)
            }
            fn ln(self) -> Self {
                <$t>::ln(self)
            }
            fn log2(self) -> Self {
                <$t>::log2(self)
            }
            fn pow(self, y: Self) -> Self {
                <$t>::powf(self, y)
            }
            fn sin(self) -> Self {
                <$t>::sin(self)
            }
            fn cos(self) -> Self {
                <$t>::cos(self)
            }
            fn tan(self) -> Self {
                <$t>::tan(self)
            }
            fn acos(self) -> Self {
                <$t>::acos(self)
            }
            fn asin(self) -> Self {
                <$t>::asin(self)
            }
            fn atan(self) -> Self {
                <$t>::atan(self)
            }
            fn atan2(self, x: Self) -> Self {
                <$t>::atan2(self, x)
            }
            fn abs(self) -> Self {
                <$t>::abs(self)
            }
            fn min(self, o: Self) -> Self {
                <$t>::min(self, o)
            }
            fn max(self, o: Self) -> Self {
                <$t>::max(self, o)
            }
            fn floor(self) -> Self {
                <$t>::floor(self)
            }
            fn ceil(self) -> Self {
                <$t>::ceil(self)
            }
            fn round(self) -> Self {
                <$t>::round_ties_even(self)
            }
            fn trunc(self) -> Self {
                <$t>::trunc(self)
            }
            fn lt(self, o: Self) -> Tri {
                Tri::from_bool(self < o)
            }
            fn le(self, o: Self) -> Tri {
                Tri::from_bool(self <= o)
            }
            fn eq(self, o: Self) -> Tri {
                Tri::from_bool(self == o)
            }
            fn hull(self, o: Self) -> Self {
                // A point cannot hold two values; the midpoint is the honest single answer.
                0.5 * (self + o)
            }
            fn lo(self) -> f64 {
                self as f64
            }
            fn hi(self) -> f64 {
                self as f64
            }
        }
    };
}
point_real!(f64, "f64");
point_real!(f32, "f32");

// ---------------------------------------------------------------- interval helpers

const INF: f64 = f64::INFINITY;

// The roundings below are written without data-dependent branches: over a batch of random cases
// a branch on which way a value rounds is mispredicted half the time, and a loop of selects over
// a column is SIMD code (`crate::lanes`).

/// `if c { a } else { b }` by masking the bits.
#[inline(always)]
fn select(c: bool, a: f64, b: f64) -> f64 {
    let m = (c as u64).wrapping_neg();
    f64::from_bits((a.to_bits() & m) | (b.to_bits() & !m))
}

/// nextUp on the grid of one float type: IEEE 754's nextUp for every x but NaN (which stays NaN)
/// and +∞ (which stays +∞): one step of the bit pattern, away from zero for positives, toward it
/// for negatives, and the smallest subnormal from ±0 (so −∞ goes to −MAX, and MAX to +∞).
macro_rules! next_up_on {
    ($name:ident, $t:ty, $sign_bit:expr) => {
        #[inline(always)]
        fn $name(x: $t) -> $t {
            let b = x.to_bits();
            let negative = (b >> $sign_bit) != 0;
            let zero = (b << 1) == 0;
            let stepped = if negative {
                b.wrapping_sub(1)
            } else {
                b.wrapping_add(1)
            };
            let stepped = if zero { 1 } else { stepped };
            if x.is_nan() || x == <$t>::INFINITY {
                x
            } else {
                <$t>::from_bits(stepped)
            }
        }
    };
}
next_up_on!(next_up, f64, 63);
next_up_on!(f32_next_up, f32, 31);

/// The next f64 below x (nextDown(x) = −nextUp(−x)).
#[inline(always)]
fn next_down(x: f64) -> f64 {
    -next_up(-x)
}

/// f64 arithmetic rounded toward −∞ and toward +∞, returned as (down, up), without branches or
/// a change of rounding mode: the nearest result, stepped by one f64 where an exact residual says
/// that it erred that way. The residuals are error-free: Knuth's TwoSum for a + b, and with an FMA
/// a·b − fl(a·b), a − fl(a/b)·b and a − fl(√a)², each exactly representable in f64 when nothing
/// underflows (Muller et al., "Handbook of Floating-Point Arithmetic", 2nd ed. 2018, §4.2 and
/// §4.4). Below 2⁻⁹⁰⁰ that may fail, and a nonzero result there is stepped both ways.
mod dir {
    use super::{next_down, next_up, select};

    /// Below this magnitude a residual may have underflowed (2⁻⁹⁰⁰, far above 2⁻⁹⁶⁹ where it can).
    const TINY: f64 = f64::from_bits((1023 - 900) << 52);

    #[inline(always)]
    fn step(x: f64, low: bool, high: bool) -> (f64, f64) {
        (select(low, next_down(x), x), select(high, next_up(x), x))
    }
    /// a + b. Its rounding error is exact (TwoSum), and NaN where the sum is infinite or NaN,
    /// which then stays as it is.
    #[inline(always)]
    pub fn add(a: f64, b: f64) -> (f64, f64) {
        let s = a + b;
        let bb = s - a;
        let err = (a - (s - bb)) + (b - bb);
        step(s, err < 0.0, err > 0.0)
    }
    /// a · b.
    #[inline(always)]
    pub fn mul(a: f64, b: f64) -> (f64, f64) {
        let p = a * b;
        let r = a.mul_add(b, -p);
        let tiny = p.abs() < TINY && a != 0.0 && b != 0.0;
        step(p, r < 0.0 || tiny, r > 0.0 || tiny)
    }
    /// a / b, for b ≠ 0.
    #[inline(always)]
    pub fn div(a: f64, b: f64) -> (f64, f64) {
        let q = a / b;
        // a = q·b + r: the exact quotient is q + r/b, above q where r and b share a sign
        let r = (-q).mul_add(b, a);
        let nonzero = r.abs() > 0.0; // and not NaN
        let above = nonzero && ((r > 0.0) == (b > 0.0));
        let tiny = a != 0.0
            && (q.abs() < TINY || a.abs() < TINY || b.abs() < TINY || b.abs() > 1.0 / TINY);
        step(q, (nonzero && !above) || tiny, above || tiny)
    }
    /// √a, for a ≥ 0.
    #[inline(always)]
    pub fn sqrt(a: f64) -> (f64, f64) {
        let s = a.sqrt();
        let r = (-s).mul_add(s, a);
        let tiny = a > 0.0 && a < TINY;
        step(s, r < 0.0 || tiny, r > 0.0 || tiny)
    }
}

/// The branch-free core of interval arithmetic on (lo, hi) pairs, every end rounded outward by
/// `dir`: what Envelope and Interval both build on.
mod pair {
    use super::{dir, select};
    pub type I = (f64, f64);

    /// The smaller, with no NaN handling (a NaN is caught where it matters, by its caller).
    #[inline(always)]
    pub fn mn(a: f64, b: f64) -> f64 {
        select(a < b, a, b)
    }
    #[inline(always)]
    pub fn mx(a: f64, b: f64) -> f64 {
        select(a > b, a, b)
    }
    #[inline(always)]
    pub fn add(a: I, b: I) -> I {
        (dir::add(a.0, b.0).0, dir::add(a.1, b.1).1)
    }
    #[inline(always)]
    pub fn neg(a: I) -> I {
        (-a.1, -a.0)
    }
    /// The four corners of a product that can be its extremes: x·y is linear in y, so for a
    /// given x it is least at y = lo where x ≥ 0 and at y = hi where x < 0 (greatest the other
    /// way), and the least of the box is the lesser of the two x = lo, x = hi: two products for
    /// each end instead of four.
    #[inline(always)]
    pub fn corners(a: I, b: I) -> [(f64, f64); 4] {
        let (pl, ph) = (a.0 >= 0.0, a.1 >= 0.0);
        [
            (a.0, select(pl, b.0, b.1)),
            (a.1, select(ph, b.0, b.1)),
            (a.0, select(pl, b.1, b.0)),
            (a.1, select(ph, b.1, b.0)),
        ]
    }
    /// The product of two intervals.
    #[inline(always)]
    pub fn mul(a: I, b: I) -> I {
        let [l0, l1, h0, h1] = corners(a, b);
        (
            mn(dir::mul(l0.0, l0.1).0, dir::mul(l1.0, l1.1).0),
            mx(dir::mul(h0.0, h0.1).1, dir::mul(h1.0, h1.1).1),
        )
    }
    /// The (dividend, divisor) corners of a quotient whose divisor excludes 0, the least first:
    /// x/y rises with x, and with y it falls where x > 0 and rises where x < 0, so each extreme
    /// is one corner. y < 0 is x/y = (−x)/(−y).
    #[inline(always)]
    pub fn quotient_corners(a: I, b: I) -> [(f64, f64); 2] {
        let flip = b.1 < 0.0;
        let (xl, xh) = (select(flip, -a.1, a.0), select(flip, -a.0, a.1));
        let (yl, yh) = (select(flip, -b.1, b.0), select(flip, -b.0, b.1));
        [
            (xl, select(xl >= 0.0, yh, yl)),
            (xh, select(xh >= 0.0, yl, yh)),
        ]
    }
    /// The quotient, for a divisor that excludes 0.
    #[inline(always)]
    pub fn div(a: I, b: I) -> I {
        let [l, h] = quotient_corners(a, b);
        (dir::div(l.0, l.1).0, dir::div(h.0, h.1).1)
    }
    /// The same, rounded to nearest (for a caller that allows for it).
    #[inline(always)]
    pub fn div_nearest(a: I, b: I) -> I {
        let [l, h] = quotient_corners(a, b);
        (l.0 / l.1, h.0 / h.1)
    }
    /// |x|: itself, its negation, or [0, max] where it holds 0.
    #[inline(always)]
    pub fn abs(a: I) -> I {
        let (pos, neg) = (a.0 >= 0.0, a.1 <= 0.0);
        (
            select(pos, a.0, select(neg, -a.1, 0.0)),
            select(pos, a.1, select(neg, -a.0, mx(-a.0, a.1))),
        )
    }
    /// √x of x ≥ 0 (the caller rules out x < 0).
    #[inline(always)]
    pub fn sqrt(a: I) -> I {
        (mx(dir::sqrt(a.0).0, 0.0), dir::sqrt(a.1).1)
    }
    /// 1/√x of x > 0: falling, so [1/√hi, 1/√lo]. Each end takes three roundings (√, ÷ and
    /// the widening product), each within 2⁻⁵³ relative, so a relative 2⁻⁵⁰ outward covers them.
    #[inline(always)]
    pub fn inverse_sqrt(a: I) -> I {
        let e = f64::from_bits((1023 - 50) << 52);
        (
            (1.0 / a.1.sqrt()) * (1.0 - e),
            (1.0 / a.0.sqrt()) * (1.0 + e),
        )
    }
}

/// The interval operations that go through libm (exp, log, pow, the trigonometry), computed in
/// f64 and rounded outward by libm's allowance so that the returned interval contains the exact
/// result, and indeterminate where the operation is undefined somewhere on the input; and the
/// comparisons, hulls and selects both interval types share. (+, −, ×, ÷ and √ are `pair`'s.)
mod iv {
    use super::*;

    pub type I = (f64, f64);
    pub const INDET: I = (-INF, INF);

    /// Outward by one f64 ULP. A zero result stays zero: IEEE 754 +, −, × and ÷ return 0 only
    /// when the exact result is 0 (no underflow reaches it from f32-range operands).
    pub fn out(lo: f64, hi: f64) -> I {
        if lo.is_nan() || hi.is_nan() {
            return INDET;
        }
        (
            select(lo == 0.0, 0.0, next_down(lo)),
            select(hi == 0.0, 0.0, next_up(hi)),
        )
    }
    /// Outward by k f64 ULPs: for libm functions, whose error glibc documents below 1 ULP for
    /// exp, exp2, log, log2, pow, sin, cos, atan, acos, asin and atan2 (we allow 4).
    pub fn out_k(lo: f64, hi: f64) -> I {
        let (mut l, mut h) = (lo, hi);
        for _ in 0..4 {
            if l != 0.0 {
                l = next_down(l);
            }
            if h != 0.0 {
                h = next_up(h);
            }
        }
        if l.is_nan() || h.is_nan() {
            INDET
        } else {
            (l, h)
        }
    }
    #[inline(always)]
    pub fn indet(a: I) -> bool {
        !(a.0.is_finite() && a.1.is_finite())
    }
    /// `a`, or the indeterminate interval where `bad`: one select per end, no branch.
    #[inline(always)]
    pub fn unless(a: I, bad: bool) -> I {
        (select(bad, -INF, a.0), select(bad, INF, a.1))
    }
    #[inline(always)]
    pub fn min(a: I, b: I) -> I {
        (a.0.min(b.0), a.1.min(b.1))
    }
    #[inline(always)]
    pub fn max(a: I, b: I) -> I {
        (a.0.max(b.0), a.1.max(b.1))
    }
    #[inline(always)]
    pub fn hull(a: I, b: I) -> I {
        (a.0.min(b.0), a.1.max(b.1))
    }
    /// `a` where the condition holds, `b` where not, their hull where it may go either way.
    #[inline(always)]
    pub fn choose(c: Tri, a: I, b: I) -> I {
        let h = hull(a, b);
        let (t, f) = (c == Tri::True, c == Tri::False);
        (
            super::select(t, a.0, super::select(f, b.0, h.0)),
            super::select(t, a.1, super::select(f, b.1, h.1)),
        )
    }
    /// A monotone increasing function.
    pub fn inc(a: I, f: impl Fn(f64) -> f64) -> I {
        out_k(f(a.0), f(a.1))
    }
    /// A monotone decreasing function.
    pub fn dec(a: I, f: impl Fn(f64) -> f64) -> I {
        out_k(f(a.1), f(a.0))
    }
    /// sin or cos over an interval: the endpoint values, widened to ±1 where an extremum lies inside.
    /// `phase` is 0 for cos, π/2 for sin (sin x = cos(x − π/2)).
    pub fn cos_shift(a: I, phase: f64) -> I {
        if indet(a) {
            return INDET;
        }
        let (l, h) = (a.0 - phase, a.1 - phase);
        if h - l >= 2.0 * std::f64::consts::PI {
            return (-1.0, 1.0);
        }
        let f = |x: f64| x.cos();
        let (fl, fh) = (f(l), f(h));
        let (mut lo, mut hi) = (fl.min(fh), fl.max(fh));
        let tau = 2.0 * std::f64::consts::PI;
        // maxima of cos at 2kπ, minima at (2k+1)π
        let k0 = (l / tau).ceil();
        if k0 * tau <= h {
            hi = 1.0;
        }
        let k1 = ((l - std::f64::consts::PI) / tau).ceil();
        if k1 * tau + std::f64::consts::PI <= h {
            lo = -1.0;
        }
        let (lo, hi) = out_k(lo, hi);
        (lo.max(-1.0), hi.min(1.0))
    }
    /// pow on x > 0: monotone in each argument, so its extremes lie at the corners.
    pub fn pow(x: I, y: I) -> I {
        if x.0 < 0.0 || indet(x) || indet(y) {
            return INDET;
        }
        let p = [x.0.powf(y.0), x.0.powf(y.1), x.1.powf(y.0), x.1.powf(y.1)];
        if p.iter().any(|v| v.is_nan()) {
            return INDET;
        }
        let lo = p.iter().cloned().fold(INF, f64::min);
        let hi = p.iter().cloned().fold(-INF, f64::max);
        let (l, h) = out_k(lo, hi);
        (l.max(0.0), h)
    }
    /// atan2 over a box: extremes at the corners unless the box meets the origin (undefined) or
    /// the negative x axis (the branch cut, where the result jumps from −π to π).
    pub fn atan2(y: I, x: I) -> I {
        if indet(x) || indet(y) {
            return INDET;
        }
        if y.0 <= 0.0 && y.1 >= 0.0 && x.0 <= 0.0 {
            if x.1 >= 0.0 {
                return INDET;
            }
            return out_k(-std::f64::consts::PI, std::f64::consts::PI);
        }
        let c = [
            y.0.atan2(x.0),
            y.0.atan2(x.1),
            y.1.atan2(x.0),
            y.1.atan2(x.1),
        ];
        let lo = c.iter().cloned().fold(INF, f64::min);
        let hi = c.iter().cloned().fold(-INF, f64::max);
        out_k(lo, hi)
    }
    #[inline(always)]
    pub fn lt(a: I, b: I) -> Tri {
        Tri::of(a.1 < b.0, a.0 >= b.1)
    }
    #[inline(always)]
    pub fn le(a: I, b: I) -> Tri {
        Tri::of(a.1 <= b.0, a.0 > b.1)
    }
    #[inline(always)]
    pub fn eq(a: I, b: I) -> Tri {
        Tri::of(
            a.0 == a.1 && b.0 == b.1 && a.0 == b.0,
            a.1 < b.0 || b.1 < a.0,
        )
    }
    pub fn floor_like(a: I, f: impl Fn(f64) -> f64) -> I {
        (f(a.0), f(a.1))
    }
}

// ---------------------------------------------------------------- the f32 grid

/// The f32 ULP at magnitude |x| as WGSL's accuracy rules use it: the spacing of f32 values in the
/// binade of x (the larger spacing at a power of two, which is the conservative choice), and the
/// smallest normal spacing below 2⁻¹²⁶.
#[inline(always)]
pub fn ulp_f32(x: f64) -> f64 {
    // 2^(e − 23) for |x| in [2^e, 2^(e+1)), e read off the f64 exponent field and held at ≥ −126;
    // no branch, so that a column of them is SIMD code.
    let biased = ((x.to_bits() >> 52) & 0x7ff) as i64;
    let e = biased.max(1023 - 126);
    let u = f64::from_bits(((e - 23) as u64) << 52);
    select(biased == 0x7ff, INF, u)
}

/// Whether x is 0 or a value with at most 12 significant bits (an integer up to 4096 times a
/// power of two): what a literal or constant written to be exact looks like.
pub fn short_significand(x: f64) -> bool {
    if x == 0.0 {
        return true;
    }
    if !x.is_finite() {
        return false;
    }
    let mantissa = x.to_bits() & ((1u64 << 52) - 1);
    mantissa.trailing_zeros() >= 52 - 11
}

/// The largest f32 ≤ x: the nearest f32, stepped down when it lies above x. (NaN gives NaN; a
/// finite x beyond f32::MAX rounds to ∞ and steps back to f32::MAX.)
#[inline(always)]
fn f32_down(x: f64) -> f64 {
    let f = x as f32;
    let stepped = -f32_next_up(-f);
    select((f as f64) > x, stepped as f64, f as f64)
}
/// The smallest f32 ≥ x.
#[inline(always)]
fn f32_up(x: f64) -> f64 {
    let f = x as f32;
    select((f as f64) < x, f32_next_up(f) as f64, f as f64)
}

// ---------------------------------------------------------------- Interval

/// A tight f64 interval: what an expression means mathematically.
#[derive(Clone, Copy, Debug, PartialEq)]
#[repr(C)]
pub struct Interval {
    pub lo: f64,
    pub hi: f64,
}

impl Interval {
    pub fn new(lo: f64, hi: f64) -> Self {
        Interval { lo, hi }
    }
    #[inline(always)]
    fn of(i: iv::I) -> Self {
        Interval { lo: i.0, hi: i.1 }
    }
    #[inline(always)]
    fn i(self) -> iv::I {
        (self.lo, self.hi)
    }
    /// Without a bound: an infinite or NaN end.
    #[inline(always)]
    fn unbounded(self) -> bool {
        iv::indet(self.i())
    }
    /// `self`, or the indeterminate interval where `bad`.
    #[inline(always)]
    fn unless(self, bad: bool) -> Self {
        Interval::of(iv::unless(self.i(), bad))
    }
    #[inline(always)]
    fn bin(self, o: Self, f: fn(iv::I, iv::I) -> iv::I) -> Self {
        Interval::of(f(self.i(), o.i())).unless(self.unbounded() | o.unbounded())
    }
}

// ---------------------------------------------------------------- Envelope

/// Every value a conforming WGSL f32 implementation may return.
#[derive(Clone, Copy, Debug, PartialEq)]
#[repr(C)]
pub struct Envelope {
    pub lo: f64,
    pub hi: f64,
}

/// WGSL's stated accuracy of one operation, applied to its exact result interval.
#[derive(Clone, Copy)]
enum Acc {
    /// Correctly rounded.
    Exact,
    /// Within k ULP of the exact result.
    Ulp(f64),
    /// Within an absolute error.
    Abs(f64),
}

/// The smallest normal f32, below which WGSL lets a value be flushed to zero.
const F32_TINY: f64 = f32::MIN_POSITIVE as f64;

impl Envelope {
    pub fn new(lo: f64, hi: f64) -> Self {
        Envelope { lo, hi }
    }
    #[inline(always)]
    fn i(self) -> iv::I {
        (self.lo, self.hi)
    }
    pub const INDETERMINATE: Envelope = Envelope { lo: -INF, hi: INF };

    /// The indeterminate envelope: the only one with an infinite (or NaN) end.
    #[inline(always)]
    fn unbounded(self) -> bool {
        iv::indet(self.i())
    }
    /// `self`, or INDETERMINATE where `bad`.
    #[inline(always)]
    fn unless(self, bad: bool) -> Self {
        let (lo, hi) = iv::unless(self.i(), bad);
        Envelope::new(lo, hi)
    }

    /// Round an exact result interval to the f32 results WGSL allows. No branch: every case is
    /// a select, so that a column of them is SIMD code.
    #[inline(always)]
    fn round(i: iv::I, acc: Acc) -> Self {
        let (lo, hi) = match acc {
            Acc::Exact => i,
            Acc::Ulp(k) => (
                dir::add(i.0, -k * ulp_f32(i.0)).0,
                dir::add(i.1, k * ulp_f32(i.1)).1,
            ),
            Acc::Abs(e) => (dir::add(i.0, -e).0, dir::add(i.1, e).1),
        };
        let (lo, hi) = (f32_down(lo), f32_up(hi));
        // Overflow: WGSL lets an implementation assume none happens, so the result is unbounded
        // (as is a NaN, which fails both comparisons).
        let overflow = !(lo >= -(f32::MAX as f64) && hi <= f32::MAX as f64);
        // Subnormal results may be flushed to zero.
        let lo = select(lo > 0.0 && lo < F32_TINY, 0.0, lo);
        let hi = select(hi < 0.0 && hi > -F32_TINY, 0.0, hi);
        // An end is a value, not a sign: a zero end is +0 (x + 0 is x for every other x), so that
        // every order of choosing among equal corners gives the same bits (avx512.rs).
        Envelope {
            lo: lo + 0.0,
            hi: hi + 0.0,
        }
        .unless(overflow)
    }
    /// Subnormal inputs may be flushed to zero too.
    #[inline(always)]
    fn ftz(self) -> iv::I {
        (
            select(self.lo > 0.0 && self.lo < F32_TINY, 0.0, self.lo),
            select(self.hi < 0.0 && self.hi > -F32_TINY, 0.0, self.hi),
        )
    }
    #[inline(always)]
    fn max_abs(self) -> f64 {
        pair::mx(self.lo.abs(), self.hi.abs())
    }
    /// The nearest and farthest magnitudes of the flushed interval (0 nearest where it holds 0).
    #[inline(always)]
    fn magnitudes(self) -> (f64, f64) {
        let (l, h) = self.ftz();
        let near = select(l <= 0.0 && h >= 0.0, 0.0, pair::mn(l.abs(), h.abs()));
        (near, self.max_abs())
    }
    /// A binary operation on the flushed exact values, correctly rounded.
    #[inline(always)]
    fn bin(self, o: Self, f: fn(iv::I, iv::I) -> iv::I) -> Self {
        Self::round(f(self.ftz(), o.ftz()), Acc::Exact).unless(self.unbounded() | o.unbounded())
    }
    /// A binary operation whose ends are ends of its flushed operands (min, max): no rounding
    /// moves them (see `abs`).
    #[inline(always)]
    fn pick(self, o: Self, f: fn(iv::I, iv::I) -> iv::I) -> Self {
        let (lo, hi) = f(self.ftz(), o.ftz());
        Envelope::new(lo, hi).unless(self.unbounded() | o.unbounded())
    }
}

// ---------------------------------------------------------------- operators

/// Exact f64 bounds of × on f32 values, for the envelope: a product of two f32 values is exact in
/// f64 (24 + 24 significand bits < 53), so four plain products are the corners (on other values,
/// the corners rounded to nearest). (+ and − are
/// exact after TwoSum, `pair::add`, so a result on the f32 grid is not pushed one f32 ULP out for
/// nothing.)
#[inline(always)]
fn f32_product(a: iv::I, b: iv::I) -> iv::I {
    let [l0, l1, h0, h1] = pair::corners(a, b);
    (
        pair::mn(l0.0 * l0.1, l1.0 * l1.1),
        pair::mx(h0.0 * h0.1, h1.0 * h1.1),
    )
}

macro_rules! interval_ops {
    ($t:ident, $add:expr, $mul:expr) => {
        impl Add for $t {
            type Output = $t;
            #[inline(always)]
            fn add(self, o: $t) -> $t {
                self.bin(o, $add)
            }
        }
        impl Sub for $t {
            type Output = $t;
            #[inline(always)]
            fn sub(self, o: $t) -> $t {
                self.bin(-o, $add)
            }
        }
        impl Mul for $t {
            type Output = $t;
            #[inline(always)]
            fn mul(self, o: $t) -> $t {
                self.bin(o, $mul)
            }
        }
        impl Neg for $t {
            type Output = $t;
            #[inline(always)]
            fn neg(self) -> $t {
                let (lo, hi) = pair::neg((self.lo, self.hi));
                $t { lo, hi }
            }
        }
    };
}

interval_ops!(Interval, pair::add, pair::mul);
interval_ops!(Envelope, pair::add, f32_product);

impl Div for Interval {
    type Output = Interval;
    /// Indeterminate where the divisor may be 0.
    #[inline(always)]
    fn div(self, o: Interval) -> Interval {
        let zero = o.lo <= 0.0 && o.hi >= 0.0;
        Interval::of(pair::div(self.i(), o.i())).unless(zero | self.unbounded() | o.unbounded())
    }
}
impl Div for Envelope {
    type Output = Envelope;
    /// 2.5 ULP for |y| in [2⁻¹²⁶, 2¹²⁶]; no bound outside.
    #[inline(always)]
    fn div(self, o: Envelope) -> Envelope {
        let (near, far) = o.magnitudes();
        let unbounded = near < F32_TINY || far > 2f64.powi(126);
        Envelope::round(pair::div(self.ftz(), o.ftz()), Acc::Ulp(2.5))
            .unless(unbounded | self.unbounded() | o.unbounded())
    }
}

// ---------------------------------------------------------------- Real for Interval

impl Real for Interval {
    const NAME: &'static str = "interval";
    #[inline(always)]
    fn from_f32(x: f32) -> Self {
        Interval::new(x as f64, x as f64)
    }
    /// A constant with a short significand (1, 0.5, 5, 50) is exact; any other (π, 0.16) is only
    /// known to f64 precision and widened by one f64 ULP each way.
    #[inline(always)]
    fn c(x: f64) -> Self {
        if short_significand(x) {
            Interval::new(x, x)
        } else {
            Interval::of(iv::out(x, x))
        }
    }
    /// The f32 rounding cell of the literal: every real that rounds to it. A literal with a short
    /// significand (1.0, 0.5, 50.0, −10.0) stands for itself: a decimal the author did not mean
    /// exactly (0.33, 1e-5, 3.14159265) rounds to a value with at most 12 significant bits with
    /// probability about 2⁻¹², so this reading almost never takes a rounded value for an exact one.
    fn wgsl_literal(x: f32) -> Self {
        let x = x as f64;
        if short_significand(x) {
            return Interval::new(x, x);
        }
        let h = 0.5 * ulp_f32(x);
        Interval::new(x - h, x + h)
    }
    fn nan() -> Self {
        Interval::of(iv::INDET)
    }
    #[inline(always)]
    fn sum_of_squares(x: &[Self]) -> Self {
        let d = Self::dot(x, x);
        Interval::new(pair::mx(d.lo, 0.0), d.hi).unless(d.unbounded())
    }
    /// The products and sums as `*` and `+` make them, with one indeterminate test at the end
    /// instead of one per operation (a chain of those kept LLVM from vectorizing a column of
    /// dot products: 26 ns per lane against 4 for the envelope's).
    #[inline(always)]
    fn dot(x: &[Self], y: &[Self]) -> Self {
        let mut s = pair::mul(x[0].i(), y[0].i());
        let mut unbounded = x[0].unbounded() | y[0].unbounded();
        for (a, b) in x[1..].iter().zip(&y[1..]) {
            s = pair::add(s, pair::mul(a.i(), b.i()));
            unbounded |= a.unbounded() | b.unbounded();
        }
        // a product or sum that overflowed is as unbounded as an unbounded operand
        Interval::of(s).unless(unbounded | iv::indet(s))
    }
    /// The square of one value: at least 0 where the interval holds 0, which the product of two
    /// independent intervals is not.
    #[inline(always)]
    fn sqr(self) -> Self {
        let p = self * self;
        Interval::new(select(self.lo <= 0.0 && self.hi >= 0.0, 0.0, p.lo), p.hi)
    }
    /// Indeterminate where the argument may be negative.
    #[inline(always)]
    fn sqrt(self) -> Self {
        Interval::of(pair::sqrt(self.i())).unless(!(self.lo >= 0.0) | self.unbounded())
    }
    /// Indeterminate where the argument may be ≤ 0.
    #[inline(always)]
    fn inverse_sqrt(self) -> Self {
        Interval::of(pair::inverse_sqrt(self.i())).unless(!(self.lo > 0.0) | self.unbounded())
    }
    fn exp(self) -> Self {
        Interval::of(iv::inc(self.i(), f64::exp))
    }
    fn exp2(self) -> Self {
        Interval::of(iv::inc(self.i(), f64::exp2))
    }
    fn ln(self) -> Self {
        if self.lo <= 0.0 {
            return Interval::of(iv::INDET);
        }
        Interval::of(iv::inc(self.i(), f64::ln))
    }
    fn log2(self) -> Self {
        if self.lo <= 0.0 {
            return Interval::of(iv::INDET);
        }
        Interval::of(iv::inc(self.i(), f64::log2))
    }
    fn pow(self, y: Self) -> Self {
        Interval::of(iv::pow(self.i(), y.i()))
    }
    fn sin(self) -> Self {
        Interval::of(iv::cos_shift(self.i(), std::f64::consts::FRAC_PI_2))
    }
    fn cos(self) -> Self {
        Interval::of(iv::cos_shift(self.i(), 0.0))
    }
    fn acos(self) -> Self {
        if self.lo < -1.0 || self.hi > 1.0 {
            return Interval::of(iv::INDET);
        }
        Interval::of(iv::dec(self.i(), f64::acos))
    }
    fn asin(self) -> Self {
        if self.lo < -1.0 || self.hi > 1.0 {
            return Interval::of(iv::INDET);
        }
        Interval::of(iv::inc(self.i(), f64::asin))
    }
    fn atan(self) -> Self {
        Interval::of(iv::inc(self.i(), f64::atan))
    }
    fn atan2(self, x: Self) -> Self {
        Interval::of(iv::atan2(self.i(), x.i()))
    }
    #[inline(always)]
    fn abs(self) -> Self {
        Interval::of(pair::abs(self.i()))
    }
    #[inline(always)]
    fn min(self, o: Self) -> Self {
        Interval::of(iv::min(self.i(), o.i()))
    }
    #[inline(always)]
    fn max(self, o: Self) -> Self {
        Interval::of(iv::max(self.i(), o.i()))
    }
    fn floor(self) -> Self {
        Interval::of(iv::floor_like(self.i(), f64::floor))
    }
    fn ceil(self) -> Self {
        Interval::of(iv::floor_like(self.i(), f64::ceil))
    }
    fn round(self) -> Self {
        Interval::of(iv::floor_like(self.i(), f64::round_ties_even))
    }
    fn trunc(self) -> Self {
        Interval::of(iv::floor_like(self.i(), f64::trunc))
    }
    #[inline(always)]
    fn lt(self, o: Self) -> Tri {
        iv::lt(self.i(), o.i())
    }
    #[inline(always)]
    fn le(self, o: Self) -> Tri {
        iv::le(self.i(), o.i())
    }
    #[inline(always)]
    fn eq(self, o: Self) -> Tri {
        iv::eq(self.i(), o.i())
    }
    #[inline(always)]
    fn hull(self, o: Self) -> Self {
        Interval::of(iv::hull(self.i(), o.i()))
    }
    #[inline(always)]
    fn select(c: Tri, a: Self, b: Self) -> Self {
        Interval::of(iv::choose(c, a.i(), b.i()))
    }
    fn lo(self) -> f64 {
        self.lo
    }
    fn hi(self) -> f64 {
        self.hi
    }
}

// ---------------------------------------------------------------- Real for Envelope

impl Envelope {
    fn unary(self, acc: Acc, f: impl Fn(iv::I) -> iv::I) -> Self {
        if iv::indet(self.i()) {
            return Self::INDETERMINATE;
        }
        Self::round(f(self.ftz()), acc)
    }
    /// The larger of two envelopes' reaches: "the worse of" two accuracy rules.
    fn worse(self, o: Self) -> Self {
        Envelope::new(self.lo.min(o.lo), self.hi.max(o.hi))
    }
}

impl Real for Envelope {
    const NAME: &'static str = "envelope";
    #[inline(always)]
    fn from_f32(x: f32) -> Self {
        Envelope::new(x as f64, x as f64)
    }
    #[inline(always)]
    fn c(x: f64) -> Self {
        Envelope::new(f32_down(x), f32_up(x))
    }
    fn wgsl_literal(x: f32) -> Self {
        Envelope::new(x as f64, x as f64)
    }
    fn nan() -> Self {
        Self::INDETERMINATE
    }
    /// Inherited from 1.0 / inverseSqrt(x). At x = 0 the inheritance has no bound
    /// (inverseSqrt(0) = ∞); pbrcheck takes sqrt(0) = 0 there, as IEEE 754 and every known
    /// Vulkan driver return, and keeps the lower end of the interval at 0.
    #[inline(always)]
    fn sqrt(self) -> Self {
        let (l, h) = self.ftz();
        let pos = Envelope::new(pair::mx(l, F32_TINY), pair::mx(h, F32_TINY));
        let r = Envelope::from_f32(1.0) / pos.inverse_sqrt();
        let r = Envelope::new(select(l == 0.0, 0.0, r.lo), r.hi);
        let r = Envelope::new(select(h == 0.0, 0.0, r.lo), select(h == 0.0, 0.0, r.hi));
        r.unless(self.unbounded() | (self.lo < 0.0))
    }
    /// 2 ULP; no bound for x ≤ 0.
    #[inline(always)]
    fn inverse_sqrt(self) -> Self {
        let (l, _) = self.ftz();
        Self::round(pair::inverse_sqrt(self.ftz()), Acc::Ulp(2.0))
            .unless(self.unbounded() | !(l > 0.0))
    }
    /// 3 + 2·|x| ULP.
    fn exp(self) -> Self {
        let k = 3.0 + 2.0 * self.max_abs();
        self.unary(Acc::Ulp(k), |i| iv::inc(i, f64::exp))
    }
    fn exp2(self) -> Self {
        let k = 3.0 + 2.0 * self.max_abs();
        self.unary(Acc::Ulp(k), |i| iv::inc(i, f64::exp2))
    }
    /// Absolute 2⁻²¹ for x in [0.5, 2]; 3 ULP outside; no bound for x ≤ 0.
    fn ln(self) -> Self {
        log_env(self, f64::ln)
    }
    fn log2(self) -> Self {
        log_env(self, f64::log2)
    }
    /// Inherited from exp2(y · log2(x)).
    fn pow(self, y: Self) -> Self {
        (y * self.log2()).exp2()
    }
    /// Absolute 2⁻¹¹ inside [−π, π]; no bound outside.
    fn sin(self) -> Self {
        trig_env(self, std::f64::consts::FRAC_PI_2)
    }
    fn cos(self) -> Self {
        trig_env(self, 0.0)
    }
    /// The worse of absolute 6.77e-5 and inherited from atan2(sqrt(1 − x·x), x).
    fn acos(self) -> Self {
        if iv::indet(self.i()) || self.lo < -1.0 || self.hi > 1.0 {
            return Self::INDETERMINATE;
        }
        let one = Envelope::from_f32(1.0);
        let inherited = (one - self * self).sqrt().atan2(self);
        let absolute = self.unary(Acc::Abs(6.77e-5), |i| iv::dec(i, f64::acos));
        inherited.worse(absolute)
    }
    /// The worse of absolute 6.77e-5 and inherited from atan2(x, sqrt(1 − x·x)).
    fn asin(self) -> Self {
        if iv::indet(self.i()) || self.lo < -1.0 || self.hi > 1.0 {
            return Self::INDETERMINATE;
        }
        let one = Envelope::from_f32(1.0);
        let inherited = self.atan2((one - self * self).sqrt());
        let absolute = self.unary(Acc::Abs(6.77e-5), |i| iv::inc(i, f64::asin));
        inherited.worse(absolute)
    }
    /// 4096 ULP.
    fn atan(self) -> Self {
        self.unary(Acc::Ulp(4096.0), |i| iv::inc(i, f64::atan))
    }
    /// 4096 ULP for |x| in [2⁻¹²⁶, 2¹²⁶], y finite and normal.
    fn atan2(self, x: Self) -> Self {
        if iv::indet(self.i()) || iv::indet(x.i()) {
            return Self::INDETERMINATE;
        }
        let (xl, xh) = x.ftz();
        let min_abs_x = if xl <= 0.0 && xh >= 0.0 {
            0.0
        } else {
            xl.abs().min(xh.abs())
        };
        if min_abs_x < 2f64.powi(-126) || x.max_abs() > 2f64.powi(126) {
            return Self::INDETERMINATE;
        }
        Self::round(iv::atan2(self.ftz(), (xl, xh)), Acc::Ulp(4096.0))
    }
    /// abs, min and max return one of their flushed operands' ends, which are f32 values, in
    /// range, and neither a positive subnormal lower end nor a negative subnormal upper end
    /// (ftz flushed those): `round` would leave them as they are, so they skip it.
    #[inline(always)]
    fn abs(self) -> Self {
        let (lo, hi) = pair::abs(self.ftz());
        Envelope::new(lo, hi).unless(self.unbounded())
    }
    #[inline(always)]
    fn min(self, o: Self) -> Self {
        self.pick(o, iv::min)
    }
    #[inline(always)]
    fn max(self, o: Self) -> Self {
        self.pick(o, iv::max)
    }
    fn floor(self) -> Self {
        self.unary(Acc::Exact, |i| iv::floor_like(i, f64::floor))
    }
    fn ceil(self) -> Self {
        self.unary(Acc::Exact, |i| iv::floor_like(i, f64::ceil))
    }
    fn round(self) -> Self {
        self.unary(Acc::Exact, |i| iv::floor_like(i, f64::round_ties_even))
    }
    fn trunc(self) -> Self {
        self.unary(Acc::Exact, |i| iv::floor_like(i, f64::trunc))
    }
    #[inline(always)]
    fn sum_of_squares(x: &[Self]) -> Self {
        let d = Self::dot(x, x);
        Envelope::new(pair::mx(d.lo, 0.0), d.hi).unless(d.unbounded())
    }
    /// Inherited from the sum of x[i]·y[i], in an order the implementation chooses and possibly
    /// fused: the exact sum, widened by the classic bound n·u·Σ|x[i]·y[i]| (Higham, "Accuracy and
    /// Stability of Numerical Algorithms", eq. 3.5) with u = 2⁻²⁴ ≤ ulp(S)/2 — we allow (n + 1)
    /// ULPs of S = Σ|x[i]·y[i]|, which covers every order of evaluation. The one ULP beyond
    /// Higham's n also covers the f64 roundings of the sums here (below 2⁻⁵²·S each, against
    /// ulp(S) ≥ 2⁻²⁴·S), so they are rounded to nearest.
    #[inline(always)]
    fn dot(x: &[Self], y: &[Self]) -> Self {
        let mut s = (0.0, 0.0);
        let mut mag = 0.0f64;
        let mut unbounded = false;
        for (a, b) in x.iter().zip(y) {
            unbounded |= a.unbounded() | b.unbounded();
            let p = f32_product(a.ftz(), b.ftz());
            mag += pair::mx(p.0.abs(), p.1.abs());
            s = (s.0 + p.0, s.1 + p.1);
        }
        let w = (x.len() as f64 + 1.0) * ulp_f32(mag);
        let e = Self::round((s.0 - w, s.1 + w), Acc::Exact);
        // All products exactly 0: so is every partial sum, in any order.
        let zero = mag == 0.0;
        Envelope::new(select(zero, 0.0, e.lo), select(zero, 0.0, e.hi)).unless(unbounded)
    }
    const REASSOCIATES: bool = true;
    /// For every lane i: the value of the chain of additions over `terms[j][i]` in any order an
    /// implementation may choose (terms negated where `negate` says). Any order of n − 1 correctly
    /// rounded additions is within (n − 1)·u·Σ|tᵢ| of the exact sum (u = 2⁻²⁴, every partial sum is
    /// at most Σ|tᵢ|; Higham eq. 4.4), plus 2⁻¹²⁶ per operation for a partial sum flushed to zero.
    /// A sum of f32 values that lands below 2⁻¹²⁶ is exact (a multiple of 2⁻¹⁴⁹ that small is an
    /// f32), so the bound holds in every range.
    fn reassociated_sum(terms: &[&[Self]], negate: &[bool]) -> Option<Vec<Self>> {
        let n = terms[0].len();
        let (mut s, mut magnitude) = (vec![(0.0, 0.0); n], vec![0.0; n]);
        for (t, &neg) in terms.iter().zip(negate) {
            s = if neg {
                chain_sub(&s, t)
            } else {
                chain_add(&s, t)
            };
            magnitude = chain_magnitude(&magnitude, t);
        }
        Some(sum_chain_end(&s, &magnitude, (terms.len() - 1) as f64))
    }
    /// The same for a chain of multiplications and divisions (`inverse` marks divisors). Any
    /// order of m correctly rounded multiplications and d divisions (2.5 ULP ≤ 5u relative each)
    /// is within a relative (1 + u)ᵐ (1 + 5u)ᵈ − 1 of the exact product. A partial product that
    /// may fall below 2⁻¹²⁶ may be flushed to zero; one that may exceed f32's range has no bound.
    /// A zero partial product makes the result 0. A subnormal one that is not flushed is
    /// rounded to 2⁻¹⁵⁰ absolute (a quotient to 2.5 · 2⁻¹⁴⁹), which the factors after it magnify
    /// by at most the largest partial product's magnitude: each of the m + d − 1 operations adds
    /// at most 2⁻¹⁴⁷ times that, where a partial product may be subnormal. No order changes the
    /// product's sign.
    fn reassociated_product(factors: &[&[Self]], inverse: &[bool]) -> Option<Vec<Self>> {
        let u = 2f64.powi(-24);
        let d = inverse.iter().filter(|&&i| i).count() as i32;
        // the first factor is no multiplication
        let m_ops = inverse.iter().skip(1).filter(|&&i| !i).count() as i32;
        // slack: 2⁻⁵² for each leaf's nearest rounding of the exact product, and two more for
        // the roundings of the widening itself
        let slack = (factors.len() + 2) as f64 * 2f64.powi(-52);
        let rho = (1.0 + u).powi(m_ops) * (1.0 + 5.0 * u).powi(d) - 1.0 + slack;
        let ops = (factors.len() - 1) as f64;
        #[cfg(target_arch = "x86_64")]
        if lanes::current() == lanes::Isa::Avx512 {
            // the same operations, folded in registers (avx512.rs)
            return Some(crate::avx512::envelope_product_chain(
                factors, inverse, rho, ops,
            ));
        }
        let n = factors[0].len();
        let mut chain = vec![ProductChain::ONE; n];
        for (f, &inv) in factors.iter().zip(inverse) {
            chain = if inv {
                chain_div(&chain, f)
            } else {
                chain_mul(&chain, f)
            };
        }
        Some(product_chain_end(&chain, rho, ops))
    }
    #[inline(always)]
    fn lt(self, o: Self) -> Tri {
        iv::lt(self.i(), o.i())
    }
    #[inline(always)]
    fn le(self, o: Self) -> Tri {
        iv::le(self.i(), o.i())
    }
    #[inline(always)]
    fn eq(self, o: Self) -> Tri {
        iv::eq(self.i(), o.i())
    }
    #[inline(always)]
    fn hull(self, o: Self) -> Self {
        let (lo, hi) = iv::hull(self.i(), o.i());
        Envelope::new(lo, hi)
    }
    #[inline(always)]
    fn select(c: Tri, a: Self, b: Self) -> Self {
        let (lo, hi) = iv::choose(c, a.i(), b.i());
        Envelope::new(lo, hi)
    }
    fn lo(self) -> f64 {
        self.lo
    }
    fn hi(self) -> f64 {
        self.hi
    }
}

// A reassociable chain is folded leaf by leaf over whole columns, in columns of pairs that SIMD
// loops handle well: the exact sum's (or product's) interval, and the magnitudes that bound the
// roundings. An unbounded leaf makes a magnitude infinite, which makes the end indeterminate.

lanes::lane_op!(
    fn chain_add(s: iv::I, t: Envelope) -> iv::I {
        pair::add(s, t.ftz())
    }
);
lanes::lane_op!(
    fn chain_sub(s: iv::I, t: Envelope) -> iv::I {
        pair::add(s, pair::neg(t.ftz()))
    }
);
lanes::lane_op!(
    /// Σ|tᵢ| so far.
    fn chain_magnitude(m: f64, t: Envelope) -> f64 {
        m + t.max_abs()
    }
);
lanes::lane_op!(
    fn sum_chain_end(s: iv::I, magnitude: f64; ops: f64) -> Envelope {
        let w = ops * (magnitude * 2f64.powi(-24) + 2f64.powi(-126));
        let e = Envelope::round((dir::add(s.0, -w).0, dir::add(s.1, w).1), Acc::Exact);
        // all terms exactly 0: so is every partial sum, in any order
        let zero = magnitude == 0.0;
        Envelope::new(select(zero, 0.0, e.lo), select(zero, 0.0, e.hi))
    }
);
/// A reassociable product so far, per lane: its exact value's interval (each end rounded to
/// nearest: a step errs by at most 2⁻⁵³ relative, which the slack of ρ covers, one 2⁻⁵² per
/// leaf), and the least and the greatest magnitude a partial product may have (the greatest ∞
/// where a factor leaves the product unbounded). Four f64 side by side, which a SIMD loop reads as
/// well as a pair.
#[derive(Clone, Copy)]
struct ProductChain {
    product: iv::I,
    smallest: f64,
    largest: f64,
}

impl ProductChain {
    const ONE: ProductChain = ProductChain {
        product: (1.0, 1.0),
        smallest: 1.0,
        largest: 1.0,
    };
}

lanes::lane_op!(
    fn chain_mul(c: ProductChain, f: Envelope) -> ProductChain {
        let (near, far) = f.magnitudes();
        ProductChain {
            product: f32_product(c.product, f.ftz()),
            smallest: c.smallest * pair::mn(near, 1.0),
            largest: c.largest * pair::mx(far, 1.0),
        }
    }
);
lanes::lane_op!(
    fn chain_div(c: ProductChain, f: Envelope) -> ProductChain {
        let (near, far) = f.magnitudes();
        // WGSL bounds a division only for divisors of magnitude in [2⁻¹²⁶, 2¹²⁶]
        let bad_divisor = near < F32_TINY || far > 2f64.powi(126);
        let largest = c.largest / pair::mn(near, 1.0);
        ProductChain {
            product: pair::div_nearest(c.product, f.ftz()),
            smallest: c.smallest / pair::mx(far, 1.0),
            largest: select(bad_divisor, INF, largest),
        }
    }
);
lanes::lane_op!(
    fn product_chain_end(c: ProductChain; rho: f64, ops: f64) -> Envelope {
        let p = c.product;
        let mag = pair::mx(p.0.abs(), p.1.abs());
        let subnormal = c.smallest < F32_TINY;
        // an exactly zero factor (p = [0, 0]) makes every order exactly 0
        let absolute = select(
            subnormal && mag > 0.0,
            ops * 2f64.powi(-147) * c.largest,
            0.0,
        );
        let (lo, hi) = (p.0 - rho * mag - absolute, p.1 + rho * mag + absolute);
        let lo = select(subnormal, pair::mn(lo, 0.0), lo);
        let hi = select(subnormal, pair::mx(hi, 0.0), hi);
        // rounding never changes a sign: factors of known signs keep the product's in any order
        let lo = select(p.0 >= 0.0, pair::mx(lo, 0.0), lo);
        let hi = select(p.1 <= 0.0, pair::mn(hi, 0.0), hi);
        Envelope::round((lo, hi), Acc::Exact).unless(!(c.largest <= f32::MAX as f64))
    }
);

fn log_env(x: Envelope, f: fn(f64) -> f64) -> Envelope {
    let (l, h) = x.ftz();
    if iv::indet(x.i()) || l <= 0.0 {
        return Envelope::INDETERMINATE;
    }
    let exact = iv::inc((l, h), f);
    // Absolute 2⁻²¹ inside [0.5, 2], 3 ULP outside: the worse of the rules the interval meets.
    let mut e = Envelope::round(exact, Acc::Exact);
    if l <= 2.0 && h >= 0.5 {
        e = e.worse(Envelope::round(exact, Acc::Abs(2f64.powi(-21))));
    }
    if l < 0.5 || h > 2.0 {
        e = e.worse(Envelope::round(exact, Acc::Ulp(3.0)));
    }
    e
}

fn trig_env(x: Envelope, phase: f64) -> Envelope {
    let pi = std::f32::consts::PI as f64;
    if iv::indet(x.i()) || x.lo < -pi || x.hi > pi {
        return Envelope::INDETERMINATE;
    }
    Envelope::round(iv::cos_shift(x.ftz(), phase), Acc::Abs(2f64.powi(-11)))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn branch_free_roundings_equal_the_standard_ones() {
        let mut specials: Vec<f64> = vec![
            0.0,
            -0.0,
            1.0,
            -1.0,
            f64::MIN_POSITIVE,
            -f64::MIN_POSITIVE,
            f64::from_bits(1),
            -f64::from_bits(1),
            f64::MAX,
            -f64::MAX,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f32::MAX as f64,
            -(f32::MAX as f64),
            f32::MAX as f64 * 1.5,
            -(f32::MAX as f64) * 1.5,
            f32::MIN_POSITIVE as f64,
            f32::MIN_POSITIVE as f64 * 0.3,
            -1e-45,
        ];
        let mut x = 0x9E37_79B9_7F4A_7C15u64;
        for _ in 0..100_000 {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            let v = f64::from_bits(x);
            if v.is_finite() {
                specials.push(v);
                specials.push(v as f32 as f64);
            }
        }
        for &v in &specials {
            assert_eq!(next_up(v).to_bits(), v.next_up().to_bits(), "next_up {v:e}");
            assert_eq!(
                next_down(v).to_bits(),
                v.next_down().to_bits(),
                "next_down {v:e}"
            );
            // the largest f32 ≤ v and the smallest ≥ v, by the definition
            let f = v as f32;
            let down = if (f as f64) > v { f.next_down() } else { f };
            let up = if (f as f64) < v { f.next_up() } else { f };
            assert_eq!(f32_down(v), down as f64, "f32_down {v:e}");
            assert_eq!(f32_up(v), up as f64, "f32_up {v:e}");
            assert!(f32_down(v) <= v && v <= f32_up(v));
        }
        assert!(next_up(f64::NAN).is_nan() && f32_down(f64::NAN).is_nan());
    }

    /// Random f64 values of moderate size (|x| in [2⁻⁶⁰, 2⁴⁰] or 0), every significand bit
    /// random: where the directed operations' residuals are exact.
    fn moderate(n: usize, seed: u64) -> Vec<f64> {
        let mut x = seed;
        (0..n)
            .map(|_| {
                x ^= x << 13;
                x ^= x >> 7;
                x ^= x << 17;
                if x.is_multiple_of(17) {
                    return 0.0;
                }
                let m = 1.0 + (x >> 12) as f64 / (1u64 << 52) as f64;
                let e = ((x >> 4) % 100) as i32 - 60;
                let s = if x & 1 == 1 { -1.0 } else { 1.0 };
                s * m * 2f64.powi(e)
            })
            .collect()
    }

    /// A sum checked in exact integer arithmetic: values that are multiples of 2⁻⁶⁰ below 2⁴⁰
    /// add exactly in i128 (and so do the f64 ends around a sum of at least 2⁻⁷, whose ULP is a
    /// multiple of 2⁻⁶⁰).
    #[test]
    fn directed_sums_bracket_the_exact_sum_tightly() {
        let xs = moderate(40_000, 0x243F_6A88_85A3_08D3);
        let fixed = |v: f64| -> Option<i128> {
            let k = v * 2f64.powi(60);
            (k.fract() == 0.0 && k.abs() < 2f64.powi(120)).then_some(k as i128)
        };
        let mut checked = 0;
        for w in xs.chunks(2) {
            let (a, b) = (w[0], w[1]);
            let (Some(ka), Some(kb)) = (fixed(a), fixed(b)) else {
                continue;
            };
            let (down, up) = dir::add(a, b);
            let exact = ka + kb;
            if (a + b).abs() < 2f64.powi(-7) {
                continue;
            }
            let (kd, ku) = (fixed(down).unwrap(), fixed(up).unwrap());
            assert!(
                kd <= exact && exact <= ku,
                "{a:e} + {b:e}: [{down:e}, {up:e}]"
            );
            assert!(
                up == down || up == down.next_up(),
                "{a:e} + {b:e}: not adjacent"
            );
            assert_eq!(down == up, kd == exact, "{a:e} + {b:e}: exactness");
            checked += 1;
        }
        // the seed is fixed: about 5,400 of the 20,000 pairs qualify
        assert!(checked > 4_000, "only {checked} sums checked");
    }

    /// Products, quotients and square roots checked by the sign of an FMA residual (a single
    /// rounding keeps the sign of the exact value, which is representable-or-not independently of
    /// how `dir` found its ends).
    #[test]
    fn directed_products_quotients_and_roots_bracket_the_exact_value_tightly() {
        let xs = moderate(40_000, 0x1319_8A2E_0370_7344);
        for w in xs.chunks(2) {
            let (a, b) = (w[0], w[1]);
            let (down, up) = dir::mul(a, b);
            assert!(
                a.mul_add(b, -down) >= 0.0 && a.mul_add(b, -up) <= 0.0,
                "{a:e}·{b:e}"
            );
            assert!(
                up == down || up == down.next_up(),
                "{a:e}·{b:e}: not adjacent"
            );
            assert_eq!(down == up, a.mul_add(b, -(a * b)) == 0.0, "{a:e}·{b:e}");
            if b != 0.0 {
                let (down, up) = dir::div(a, b);
                // down ≤ a/b ≤ up, multiplied through by b (which flips for b < 0)
                let (r_down, r_up) = (down.mul_add(b, -a), up.mul_add(b, -a));
                if b > 0.0 {
                    assert!(
                        r_down <= 0.0 && r_up >= 0.0,
                        "{a:e}/{b:e}: [{down:e}, {up:e}]"
                    );
                } else {
                    assert!(
                        r_down >= 0.0 && r_up <= 0.0,
                        "{a:e}/{b:e}: [{down:e}, {up:e}]"
                    );
                }
                assert!(
                    up == down || up == down.next_up(),
                    "{a:e}/{b:e}: not adjacent"
                );
            }
            let r = a.abs();
            let (down, up) = dir::sqrt(r);
            assert!(
                down.mul_add(down, -r) <= 0.0 && up.mul_add(up, -r) >= 0.0,
                "√{r:e}"
            );
            assert!(up == down || up == down.next_up(), "√{r:e}: not adjacent");
        }
        // exact results stay exact: 1·1, 6/3, √4, and 0 times anything
        assert_eq!(dir::mul(1.0, 1.0), (1.0, 1.0));
        assert_eq!(dir::div(6.0, 3.0), (2.0, 2.0));
        assert_eq!(dir::sqrt(4.0), (2.0, 2.0));
        assert_eq!(dir::mul(0.0, 3.7), (0.0, 0.0));
        // and one that is not: 1/3 lies strictly between its ends
        let (d, u) = dir::div(1.0, 3.0);
        assert!(d < u && 3.0f64.mul_add(d, -1.0) < 0.0 && 3.0f64.mul_add(u, -1.0) > 0.0);
    }

    #[test]
    fn short_literals_are_exact_and_other_literals_their_rounding_cell() {
        for x in [1.0f32, -1.0, 0.5, 50.0, 4096.0, 0.0] {
            let i = Interval::wgsl_literal(x);
            assert_eq!((i.lo, i.hi), (x as f64, x as f64), "{x}");
        }
        for x in [0.33f32, 1e-5, std::f32::consts::PI, 0.16] {
            let i = Interval::wgsl_literal(x);
            assert!(i.lo < (x as f64) && (x as f64) < i.hi, "{x}");
        }
        // the constants of the reference likewise: 2 is exact, π is widened
        assert_eq!(Interval::c(2.0).lo, 2.0);
        assert!(Interval::c(std::f64::consts::PI).lo < std::f64::consts::PI);
    }

    #[test]
    fn abs_min_and_max_need_no_rounding() {
        // their ends are operands' flushed ends: rounding them changes nothing, subnormals and
        // infinities included
        let mut rng = crate::truth::sampling::Rng::new(11);
        let mut end = || {
            let x = match rng.below(6) {
                0 => 0.0,
                1 => (rng.uniform() - 0.5) * 4.0 * F32_TINY,
                2 => f32::MAX as f64,
                3 => INF,
                _ => (rng.uniform() - 0.5) * 2f64.powi(rng.below(60) as i32 - 30),
            };
            x as f32 as f64
        };
        for _ in 0..20_000 {
            let (a, b, c, d) = (end(), end(), end(), end());
            let x = Envelope::new(a.min(b), a.max(b));
            let y = Envelope::new(c.min(d), c.max(d));
            let rounded = |i: iv::I, bad: bool| Envelope::round(i, Acc::Exact).unless(bad);
            let bad = x.unbounded() | y.unbounded();
            assert_eq!(x.abs(), rounded(pair::abs(x.ftz()), x.unbounded()), "{x:?}");
            assert_eq!(
                x.min(y),
                rounded(iv::min(x.ftz(), y.ftz()), bad),
                "{x:?} {y:?}"
            );
            assert_eq!(
                x.max(y),
                rounded(iv::max(x.ftz(), y.ftz()), bad),
                "{x:?} {y:?}"
            );
        }
    }

    #[test]
    fn a_reassociated_product_keeps_an_exact_zero_and_its_sign() {
        let (z, x) = (Envelope::from_f32(0.0), Envelope::from_f32(1e-30));
        let big = Envelope::from_f32(36.0);
        let product = |f: &[Envelope]| {
            let cols: Vec<&[Envelope]> = f.iter().map(std::slice::from_ref).collect();
            Envelope::reassociated_product(&cols, &vec![false; f.len()]).unwrap()[0]
        };
        // a factor exactly 0: every order gives exactly 0, even with partial products that may
        // be subnormal (1e-30 · 36 · 1e-30)
        assert_eq!(product(&[x, z, big, x]), z);
        // factors ≥ 0, one of them possibly 0 or subnormal: never below 0
        let near_zero = Envelope::new(0.0, 0.5);
        assert!(product(&[near_zero, x, big, x]).lo >= 0.0);
        assert!(product(&[-near_zero, x, big]).hi <= 0.0);
    }

    #[test]
    fn a_dot_product_or_sum_of_exact_zeros_is_exactly_zero() {
        // 0 · x is exact and so is every sum of zeros: no rounding, no flush, in any order.
        let z = Envelope::from_f32(0.0);
        let x = Envelope::from_f32(3.5);
        assert_eq!(Envelope::dot(&[z, z, z], &[x, z, x]), z);
        assert_eq!(
            Envelope::reassociated_sum(&[&[z][..], &[z], &[z]], &[false, true, false]),
            Some(vec![z])
        );
        // while a nonzero term keeps its rounding
        let y = Envelope::from_f32(0.1);
        assert!(Envelope::dot(&[y, z], &[y, z]).hi > Envelope::dot(&[y, z], &[y, z]).lo);
    }

    #[test]
    fn envelope_of_a_sum_holds_the_f32_sum_and_the_exact_one() {
        let a = 0.1f32;
        let b = 0.7f32;
        let e = Envelope::from_f32(a) + Envelope::from_f32(b);
        let f = (a + b) as f64;
        assert!(e.lo <= f && f <= e.hi);
        let exact = a as f64 + b as f64;
        assert!(e.lo <= exact && exact <= e.hi);
        // correctly rounded: at most the two f32 neighbours of the exact sum
        assert!(e.hi - e.lo <= ulp_f32(exact));
    }

    #[test]
    fn ulp_is_the_spacing_of_the_binade() {
        assert_eq!(ulp_f32(1.0), f32::EPSILON as f64);
        assert_eq!(ulp_f32(1.5), f32::EPSILON as f64);
        assert_eq!(ulp_f32(0.75), f32::EPSILON as f64 / 2.0);
        assert_eq!(ulp_f32(-3.0), 2.0 * f32::EPSILON as f64);
        let x = 0.1f32;
        assert_eq!(ulp_f32(x as f64), (x.next_up() - x) as f64);
    }

    #[test]
    fn division_by_a_possible_zero_is_indeterminate() {
        let z = Envelope::new(-1e-3, 1e-3);
        assert!((Envelope::from_f32(1.0) / z).indeterminate());
        let z = Interval::new(0.0, 1.0);
        assert!((Interval::from_f32(1.0) / z).indeterminate());
    }

    #[test]
    fn pow_of_zero_is_indeterminate_in_wgsl_but_not_in_mathematics() {
        let z = Envelope::from_f32(0.0);
        assert!(z.pow(Envelope::from_f32(5.0)).indeterminate());
        let z = Interval::from_f32(0.0);
        let p = z.pow(Interval::from_f32(5.0));
        assert!(!p.indeterminate() && p.lo <= 0.0 && p.hi >= 0.0);
    }

    #[test]
    fn literal_cell_contains_the_real_it_was_rounded_from() {
        let pi = Interval::wgsl_literal(std::f32::consts::PI);
        assert!(pi.lo <= std::f64::consts::PI && std::f64::consts::PI <= pi.hi);
        let c = Interval::c(0.16);
        let l = Interval::wgsl_literal(0.16f32);
        assert!(l.lo <= c.lo && c.hi <= l.hi);
    }

    #[test]
    fn division_envelope_is_two_and_a_half_ulp() {
        let q = Envelope::from_f32(1.0) / Envelope::from_f32(3.0);
        let exact = 1.0 / 3.0;
        let u = ulp_f32(exact);
        assert!(q.lo <= exact - 2.5 * u && q.hi >= exact + 2.5 * u);
        assert!(q.hi - q.lo <= 7.0 * u);
    }

    #[test]
    fn trig_envelope_is_absolute() {
        let c = Envelope::from_f32(0.5).cos();
        let exact = 0.5f64.cos();
        assert!(c.lo <= exact - 2f64.powi(-11) + 1e-9 && c.hi >= exact + 2f64.powi(-11) - 1e-9);
    }
}
