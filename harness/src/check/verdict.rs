//! Per-case verdicts (docs/DESIGN.md, "The verdict").

use serde::Serialize;
use wgsl_cpu::rounding::ulp_f32;
use wgsl_cpu::{Envelope, Interval};

/// The four verdicts of one case, over all result components.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct Verdict {
    /// Inside the kernel's documented (stable) domain: stability is judged.
    pub in_domain: bool,
    /// Conformance and correctness could be judged: inside the domain always (an indeterminate
    /// envelope there fails), outside it only where the envelope and both intervals are determinate.
    pub judged: bool,
    /// The GPU value is finite and inside the f32 envelope of the WGSL.
    pub conformance: bool,
    /// The WGSL's mathematics (tight interval) overlaps the reference's.
    pub correctness: bool,
    /// The envelope is determinate and within the kernel's budget.
    pub stability: bool,
    pub indeterminate: bool,
    pub nonfinite: bool,
    /// ULP distance of the GPU value from the reference's f64 value (the worst component).
    pub ulp: f64,
    /// Relative width of the envelope (the worst component).
    pub width: f64,
}

impl Verdict {
    pub fn pass(&self) -> bool {
        (!self.judged || (self.conformance && self.correctness))
            && (!self.in_domain || self.stability)
    }
    /// 2: the GPU or the mathematics is wrong; 1: unstable only; 0: passes.
    pub fn severity(&self) -> u8 {
        if self.judged && !(self.conformance && self.correctness) {
            2
        } else if self.in_domain && !self.stability {
            1
        } else {
            0
        }
    }
    /// Whether this verdict is worse than `o`: more severe, then a larger ULP error.
    pub fn worse_than(&self, o: &Verdict) -> bool {
        self.severity() > o.severity() || (self.severity() == o.severity() && self.ulp > o.ulp)
    }
}

/// The absolute width below which an envelope cannot change a stored pixel: the spacing of f16's
/// subnormals, 2⁻²⁴, at an exposure where 1.0 is scene white (an HDR target stores f16).
pub const F16_SUBNORMAL_SPACING: f64 = 1.0 / 16_777_216.0;

/// Width of an envelope relative to its magnitude: 0 for a single value, ∞ when indeterminate.
/// An envelope narrower than [`F16_SUBNORMAL_SPACING`] at the exposure that maps `white` to 1.0
/// counts as 0: f16 cannot tell its ends apart. (`white` is the kernel's scene white for the case:
/// 1 for a BRDF, a light's own brightness for a light.) `magnitude` is a floor under the
/// envelope's own size: a direction's length, so that its components' widths count as angles.
pub fn relative_width(e: Envelope, white: f64, magnitude: f64) -> f64 {
    if !(e.lo.is_finite() && e.hi.is_finite()) {
        return f64::INFINITY;
    }
    if e.hi - e.lo <= F16_SUBNORMAL_SPACING * white {
        return 0.0;
    }
    (e.hi - e.lo) / e.lo.abs().max(e.hi.abs()).max(magnitude)
}

