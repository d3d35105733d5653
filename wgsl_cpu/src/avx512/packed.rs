//! Intervals as they lie in memory, packed [lo, hi, lo, hi, ...]: four f64 intervals a vector,
//! or eight envelopes as f32; even lanes are lower ends and round down, odd lanes upper ends and
//! round up.

use crate::{Envelope, Interval};
use std::arch::x86_64::*;

pub(super) const DOWN: i32 = _MM_FROUND_TO_NEG_INF | _MM_FROUND_NO_EXC;
pub(super) const UP: i32 = _MM_FROUND_TO_POS_INF | _MM_FROUND_NO_EXC;
/// The upper ends' lanes.
const HI: __mmask8 = 0xAA;
const LO: __mmask8 = 0x55;
/// `vfpclasspd`'s classes QNaN, SNaN, +∞ and −∞.
pub(super) const NONFINITE: i32 = 0x99;

/// Both ends of an interval where either lane of its pair is set.
#[inline(always)]
pub(super) fn pairs(m: __mmask8) -> __mmask8 {
    m | ((m & HI) >> 1) | ((m & LO) << 1)
}

#[inline]
#[target_feature(enable = "avx512f,avx512dq")]
fn indeterminate_where(x: __m512d, bad: __mmask8) -> __m512d {
    let (n, p) = (f64::NEG_INFINITY, f64::INFINITY);
    _mm512_mask_mov_pd(x, pairs(bad), _mm512_set_pd(p, n, p, n, p, n, p, n))
}

#[inline]
#[target_feature(enable = "avx512f,avx512dq")]
fn nonfinite(x: __m512d) -> __mmask8 {
    _mm512_fpclass_pd_mask::<NONFINITE>(x)
}

/// Each interval with its ends swapped: `[hi, lo, ...]`.
#[inline]
#[target_feature(enable = "avx512f")]
fn swapped(x: __m512d) -> __m512d {
    _mm512_permute_pd::<0x55>(x)
}

/// The sum rounded outward: `pair::add`. An exact zero sum of a lower end is +0 there, as the
/// nearest sum has it (rounding down gives −0).
#[inline]
#[target_feature(enable = "avx512f,avx512dq")]
fn sum_outward(a: __m512d, b: __m512d) -> __m512d {
    let s = _mm512_add_round_pd::<DOWN>(a, b);
    let s = _mm512_mask_add_round_pd::<UP>(s, HI, a, b);
    let zero = _mm512_mask_cmp_pd_mask::<_CMP_EQ_OQ>(LO, s, _mm512_setzero_pd());
    _mm512_mask_add_pd(s, zero, a, b)
}

/// `pair::corners`: for each end, the two products that can be its extreme, in the lanes of the
/// end: `(lower end's, upper end's)` factors of `a`'s lanes. x·y is least at y = lo where x ≥ 0.
#[inline]
#[target_feature(enable = "avx512f,avx512dq")]
fn corner_partners(a: __m512d, b: __m512d) -> (__m512d, __m512d) {
    let b_lo = _mm512_movedup_pd(b);
    let b_hi = _mm512_permute_pd::<0xFF>(b);
    let nonnegative = _mm512_cmp_pd_mask::<_CMP_GE_OQ>(a, _mm512_setzero_pd());
    (
        _mm512_mask_blend_pd(nonnegative, b_hi, b_lo),
        _mm512_mask_blend_pd(nonnegative, b_lo, b_hi),
    )
}

/// The lesser of each pair's two lower-end products and the greater of its two upper-end ones,
/// chosen as `pair::mn` and `pair::mx` choose (the second where they compare equal).
#[inline]
#[target_feature(enable = "avx512f,avx512dq")]
fn least_and_greatest(low: __m512d, high: __m512d) -> __m512d {
    // lane 2k: mn(low[2k], low[2k + 1]) = low[2k] where it is less, else low[2k + 1]
    let other = swapped(low);
    let lo = _mm512_mask_blend_pd(_mm512_cmp_pd_mask::<_CMP_LT_OQ>(low, other), other, low);
    // lane 2k + 1: mx(high[2k], high[2k + 1]) = high[2k] where it is greater, else high[2k + 1]
    let other = swapped(high);
    let hi = _mm512_mask_blend_pd(_mm512_cmp_pd_mask::<_CMP_GT_OQ>(other, high), high, other);
    _mm512_mask_blend_pd(HI, lo, hi)
}

