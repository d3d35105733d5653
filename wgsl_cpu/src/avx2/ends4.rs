//! The envelope's division, square root and inverse square root, four envelopes a time, their
//! lower ends in one f64 vector and their upper ends in another (avx512/ends8.rs, on AVX2).
//!
//! A lower end rounds down with MXCSR and an upper end up as −RD(−x). The inverse square root's
//! first roundings are to nearest (`pair::inverse_sqrt`), so those kernels round to nearest for
//! that part of each block and change the mode for the rest: both parts are `asm!` blocks, and
//! keep their order about the change. So does a reassociable product's envelope, whose chain is
//! folded to nearest in registers and rounded outward at its end.

use super::rounding::{add_pd, cvtpd_ps, div_pd, mul_pd, sqrt_pd, Modes};

/// x − y (IEEE 754's x + (−y), to the bit).
#[inline]
#[target_feature(enable = "avx2,fma")]
fn sub_pd(x: __m256d, y: __m256d) -> __m256d {
    add_pd(x, neg(y))
}
use super::packed::{nonfinite, rest};
use crate::Envelope;
use std::arch::x86_64::*;

/// −x.
#[inline]
#[target_feature(enable = "avx2,fma")]
fn neg(x: __m256d) -> __m256d {
    _mm256_xor_pd(x, _mm256_set1_pd(-0.0))
}
/// `select(c, a, b)`.
#[inline]
#[target_feature(enable = "avx2,fma")]
fn pick(c: __m256d, a: __m256d, b: __m256d) -> __m256d {
    _mm256_blendv_pd(b, a, c)
}
#[inline]
#[target_feature(enable = "avx2,fma")]
fn lt(a: __m256d, b: __m256d) -> __m256d {
    _mm256_cmp_pd::<_CMP_LT_OQ>(a, b)
}
/// `pair::mn`.
#[inline]
#[target_feature(enable = "avx2,fma")]
fn least(a: __m256d, b: __m256d) -> __m256d {
    pick(lt(a, b), a, b)
}
/// `pair::mx`.
#[inline]
#[target_feature(enable = "avx2,fma")]
fn greatest(a: __m256d, b: __m256d) -> __m256d {
    pick(lt(b, a), a, b)
}
#[inline]
#[target_feature(enable = "avx2,fma")]
fn magnitude(x: __m256d) -> __m256d {
    _mm256_andnot_pd(_mm256_set1_pd(-0.0), x)
}
/// Where `x ≥ 0`.
#[inline]
#[target_feature(enable = "avx2,fma")]
fn nonnegative(x: __m256d) -> __m256d {
    _mm256_cmp_pd::<_CMP_GE_OQ>(x, _mm256_setzero_pd())
}
#[inline]
#[target_feature(enable = "avx2,fma")]
fn nonfinite_ends(lo: __m256d, hi: __m256d) -> __m256d {
    _mm256_or_pd(nonfinite(lo), nonfinite(hi))
}
#[inline]
#[target_feature(enable = "avx2,fma")]
fn any(a: __m256d, b: __m256d) -> __m256d {
    _mm256_or_pd(a, b)
}

/// WGSL's flush of subnormals (`Envelope::ftz`, and the last step of `Envelope::round`).
#[inline]
#[target_feature(enable = "avx2,fma")]
fn flushed4(lo: __m256d, hi: __m256d) -> (__m256d, __m256d) {
    let (zero, tiny) = (
        _mm256_setzero_pd(),
        _mm256_set1_pd(f32::MIN_POSITIVE as f64),
    );
    (
        pick(_mm256_and_pd(lt(zero, lo), lt(lo, tiny)), zero, lo),
        pick(_mm256_and_pd(lt(hi, zero), lt(neg(tiny), hi)), zero, hi),
    )
}

/// One factor's flushed ends and its (near, far) magnitudes (`Envelope::magnitudes`).
#[inline]
#[target_feature(enable = "avx2,fma")]
fn factor(lo: __m256d, hi: __m256d) -> (__m256d, __m256d, __m256d, __m256d) {
    let zero = _mm256_setzero_pd();
    let (l, h) = flushed4(lo, hi);
    let holds_zero = _mm256_and_pd(
        _mm256_cmp_pd::<_CMP_LE_OQ>(l, zero),
        _mm256_cmp_pd::<_CMP_GE_OQ>(h, zero),
    );
    let near = pick(holds_zero, zero, least(magnitude(l), magnitude(h)));
    let far = greatest(magnitude(lo), magnitude(hi));
    (l, h, near, far)
}

