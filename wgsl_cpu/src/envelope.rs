//! The WGSL f32 envelope: every value a conforming implementation may return.

use crate::fetch::FetchModel;
use crate::rounding::*;
use crate::{lanes, Real, Tri};
use std::ops::{Add, Div, Mul, Neg, Sub};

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

interval_ops!(Envelope, pair::add, f32_product);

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
    /// Everything a device of the given filtering precision may return for a box of arguments.
    fn fetch_model(precision: (u32, u32)) -> FetchModel {
        FetchModel::Boxed {
            // The device projects the (exact f32) direction itself: sc / ma (a division or a
            // reciprocal and a product, each a few f32 ULPs of a value ≤ 1), then · 0.5 + 0.5.
            // 2⁻¹⁸ is 32 ULPs of 1: generous, and still only w · 2⁻¹⁸ texels (6e-5 at w = 16,
            // below the weights' own 2⁻⁸).
            st: 2f64.powi(-18),
            sub_texel: 2f64.powi(precision.0 as i32),
            mip: 2f64.powi(precision.1 as i32),
            // The weighted sum of four (eight) f32 texels in f32: a few roundings of values no
            // larger than the largest texel.
            arithmetic: 8.0 * f32::EPSILON as f64,
            ftz: true,
        }
    }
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
    /// The worse of absolute 6.81e-5 and inherited from atan2(x, sqrt(1 − x·x)).
    fn asin(self) -> Self {
        if iv::indet(self.i()) || self.lo < -1.0 || self.hi > 1.0 {
            return Self::INDETERMINATE;
        }
        let one = Envelope::from_f32(1.0);
        let inherited = self.atan2((one - self * self).sqrt());
        let absolute = self.unary(Acc::Abs(6.81e-5), |i| iv::inc(i, f64::asin));
        inherited.worse(absolute)
    }
    /// 4096 ULP.
    fn atan(self) -> Self {
        self.unary(Acc::Ulp(4096.0), |i| iv::inc(i, f64::atan))
    }
    /// 4096 ULP for |x| in [2⁻¹²⁶, 2¹²⁶], y finite and normal; no bound elsewhere, y = 0 included
    /// (as the WebGPU CTS reads it: atan2 outside that domain accepts any value), so that acos
    /// and asin, which inherit from it, have none at 0 and ±1 either.
    fn atan2(self, x: Self) -> Self {
        if iv::indet(self.i()) || iv::indet(x.i()) {
            return Self::INDETERMINATE;
        }
        let nearest = |(l, h): iv::I| {
            if l <= 0.0 && h >= 0.0 {
                0.0
            } else {
                l.abs().min(h.abs())
            }
        };
        let (x_ends, y_ends) = (x.ftz(), self.ftz());
        let normal_y = nearest(y_ends) >= F32_TINY;
        if nearest(x_ends) < F32_TINY || x.max_abs() > 2f64.powi(126) || !normal_y {
            return Self::INDETERMINATE;
        }
        Self::round(iv::atan2(y_ends, x_ends), Acc::Ulp(4096.0))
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
        // the same operations, folded in registers (avx512/, avx2/)
        #[cfg(target_arch = "x86_64")]
        match lanes::current() {
            lanes::Isa::Avx512 => {
                return Some(crate::avx512::envelope_product_chain(
                    factors, inverse, rho, ops,
                ))
            }
            lanes::Isa::Avx2 => {
                return Some(crate::avx2::envelope_product_chain(
                    factors, inverse, rho, ops,
                ))
            }
            lanes::Isa::Portable => {}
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
    use crate::{Interval, Real};

    #[test]
    fn abs_min_and_max_need_no_rounding() {
        // their ends are operands' flushed ends: rounding them changes nothing, subnormals and
        // infinities included
        use proptest::prelude::Rng;
        let mut runner = proptest::test_runner::TestRunner::deterministic();
        let rng = runner.rng();
        let mut below = |n: u64| rng.next_u64() % n;
        let mut end = || {
            let uniform = |b: u64| (b >> 11) as f64 / (1u64 << 53) as f64;
            let x = match below(6) {
                0 => 0.0,
                1 => (uniform(below(u64::MAX)) - 0.5) * 4.0 * F32_TINY,
                2 => f32::MAX as f64,
                3 => INF,
                _ => (uniform(below(u64::MAX)) - 0.5) * 2f64.powi(below(60) as i32 - 30),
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