/// −b: `pair::neg`, `[−hi, −lo]`.
#[inline]
#[target_feature(enable = "avx512f")]
fn negated(b: __m512d) -> __m512d {
    _mm512_castsi512_pd(_mm512_xor_si512(
        _mm512_castpd_si512(swapped(b)),
        _mm512_set1_epi64(i64::MIN),
    ))
}

#[inline]
#[target_feature(enable = "avx512f,avx512dq")]
fn interval_add(a: __m512d, b: __m512d) -> __m512d {
    indeterminate_where(sum_outward(a, b), nonfinite(a) | nonfinite(b))
}

#[inline]
#[target_feature(enable = "avx512f,avx512dq")]
fn interval_sub(a: __m512d, b: __m512d) -> __m512d {
    interval_add(a, negated(b))
}

/// `pair::mul`, each corner product rounded down or up by the instruction. The exception: below
/// 2⁻⁹⁰⁰ the portable product steps outward whether or not the product was exact (its FMA
/// residual may have underflowed there), and this one rounds exactly, so there its end may be
/// one f64 step tighter. Both enclose the product.
#[inline]
#[target_feature(enable = "avx512f,avx512dq")]
fn interval_mul(a: __m512d, b: __m512d) -> __m512d {
    let (for_lo, for_hi) = corner_partners(a, b);
    let low = _mm512_mul_round_pd::<DOWN>(a, for_lo);
    let high = _mm512_mul_round_pd::<UP>(a, for_hi);
    indeterminate_where(least_and_greatest(low, high), nonfinite(a) | nonfinite(b))
}

// The envelope's ends are f32 values (or infinite), so its kernels work on f32 lanes: eight
// envelopes a vector instead of four, converted exactly on the way in (see `narrow`) and out.
// A directed f32 operation rounds the exact result once, as `f32_down` and `f32_up` do after the
// exact (or outward-rounded) f64 result.

/// Sixteen f32 lanes: the ends of eight envelopes.
#[derive(Clone, Copy)]
struct Ends(__m512);

const HI16: __mmask16 = 0xAAAA;
const LO16: __mmask16 = 0x5555;

#[inline(always)]
fn pairs16(m: __mmask16) -> __mmask16 {
    m | ((m & HI16) >> 1) | ((m & LO16) << 1)
}

/// Two vectors of four envelopes as one of f32 ends: exact for ends on the f32 grid, which every
/// envelope operation returns, and outward for any other (an `Envelope::new` of other values).
#[inline]
#[target_feature(enable = "avx512f,avx512dq")]
fn narrow(a: __m512d, b: __m512d) -> Ends {
    let outward =
        |x: __m512d| _mm512_mask_cvt_roundpd_ps::<UP>(_mm512_cvt_roundpd_ps::<DOWN>(x), HI, x);
    Ends(_mm512_insertf32x8::<1>(
        _mm512_castps256_ps512(outward(a)),
        outward(b),
    ))
}

#[inline]
#[target_feature(enable = "avx512f,avx512dq")]
fn widen(x: Ends) -> (__m512d, __m512d) {
    (
        _mm512_cvtps_pd(_mm512_castps512_ps256(x.0)),
        _mm512_cvtps_pd(_mm512_extractf32x8_ps::<1>(x.0)),
    )
}

#[inline]
#[target_feature(enable = "avx512f,avx512dq")]
fn nonfinite16(x: Ends) -> __mmask16 {
    _mm512_fpclass_ps_mask::<NONFINITE>(x.0)
}

/// WGSL's flush of subnormals (`Envelope::ftz`, and the last step of `Envelope::round`): a lower
/// end in (0, 2⁻¹²⁶) and an upper end in (−2⁻¹²⁶, 0) become 0.
#[inline]
#[target_feature(enable = "avx512f,avx512dq")]
fn flushed16(x: Ends) -> Ends {
    let tiny = _mm512_set1_ps(f32::MIN_POSITIVE);
    // the upper ends (the high half of each 64 bits) negated, so that one test serves both
    let y = _mm512_xor_ps(x.0, _mm512_castsi512_ps(_mm512_set1_epi64(i64::MIN)));
    let m = _mm512_cmp_ps_mask::<_CMP_GT_OQ>(y, _mm512_setzero_ps());
    let m = _mm512_mask_cmp_ps_mask::<_CMP_LT_OQ>(m, y, tiny);
    Ends(_mm512_mask_mov_ps(x.0, m, _mm512_setzero_ps()))
}