/// `pair::quotient_corners`: the (dividend, divisor) of the least quotient and of the greatest.
#[inline]
#[target_feature(enable = "avx2,fma")]
fn quotient_corners4(
    xl: __m256d,
    xh: __m256d,
    yl: __m256d,
    yh: __m256d,
) -> ((__m256d, __m256d), (__m256d, __m256d)) {
    let flip = lt(yh, _mm256_setzero_pd());
    let (xl, xh) = (pick(flip, neg(xh), xl), pick(flip, neg(xl), xh));
    let (yl, yh) = (pick(flip, neg(yh), yl), pick(flip, neg(yl), yh));
    (
        (xl, pick(nonnegative(xl), yh, yl)),
        (xh, pick(nonnegative(xh), yl, yh)),
    )
}

/// WGSL bounds a division only for divisors of magnitude in [2⁻¹²⁶, 2¹²⁶].
#[inline]
#[target_feature(enable = "avx2,fma")]
fn unbounded_divisor(near: __m256d, far: __m256d) -> __m256d {
    any(
        lt(near, _mm256_set1_pd(f32::MIN_POSITIVE as f64)),
        lt(_mm256_set1_pd(2f64.powi(126)), far),
    )
}

/// `ulp_f32` of each lane: 2^(e − 23) for |x| in [2^e, 2^(e+1)), e held at ≥ −126; ∞ for an
/// infinite or NaN x.
#[inline]
#[target_feature(enable = "avx2,fma")]
fn ulp_f32(x: __m256d) -> __m256d {
    let biased = _mm256_and_si256(
        _mm256_srli_epi64::<52>(_mm256_castpd_si256(x)),
        _mm256_set1_epi64x(0x7ff),
    );
    let least = _mm256_set1_epi64x(1023 - 126);
    let e = _mm256_blendv_epi8(biased, least, _mm256_cmpgt_epi64(least, biased));
    let ulp = _mm256_castsi256_pd(_mm256_slli_epi64::<52>(_mm256_sub_epi64(
        e,
        _mm256_set1_epi64x(23),
    )));
    let special = _mm256_castsi256_pd(_mm256_cmpeq_epi64(biased, _mm256_set1_epi64x(0x7ff)));
    pick(special, _mm256_set1_pd(f64::INFINITY), ulp)
}

/// `Envelope::round(.., Acc::Exact)`, and indeterminate where `bad`. Rounding down.
#[inline]
#[target_feature(enable = "avx2,fma")]
fn rounded_exact(lo: __m256d, hi: __m256d, bad: __m256d) -> (__m256d, __m256d) {
    let lo = _mm256_cvtps_pd(cvtpd_ps(lo));
    let hi = neg(_mm256_cvtps_pd(cvtpd_ps(neg(hi))));
    let max = _mm256_set1_pd(f32::MAX as f64);
    let overflow = any(
        _mm256_cmp_pd::<_CMP_NGE_UQ>(lo, neg(max)),
        _mm256_cmp_pd::<_CMP_NLE_UQ>(hi, max),
    );
    let (lo, hi) = flushed4(lo, hi);
    // a zero end is +0
    let zero = |x: __m256d| _mm256_cmp_pd::<_CMP_EQ_OQ>(x, _mm256_setzero_pd());
    let (lo, hi) = (
        _mm256_andnot_pd(zero(lo), lo),
        _mm256_andnot_pd(zero(hi), hi),
    );
    let bad = any(overflow, bad);
    (
        pick(bad, _mm256_set1_pd(f64::NEG_INFINITY), lo),
        pick(bad, _mm256_set1_pd(f64::INFINITY), hi),
    )
}

