//! Intervals as the kernels hold them, `[lo, −hi, lo, −hi, ...]`: two f64 intervals a vector, or
//! four envelopes as f32. With MXCSR rounding toward −∞, the even lanes round their lower ends
//! down and the odd lanes, negated, their upper ends up.

use super::rounding::{add_pd, add_ps, cvtpd_ps, mul_pd, mul_ps, Downward};
use crate::{Envelope, Interval};
use std::arch::x86_64::*;

// ---------------------------------------------------------------- f64 lanes: intervals

/// The sign of the odd (upper-end) lanes: memory's `[lo, hi]` to the kernels' `[lo, −hi]`.
#[inline]
#[target_feature(enable = "avx2,fma")]
fn flipped(x: __m256d) -> __m256d {
    _mm256_xor_pd(x, _mm256_set_pd(-0.0, 0.0, -0.0, 0.0))
}

/// The lower ends' lanes, as a mask.
#[inline]
#[target_feature(enable = "avx2,fma")]
fn lower_lanes() -> __m256d {
    _mm256_castsi256_pd(_mm256_set_epi64x(0, -1, 0, -1))
}

/// Each interval's two lanes swapped. In the kernels' form that is the negation:
/// −[lo, hi] = [−hi, −lo], held as `[−hi, lo]`.
#[inline]
#[target_feature(enable = "avx2,fma")]
fn swapped(x: __m256d) -> __m256d {
    _mm256_permute_pd::<0b0101>(x)
}

/// Where x is infinite or NaN, as a mask.
#[inline]
#[target_feature(enable = "avx2,fma")]
pub(super) fn nonfinite(x: __m256d) -> __m256d {
    let e = _mm256_set1_epi64x(0x7ff0_0000_0000_0000);
    _mm256_castsi256_pd(_mm256_cmpeq_epi64(
        _mm256_and_si256(_mm256_castpd_si256(x), e),
        e,
    ))
}

/// The indeterminate interval (−∞, ∞), `[−∞, −∞]` in the kernels' form, where either lane of
/// an interval is in `bad`.
#[inline]
#[target_feature(enable = "avx2,fma")]
fn indeterminate_where(x: __m256d, bad: __m256d) -> __m256d {
    let both = _mm256_or_pd(bad, swapped(bad));
    _mm256_blendv_pd(x, _mm256_set1_pd(f64::NEG_INFINITY), both)
}

/// The sum rounded outward: `pair::add`. An exact zero sum of a lower end is the nearest sum's
/// zero there (−0 only for −0 + −0), where rounding down gives −0 for x + (−x); the upper end's
/// zero is the nearest sum's already, by the symmetry.
#[inline]
#[target_feature(enable = "avx2,fma")]
fn sum_outward(a: __m256d, b: __m256d) -> __m256d {
    let s = add_pd(a, b);
    let zero = _mm256_and_pd(
        _mm256_cmp_pd::<_CMP_EQ_OQ>(s, _mm256_setzero_pd()),
        lower_lanes(),
    );
    let nearest_zero = _mm256_and_pd(_mm256_and_pd(a, b), _mm256_set1_pd(-0.0));
    _mm256_blendv_pd(s, nearest_zero, zero)
}

/// `pair::mul` without the indeterminate test: for each end the two corner products that can be
/// its extreme (`pair::corners`), the lower rounded down and the upper up (as −RD(−x·y)), the
/// least and greatest chosen as `pair::mn` and `pair::mx` choose (the second where equal).
#[inline]
#[target_feature(enable = "avx2,fma")]
fn interval_product(a: __m256d, b: __m256d) -> __m256d {
    let (a, b) = (flipped(a), flipped(b));
    let (b_lo, b_hi) = (_mm256_movedup_pd(b), _mm256_permute_pd::<0b1111>(b));
    let nonnegative = _mm256_cmp_pd::<_CMP_GE_OQ>(a, _mm256_setzero_pd());
    let for_lo = _mm256_blendv_pd(b_hi, b_lo, nonnegative);
    let for_hi = _mm256_blendv_pd(b_lo, b_hi, nonnegative);
    let low = mul_pd(a, for_lo);
    let negated_high = mul_pd(_mm256_xor_pd(a, _mm256_set1_pd(-0.0)), for_hi);
    // lane 2k: mn(low[2k], low[2k + 1])
    let other = swapped(low);
    let lo = _mm256_blendv_pd(other, low, _mm256_cmp_pd::<_CMP_LT_OQ>(low, other));
    // lane 2k + 1: mx(high[2k], high[2k + 1]) = −mn(−high[2k], −high[2k + 1])
    let other = swapped(negated_high);
    let hi = _mm256_blendv_pd(
        negated_high,
        other,
        _mm256_cmp_pd::<_CMP_LT_OQ>(other, negated_high),
    );
    _mm256_blend_pd::<0b1010>(lo, hi)
}