/// Overflow and unbounded operands make the envelope indeterminate; subnormal ends flush.
#[inline]
#[target_feature(enable = "avx512f,avx512dq")]
fn finished16(r: Ends, bad: __mmask16) -> Ends {
    // a zero end is +0 (`Envelope::round`)
    let r = flushed16(Ends(_mm512_add_ps(r.0, _mm512_setzero_ps())));
    let bad = pairs16(bad | nonfinite16(r));
    let (n, p) = (f32::NEG_INFINITY, f32::INFINITY);
    let indeterminate = _mm512_castpd_ps(_mm512_set1_pd(f64::from_bits(
        ((p.to_bits() as u64) << 32) | n.to_bits() as u64,
    )));
    Ends(_mm512_mask_mov_ps(r.0, bad, indeterminate))
}

#[inline]
#[target_feature(enable = "avx512f,avx512dq")]
fn envelope_add(a: Ends, b: Ends) -> Ends {
    let bad = nonfinite16(a) | nonfinite16(b);
    let (a, b) = (flushed16(a), flushed16(b));
    let s = _mm512_add_round_ps::<DOWN>(a.0, b.0);
    let s = _mm512_mask_add_round_ps::<UP>(s, HI16, a.0, b.0);
    finished16(Ends(s), bad)
}

#[inline]
#[target_feature(enable = "avx512f,avx512dq")]
fn negated16(b: Ends) -> Ends {
    let swapped = _mm512_permute_ps::<0xB1>(b.0);
    Ends(_mm512_castsi512_ps(_mm512_xor_si512(
        _mm512_castps_si512(swapped),
        _mm512_set1_epi32(i32::MIN),
    )))
}

/// `f32_product` then `round`: the corner products rounded down for the lower end and up for
/// the upper, the least and the greatest chosen as `pair::mn` and `pair::mx` choose.
#[inline]
#[target_feature(enable = "avx512f,avx512dq")]
fn envelope_mul(a: Ends, b: Ends) -> Ends {
    let bad = nonfinite16(a) | nonfinite16(b);
    let (a, b) = (flushed16(a), flushed16(b));
    // An f32 product that is or may be subnormal costs the CPU a microcode assist (about 100
    // cycles a vector): where a factor is below 2⁻⁶³ the products are taken in f64 instead, where
    // they are exact, and rounded once on the way back.
    if small(a) | small(b) != 0 {
        return finished16(envelope_mul_f64(a, b), bad);
    }
    let (b_lo, b_hi) = (_mm512_moveldup_ps(b.0), _mm512_movehdup_ps(b.0));
    let nonnegative = _mm512_cmp_ps_mask::<_CMP_GE_OQ>(a.0, _mm512_setzero_ps());
    let for_lo = _mm512_mask_blend_ps(nonnegative, b_hi, b_lo);
    let for_hi = _mm512_mask_blend_ps(nonnegative, b_lo, b_hi);
    let low = _mm512_mul_round_ps::<DOWN>(a.0, for_lo);
    let high = _mm512_mul_round_ps::<UP>(a.0, for_hi);
    let other = _mm512_permute_ps::<0xB1>(low);
    let lo = _mm512_mask_blend_ps(_mm512_cmp_ps_mask::<_CMP_LT_OQ>(low, other), other, low);
    let other = _mm512_permute_ps::<0xB1>(high);
    let hi = _mm512_mask_blend_ps(_mm512_cmp_ps_mask::<_CMP_GT_OQ>(other, high), high, other);
    finished16(Ends(_mm512_mask_blend_ps(HI16, lo, hi)), bad)
}

/// The lanes of magnitude in (0, 2⁻⁶³), subnormals among them.
#[inline]
#[target_feature(enable = "avx512f,avx512dq")]
fn small(x: Ends) -> __mmask16 {
    let magnitude = _mm512_and_si512(_mm512_castps_si512(x.0), _mm512_set1_epi32(i32::MAX));
    let below = _mm512_set1_epi32((2f32.powi(-63).to_bits() - 1) as i32);
    // |x| − 1 below 2⁻⁶³ − 1 as unsigned integers: 0 < |x| < 2⁻⁶³
    _mm512_cmplt_epu32_mask(_mm512_sub_epi32(magnitude, _mm512_set1_epi32(1)), below)
}

/// `f32_product` exactly: the corners' products in f64 (exact for f32 ends), chosen there, and
/// each end rounded outward to f32 by `narrow`.
#[inline]
#[target_feature(enable = "avx512f,avx512dq")]
fn envelope_mul_f64(a: Ends, b: Ends) -> Ends {
    let ((a0, a1), (b0, b1)) = (widen(a), widen(b));
    let product = |a: __m512d, b: __m512d| {
        let (for_lo, for_hi) = corner_partners(a, b);
        least_and_greatest(_mm512_mul_pd(a, for_lo), _mm512_mul_pd(a, for_hi))
    };
    narrow(product(a0, b0), product(a1, b1))
}

