//! Directed rounding on f64 and the f32 grid: the branch-free core both interval types build on.

use crate::Tri;

// ---------------------------------------------------------------- interval helpers

pub(crate) const INF: f64 = f64::INFINITY;

// The roundings below are written without data-dependent branches: over a batch of random cases
// a branch on which way a value rounds is mispredicted half the time, and a loop of selects over
// a column is SIMD code (`crate::lanes`).

/// `if c { a } else { b }` by masking the bits.
#[inline(always)]
pub(crate) fn select(c: bool, a: f64, b: f64) -> f64 {
    let m = (c as u64).wrapping_neg();
    f64::from_bits((a.to_bits() & m) | (b.to_bits() & !m))
}

/// nextUp on the grid of one float type: IEEE 754's nextUp for every x but NaN (which stays NaN)
/// and +∞ (which stays +∞): one step of the bit pattern, away from zero for positives, toward it
/// for negatives, and the smallest subnormal from ±0 (so −∞ goes to −MAX, and MAX to +∞).
macro_rules! next_up_on {
    ($name:ident, $t:ty, $sign_bit:expr) => {
        #[inline(always)]
        pub(crate) fn $name(x: $t) -> $t {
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
pub(crate) fn next_down(x: f64) -> f64 {
    -next_up(-x)
}

/// f64 arithmetic rounded toward −∞ and toward +∞, returned as (down, up), without branches or
/// a change of rounding mode: the nearest result, stepped by one f64 where an exact residual says
/// that it erred that way. The residuals are error-free: Knuth's TwoSum for a + b, and with an FMA
/// a·b − fl(a·b), a − fl(a/b)·b and a − fl(√a)², each exactly representable in f64 when nothing
/// underflows (Muller et al., "Handbook of Floating-Point Arithmetic", 2nd ed. 2018, §4.2 and
/// §4.4). Below 2⁻⁹⁰⁰ that may fail, and a nonzero result there is stepped both ways.
pub(crate) mod dir {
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
pub(crate) mod pair {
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
pub(crate) mod iv {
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
            select(t, a.0, select(f, b.0, h.0)),
            select(t, a.1, select(f, b.1, h.1)),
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
pub(crate) fn f32_down(x: f64) -> f64 {
    let f = x as f32;
    let stepped = -f32_next_up(-f);
    select((f as f64) > x, stepped as f64, f as f64)
}
/// The smallest f32 ≥ x.
#[inline(always)]
pub(crate) fn f32_up(x: f64) -> f64 {
    let f = x as f32;
    select((f as f64) < x, f32_next_up(f) as f64, f as f64)
}
// ---------------------------------------------------------------- operators

/// Exact f64 bounds of × on f32 values, for the envelope: a product of two f32 values is exact in
/// f64 (24 + 24 significand bits < 53), so four plain products are the corners (on other values,
/// the corners rounded to nearest). (+ and − are
/// exact after TwoSum, `pair::add`, so a result on the f32 grid is not pushed one f32 ULP out for
/// nothing.)
#[inline(always)]
pub(crate) fn f32_product(a: iv::I, b: iv::I) -> iv::I {
    let [l0, l1, h0, h1] = pair::corners(a, b);
    (
        pair::mn(l0.0 * l0.1, l1.0 * l1.1),
        pair::mx(h0.0 * h0.1, h1.0 * h1.1),
    )
}

/// +, −, × and negation for an interval type, from its `bin` and the pair operations.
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
pub(crate) use interval_ops;

#[cfg(test)]
pub(crate) mod tests {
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
    fn ulp_is_the_spacing_of_the_binade() {
        assert_eq!(ulp_f32(1.0), f32::EPSILON as f64);
        assert_eq!(ulp_f32(1.5), f32::EPSILON as f64);
        assert_eq!(ulp_f32(0.75), f32::EPSILON as f64 / 2.0);
        assert_eq!(ulp_f32(-3.0), 2.0 * f32::EPSILON as f64);
        let x = 0.1f32;
        assert_eq!(ulp_f32(x as f64), (x.next_up() - x) as f64);
    }
}