/// `Envelope::round(.., Acc::Ulp(k))`: each end k ULPs outward, then as `rounded_exact`.
/// Rounding down.
#[inline]
#[target_feature(enable = "avx2,fma")]
fn rounded_ulps(lo: __m256d, hi: __m256d, k: f64, bad: __m256d) -> (__m256d, __m256d) {
    let k = _mm256_set1_pd(-k);
    let lo = add_pd(lo, mul_pd(k, ulp_f32(lo)));
    let hi = neg(add_pd(neg(hi), mul_pd(k, ulp_f32(hi))));
    rounded_exact(lo, hi, bad)
}

/// `Envelope`'s ÷ (2.5 ULP for a divisor of magnitude in [2⁻¹²⁶, 2¹²⁶]). Rounding down.
#[inline]
#[target_feature(enable = "avx2,fma")]
fn quotient4(al: __m256d, ah: __m256d, bl: __m256d, bh: __m256d) -> (__m256d, __m256d) {
    let bad = any(nonfinite_ends(al, ah), nonfinite_ends(bl, bh));
    let (al, ah, _, _) = factor(al, ah);
    let (bl, bh, near, far) = factor(bl, bh);
    let ((xl, lo_by), (xh, hi_by)) = quotient_corners4(al, ah, bl, bh);
    let lo = div_pd(xl, lo_by);
    let hi = neg(div_pd(neg(xh), hi_by));
    rounded_ulps(lo, hi, 2.5, any(bad, unbounded_divisor(near, far)))
}

/// `pair::inverse_sqrt` of flushed ends: each end's three roundings, to nearest, covered by
/// 2⁻⁵⁰ relative. Rounding to nearest.
#[inline]
#[target_feature(enable = "avx2,fma")]
fn inverse_sqrt_nearest(l: __m256d, h: __m256d) -> (__m256d, __m256d) {
    let e = f64::from_bits((1023 - 50) << 52);
    let one = _mm256_set1_pd(1.0);
    (
        mul_pd(div_pd(one, sqrt_pd(h)), _mm256_set1_pd(1.0 - e)),
        mul_pd(div_pd(one, sqrt_pd(l)), _mm256_set1_pd(1.0 + e)),
    )
}

/// `Envelope::inverse_sqrt`: 2 ULP; no bound where x may be ≤ 0. Entered rounding to nearest,
/// left rounding down.
#[inline]
#[target_feature(enable = "avx2,fma")]
fn envelope_inverse_sqrt(lo: __m256d, hi: __m256d, modes: &Modes) -> (__m256d, __m256d) {
    let (l, h, _, _) = factor(lo, hi);
    let bad = any(
        nonfinite_ends(lo, hi),
        _mm256_cmp_pd::<_CMP_NLT_UQ>(_mm256_setzero_pd(), l),
    );
    let (ilo, ihi) = inverse_sqrt_nearest(l, h);
    modes.down();
    rounded_ulps(ilo, ihi, 2.0, bad)
}

/// `Envelope::sqrt`: inherited from 1 / inverseSqrt(x), 0 at 0. Entered rounding to nearest,
/// left rounding down.
#[inline]
#[target_feature(enable = "avx2,fma")]
fn envelope_sqrt(lo: __m256d, hi: __m256d, modes: &Modes) -> (__m256d, __m256d) {
    let (zero, one) = (_mm256_setzero_pd(), _mm256_set1_pd(1.0));
    let tiny = _mm256_set1_pd(f32::MIN_POSITIVE as f64);
    let bad = any(nonfinite_ends(lo, hi), lt(lo, zero));
    let (l, h, _, _) = factor(lo, hi);
    let (pl, ph) = envelope_inverse_sqrt(greatest(l, tiny), greatest(h, tiny), modes);
    let (rl, rh) = quotient4(one, one, pl, ph);
    let eq0 = |x: __m256d| _mm256_cmp_pd::<_CMP_EQ_OQ>(x, zero);
    let rl = pick(eq0(l), zero, rl);
    let (rl, rh) = (pick(eq0(h), zero, rl), pick(eq0(h), zero, rh));
    (
        pick(bad, _mm256_set1_pd(f64::NEG_INFINITY), rl),
        pick(bad, _mm256_set1_pd(f64::INFINITY), rh),
    )
}

#[inline]
#[target_feature(enable = "avx2,fma")]
fn envelope_div(
    al: __m256d,
    ah: __m256d,
    bl: __m256d,
    bh: __m256d,
    modes: &Modes,
) -> (__m256d, __m256d) {
    modes.down();
    quotient4(al, ah, bl, bh)
}