#[inline]
#[target_feature(enable = "avx2,fma")]
fn interval_add(a: __m256d, b: __m256d) -> __m256d {
    indeterminate_where(sum_outward(a, b), _mm256_or_pd(nonfinite(a), nonfinite(b)))
}

#[inline]
#[target_feature(enable = "avx2,fma")]
fn interval_sub(a: __m256d, b: __m256d) -> __m256d {
    interval_add(a, swapped(b))
}

#[inline]
#[target_feature(enable = "avx2,fma")]
fn interval_mul(a: __m256d, b: __m256d) -> __m256d {
    indeterminate_where(
        interval_product(a, b),
        _mm256_or_pd(nonfinite(a), nonfinite(b)),
    )
}

/// `Interval::dot`: the products and sums, one indeterminate test at the end.
#[inline]
#[target_feature(enable = "avx2,fma")]
fn interval_dot<const N: usize>(x: [__m256d; N], y: [__m256d; N]) -> __m256d {
    let mut s = interval_product(x[0], y[0]);
    let mut bad = _mm256_or_pd(nonfinite(x[0]), nonfinite(y[0]));
    for k in 1..N {
        s = sum_outward(s, interval_product(x[k], y[k]));
        bad = _mm256_or_pd(bad, _mm256_or_pd(nonfinite(x[k]), nonfinite(y[k])));
    }
    indeterminate_where(s, _mm256_or_pd(bad, nonfinite(s)))
}

/// `Interval::sum_of_squares`: the dot product with itself, its lower end at least 0.
#[inline]
#[target_feature(enable = "avx2,fma")]
fn interval_sum_of_squares<const N: usize>(x: [__m256d; N]) -> __m256d {
    let d = interval_dot(x, x);
    let positive = _mm256_cmp_pd::<_CMP_GT_OQ>(d, _mm256_setzero_pd());
    let r = _mm256_blendv_pd(
        d,
        _mm256_setzero_pd(),
        _mm256_andnot_pd(positive, lower_lanes()),
    );
    indeterminate_where(r, nonfinite(d))
}

// ---------------------------------------------------------------- f32 lanes: envelopes

/// Eight f32 lanes: the ends of four envelopes, `[lo, −hi, ...]`.
#[derive(Clone, Copy)]
struct Ends(__m256);

/// The odd lanes' sign; as a value, each envelope's zero end (`[+0, −0]` is `[0, 0]`).
#[inline]
#[target_feature(enable = "avx2,fma")]
fn upper_signs() -> __m256 {
    _mm256_castsi256_ps(_mm256_set1_epi64x(i64::MIN))
}

/// Two vectors of two envelopes (f64 lanes, the kernels' form) as one of f32 ends, rounded
/// outward: exact for ends on the f32 grid, which every envelope operation returns.
#[inline]
#[target_feature(enable = "avx2,fma")]
fn narrow(a: __m256d, b: __m256d) -> Ends {
    Ends(_mm256_set_m128(cvtpd_ps(b), cvtpd_ps(a)))
}

/// The inverse of `narrow` (exact).
#[inline]
#[target_feature(enable = "avx2,fma")]
fn widen(x: Ends) -> (__m256d, __m256d) {
    (
        _mm256_cvtps_pd(_mm256_castps256_ps128(x.0)),
        _mm256_cvtps_pd(_mm256_extractf128_ps::<1>(x.0)),
    )
}

