//! Image based lighting at run time, the split sum (Karis 2013; Frostbite section 4.9): the twin
//! of shaders/ibl.wgsl.

#![allow(non_snake_case)]

use std::f64::consts::PI;
use wgsl_cpu::texture::cubemap::Cubemap;
use wgsl_cpu::texture::texture2d::Texture2d;
use wgsl_cpu::vec3::{dot, Vec3};
use wgsl_cpu::Real;

/// Frostbite's dominant direction of the GGX lobe (listing 22): lerp(n, r, s (√s + α)), s = 1 − α.
pub fn specular_dominant_direction<R: Real>(n: Vec3<R>, r: Vec3<R>, a: R) -> Vec3<R> {
    let s = R::one() - a;
    let t = s * (s.sqrt() + a);
    n.scale(R::one() - t) + r.scale(t)
}

/// The prefiltered level for roughness r when level m holds r = m/(levels − 1).
pub fn prefiltered_lod<R: Real>(perceptual_roughness: R, level_count: R) -> R {
    perceptual_roughness * (level_count - R::one())
}

/// LD (f0 DFG1 + f90 DFG2) per channel.
pub fn ibl_specular<R: Real>(ld: Vec3<R>, dfg1: R, dfg2: R, f0: Vec3<R>, f90: R) -> Vec3<R> {
    let albedo = |f0: R| f0 * dfg1 + f90 * dfg2;
    Vec3::new(
        ld.x * albedo(f0.x),
        ld.y * albedo(f0.y),
        ld.z * albedo(f0.z),
    )
}

/// Karis's fit of (DFG1, DFG2) in r and ⟨n·v⟩ ("Physically Based Shading on Mobile", 2014, after
/// Lazarov 2013), as (A, B): with s = 1 − r and b = min(s², 2^(−9.28 ⟨n·v⟩)) s + 0.0425 − 0.0275 r,
/// A = 1.04 (1 − b) − 0.572 r and B = 1.04 b + 0.022 r − 0.04.
pub fn env_brdf_approx_scale_bias<R: Real>(perceptual_roughness: R, NoV: R) -> (R, R) {
    let r = perceptual_roughness;
    let s = R::one() - r;
    let b = (s * s).min((R::c(-9.28) * NoV).exp2()) * s + (R::c(0.0425) - R::c(0.0275) * r);
    (
        R::c(1.04) * (R::one() - b) - R::c(0.572) * r,
        R::c(1.04) * b + R::c(0.022) * r - R::c(0.04),
    )
}

/// f0 A + f90 B per channel: the fit in place of the table's f0 DFG1 + f90 DFG2.
pub fn EnvBRDFApprox<R: Real>(f0: Vec3<R>, f90: R, perceptual_roughness: R, NoV: R) -> Vec3<R> {
    let (scale, bias) = env_brdf_approx_scale_bias(perceptual_roughness, NoV);
    let albedo = |f0: R| f0 * scale + f90 * bias;
    Vec3::new(albedo(f0.x), albedo(f0.y), albedo(f0.z))
}

/// Kulla & Conty's multiple-scattering compensation as Filament gives it (section 4.7.2): the
/// specular lobe's directional albedo E(μ) for F = 1 is DFG1 + DFG2, the energy its multiple
/// scattering would add is (1 − E)/E of the single-scattered part times f0, so the lobe is
/// scaled by 1 + f0 (1 − E)/E per channel.
pub fn energy_compensation<R: Real>(f0: Vec3<R>, dfg1: R, dfg2: R) -> Vec3<R> {
    let e = dfg1 + dfg2;
    f0.map(|f| R::one() + f * ((R::one() - e) / e))
}

/// The real spherical harmonics of bands 0–2 at a unit direction (Ramamoorthi & Hanrahan 2001,
/// eq. 3), in the order Y00, Y1−1, Y10, Y11, Y2−2, Y2−1, Y20, Y21, Y22.
pub fn sh9_basis<R: Real>(d: Vec3<R>) -> [R; 9] {
    let (x, y, z) = (d.x, d.y, d.z);
    let k1 = R::c(0.5 * (3.0 / PI).sqrt());
    let k2 = R::c(0.5 * (15.0 / PI).sqrt());
    [
        R::c(0.5 / PI.sqrt()),
        k1 * y,
        k1 * z,
        k1 * x,
        k2 * x * y,
        k2 * y * z,
        R::c(0.25 * (5.0 / PI).sqrt()) * (R::c(3.0) * z * z - R::one()),
        k2 * x * z,
        R::c(0.25 * (15.0 / PI).sqrt()) * (x * x - y * y),
    ]
}