/// Four envelopes from `p` as (lower ends, upper ends), in the order [0, 2, 1, 3].
///
/// # Safety
/// `p` points to eight f64.
#[inline]
#[target_feature(enable = "avx2,fma")]
unsafe fn load4(p: *const f64) -> (__m256d, __m256d) {
    // SAFETY: the caller's
    let (a, b) = unsafe { (_mm256_loadu_pd(p), _mm256_loadu_pd(p.add(4))) };
    (_mm256_unpacklo_pd(a, b), _mm256_unpackhi_pd(a, b))
}
/// The inverse of `load4`.
///
/// # Safety
/// `p` points to room for eight f64.
#[inline]
#[target_feature(enable = "avx2,fma")]
unsafe fn store4(lo: __m256d, hi: __m256d, p: *mut f64) {
    // SAFETY: the caller's
    unsafe {
        _mm256_storeu_pd(p, _mm256_unpacklo_pd(lo, hi));
        _mm256_storeu_pd(p.add(4), _mm256_unpackhi_pd(lo, hi));
    }
}

/// Envelopes i..i + 4 of `c` as `load4` gives them: past the column's end, its rest and zeros.
#[inline]
#[target_feature(enable = "avx2,fma")]
fn block4(c: &[Envelope], i: usize) -> (__m256d, __m256d) {
    if c.len() - i >= 4 {
        // SAFETY: an Envelope is two f64 (repr(C)); elements i..i + 4 exist
        unsafe { load4((c.as_ptr() as *const f64).add(2 * i)) }
    } else {
        // SAFETY: eight f64
        unsafe { load4(rest::<Envelope, 8>(c, i).as_ptr()) }
    }
}

/// (lo, hi) as envelopes i..min(i + 4, n) of the n that `po` has room for.
///
/// # Safety
/// `po` points to room for n envelopes, and i < n.
#[inline]
#[target_feature(enable = "avx2,fma")]
unsafe fn store_block4(po: *mut f64, n: usize, i: usize, lo: __m256d, hi: __m256d) {
    let mut r = [0.0; 8];
    // SAFETY: eight f64 in r; the caller's for po, i + min(n − i, 4) ≤ n
    unsafe {
        store4(lo, hi, r.as_mut_ptr());
        std::ptr::copy_nonoverlapping(r.as_ptr(), po.add(2 * i), 2 * (n - i).min(4));
    }
}

/// `$f` on four envelopes of each column at a time; each block is entered rounding to nearest,
/// and left rounding down (`$f` changes the mode), and the mode is restored after each.
macro_rules! envelope_columns {
    ($name:ident($($a:ident),+) = $f:ident) => {
        #[inline(never)]
        #[target_feature(enable = "avx2,fma")]
        fn $name($($a: &[Envelope]),+) -> Vec<Envelope> {
            let n = crate::lanes::common_len(&[$($a.len()),+]);
            let mut out: Vec<Envelope> = Vec::with_capacity(n);
            let po = out.as_mut_ptr() as *mut f64;
            let modes = Modes::new();
            let mut i = 0;
            while i < n {
                $(let $a = block4($a, i);)+
                let (lo, hi) = $f($($a.0, $a.1,)+ &modes);
                modes.restore();
                // SAFETY: out has room for n envelopes, and i < n
                unsafe { store_block4(po, n, i, lo, hi) };
                i += 4;
            }
            // SAFETY: every element below n was written above
            unsafe { out.set_len(n) };
            out
        }
    };
}
crate::dispatch::ends_kernels!();