/// Each envelope's two lanes swapped: its negation, as for intervals.
#[inline]
#[target_feature(enable = "avx2,fma")]
fn swapped8(x: Ends) -> Ends {
    Ends(_mm256_permute_ps::<0b1011_0001>(x.0))
}

#[inline]
#[target_feature(enable = "avx2,fma")]
fn nonfinite8(x: Ends) -> __m256 {
    let e = _mm256_set1_epi32(0x7f80_0000);
    _mm256_castsi256_ps(_mm256_cmpeq_epi32(
        _mm256_and_si256(_mm256_castps_si256(x.0), e),
        e,
    ))
}

/// WGSL's flush of subnormals (`Envelope::ftz`, and the last step of `Envelope::round`): a lower
/// end in (0, 2⁻¹²⁶) and an upper end in (−2⁻¹²⁶, 0), both lanes in (0, 2⁻¹²⁶) here, become 0.
#[inline]
#[target_feature(enable = "avx2,fma")]
fn flushed8(x: Ends) -> Ends {
    let m = _mm256_and_ps(
        _mm256_cmp_ps::<_CMP_GT_OQ>(x.0, _mm256_setzero_ps()),
        _mm256_cmp_ps::<_CMP_LT_OQ>(x.0, _mm256_set1_ps(f32::MIN_POSITIVE)),
    );
    Ends(_mm256_blendv_ps(x.0, upper_signs(), m))
}

/// Overflow and unbounded operands make the envelope indeterminate; subnormal ends flush; a zero
/// end is +0 (`Envelope::round`).
#[inline]
#[target_feature(enable = "avx2,fma")]
fn finished8(r: Ends, bad: __m256) -> Ends {
    let zero = _mm256_cmp_ps::<_CMP_EQ_OQ>(r.0, _mm256_setzero_ps());
    let r = flushed8(Ends(_mm256_blendv_ps(r.0, upper_signs(), zero)));
    let bad = _mm256_or_ps(bad, nonfinite8(r));
    let both = _mm256_or_ps(bad, swapped8(Ends(bad)).0);
    Ends(_mm256_blendv_ps(
        r.0,
        _mm256_set1_ps(f32::NEG_INFINITY),
        both,
    ))
}

#[inline]
#[target_feature(enable = "avx2,fma")]
fn envelope_add(a: Ends, b: Ends) -> Ends {
    let bad = _mm256_or_ps(nonfinite8(a), nonfinite8(b));
    let (a, b) = (flushed8(a), flushed8(b));
    finished8(Ends(add_ps(a.0, b.0)), bad)
}

#[inline]
#[target_feature(enable = "avx2,fma")]
fn envelope_sub(a: Ends, b: Ends) -> Ends {
    envelope_add(a, swapped8(b))
}

/// The lanes of magnitude in (0, 2⁻⁶³), subnormals among them, as a bit each.
#[inline]
#[target_feature(enable = "avx2,fma")]
fn small(x: Ends) -> i32 {
    let magnitude = _mm256_and_si256(_mm256_castps_si256(x.0), _mm256_set1_epi32(i32::MAX));
    let limit = _mm256_set1_epi32(2f32.powi(-63).to_bits() as i32);
    let m = _mm256_and_si256(
        _mm256_cmpgt_epi32(magnitude, _mm256_setzero_si256()),
        _mm256_cmpgt_epi32(limit, magnitude),
    );
    _mm256_movemask_ps(_mm256_castsi256_ps(m))
}

