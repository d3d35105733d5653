//! The bakes of image based lighting, one texel at a time: the twin of shaders/ibl_bake.wgsl.
//! The split sum (Karis 2013; Frostbite section 4.9.2) pre-integrates, for ⟨n·v⟩ = μ and α = r²,
//! DFG1 = ∫ (1 − Fc) V D ⟨n·l⟩ dl and DFG2 = ∫ Fc V D ⟨n·l⟩ dl, Fc = (1 − ⟨l·h⟩)⁵, and the
//! Burley albedo ∫ Fd ⟨n·l⟩ dl, here as quadratures over the Hammersley set.
#![allow(non_snake_case)]

use crate::brdf::{Fd_Burley, V_SmithGGXCorrelated};
use crate::real::Real;
use crate::sampling::{circle_point, hammersley};
use crate::vec3::{dot, Vec3};
use std::f64::consts::PI;

/// A GGX half vector for the point (ξ, y), and the weight of its azimuth. GGX's ⟨n·h⟩ has
/// pdf D ⟨n·h⟩, whose cumulative distribution inverts to tan²θ = α² ξ / (1 − ξ) (Walter et al.
/// 2007, eq. 35): cos²θ = (1 − ξ)/(1 + (α² − 1) ξ) and sin²θ = α² ξ/(1 + (α² − 1) ξ). The
/// azimuth φ(y) of circle_point has density (dφ/dy)⁻¹: the weight (dφ/dy)/2π makes it uniform.
pub fn ggx_half_vector<R: Real>(u: (R, R), a: R) -> (Vec3<R>, R) {
    let (xi, y) = u;
    let denominator = R::one() + (a.sqr() - R::one()) * xi;
    let cos_theta = ((R::one() - xi) / denominator).sqrt();
    let sin_theta = (a.sqr() * xi / denominator).sqrt();
    let phi = circle_point(y);
    let h = Vec3::new(sin_theta * phi.x, sin_theta * phi.y, cos_theta);
    (h, phi.z / R::c(2.0 * PI))
}

/// A direction of pdf ⟨n·l⟩/π (Malley's method: a uniform point of the unit disk, sin²θ = ξ,
/// lifted to the hemisphere), and the weight of its azimuth.
pub fn cosine_direction<R: Real>(u: (R, R)) -> (Vec3<R>, R) {
    let (xi, y) = u;
    let phi = circle_point(y);
    let s = xi.sqrt();
    let l = Vec3::new(s * phi.x, s * phi.y, (R::one() - xi).sqrt());
    (l, phi.z / R::c(2.0 * PI))
}

/// (DFG1, DFG2, Burley albedo) at ⟨n·v⟩ = NoV. With l the mirror of v about a GGX half vector,
/// pdf(l) = D ⟨n·h⟩ / (4 ⟨v·h⟩), so each specular sample is V D ⟨n·l⟩ / pdf = 4 V ⟨n·l⟩ ⟨v·h⟩ / ⟨n·h⟩,
/// counted where l and h are above the surface; each diffuse sample of pdf ⟨n·l⟩/π is π Fd, with
/// ⟨l·h⟩ = cos(½∠(v, l)) = √((1 + ⟨v·l⟩)/2). Normalized by the sum of the azimuth weights (a
/// ratio estimator): exact in φ for integrands that do not depend on it.
pub fn dfg_integrals<R: Real>(NoV: R, perceptual_roughness: R, sample_count: R) -> Vec3<R> {
    let a = perceptual_roughness.sqr();
    let v = Vec3::new((R::one() - NoV.sqr()).max(R::zero()).sqrt(), R::zero(), NoV);
    let n = sample_count.hi() as u32;
    let mut dfg = Vec3::new(R::zero(), R::zero(), R::zero());
    let mut weight_sum = R::zero();
    for i in 0..n {
        let u = hammersley::<R>(i, n);
        let (h, w) = ggx_half_vector(u, a);
        weight_sum = weight_sum + w;
        let VoH = dot(v, h);
        let NoL = R::c(2.0) * VoH * h.z - NoV;
        let above = NoL.gt(R::zero()).and(VoH.gt(R::zero()));
        let specular = R::c(4.0) * V_SmithGGXCorrelated(NoV, NoL, a) * NoL * VoH / h.z * w;
        let Fc = (R::one() - VoH).pow5();
        dfg.x = dfg.x + R::select(above, (R::one() - Fc) * specular, R::zero());
        dfg.y = dfg.y + R::select(above, Fc * specular, R::zero());
        let (l, w) = cosine_direction(u);
        let LoH = ((R::one() + dot(v, l)) / R::c(2.0)).sqrt();
        dfg.z = dfg.z + R::c(PI) * Fd_Burley(NoV, l.z, LoH, perceptual_roughness) * w;
    }
    dfg.scale(R::one() / weight_sum)
}