/// `Envelope::reassociated_product`'s chain (`chain_mul`, `chain_div` and `product_chain_end`,
/// their operations in their order) on four lanes at a time, as avx512/ends8.rs folds it.
#[inline(never)]
#[target_feature(enable = "avx2,fma")]
fn product_chain(factors: &[&[Envelope]], inverse: &[bool], rho: f64, ops: f64) -> Vec<Envelope> {
    let n = crate::lanes::common_len(&factors.iter().map(|f| f.len()).collect::<Vec<_>>());
    let mut out: Vec<Envelope> = Vec::with_capacity(n);
    let po = out.as_mut_ptr() as *mut f64;
    let (zero, one) = (_mm256_setzero_pd(), _mm256_set1_pd(1.0));
    let tiny = _mm256_set1_pd(f32::MIN_POSITIVE as f64);
    let inf = _mm256_set1_pd(f64::INFINITY);
    let modes = Modes::new();
    let mut i = 0;
    while i < n {
        let (mut p0, mut p1, mut smallest, mut largest) = (one, one, one, one);
        // Where every factor of the block is ≥ 0 (as most of a BRDF's are), a product's corners
        // are its ends' products: p0 · l and p1 · h, the least and greatest magnitudes l and h.
        // The same values as the corners' picks (a zero's sign aside, which the end makes +0).
        let nonnegative_block = factors
            .iter()
            .all(|f| _mm256_movemask_pd(nonnegative(block4(f, i).0)) == 0b1111);
        for (f, &inv) in factors.iter().zip(inverse) {
            let (lo, hi) = block4(f, i);
            if nonnegative_block && !inv {
                let l = pick(lt(lo, tiny), zero, lo);
                (p0, p1) = (mul_pd(p0, l), mul_pd(p1, hi));
                smallest = mul_pd(smallest, least(l, one));
                largest = mul_pd(largest, greatest(hi, one));
                continue;
            }
            let (l, h, near, far) = factor(lo, hi);
            if inv {
                let q = div_pd(largest, least(near, one));
                let ((xl, lo_by), (xh, hi_by)) = quotient_corners4(p0, p1, l, h);
                (p0, p1) = (div_pd(xl, lo_by), div_pd(xh, hi_by));
                smallest = div_pd(smallest, greatest(far, one));
                largest = pick(unbounded_divisor(near, far), inf, q);
            } else {
                let (pl, ph) = (nonnegative(p0), nonnegative(p1));
                let l0 = mul_pd(p0, pick(pl, l, h));
                let l1 = mul_pd(p1, pick(ph, l, h));
                let h0 = mul_pd(p0, pick(pl, h, l));
                let h1 = mul_pd(p1, pick(ph, h, l));
                (p0, p1) = (least(l0, l1), greatest(h0, h1));
                smallest = mul_pd(smallest, least(near, one));
                largest = mul_pd(largest, greatest(far, one));
            }
        }
        // product_chain_end
        let mag = greatest(magnitude(p0), magnitude(p1));
        let subnormal = lt(smallest, tiny);
        let absolute = pick(
            _mm256_and_pd(subnormal, lt(zero, mag)),
            mul_pd(_mm256_set1_pd(ops * 2f64.powi(-147)), largest),
            zero,
        );
        let widen = mul_pd(_mm256_set1_pd(rho), mag);
        let lo = sub_pd(sub_pd(p0, widen), absolute);
        let hi = add_pd(add_pd(p1, widen), absolute);
        let lo = pick(subnormal, least(lo, zero), lo);
        let hi = pick(subnormal, greatest(hi, zero), hi);
        let lo = pick(nonnegative(p0), greatest(lo, zero), lo);
        let hi = pick(_mm256_cmp_pd::<_CMP_LE_OQ>(p1, zero), least(hi, zero), hi);
        // Envelope::round(.., Exact), unless the greatest partial product may overflow
        let unbounded = _mm256_cmp_pd::<_CMP_NLE_UQ>(largest, _mm256_set1_pd(f32::MAX as f64));
        modes.down();
        let (lo, hi) = rounded_exact(lo, hi, unbounded);
        modes.restore();
        // SAFETY: out has room for n envelopes, and i < n
        unsafe { store_block4(po, n, i, lo, hi) };
        i += 4;
    }
    // SAFETY: every element below n was written above
    unsafe { out.set_len(n) };
    out
}

/// `Envelope::reassociated_product`'s envelope, on a CPU that runs AVX2 and FMA (the caller
/// checks).
pub fn envelope_product_chain(
    factors: &[&[Envelope]],
    inverse: &[bool],
    rho: f64,
    ops: f64,
) -> Vec<Envelope> {
    // SAFETY: the caller checked for AVX2 and FMA
    unsafe { product_chain(factors, inverse, rho, ops) }
}
