//! Deterministic quadrature with a refinement error estimate.

/// Gauss–Legendre nodes and weights on [0, 1] (Newton iteration on P_n; Golub–Welsch would do too).
pub fn gauss_legendre_01(n: usize) -> Vec<(f64, f64)> {
    let mut out = Vec::with_capacity(n);
    for i in 0..n {
        // Tricomi's initial guess for the i-th root of P_n.
        let mut x = (std::f64::consts::PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
        let mut dp = 0.0;
        for _ in 0..100 {
            let (mut p0, mut p1) = (1.0, x);
            for k in 2..=n {
                let p2 = ((2 * k - 1) as f64 * x * p1 - (k - 1) as f64 * p0) / k as f64;
                p0 = p1;
                p1 = p2;
            }
            // P_n(x) = p1, P_{n-1}(x) = p0
            dp = n as f64 * (x * p1 - p0) / (x * x - 1.0);
            let dx = p1 / dp;
            x -= dx;
            if dx.abs() < 1e-15 {
                break;
            }
        }
        let w = 2.0 / ((1.0 - x * x) * dp * dp);
        out.push((0.5 * (1.0 - x), 0.5 * w));
    }
    out
}

/// An integral with its error estimate.
#[derive(Clone, Copy, Debug)]
pub struct Estimate {
    pub value: f64,
    /// |I(2n) − I(n)| + |I(n) − I(n/2)|: the refinement differences over two levels, an upper
    /// estimate of the error of I(2n) for a rule that converges. (One level alone can agree by
    /// chance: on an integrand with a kink, as the specular lobe's at the horizon, I(192) and
    /// I(96) met within 1.5e-7 while both were 1.8e-6 off.)
    pub error: f64,
}

/// ∫∫ f(u, w) du dw over [0, 1]², Gauss–Legendre in u and the periodic trapezoid rule in w (which
/// converges geometrically for smooth periodic integrands), at n/2, n and 2n nodes per axis.
pub fn integrate_unit_square(n: usize, f: impl Fn(f64, f64) -> f64) -> Estimate {
    let rule = |n: usize| {
        let gl = gauss_legendre_01(n);
        let mut s = 0.0;
        for &(u, wu) in &gl {
            for j in 0..n {
                let w = (j as f64 + 0.5) / n as f64;
                s += wu * f(u, w) / n as f64;
            }
        }
        s
    };
    let (coarsest, coarse, fine) = (rule((n / 2).max(1)), rule(n), rule(2 * n));
    Estimate {
        value: fine,
        error: (fine - coarse).abs() + (coarse - coarsest).abs(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gauss_legendre_integrates_polynomials_exactly() {
        let gl = gauss_legendre_01(8);
        let s: f64 = gl.iter().map(|&(x, w)| w * x.powi(15)).sum();
        assert!((s - 1.0 / 16.0).abs() < 1e-14, "{s}");
    }
}