/// E(n) = Σ Âₗ Lₗₘ Yₗₘ(n) with the cosine lobe's band factors Â = (π, 2π/3, π/4)
/// (Ramamoorthi & Hanrahan 2001, eqs. 7–8).
#[allow(clippy::too_many_arguments)]
pub fn irradiance_sh9<R: Real>(
    n: Vec3<R>,
    c0: Vec3<R>,
    c1: Vec3<R>,
    c2: Vec3<R>,
    c3: Vec3<R>,
    c4: Vec3<R>,
    c5: Vec3<R>,
    c6: Vec3<R>,
    c7: Vec3<R>,
    c8: Vec3<R>,
) -> Vec3<R> {
    let y = sh9_basis(n);
    let band = [
        PI,
        2.0 * PI / 3.0,
        2.0 * PI / 3.0,
        2.0 * PI / 3.0,
        PI / 4.0,
        PI / 4.0,
        PI / 4.0,
        PI / 4.0,
        PI / 4.0,
    ];
    let c = [c0, c1, c2, c3, c4, c5, c6, c7, c8];
    (0..9).fold(Vec3::new(R::zero(), R::zero(), R::zero()), |e, k| {
        e + c[k].scale(R::c(band[k]) * y[k])
    })
}

// ---------------------------------------------------------------- with the baked textures (f64)

/// The table's (DFG1, DFG2, Burley albedo) at (⟨n·v⟩, r): its texel (i, j) holds the point
/// ⟨n·v⟩ = ((i + 1)/size)², r = (j + 1)/size, so in (√⟨n·v⟩, r) the bilinear interpolant of the
/// texels between those points, and beyond the outer ones the edge texels (⟨n·v⟩ below
/// 1/size², a normal facing away from v included, reads the first column).
pub fn dfg_lookup(dfg: &Texture2d, NoV: f64, perceptual_roughness: f64) -> [f64; 3] {
    // texel k's centre is texture coordinate (k + ½)/size, its point (k + 1)/size
    let (du, dv) = (0.5 / dfg.width as f64, 0.5 / dfg.height as f64);
    dfg.sample(NoV.max(0.0).sqrt() - du, perceptual_roughness - dv)
}

/// LD in direction `d` at the lod of roughness r, times f0 DFG1 + f90 DFG2 at (⟨n·v⟩, r).
#[allow(clippy::too_many_arguments)]
fn split_sum_specular(
    prefiltered: &Cubemap,
    dfg: &Texture2d,
    d: Vec3<f64>,
    NoV: f64,
    f0: [f64; 3],
    f90: f64,
    perceptual_roughness: f64,
) -> [f64; 3] {
    let lod = prefiltered_lod(perceptual_roughness, prefiltered.levels.len() as f64);
    let ld = prefiltered.sample_level(d.to_array(), lod);
    let [dfg1, dfg2, _] = dfg_lookup(dfg, NoV, perceptual_roughness);
    [0, 1, 2].map(|c| ld[c] * (f0[c] * dfg1 + f90 * dfg2))
}

/// The mirror direction of v about n, with ⟨n·v⟩ clamped at 0 as the table is.
fn clamped_mirror(n: Vec3<f64>, v: Vec3<f64>) -> (Vec3<f64>, f64) {
    let NoV = dot(n, v).max(0.0);
    (n.scale(2.0 * NoV) - v, NoV)
}

/// The split sum's specular radiance toward v, LD fetched in the dominant direction
/// (Karis 2013, eq. 8; Frostbite listing 24).
#[allow(clippy::too_many_arguments)]
pub fn ibl_specular_radiance(
    prefiltered: &Cubemap,
    dfg: &Texture2d,
    n: Vec3<f64>,
    v: Vec3<f64>,
    f0: [f64; 3],
    f90: f64,
    perceptual_roughness: f64,
) -> [f64; 3] {
    let (mirror, NoV) = clamped_mirror(n, v);
    let a = perceptual_roughness * perceptual_roughness;
    let d = specular_dominant_direction(n, mirror, a);
    split_sum_specular(prefiltered, dfg, d, NoV, f0, f90, perceptual_roughness)
}

/// The same, LD fetched in the mirror direction.
#[allow(clippy::too_many_arguments)]
pub fn ibl_specular_radiance_mirror(
    prefiltered: &Cubemap,
    dfg: &Texture2d,
    n: Vec3<f64>,
    v: Vec3<f64>,
    f0: [f64; 3],
    f90: f64,
    perceptual_roughness: f64,
) -> [f64; 3] {
    let (mirror, NoV) = clamped_mirror(n, v);
    split_sum_specular(prefiltered, dfg, mirror, NoV, f0, f90, perceptual_roughness)
}

/// Burley's diffuse radiance for albedo 1: E(n)/π from the SH coefficients, times the table's
/// Burley albedo at (⟨n·v⟩, r) (Frostbite section 4.9.3).
pub fn ibl_diffuse_radiance(
    dfg: &Texture2d,
    n: Vec3<f64>,
    v: Vec3<f64>,
    perceptual_roughness: f64,
    sh: [Vec3<f64>; 9],
) -> [f64; 3] {
    let [c0, c1, c2, c3, c4, c5, c6, c7, c8] = sh;
    let e = irradiance_sh9(n, c0, c1, c2, c3, c4, c5, c6, c7, c8);
    let albedo = dfg_lookup(dfg, dot(n, v), perceptual_roughness)[2];
    e.scale(albedo / PI).to_array()
}

/// The environment's radiance in direction d: its bilinear interpolant on level 0.
pub fn skybox_radiance(environment: &Cubemap, direction: Vec3<f64>) -> [f64; 3] {
    environment.sample_level(direction.to_array(), 0.0)
}
