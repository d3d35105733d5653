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

use crate::{Envelope, Interval, Real};
use std::any::TypeId;
use std::arch::x86_64::*;

const DOWN: i32 = _MM_FROUND_TO_NEG_INF | _MM_FROUND_NO_EXC;
const UP: i32 = _MM_FROUND_TO_POS_INF | _MM_FROUND_NO_EXC;
/// The upper ends' lanes.
const HI: __mmask8 = 0xAA;
const LO: __mmask8 = 0x55;
/// `vfpclasspd`'s classes QNaN, SNaN, +∞ and −∞.
const NONFINITE: i32 = 0x99;

/// Both ends of an interval where either lane of its pair is set.
#[inline(always)]
fn pairs(m: __mmask8) -> __mmask8 {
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
fn envelope_add16(a: Ends, b: Ends) -> Ends {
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
fn envelope_mul16(a: Ends, b: Ends) -> Ends {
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
fn envelope_sub16(a: Ends, b: Ends) -> Ends {
    envelope_add16(a, negated16(b))
}

#[inline]
#[target_feature(enable = "avx512f,avx512dq")]
fn envelope_mix16(x: Ends, y: Ends, t: Ends) -> Ends {
    let one = Ends(_mm512_set1_ps(1.0));
    envelope_add16(
        envelope_mul16(x, envelope_sub16(one, t)),
        envelope_mul16(y, t),
    )
}

#[inline]
#[target_feature(enable = "avx512f,avx512dq")]
fn envelope_cross_term16(a: Ends, b: Ends, c: Ends, d: Ends) -> Ends {
    envelope_sub16(envelope_mul16(a, b), envelope_mul16(c, d))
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

/// `$f` over columns of `$t`, four intervals at a time, the last vector masked.
macro_rules! columns {
    ($name:ident($($a:ident),+) = $f:ident on $t:ty) => {
        #[target_feature(enable = "avx512f,avx512dq")]
        #[allow(clippy::too_many_arguments)]
        fn $name($($a: &[$t]),+) -> Vec<$t> {
            let n = crate::lanes::common_len(&[$($a.len()),+]);
            let mut out: Vec<$t> = Vec::with_capacity(n);
            let po = out.as_mut_ptr() as *mut f64;
            let mut i = 0;
            // SAFETY: $t is two f64 (repr(C)); every load and store lies inside the first n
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

/// The columns as `T`, which `R` is.
///
/// # Safety
/// `R` is `T`.
unsafe fn cast<R, T>(a: &[R]) -> &[T] {
    unsafe { std::slice::from_raw_parts(a.as_ptr() as *const T, a.len()) }
}

fn into_columns<T: 'static, R: 'static>(v: Vec<T>) -> Vec<R> {
    assert_eq!(TypeId::of::<R>(), TypeId::of::<T>());
    let mut v = std::mem::ManuallyDrop::new(v);
    // SAFETY: R and T are one type (checked above)
    unsafe { Vec::from_raw_parts(v.as_mut_ptr() as *mut R, v.len(), v.capacity()) }
}

/// `pub fn name<R>(columns) -> Option<Vec<R>>`: the kernel of R's type where it has one (the
/// caller has checked that the CPU runs AVX-512), `None` for other scalars.
macro_rules! kernels {
    ($name:ident($($a:ident),+)
        envelope: $e:ident = $ef:ident
        interval: $i:ident = $if_:ident) => {
        envelope_columns!($e($($a),+) = $ef);
        kernels!($name($($a),+) interval: $i = $if_; also
            if TypeId::of::<R>() == TypeId::of::<Envelope>() {
                // SAFETY: R is Envelope, and the caller checked for AVX-512F and DQ.
                return Some(into_columns(unsafe { $e($(cast::<R, Envelope>($a)),+) }));
            });
    };
    ($name:ident($($a:ident),+) interval: $i:ident = $if_:ident $(; also $($envelope:tt)+)?) => {
        columns!($i($($a),+) = $if_ on Interval);
        #[allow(clippy::too_many_arguments)]
        pub fn $name<R: Real>($($a: &[R]),+) -> Option<Vec<R>> {
            $($($envelope)+)?
            if TypeId::of::<R>() == TypeId::of::<Interval>() {
                // SAFETY: R is Interval, and the caller checked for AVX-512F and DQ.
                return Some(into_columns(unsafe { $i($(cast::<R, Interval>($a)),+) }));
            }
            None
        }
    };
}

kernels!(add(a, b)
    envelope: envelope_add_columns = envelope_add16
    interval: interval_add_columns = interval_add);
kernels!(sub(a, b)
    envelope: envelope_sub_columns = envelope_sub16
    interval: interval_sub_columns = interval_sub);
kernels!(mul(a, b)
    envelope: envelope_mul_columns = envelope_mul16
    interval: interval_mul_columns = interval_mul);
kernels!(mix(a, b, t)
    envelope: envelope_mix_columns = envelope_mix16
    interval: interval_mix_columns = interval_mix);
kernels!(cross_term(a, b, c, d)
    envelope: envelope_cross_term_columns = envelope_cross_term16
    interval: interval_cross_term_columns = interval_cross_term);
kernels!(dot2(x0, x1, y0, y1)
    interval: interval_dot2_columns = interval_dot2);
kernels!(dot3(x0, x1, x2, y0, y1, y2)
    interval: interval_dot3_columns = interval_dot3);
kernels!(dot4(x0, x1, x2, x3, y0, y1, y2, y3)
    interval: interval_dot4_columns = interval_dot4);
kernels!(sum_of_squares1(x0)
    interval: interval_sum_of_squares1_columns = interval_sum_of_squares1);
kernels!(sum_of_squares2(x0, x1)
    interval: interval_sum_of_squares2_columns = interval_sum_of_squares2);
kernels!(sum_of_squares3(x0, x1, x2)
    interval: interval_sum_of_squares3_columns = interval_sum_of_squares3);
kernels!(sum_of_squares4(x0, x1, x2, x3)
    interval: interval_sum_of_squares4_columns = interval_sum_of_squares4);

// A reassociable product (`Envelope::reassociated_product`), folded over all its factors in
// registers, eight lanes at a time, each lane's quantities in a vector of their own: the exact
// product's interval, the least and greatest magnitude of a partial product. The operations are
// `chain_mul`'s, `chain_div`'s and `product_chain_end`'s, in their order, so the bits are theirs.

/// Eight envelopes' lower ends and upper ends (the last ones masked to `m`: zeros beyond).
#[inline]
#[target_feature(enable = "avx512f,avx512dq")]
fn ends8(c: &[Envelope], i: usize, m: u16) -> (__m512d, __m512d) {
    let p = c.as_ptr() as *const f64;
    // SAFETY: the mask keeps the loads inside the column's first n elements (the caller's n)
    let (a, b) = unsafe {
        (
            _mm512_maskz_loadu_pd(m as __mmask8, p.add(2 * i)),
            _mm512_maskz_loadu_pd((m >> 8) as __mmask8, p.add(2 * i + 8)),
        )
    };
    let even = _mm512_set_epi64(14, 12, 10, 8, 6, 4, 2, 0);
    let odd = _mm512_set_epi64(15, 13, 11, 9, 7, 5, 3, 1);
    (
        _mm512_permutex2var_pd(a, even, b),
        _mm512_permutex2var_pd(a, odd, b),
    )
}

/// `select(c, a, b)`.
#[inline(always)]
fn pick(c: __mmask8, a: __m512d, b: __m512d) -> __m512d {
    // SAFETY: a blend; the callers run on AVX-512F
    unsafe { _mm512_mask_blend_pd(c, b, a) }
}
#[inline]
#[target_feature(enable = "avx512f,avx512dq")]
fn lt(a: __m512d, b: __m512d) -> __mmask8 {
    _mm512_cmp_pd_mask::<_CMP_LT_OQ>(a, b)
}
/// `pair::mn`.
#[inline]
#[target_feature(enable = "avx512f,avx512dq")]
fn least(a: __m512d, b: __m512d) -> __m512d {
    pick(lt(a, b), a, b)
}
/// `pair::mx`.
#[inline]
#[target_feature(enable = "avx512f,avx512dq")]
fn greatest(a: __m512d, b: __m512d) -> __m512d {
    pick(lt(b, a), a, b)
}
#[inline]
#[target_feature(enable = "avx512f,avx512dq")]
fn magnitude(x: __m512d) -> __m512d {
    _mm512_abs_pd(x)
}

/// WGSL's flush of subnormals on eight lanes' ends (`Envelope::ftz`, and the last step of
/// `Envelope::round`): a lower end in (0, 2⁻¹²⁶) and an upper end in (−2⁻¹²⁶, 0) become 0.
#[inline]
#[target_feature(enable = "avx512f,avx512dq")]
fn flushed8(lo: __m512d, hi: __m512d) -> (__m512d, __m512d) {
    let (zero, tiny) = (
        _mm512_setzero_pd(),
        _mm512_set1_pd(f32::MIN_POSITIVE as f64),
    );
    (
        pick(lt(zero, lo) & lt(lo, tiny), zero, lo),
        pick(lt(hi, zero) & lt(_mm512_sub_pd(zero, tiny), hi), zero, hi),
    )
}

/// Where `x ≥ 0`.
#[inline]
#[target_feature(enable = "avx512f,avx512dq")]
fn nonnegative(x: __m512d) -> __mmask8 {
    _mm512_cmp_pd_mask::<_CMP_GE_OQ>(x, _mm512_setzero_pd())
}

/// `pair::quotient_corners` of (xl, xh) ÷ (yl, yh), a divisor that excludes 0: the (dividend,
/// divisor) of the least quotient and of the greatest.
#[inline]
#[target_feature(enable = "avx512f,avx512dq")]
fn quotient_corners8(
    xl: __m512d,
    xh: __m512d,
    yl: __m512d,
    yh: __m512d,
) -> ((__m512d, __m512d), (__m512d, __m512d)) {
    let neg = |x: __m512d| _mm512_xor_pd(x, _mm512_set1_pd(-0.0));
    let flip = lt(yh, _mm512_setzero_pd());
    let (xl, xh) = (pick(flip, neg(xh), xl), pick(flip, neg(xl), xh));
    let (yl, yh) = (pick(flip, neg(yh), yl), pick(flip, neg(yl), yh));
    (
        (xl, pick(nonnegative(xl), yh, yl)),
        (xh, pick(nonnegative(xh), yl, yh)),
    )
}

/// WGSL bounds a division only for divisors of magnitude in [2⁻¹²⁶, 2¹²⁶]: where (near, far)
/// leaves that.
#[inline]
#[target_feature(enable = "avx512f,avx512dq")]
fn unbounded_divisor(near: __m512d, far: __m512d) -> __mmask8 {
    lt(near, _mm512_set1_pd(f32::MIN_POSITIVE as f64)) | lt(_mm512_set1_pd(2f64.powi(126)), far)
}

/// One factor's flushed ends (`Envelope::ftz`) and its (near, far) magnitudes
/// (`Envelope::magnitudes`).
#[inline]
#[target_feature(enable = "avx512f,avx512dq")]
fn factor(lo: __m512d, hi: __m512d) -> (__m512d, __m512d, __m512d, __m512d) {
    let zero = _mm512_setzero_pd();
    let (l, h) = flushed8(lo, hi);
    let holds_zero =
        _mm512_cmp_pd_mask::<_CMP_LE_OQ>(l, zero) & _mm512_cmp_pd_mask::<_CMP_GE_OQ>(h, zero);
    let near = pick(holds_zero, zero, least(magnitude(l), magnitude(h)));
    let far = greatest(magnitude(lo), magnitude(hi));
    (l, h, near, far)
}

/// `Envelope::round(.., Acc::Exact)` on eight lanes' ends, and indeterminate where `bad`.
#[inline]
#[target_feature(enable = "avx512f,avx512dq")]
fn rounded_exact(lo: __m512d, hi: __m512d, bad: __mmask8) -> (__m512d, __m512d) {
    let zero = _mm512_setzero_pd();
    let lo = _mm512_cvtps_pd(_mm512_cvt_roundpd_ps::<DOWN>(lo));
    let hi = _mm512_cvtps_pd(_mm512_cvt_roundpd_ps::<UP>(hi));
    let max = _mm512_set1_pd(f32::MAX as f64);
    let overflow = !(_mm512_cmp_pd_mask::<_CMP_GE_OQ>(lo, _mm512_sub_pd(zero, max))
        & _mm512_cmp_pd_mask::<_CMP_LE_OQ>(hi, max));
    let (lo, hi) = flushed8(lo, hi);
    let (lo, hi) = (_mm512_add_pd(lo, zero), _mm512_add_pd(hi, zero));
    let bad = overflow | bad;
    (
        pick(bad, _mm512_set1_pd(f64::NEG_INFINITY), lo),
        pick(bad, _mm512_set1_pd(f64::INFINITY), hi),
    )
}

/// Eight lanes' ends back as `[lo, hi]` pairs at envelope i of `po`, masked to `m` (`ends8`).
///
/// # Safety
/// `po` points to at least i + 8 envelopes, or to as many as `m` covers.
#[inline]
#[target_feature(enable = "avx512f,avx512dq")]
unsafe fn store8(po: *mut f64, i: usize, m: u16, lo: __m512d, hi: __m512d) {
    let first = _mm512_set_epi64(11, 3, 10, 2, 9, 1, 8, 0);
    let second = _mm512_set_epi64(15, 7, 14, 6, 13, 5, 12, 4);
    // SAFETY: the caller's
    unsafe {
        _mm512_mask_storeu_pd(
            po.add(2 * i),
            m as __mmask8,
            _mm512_permutex2var_pd(lo, first, hi),
        );
        _mm512_mask_storeu_pd(
            po.add(2 * i + 8),
            (m >> 8) as __mmask8,
            _mm512_permutex2var_pd(lo, second, hi),
        );
    }
}

/// The lanes of i..n that a block of eight covers, as a mask of their f64 ends.
fn block_mask(n: usize, i: usize) -> u16 {
    if n - i >= 8 {
        0xFFFF
    } else {
        ((1u32 << (2 * (n - i))) - 1) as u16
    }
}

/// `ulp_f32` of each lane: 2^(e − 23) for |x| in [2^e, 2^(e+1)), e held at ≥ −126; ∞ for an
/// infinite or NaN x.
#[inline]
#[target_feature(enable = "avx512f,avx512dq")]
fn ulp_f32(x: __m512d) -> __m512d {
    let bits = _mm512_castpd_si512(x);
    let biased = _mm512_and_si512(_mm512_srli_epi64::<52>(bits), _mm512_set1_epi64(0x7ff));
    let e = _mm512_max_epi64(biased, _mm512_set1_epi64(1023 - 126));
    let ulp = _mm512_castsi512_pd(_mm512_slli_epi64::<52>(_mm512_sub_epi64(
        e,
        _mm512_set1_epi64(23),
    )));
    let special = _mm512_cmpeq_epi64_mask(biased, _mm512_set1_epi64(0x7ff));
    pick(special, _mm512_set1_pd(f64::INFINITY), ulp)
}

/// `Envelope::round(.., Acc::Ulp(k))`: each end k ULPs outward, then as `rounded_exact`.
#[inline]
#[target_feature(enable = "avx512f,avx512dq")]
fn rounded_ulps(lo: __m512d, hi: __m512d, k: f64, bad: __mmask8) -> (__m512d, __m512d) {
    let lo = _mm512_add_round_pd::<DOWN>(lo, _mm512_mul_pd(_mm512_set1_pd(-k), ulp_f32(lo)));
    let hi = _mm512_add_round_pd::<UP>(hi, _mm512_mul_pd(_mm512_set1_pd(k), ulp_f32(hi)));
    rounded_exact(lo, hi, bad)
}

#[inline]
#[target_feature(enable = "avx512f,avx512dq")]
fn nonfinite_ends(lo: __m512d, hi: __m512d) -> __mmask8 {
    _mm512_fpclass_pd_mask::<NONFINITE>(lo) | _mm512_fpclass_pd_mask::<NONFINITE>(hi)
}

/// `Envelope`'s ÷: 2.5 ULP for a divisor of magnitude in [2⁻¹²⁶, 2¹²⁶], no bound outside; the
/// quotient's corners (`pair::div`) rounded outward by the instruction. (`dir::div` rounds
/// exactly too for f32 ends: its residual cannot underflow there.)
#[inline]
#[target_feature(enable = "avx512f,avx512dq")]
fn envelope_div8(al: __m512d, ah: __m512d, bl: __m512d, bh: __m512d) -> (__m512d, __m512d) {
    let bad = nonfinite_ends(al, ah) | nonfinite_ends(bl, bh);
    let (al, ah, _, _) = factor(al, ah);
    let (bl, bh, near, far) = factor(bl, bh);
    let ((xl, lo_by), (xh, hi_by)) = quotient_corners8(al, ah, bl, bh);
    let lo = _mm512_div_round_pd::<DOWN>(xl, lo_by);
    let hi = _mm512_div_round_pd::<UP>(xh, hi_by);
    rounded_ulps(lo, hi, 2.5, bad | unbounded_divisor(near, far))
}

/// `Envelope::inverse_sqrt`: 2 ULP; no bound where x may be ≤ 0.
#[inline]
#[target_feature(enable = "avx512f,avx512dq")]
fn envelope_inverse_sqrt8(lo: __m512d, hi: __m512d) -> (__m512d, __m512d) {
    let bad = nonfinite_ends(lo, hi);
    let (l, h, _, _) = factor(lo, hi);
    let bad = bad | !lt(_mm512_setzero_pd(), l);
    // pair::inverse_sqrt: each end's three roundings covered by 2⁻⁵⁰ relative
    let e = f64::from_bits((1023 - 50) << 52);
    let one = _mm512_set1_pd(1.0);
    let ilo = _mm512_mul_pd(
        _mm512_div_pd(one, _mm512_sqrt_pd(h)),
        _mm512_set1_pd(1.0 - e),
    );
    let ihi = _mm512_mul_pd(
        _mm512_div_pd(one, _mm512_sqrt_pd(l)),
        _mm512_set1_pd(1.0 + e),
    );
    rounded_ulps(ilo, ihi, 2.0, bad)
}

/// `Envelope::sqrt`: inherited from 1 / inverseSqrt(x), 0 at 0.
#[inline]
#[target_feature(enable = "avx512f,avx512dq")]
fn envelope_sqrt8(lo: __m512d, hi: __m512d) -> (__m512d, __m512d) {
    let (zero, one) = (_mm512_setzero_pd(), _mm512_set1_pd(1.0));
    let tiny = _mm512_set1_pd(f32::MIN_POSITIVE as f64);
    let bad = nonfinite_ends(lo, hi) | lt(lo, zero);
    let (l, h, _, _) = factor(lo, hi);
    let (pl, ph) = envelope_inverse_sqrt8(greatest(l, tiny), greatest(h, tiny));
    let (rl, rh) = envelope_div8(one, one, pl, ph);
    let eq0 = |x: __m512d| _mm512_cmp_pd_mask::<_CMP_EQ_OQ>(x, zero);
    let rl = pick(eq0(l), zero, rl);
    let (rl, rh) = (pick(eq0(h), zero, rl), pick(eq0(h), zero, rh));
    (
        pick(bad, _mm512_set1_pd(f64::NEG_INFINITY), rl),
        pick(bad, _mm512_set1_pd(f64::INFINITY), rh),
    )
}

/// `$f` on eight envelopes of each column at a time.
macro_rules! envelope_ends_columns {
    ($name:ident($($a:ident),+) = $f:ident) => {
        #[target_feature(enable = "avx512f,avx512dq")]
        fn $name($($a: &[Envelope]),+) -> Vec<Envelope> {
            let n = crate::lanes::common_len(&[$($a.len()),+]);
            let mut out: Vec<Envelope> = Vec::with_capacity(n);
            let po = out.as_mut_ptr() as *mut f64;
            let mut i = 0;
            while i < n {
                let m = block_mask(n, i);
                // each column's eight envelopes as (lower ends, upper ends)
                $(let $a = ends8($a, i, m);)+
                let (lo, hi) = $f($($a.0, $a.1),+);
                // SAFETY: po holds n elements, and the mask is i's lanes below n
                unsafe { store8(po, i, m, lo, hi) };
                i += 8;
            }
            // SAFETY: every element below n was stored above
            unsafe { out.set_len(n) };
            out
        }
    };
}
envelope_ends_columns!(envelope_div_columns(a, b) = envelope_div8);
envelope_ends_columns!(envelope_sqrt_columns(a) = envelope_sqrt8);
envelope_ends_columns!(envelope_inverse_sqrt_columns(a) = envelope_inverse_sqrt8);

/// `a ÷ b` for envelopes on AVX-512 (the caller has checked); `None` for other scalars.
pub fn div<R: Real>(a: &[R], b: &[R]) -> Option<Vec<R>> {
    (TypeId::of::<R>() == TypeId::of::<Envelope>()).then(|| {
        // SAFETY: R is Envelope, and the caller checked for AVX-512F and DQ.
        into_columns(unsafe { envelope_div_columns(cast(a), cast(b)) })
    })
}
pub fn sqrt<R: Real>(a: &[R]) -> Option<Vec<R>> {
    (TypeId::of::<R>() == TypeId::of::<Envelope>()).then(|| {
        // SAFETY: as for div
        into_columns(unsafe { envelope_sqrt_columns(cast(a)) })
    })
}
pub fn inverse_sqrt<R: Real>(a: &[R]) -> Option<Vec<R>> {
    (TypeId::of::<R>() == TypeId::of::<Envelope>()).then(|| {
        // SAFETY: as for div
        into_columns(unsafe { envelope_inverse_sqrt_columns(cast(a)) })
    })
}

#[target_feature(enable = "avx512f,avx512dq")]
fn product_chain(factors: &[&[Envelope]], inverse: &[bool], rho: f64, ops: f64) -> Vec<Envelope> {
    let n = crate::lanes::common_len(&factors.iter().map(|f| f.len()).collect::<Vec<_>>());
    let mut out: Vec<Envelope> = Vec::with_capacity(n);
    let po = out.as_mut_ptr() as *mut f64;
    let (zero, one) = (_mm512_setzero_pd(), _mm512_set1_pd(1.0));
    let tiny = _mm512_set1_pd(f32::MIN_POSITIVE as f64);
    let inf = _mm512_set1_pd(f64::INFINITY);
    let mut i = 0;
    while i < n {
        let m = block_mask(n, i);
        let (mut p0, mut p1, mut smallest, mut largest) = (one, one, one, one);
        for (f, &inv) in factors.iter().zip(inverse) {
            let (lo, hi) = ends8(f, i, m);
            let (l, h, near, far) = factor(lo, hi);
            if inv {
                // chain_div
                let q = _mm512_div_pd(largest, least(near, one));
                // pair::div_nearest(product, (l, h))
                let ((xl, lo_by), (xh, hi_by)) = quotient_corners8(p0, p1, l, h);
                (p0, p1) = (_mm512_div_pd(xl, lo_by), _mm512_div_pd(xh, hi_by));
                smallest = _mm512_div_pd(smallest, greatest(far, one));
                largest = pick(unbounded_divisor(near, far), inf, q);
            } else {
                // chain_mul: f32_product(product, (l, h)) and the magnitudes
                let (pl, ph) = (nonnegative(p0), nonnegative(p1));
                let l0 = _mm512_mul_pd(p0, pick(pl, l, h));
                let l1 = _mm512_mul_pd(p1, pick(ph, l, h));
                let h0 = _mm512_mul_pd(p0, pick(pl, h, l));
                let h1 = _mm512_mul_pd(p1, pick(ph, h, l));
                (p0, p1) = (least(l0, l1), greatest(h0, h1));
                smallest = _mm512_mul_pd(smallest, least(near, one));
                largest = _mm512_mul_pd(largest, greatest(far, one));
            }
        }
        // product_chain_end
        let mag = greatest(magnitude(p0), magnitude(p1));
        let subnormal = lt(smallest, tiny);
        let absolute = pick(
            subnormal & lt(zero, mag),
            _mm512_mul_pd(_mm512_set1_pd(ops * 2f64.powi(-147)), largest),
            zero,
        );
        let widen = _mm512_mul_pd(_mm512_set1_pd(rho), mag);
        let lo = _mm512_sub_pd(_mm512_sub_pd(p0, widen), absolute);
        let hi = _mm512_add_pd(_mm512_add_pd(p1, widen), absolute);
        let lo = pick(subnormal, least(lo, zero), lo);
        let hi = pick(subnormal, greatest(hi, zero), hi);
        let lo = pick(
            _mm512_cmp_pd_mask::<_CMP_GE_OQ>(p0, zero),
            greatest(lo, zero),
            lo,
        );
        let hi = pick(
            _mm512_cmp_pd_mask::<_CMP_LE_OQ>(p1, zero),
            least(hi, zero),
            hi,
        );
        // Envelope::round(.., Exact), unless the greatest partial product may overflow
        let unbounded = !_mm512_cmp_pd_mask::<_CMP_LE_OQ>(largest, _mm512_set1_pd(f32::MAX as f64));
        let (lo, hi) = rounded_exact(lo, hi, unbounded);
        // SAFETY: po holds n elements, and the mask is i's lanes below n
        unsafe { store8(po, i, m, lo, hi) };
        i += 8;
    }
    // SAFETY: every element below n was stored above
    unsafe { out.set_len(n) };
    out
}

/// `Envelope::reassociated_product`'s envelope, on a CPU that runs AVX-512 (the caller checks).
pub fn envelope_product_chain(
    factors: &[&[Envelope]],
    inverse: &[bool],
    rho: f64,
    ops: f64,
) -> Vec<Envelope> {
    // SAFETY: the caller checked for AVX-512F and DQ
    unsafe { product_chain(factors, inverse, rho, ops) }
}