/// `f32_product` then `round`, as `interval_product` on f32 lanes.
#[inline]
#[target_feature(enable = "avx2,fma")]
fn envelope_mul(a: Ends, b: Ends) -> Ends {
    let bad = _mm256_or_ps(nonfinite8(a), nonfinite8(b));
    let (a, b) = (flushed8(a), flushed8(b));
    // An f32 product that is or may be subnormal costs a microcode assist: where a factor is
    // below 2⁻⁶³ the products are taken in f64, where they are exact, and rounded once.
    if small(a) | small(b) != 0 {
        let ((a0, a1), (b0, b1)) = (widen(a), widen(b));
        return finished8(
            narrow(interval_product(a0, b0), interval_product(a1, b1)),
            bad,
        );
    }
    let sign = upper_signs();
    let (a, b) = (_mm256_xor_ps(a.0, sign), _mm256_xor_ps(b.0, sign));
    let (b_lo, b_hi) = (_mm256_moveldup_ps(b), _mm256_movehdup_ps(b));
    let nonnegative = _mm256_cmp_ps::<_CMP_GE_OQ>(a, _mm256_setzero_ps());
    let for_lo = _mm256_blendv_ps(b_hi, b_lo, nonnegative);
    let for_hi = _mm256_blendv_ps(b_lo, b_hi, nonnegative);
    let low = mul_ps(a, for_lo);
    let negated_high = mul_ps(_mm256_xor_ps(a, _mm256_set1_ps(-0.0)), for_hi);
    let other = swapped8(Ends(low)).0;
    let lo = _mm256_blendv_ps(other, low, _mm256_cmp_ps::<_CMP_LT_OQ>(low, other));
    let other = swapped8(Ends(negated_high)).0;
    let hi = _mm256_blendv_ps(
        negated_high,
        other,
        _mm256_cmp_ps::<_CMP_LT_OQ>(other, negated_high),
    );
    finished8(Ends(_mm256_blend_ps::<0b1010_1010>(lo, hi)), bad)
}

/// `Real::mix`: x·(1 − t) + y·t, each operation the scalar's.
macro_rules! mix_of {
    ($name:ident($t:ty, $one:expr): $add:ident, $sub:ident, $mul:ident) => {
        #[inline]
        #[target_feature(enable = "avx2,fma")]
        fn $name(x: $t, y: $t, t: $t) -> $t {
            $add($mul(x, $sub($one, t)), $mul(y, t))
        }
    };
}
mix_of!(interval_mix(__m256d, _mm256_set_pd(-1.0, 1.0, -1.0, 1.0)):
    interval_add, interval_sub, interval_mul);
mix_of!(envelope_mix(Ends, Ends(_mm256_xor_ps(_mm256_set1_ps(1.0), upper_signs()))):
    envelope_add, envelope_sub, envelope_mul);

/// a·b − c·d: one component of a cross product.
macro_rules! cross_term_of {
    ($name:ident($t:ty): $sub:ident, $mul:ident) => {
        #[inline]
        #[target_feature(enable = "avx2,fma")]
        fn $name(a: $t, b: $t, c: $t, d: $t) -> $t {
            $sub($mul(a, b), $mul(c, d))
        }
    };
}
cross_term_of!(interval_cross_term(__m256d): interval_sub, interval_mul);
cross_term_of!(envelope_cross_term(Ends): envelope_sub, envelope_mul);

macro_rules! dots {
    ($($name:ident($($x:ident),+; $($y:ident),+);)+) => {$(
        #[inline]
        #[target_feature(enable = "avx2,fma")]
        #[allow(clippy::too_many_arguments)]
        fn $name($($x: __m256d,)+ $($y: __m256d),+) -> __m256d {
            interval_dot([$($x),+], [$($y),+])
        }
    )+};
}
dots! {
    interval_dot2(x0, x1; y0, y1);
    interval_dot3(x0, x1, x2; y0, y1, y2);
    interval_dot4(x0, x1, x2, x3; y0, y1, y2, y3);
}
macro_rules! sums_of_squares {
    ($($name:ident($($x:ident),+);)+) => {$(
        #[inline]
        #[target_feature(enable = "avx2,fma")]
        fn $name($($x: __m256d),+) -> __m256d {
            interval_sum_of_squares([$($x),+])
        }
    )+};
}
sums_of_squares! {
    interval_sum_of_squares1(x0);
    interval_sum_of_squares2(x0, x1);
    interval_sum_of_squares3(x0, x1, x2);
    interval_sum_of_squares4(x0, x1, x2, x3);
}