/// The verdicts of one case. Outside the kernel's documented domain stability is not judged, and
/// a case whose envelope or intervals are indeterminate there is not judged at all.
#[allow(clippy::too_many_arguments)]
pub fn judge(
    gpu: &[f32],
    envelope: &[Envelope],
    math: &[Interval],
    reference: &[Interval],
    reference_value: &[f64],
    budget: f64,
    in_domain: bool,
    white: f64,
    relative_to_length: bool,
) -> Verdict {
    let magnitude = if relative_to_length {
        let sqr = |e: &Envelope| e.lo.abs().max(e.hi.abs()).powi(2);
        envelope.iter().map(sqr).sum::<f64>().sqrt()
    } else {
        0.0
    };
    // One pass over the components; `&` and `|` on bools rather than `&&` and `||`: every
    // operand is cheap and defined, and a branch per test cost more than the tests (a case's
    // components are judged a million times a second per core).
    let finite = |lo: f64, hi: f64| lo.is_finite() & hi.is_finite();
    let mut determinate = true;
    let mut v = Verdict {
        in_domain,
        judged: true,
        conformance: true,
        correctness: true,
        stability: true,
        indeterminate: false,
        nonfinite: false,
        ulp: 0.0,
        width: 0.0,
    };
    let components = gpu.iter().zip(envelope).zip(math).zip(reference);
    for ((((&g, &e), &m), &r), &exact) in components.zip(reference_value) {
        let g = g as f64;
        let (e_finite, m_finite, r_finite) =
            (finite(e.lo, e.hi), finite(m.lo, m.hi), finite(r.lo, r.hi));
        determinate &= e_finite & m_finite & r_finite;
        v.indeterminate |= !e_finite;
        v.nonfinite |= !g.is_finite();
        v.conformance &= g.is_finite() & e_finite & (e.lo <= g) & (g <= e.hi);
        v.correctness &= m_finite & r_finite & (m.lo <= r.hi) & (r.lo <= m.hi);
        let w = relative_width(e, white, magnitude);
        v.width = v.width.max(w);
        // (an indeterminate envelope's width is ∞)
        v.stability &= w <= budget;
        let ulp = if g.is_finite() & exact.is_finite() {
            (g - exact).abs() / ulp_f32(exact)
        } else {
            f64::INFINITY
        };
        v.ulp = v.ulp.max(ulp);
    }
    v.judged = in_domain | determinate;
    v
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Each verdict of `judge` on a two-component case, one component at a time made to fail it:
    /// the GPU value outside the envelope, the WGSL's interval apart from the reference's, an
    /// envelope wider than the budget, an indeterminate envelope (judged only in the domain), a
    /// non-finite GPU value; and the ULP error and width of the worst component.
    #[test]
    fn judge_fails_each_verdict_on_its_own_cause() {
        let env = |lo: f64, hi: f64| Envelope { lo, hi };
        let iv = |lo: f64, hi: f64| Interval { lo, hi };
        let ulp = ulp_f32(1.0);
        // component 0 always passes; component 1 is changed below
        let good = (
            1.0f32,
            env(1.0 - ulp, 1.0 + ulp),
            iv(1.0, 1.0),
            iv(1.0, 1.0),
            1.0,
        );
        let run = |c1: (f32, Envelope, Interval, Interval, f64), in_domain: bool| {
            let g = [good.0, c1.0];
            let e = [good.1, c1.1];
            let (m, r, x) = ([good.2, c1.2], [good.3, c1.3], [good.4, c1.4]);
            judge(&g, &e, &m, &r, &x, 1e-3, in_domain, 1.0, false)
        };
        let v = run(good, true);
        assert!(v.pass() && v.judged && !v.indeterminate && !v.nonfinite);
        assert_eq!((v.ulp, v.width), (0.0, 2.0 * ulp / (1.0 + ulp)));
        // the GPU one ULP above the envelope: conformance fails, and the error is one ULP
        let above = 1.0 + 2.0 * ulp;
        let v = run((above as f32, good.1, good.2, good.3, good.4), true);
        assert!(!v.conformance && v.correctness && v.stability && !v.pass());
        assert_eq!(v.ulp, 2.0);
        // the mathematics apart from the reference, above it and below it
        for m in [iv(1.1, 1.2), iv(0.8, 0.9)] {
            let v = run((1.0, good.1, m, good.3, 1.0), true);
            assert!(v.conformance && !v.correctness && v.stability);
        }
        // an envelope wider than the budget
        let v = run((1.0, env(0.99, 1.01), good.2, good.3, 1.0), true);
        assert!(v.conformance && v.correctness && !v.stability);
        assert!((v.width - 0.02 / 1.01).abs() < 1e-15);
        // outside the domain stability is not asked
        assert!(run((1.0, env(0.99, 1.01), good.2, good.3, 1.0), false).pass());
        // an indeterminate envelope: judged (and failed) inside the domain, not judged outside
        let nan = (
            1.0,
            env(f64::NEG_INFINITY, f64::INFINITY),
            good.2,
            good.3,
            1.0,
        );
        let v = run(nan, true);
        assert!(v.judged && v.indeterminate && !v.conformance && !v.stability);
        let v = run(nan, false);
        assert!(!v.judged && v.indeterminate && v.pass());
        // an indeterminate reference alone also leaves a case outside the domain unjudged
        let v = run((1.0, good.1, good.2, iv(f64::NAN, 1.0), 1.0), false);
        assert!(!v.judged && !v.indeterminate);
        // a non-finite GPU value
        let v = run((f32::NAN, good.1, good.2, good.3, good.4), true);
        assert!(v.nonfinite && !v.conformance && v.ulp.is_infinite());
    }
}