#[inline]
#[target_feature(enable = "avx512f,avx512dq")]
fn envelope_sub(a: Ends, b: Ends) -> Ends {
    envelope_add(a, negated16(b))
}

#[inline]
#[target_feature(enable = "avx512f,avx512dq")]
fn envelope_mix(x: Ends, y: Ends, t: Ends) -> Ends {
    let one = Ends(_mm512_set1_ps(1.0));
    envelope_add(envelope_mul(x, envelope_sub(one, t)), envelope_mul(y, t))
}

#[inline]
#[target_feature(enable = "avx512f,avx512dq")]
fn envelope_cross_term(a: Ends, b: Ends, c: Ends, d: Ends) -> Ends {
    envelope_sub(envelope_mul(a, b), envelope_mul(c, d))
}

/// `$f` over columns of envelopes, eight at a time, the last ones masked.
macro_rules! envelope_columns {
    ($name:ident($($a:ident),+) = $f:ident) => {
        #[target_feature(enable = "avx512f,avx512dq")]
        fn $name($($a: &[Envelope]),+) -> Vec<Envelope> {
            let n = crate::lanes::common_len(&[$($a.len()),+]);
            let mut out: Vec<Envelope> = Vec::with_capacity(n);
            let po = out.as_mut_ptr() as *mut f64;
            let mut i = 0;
            // SAFETY: an Envelope is two f64 (repr(C)); every load and store lies inside the
            // first n elements of the columns and of out (the last ones masked to them), and
            // out's n elements are all written before its length is set.
            unsafe {
                while i + 8 <= n {
                    let at = |c: &[Envelope]| {
                        let p = c.as_ptr() as *const f64;
                        narrow(_mm512_loadu_pd(p.add(2 * i)), _mm512_loadu_pd(p.add(2 * i + 8)))
                    };
                    let (r0, r1) = widen($f($(at($a)),+));
                    _mm512_storeu_pd(po.add(2 * i), r0);
                    _mm512_storeu_pd(po.add(2 * i + 8), r1);
                    i += 8;
                }
                if i < n {
                    let m = ((1u32 << (2 * (n - i))) - 1) as u16;
                    let (m0, m1) = ((m & 0xFF) as __mmask8, (m >> 8) as __mmask8);
                    let at = |c: &[Envelope]| {
                        let p = c.as_ptr() as *const f64;
                        narrow(
                            _mm512_maskz_loadu_pd(m0, p.add(2 * i)),
                            _mm512_maskz_loadu_pd(m1, p.add(2 * i + 8)),
                        )
                    };
                    let (r0, r1) = widen($f($(at($a)),+));
                    _mm512_mask_storeu_pd(po.add(2 * i), m0, r0);
                    _mm512_mask_storeu_pd(po.add(2 * i + 8), m1, r1);
                }
                out.set_len(n);
            }
            out
        }
    };
}

/// The products of the corners without the indeterminate test (for a chain that tests once).
#[inline]
#[target_feature(enable = "avx512f,avx512dq")]
fn interval_product(a: __m512d, b: __m512d) -> __m512d {
    let (for_lo, for_hi) = corner_partners(a, b);
    let low = _mm512_mul_round_pd::<DOWN>(a, for_lo);
    let high = _mm512_mul_round_pd::<UP>(a, for_hi);
    least_and_greatest(low, high)
}

/// `Interval::dot`: the products and sums, one indeterminate test at the end.
#[inline]
#[target_feature(enable = "avx512f,avx512dq")]
fn interval_dot<const N: usize>(x: [__m512d; N], y: [__m512d; N]) -> __m512d {
    let mut s = interval_product(x[0], y[0]);
    let mut bad = nonfinite(x[0]) | nonfinite(y[0]);
    for k in 1..N {
        s = sum_outward(s, interval_product(x[k], y[k]));
        bad |= nonfinite(x[k]) | nonfinite(y[k]);
    }
    indeterminate_where(s, bad | nonfinite(s))
}

/// `Interval::sum_of_squares`: the dot product with itself, its lower end at least 0.
#[inline]
#[target_feature(enable = "avx512f,avx512dq")]
fn interval_sum_of_squares<const N: usize>(x: [__m512d; N]) -> __m512d {
    let d = interval_dot(x, x);
    let positive = _mm512_cmp_pd_mask::<_CMP_GT_OQ>(d, _mm512_setzero_pd());
    let r = _mm512_mask_mov_pd(d, LO & !positive, _mm512_setzero_pd());
    indeterminate_where(r, nonfinite(d))
}