// ---------------------------------------------------------------- columns

/// The rest of a column from element i (fewer than a step's), and zeros after it.
#[inline(always)]
pub(super) fn rest<T, const F: usize>(c: &[T], i: usize) -> [f64; F] {
    let mut b = [0.0; F];
    let k = c.len() - i;
    assert!(2 * k <= F);
    // SAFETY: T is two f64 (an Envelope or Interval, repr(C)); elements i..i + k exist
    unsafe {
        std::ptr::copy_nonoverlapping(c.as_ptr().add(i) as *const f64, b.as_mut_ptr(), 2 * k)
    };
    b
}

/// `$f` over columns of `$t`, `$per` elements a step (loaded by `$load` from two f64 each and
/// stored by `$store`), with MXCSR rounding down for the whole loop. Never inlined (the module's
/// comment says why).
macro_rules! columns {
    ($name:ident($($a:ident),+) = $f:ident on $t:ty, $per:literal,
        $load:ident, $store:ident) => {
        #[inline(never)]
        #[target_feature(enable = "avx2,fma")]
        #[allow(clippy::too_many_arguments)]
        fn $name($($a: &[$t]),+) -> Vec<$t> {
            let n = crate::lanes::common_len(&[$($a.len()),+]);
            let mut out: Vec<$t> = Vec::with_capacity(n);
            let po = out.as_mut_ptr() as *mut f64;
            let down = Downward::new();
            let mut i = 0;
            // SAFETY: $t is two f64 (repr(C)); each step reads and writes elements i..i + $per,
            // all below n, of the columns and of out (which has room for n)
            unsafe {
                while i + $per <= n {
                    let r = $f($($load(($a.as_ptr() as *const f64).add(2 * i))),+);
                    $store(r, po.add(2 * i));
                    i += $per;
                }
            }
            if i < n {
                $(let $a = rest::<$t, { 2 * $per }>($a, i);)+
                let mut r = [0.0; 2 * $per];
                // SAFETY: the buffers hold $per elements each
                unsafe {
                    $store($f($($load($a.as_ptr())),+), r.as_mut_ptr());
                    std::ptr::copy_nonoverlapping(r.as_ptr(), po.add(2 * i), 2 * (n - i));
                }
            }
            drop(down);
            // SAFETY: every element below n was written above
            unsafe { out.set_len(n) };
            out
        }
    };
}

/// Two intervals from `p`.
///
/// # Safety
/// `p` points to four f64.
#[inline]
#[target_feature(enable = "avx2,fma")]
unsafe fn load2(p: *const f64) -> __m256d {
    // SAFETY: the caller's
    flipped(unsafe { _mm256_loadu_pd(p) })
}
/// # Safety
/// `p` points to room for four f64.
#[inline]
#[target_feature(enable = "avx2,fma")]
unsafe fn store2(x: __m256d, p: *mut f64) {
    // SAFETY: the caller's
    unsafe { _mm256_storeu_pd(p, flipped(x)) }
}
/// Four envelopes from `p`.
///
/// # Safety
/// `p` points to eight f64.
#[inline]
#[target_feature(enable = "avx2,fma")]
unsafe fn load4(p: *const f64) -> Ends {
    // SAFETY: the caller's
    unsafe { narrow(load2(p), load2(p.add(4))) }
}
/// # Safety
/// `p` points to room for eight f64.
#[inline]
#[target_feature(enable = "avx2,fma")]
unsafe fn store4(x: Ends, p: *mut f64) {
    let (a, b) = widen(x);
    // SAFETY: the caller's
    unsafe {
        store2(a, p);
        store2(b, p.add(4));
    }
}

macro_rules! envelope_columns {
    ($name:ident($($a:ident),+) = $f:ident) => {
        columns!($name($($a),+) = $f on Envelope, 4, load4, store4);
    };
}
macro_rules! interval_columns {
    ($name:ident($($a:ident),+) = $f:ident) => {
        columns!($name($($a),+) = $f on Interval, 2, load2, store2);
    };
}
crate::dispatch::packed_kernels!();
