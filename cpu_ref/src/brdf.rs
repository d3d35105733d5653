//! The standard model, from the mathematics of Frostbite section 3 (Lagarde & de Rousiers 2014) and
//! the papers it cites: the twin of shaders/brdf.wgsl, same names, same parameters, written from
//! the formulas rather than from the shader's arithmetic.
#![allow(non_snake_case)]

use std::f64::consts::PI;
use wgsl_cpu::vec3::{cross, dot, Vec3};
use wgsl_cpu::Real;

/// The perceptual-roughness floor of `brdf_standard` (shaders/common.wgsl says why).
pub const MIN_PERCEPTUAL_ROUGHNESS: f64 = 0.045;

/// GGX distribution (Walter et al. 2007, eq. 33): D = α² / (π (sin²θ + α² cos²θ)²).
pub fn D_GGX<R: Real>(NoH: R, a: R) -> R {
    let cos2 = NoH * NoH;
    let sin2 = R::one() - cos2;
    let d = sin2 + a * a * cos2;
    a * a / (R::c(PI) * d * d)
}

/// GGX with sin²θ given as |n × h|² (Lagrange's identity), as Filament evaluates it.
pub fn D_GGX_Lagrange<R: Real>(NoH: R, NxH: Vec3<R>, a: R) -> R {
    let sin2 = dot(NxH, NxH);
    let d = sin2 + a * a * NoH * NoH;
    a * a / (R::c(PI) * d * d)
}

/// Height-correlated Smith G2 = 1 / (1 + Λ(v) + Λ(l)), Λ(μ) = (√(1 + α² tan²θ) − 1) / 2
/// (Heitz 2014, eq. 99), divided by 4 μv μl. Multiplying through by μv μl:
/// V = 1 / (2 (μl √(μv² + α²(1 − μv²)) + μv √(μl² + α²(1 − μl²)))).
pub fn V_SmithGGXCorrelated<R: Real>(NoV: R, NoL: R, a: R) -> R {
    let a2 = a * a;
    let lambda_v = (NoV * NoV + a2 * (R::one() - NoV * NoV)).sqrt();
    let lambda_l = (NoL * NoL + a2 * (R::one() - NoL * NoL)).sqrt();
    R::one() / (R::c(2.0) * (NoL * lambda_v + NoV * lambda_l))
}

/// Hammon's approximation (GDC 2017): each square root replaced by its linear interpolation
/// between μ (at α = 0) and 1 (at α = 1).
pub fn V_SmithGGXCorrelatedFast<R: Real>(NoV: R, NoL: R, a: R) -> R {
    let lv = NoV + (R::one() - NoV) * a;
    let ll = NoL + (R::one() - NoL) * a;
    R::one() / (R::c(2.0) * (NoL * lv + NoV * ll))
}

/// Schlick's Fresnel as a blend: F = f0 (1 − Fc) + f90 Fc, Fc = (1 − u)⁵.
pub fn F_Schlick<R: Real>(f0: Vec3<R>, f90: R, u: R) -> Vec3<R> {
    let fc = (R::one() - u).pow5();
    f0.map(|c| c * (R::one() - fc) + f90 * fc)
}

/// Hoffman's F82-tint (Hoffman 2019, "Fresnel Equations Considered Harmful"): F(μ) = S(μ) −
/// a μ (1 − μ)⁶ with Schlick's S (f90 = 1) and a chosen so that F(μ̄) = tint · S(μ̄) at μ̄ = 1/7:
/// a = S(μ̄) (1 − tint) / (μ̄ (1 − μ̄)⁶).
pub fn F_Schlick_F82<R: Real>(f0: Vec3<R>, f82_tint: Vec3<R>, u: R) -> Vec3<R> {
    let mu_bar = R::one() / R::c(7.0);
    let schlick = |f0: R, mu: R| f0 + (R::one() - f0) * (R::one() - mu).pow5();
    let bar = (R::one() - mu_bar).pow5() * (R::one() - mu_bar);
    let channel = |f0: R, tint: R| {
        let a = schlick(f0, mu_bar) * (R::one() - tint) / (mu_bar * bar);
        let w = (R::one() - u).pow5() * (R::one() - u);
        schlick(f0, u) - a * u * w
    };
    Vec3::new(
        channel(f0.x, f82_tint.x),
        channel(f0.y, f82_tint.y),
        channel(f0.z, f82_tint.z),
    )
}

/// The same with the power written as pow(1 − u, 5).
pub fn F_Schlick_pow<R: Real>(f0: Vec3<R>, f90: R, u: R) -> Vec3<R> {
    let fc = (R::one() - u).pow(R::c(5.0));
    f0.map(|c| c * (R::one() - fc) + f90 * fc)
}

