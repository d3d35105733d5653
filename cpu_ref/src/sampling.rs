//! Deterministic sample points and the maps that turn them into directions: the twin of
//! shaders/sampling.wgsl. The maps are the shader's own (an estimate depends on where its points
//! fall); what they mean is derived here.

use wgsl_cpu::vec3::Vec3;
use wgsl_cpu::Real;

/// t1 ⟂ w with (t1, w × t1, w) right-handed and orthonormal (Duff et al. 2017, listing 3).
pub fn orthonormal_tangent<R: Real>(w: Vec3<R>) -> Vec3<R> {
    let s = R::select(w.z.ge(R::zero()), R::one(), -R::one());
    let a = -R::one() / (s + w.z);
    Vec3::new(R::one() + s * w.x.sqr() * a, s * w.x * w.y * a, -s * w.x)
}

/// (cos θ, sin θ, dθ/dy) for y ∈ [0, 1): with s = tan(θ/2), cos θ = (1 − s²)/(1 + s²) and
/// sin θ = 2s/(1 + s²); s = 4y − 1 covers θ ∈ [−π/2, π/2), and s = 3 − 4y with cos θ negated the
/// rest. dθ = 2 ds/(1 + s²) and |ds/dy| = 4.
pub fn circle_point<R: Real>(y: R) -> Vec3<R> {
    let left = y.ge(R::c(0.5));
    let s = R::select(left, R::c(3.0) - R::c(4.0) * y, R::c(4.0) * y - R::one());
    let q = R::one() + s.sqr();
    let c = (R::one() - s.sqr()) / q;
    Vec3::new(R::select(left, -c, c), R::c(2.0) * s / q, R::c(8.0) / q)
}

/// The i-th of n Hammersley points ((i + ½)/n, Φ₂(i)), Φ₂ the base-2 radical inverse
/// (Hammersley 1960), its first 24 binary digits: Φ₂(i) = Σ bₖ 2⁻ᵏ⁻¹ for i = Σ bₖ 2ᵏ.
pub fn hammersley<R: Real>(i: u32, n: u32) -> (R, R) {
    let digits = (0..24).fold(0.0, |phi, k| {
        phi + ((i >> k) & 1) as f64 * 0.5f64.powi(k + 1)
    });
    ((R::c(i as f64) + R::c(0.5)) / R::c(n as f64), R::c(digits))
}