/// `Real::mix`: x·(1 − t) + y·t, each operation the scalar's.
macro_rules! mix_of {
    ($name:ident: $add:ident, $sub:ident, $mul:ident) => {
        #[inline]
        #[target_feature(enable = "avx512f,avx512dq")]
        fn $name(x: __m512d, y: __m512d, t: __m512d) -> __m512d {
            let one = _mm512_set1_pd(1.0);
            $add($mul(x, $sub(one, t)), $mul(y, t))
        }
    };
}
mix_of!(interval_mix: interval_add, interval_sub, interval_mul);

/// a·b − c·d: one component of a cross product.
macro_rules! cross_term_of {
    ($name:ident: $sub:ident, $mul:ident) => {
        #[inline]
        #[target_feature(enable = "avx512f,avx512dq")]
        fn $name(a: __m512d, b: __m512d, c: __m512d, d: __m512d) -> __m512d {
            $sub($mul(a, b), $mul(c, d))
        }
    };
}
cross_term_of!(interval_cross_term: interval_sub, interval_mul);

#[inline]
#[target_feature(enable = "avx512f,avx512dq")]
fn interval_dot2(x0: __m512d, x1: __m512d, y0: __m512d, y1: __m512d) -> __m512d {
    interval_dot([x0, x1], [y0, y1])
}
#[inline]
#[target_feature(enable = "avx512f,avx512dq")]
fn interval_dot3(
    x0: __m512d,
    x1: __m512d,
    x2: __m512d,
    y0: __m512d,
    y1: __m512d,
    y2: __m512d,
) -> __m512d {
    interval_dot([x0, x1, x2], [y0, y1, y2])
}
#[inline]
#[target_feature(enable = "avx512f,avx512dq")]
#[allow(clippy::too_many_arguments)]
fn interval_dot4(
    x0: __m512d,
    x1: __m512d,
    x2: __m512d,
    x3: __m512d,
    y0: __m512d,
    y1: __m512d,
    y2: __m512d,
    y3: __m512d,
) -> __m512d {
    interval_dot([x0, x1, x2, x3], [y0, y1, y2, y3])
}
#[inline]
#[target_feature(enable = "avx512f,avx512dq")]
fn interval_sum_of_squares1(x0: __m512d) -> __m512d {
    interval_sum_of_squares([x0])
}
#[inline]
#[target_feature(enable = "avx512f,avx512dq")]
fn interval_sum_of_squares2(x0: __m512d, x1: __m512d) -> __m512d {
    interval_sum_of_squares([x0, x1])
}
#[inline]
#[target_feature(enable = "avx512f,avx512dq")]
fn interval_sum_of_squares3(x0: __m512d, x1: __m512d, x2: __m512d) -> __m512d {
    interval_sum_of_squares([x0, x1, x2])
}
#[inline]
#[target_feature(enable = "avx512f,avx512dq")]
fn interval_sum_of_squares4(x0: __m512d, x1: __m512d, x2: __m512d, x3: __m512d) -> __m512d {
    interval_sum_of_squares([x0, x1, x2, x3])
}

/// `$f` over columns of intervals, four at a time, the last vector masked.
macro_rules! interval_columns {
    ($name:ident($($a:ident),+) = $f:ident) => {
        #[target_feature(enable = "avx512f,avx512dq")]
        #[allow(clippy::too_many_arguments)]
        fn $name($($a: &[Interval]),+) -> Vec<Interval> {
            let n = crate::lanes::common_len(&[$($a.len()),+]);
            let mut out: Vec<Interval> = Vec::with_capacity(n);
            let po = out.as_mut_ptr() as *mut f64;
            let mut i = 0;
            // SAFETY: Interval is two f64 (repr(C)); every load and store lies inside the first n
            // elements of the columns and of out (the last ones masked to them), and out's n
            // elements are all written before its length is set.
            unsafe {
                while i + 4 <= n {
                    let r = $f($(_mm512_loadu_pd(($a.as_ptr() as *const f64).add(2 * i))),+);
                    _mm512_storeu_pd(po.add(2 * i), r);
                    i += 4;
                }
                if i < n {
                    let m = ((1u32 << (2 * (n - i))) - 1) as __mmask8;
                    let r = $f($(_mm512_maskz_loadu_pd(m, ($a.as_ptr() as *const f64).add(2 * i))),+);
                    _mm512_mask_storeu_pd(po.add(2 * i), m, r);
                }
                out.set_len(n);
            }
            out
        }
    };
}

crate::dispatch::packed_kernels!();
