//! The tight f64 interval: what an expression means mathematically.

use crate::fetch::FetchModel;
use crate::rounding::*;
use crate::{Real, Tri};
use std::ops::{Add, Div, Mul, Neg, Sub};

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

interval_ops!(Interval, pair::add, pair::mul);

impl Div for Interval {
    type Output = Interval;
    /// Indeterminate where the divisor may be 0.
    #[inline(always)]
    fn div(self, o: Interval) -> Interval {
        let zero = o.lo <= 0.0 && o.hi >= 0.0;
        Interval::of(pair::div(self.i(), o.i())).unless(zero | self.unbounded() | o.unbounded())
    }
}
// ---------------------------------------------------------------- Real for Interval

impl Real for Interval {
    const NAME: &'static str = "interval";
    /// The exact mathematics of the filter over a box of arguments: the projection's f64
    /// arithmetic, a few f64 ULPs.
    fn fetch_model(_: (u32, u32)) -> FetchModel {
        FetchModel::Boxed {
            st: 1e-15,
            sub_texel: 0.0,
            mip: 0.0,
            arithmetic: 1e-15,
            ftz: false,
        }
    }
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Real;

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
    fn literal_cell_contains_the_real_it_was_rounded_from() {
        let pi = Interval::wgsl_literal(std::f32::consts::PI);
        assert!(pi.lo <= std::f64::consts::PI && std::f64::consts::PI <= pi.hi);
        let c = Interval::c(0.16);
        let l = Interval::wgsl_literal(0.16f32);
        assert!(l.lo <= c.lo && c.hi <= l.hi);
    }
}