/// Lambert: ρ/π for ρ = 1.
pub fn Fd_Lambert<R: Real>() -> R {
    R::one() / R::c(PI)
}

/// Burley's diffuse with Frostbite's renormalization (listing 1): F_D90 = 0.5 r + 2 r ⟨l·h⟩²,
/// scaled by lerp(1, 1/1.51, r), for albedo 1.
pub fn Fd_Burley<R: Real>(NoV: R, NoL: R, LoH: R, perceptual_roughness: R) -> R {
    let r = perceptual_roughness;
    let fd90 = R::c(0.5) * r + R::c(2.0) * r * LoH * LoH;
    let s = |u: R| R::one() + (fd90 - R::one()) * (R::one() - u).pow5();
    let energy_factor = R::one() - r * R::c(1.0 - 1.0 / 1.51);
    s(NoL) * s(NoV) * energy_factor / R::c(PI)
}

/// Burley's diffuse as Disney published it (Burley 2012, §5.3): F_D90 = 0.5 + 2 r ⟨l·h⟩², the
/// scatter terms 1 + (F_D90 − 1)(1 − cos θ)⁵ of light and view, for albedo 1, not renormalized.
pub fn Fd_Disney<R: Real>(NoV: R, NoL: R, LoH: R, perceptual_roughness: R) -> R {
    let fd90 = R::c(0.5) + R::c(2.0) * perceptual_roughness * LoH * LoH;
    let s = |u: R| R::one() + (fd90 - R::one()) * (R::one() - u).pow5();
    s(NoL) * s(NoV) / R::c(PI)
}

/// f0 = 0.16 · reflectance² (Frostbite 3.2.1).
pub fn f0_from_reflectance<R: Real>(reflectance: R) -> R {
    R::c(0.16) * reflectance.sqr()
}

/// f0 = ((n − 1)/(n + 1))² at normal incidence against air (Fresnel's equations at θ = 0).
pub fn f0_from_ior<R: Real>(ior: R) -> R {
    ((ior - R::one()) / (ior + R::one())).sqr()
}

/// f90 = saturate(50 · (0.33 f0.r + 0.33 f0.g + 0.33 f0.b)).
pub fn f90_micro_occlusion<R: Real>(f0: Vec3<R>) -> R {
    (R::c(50.0 * 0.33) * (f0.x + f0.y + f0.z)).saturate()
}

/// h = (v + l)/|v + l|, or n where |v + l|² ≤ 1e-6 (v and l within 1e-3 rad of opposite).
pub fn half_vector<R: Real>(n: Vec3<R>, v: Vec3<R>, l: Vec3<R>) -> Vec3<R> {
    let sum = v + l;
    let len2 = dot(sum, sum);
    let unit = sum.scale(R::one() / len2.max(R::c(1e-6)).sqrt());
    Vec3::select(len2.gt(R::c(1e-6)), unit, n)
}

/// The whole f(v, l) = f_d + f_r, Frostbite's guards included: ⟨n·v⟩ = |n·v| + 1e-5, the other
/// cosines saturated, r clamped to [MIN_PERCEPTUAL_ROUGHNESS, 1], and h = n where |v + l|² ≤ 1e-6.
#[allow(clippy::too_many_arguments)]
pub fn brdf_standard<R: Real>(
    n: Vec3<R>,
    v: Vec3<R>,
    l: Vec3<R>,
    base_color: Vec3<R>,
    metallic: R,
    perceptual_roughness: R,
    reflectance: R,
) -> Vec3<R> {
    let h = half_vector(n, v, l);
    let NoV = dot(n, v).abs() + R::c(1e-5);
    let NoL = dot(n, l).saturate();
    let NoH = dot(n, h).saturate();
    let LoH = dot(l, h).saturate();

    let r = perceptual_roughness.clamp(R::c(MIN_PERCEPTUAL_ROUGHNESS), R::one());
    let a = r * r;
    let dielectric = f0_from_reflectance(reflectance);
    // Metals reflect their base colour; dielectrics the reflectance-derived f0 (Frostbite 3.2.1).
    let f0 = base_color.map(|c| dielectric * (R::one() - metallic) + c * metallic);
    let f90 = f90_micro_occlusion(f0);

    let specular = F_Schlick(f0, f90, LoH)
        .scale(D_GGX_Lagrange(NoH, cross(n, h), a) * V_SmithGGXCorrelated(NoV, NoL, a));
    let diffuse = base_color.scale((R::one() - metallic) * Fd_Burley(NoV, NoL, LoH, r));
    diffuse + specular
}
