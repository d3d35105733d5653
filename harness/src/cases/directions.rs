//! Directions from angles: sines and cosines computed inline, unit vectors at polar angles, and
//! orthonormal frames. In f64; what a kernel reads is rounded once to f32.

/// (sin x, cos x) in f64, within 1.5 ulp for |x| ≤ 10⁵ (libm's beyond). Inlined, with no call
/// into libm and no rounding-mode save and restore, a case's geometry overlaps its angles' work:
/// the geometry of a batch took a third of its time in libm's sincos (perf, brdf_standard).
/// Plain multiplications and additions (no FMA, which the baseline x86-64 target lacks and
/// would call libm for), so the cases are the same on every machine.
///
/// x = k·π/2 + r with |r| ≤ π/4, by Cody and Waite's reduction: π/2 in three parts, the first two
/// of 33 bits so that k times each is exact (|k| < 2²⁰), and x − k·P1 exact by Sterbenz's lemma;
/// what is left of π/2 after the three, about 1e-37, is far below an ulp of any r. Then Taylor
/// series in r, summed by Horner's rule in r⁴ on alternate coefficients: through r¹⁷ for sin
/// (the next term, (π/4)¹⁹/19! ≈ 8e-20, is below 0.001 ulp) and r¹⁸ for cos (3e-21). The
/// leading terms r and 1 are exact and the rest at most a third of the result, so the sums add
/// a rounding of the result's and a fraction of one of r's.
#[inline(always)]
pub fn sin_cos(x: f64) -> (f64, f64) {
    // π/2 = P1 + P2 + P3 (P1, P2 of 33 significant bits; P3 the rest, rounded)
    const P1: f64 = 1.570_796_326_734_125_6;
    const P2: f64 = 6.077_100_506_303_966e-11;
    const P3: f64 = 2.022_266_248_795_950_6e-21;
    if x.is_nan() || x.abs() > 1e5 {
        return (x.sin(), x.cos());
    }
    // nearest integer by the 1.5·2⁵² trick (|x·2/π| < 2⁵¹): f64::round is a libm call here
    const ROUND: f64 = 6_755_399_441_055_744.0;
    let k = (x * std::f64::consts::FRAC_2_PI + ROUND) - ROUND;
    let r = ((x - k * P1) - k * P2) - k * P3;
    let r2 = r * r;
    // 1/n! for the odd (sin) and even (cos) terms, highest first
    const SIN: [f64; 8] = [
        1.0 / 355_687_428_096_000.0,
        -1.0 / 1_307_674_368_000.0,
        1.0 / 6_227_020_800.0,
        -1.0 / 39_916_800.0,
        1.0 / 362_880.0,
        -1.0 / 5_040.0,
        1.0 / 120.0,
        -1.0 / 6.0,
    ];
    const COS: [f64; 9] = [
        1.0 / 6_402_373_705_728_000.0,
        -1.0 / 20_922_789_888_000.0,
        1.0 / 87_178_291_200.0,
        -1.0 / 479_001_600.0,
        1.0 / 3_628_800.0,
        -1.0 / 40_320.0,
        1.0 / 720.0,
        -1.0 / 24.0,
        1.0 / 2.0,
    ];
    let r4 = r2 * r2;
    // Horner's rule in r⁴ on alternate coefficients: two chains half as long, for the latency
    let split = |c: &[f64]| {
        let (mut a, mut b) = (0.0, 0.0);
        for (i, &c) in c.iter().enumerate() {
            if i % 2 == 0 {
                a = a * r4 + c;
            } else {
                b = b * r4 + c;
            }
        }
        (a, b)
    };
    // SIN has 8 coefficients (c0 r¹⁴ + … + c7): a holds c0, c2, … (r² times the b terms' powers)
    let (a, b) = split(&SIN);
    let ps = a * r2 + b;
    // COS has 9 (c0 r¹⁶ + … + c8): a holds c0, c2, …, c8 (the even powers of r⁴), b the rest
    let (a, b) = split(&COS);
    let pc = b * r2 + a;
    let sin_r = r + (r * r2) * ps;
    let cos_r = 1.0 - r2 * pc;
    // the quadrant: x = k·π/2 + r turns (sin r, cos r) by k quarter turns
    match (k as i64).rem_euclid(4) {
        0 => (sin_r, cos_r),
        1 => (cos_r, -sin_r),
        2 => (-sin_r, -cos_r),
        _ => (-cos_r, sin_r),
    }
}

/// A unit vector at polar angle θ from +z and azimuth φ.
pub(super) fn polar_dir(theta: f64, phi: f64) -> [f64; 3] {
    let ((st, ct), (sp, cp)) = (sin_cos(theta), sin_cos(phi));
    [st * cp, st * sp, ct]
}

/// Two unit vectors completing w to an orthonormal frame (Frisvad's construction, made safe at
/// w = −z by Duff et al. 2017).
pub fn frame(w: [f64; 3]) -> ([f64; 3], [f64; 3]) {
    let s = 1f64.copysign(w[2]);
    let a = -1.0 / (s + w[2]);
    let b = w[0] * w[1] * a;
    (
        [1.0 + s * w[0] * w[0] * a, s * b, -s * w[0]],
        [b, s + w[1] * w[1] * a, -w[1]],
    )
}

/// a cos t + b sin t.
pub(super) fn rotate(a: [f64; 3], b: [f64; 3], t: f64) -> [f64; 3] {
    let (s, c) = sin_cos(t);
    [
        a[0] * c + b[0] * s,
        a[1] * c + b[1] * s,
        a[2] * c + b[2] * s,
    ]
}

#[cfg(test)]
mod tests {
    use super::*;
    use cpu_ref::truth::sampling::Rng;
    use std::f64::consts::{FRAC_PI_2, PI};

    /// sin_cos against libm: within its own 1.5 ulp (sin_cos's derivation) and libm's 1 (glibc's
    /// documented bound, cpu_ref's out_k), on a million angles over the cases' range and beyond,
    /// and at the multiples of π/2, where the reduction leaves the least of x.
    #[test]
    fn sin_cos_is_libms_within_their_two_errors() {
        let ulp = |y: f64| {
            let b = y.abs().to_bits();
            f64::from_bits(b + 1) - f64::from_bits(b)
        };
        let mut rng = Rng::new(5);
        let mut xs: Vec<f64> = (0..1_000_000)
            .map(|_| 40.0 * rng.uniform() - 20.0)
            .collect();
        for k in -12..=12 {
            let x = k as f64 * FRAC_PI_2;
            xs.extend([x, next_up(x), next_down(x)]);
        }
        xs.extend([0.0, -0.0, 1e-300, 1e-8, PI, 2.0 * PI, 99_999.0]);
        for &x in &xs {
            let (s, c) = sin_cos(x);
            let (es, ec) = (
                (s - x.sin()).abs() / ulp(x.sin()),
                (c - x.cos()).abs() / ulp(x.cos()),
            );
            assert!(
                es <= 2.5 && ec <= 2.5,
                "x = {x:e}: sin off by {es} ulp, cos by {ec}"
            );
        }
        // beyond the reduction's range it is libm's
        for x in [1e6, -3e7, 1e300] {
            assert_eq!(sin_cos(x), (x.sin(), x.cos()));
        }
    }

    fn next_up(x: f64) -> f64 {
        if x == 0.0 {
            return f64::from_bits(1);
        }
        f64::from_bits(if x > 0.0 {
            x.to_bits() + 1
        } else {
            x.to_bits() - 1
        })
    }
    fn next_down(x: f64) -> f64 {
        -next_up(-x)
    }
}
