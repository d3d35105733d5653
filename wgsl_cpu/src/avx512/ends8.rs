//! A reassociable product's envelope folded in registers, and the envelope's division, square
//! root and inverse square root: eight envelopes a time, their ends in two f64 vectors.

use super::packed::{DOWN, NONFINITE, UP};
use crate::Envelope;
use std::arch::x86_64::*;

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
fn envelope_div(al: __m512d, ah: __m512d, bl: __m512d, bh: __m512d) -> (__m512d, __m512d) {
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
fn envelope_inverse_sqrt(lo: __m512d, hi: __m512d) -> (__m512d, __m512d) {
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
fn envelope_sqrt(lo: __m512d, hi: __m512d) -> (__m512d, __m512d) {
    let (zero, one) = (_mm512_setzero_pd(), _mm512_set1_pd(1.0));
    let tiny = _mm512_set1_pd(f32::MIN_POSITIVE as f64);
    let bad = nonfinite_ends(lo, hi) | lt(lo, zero);
    let (l, h, _, _) = factor(lo, hi);
    let (pl, ph) = envelope_inverse_sqrt(greatest(l, tiny), greatest(h, tiny));
    let (rl, rh) = envelope_div(one, one, pl, ph);
    let eq0 = |x: __m512d| _mm512_cmp_pd_mask::<_CMP_EQ_OQ>(x, zero);
    let rl = pick(eq0(l), zero, rl);
    let (rl, rh) = (pick(eq0(h), zero, rl), pick(eq0(h), zero, rh));
    (
        pick(bad, _mm512_set1_pd(f64::NEG_INFINITY), rl),
        pick(bad, _mm512_set1_pd(f64::INFINITY), rh),
    )
}

/// `$f` on eight envelopes of each column at a time.
macro_rules! envelope_columns {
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
crate::dispatch::ends_kernels!();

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
