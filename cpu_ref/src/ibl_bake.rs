//! The bakes of image based lighting, one texel at a time: the twin of shaders/ibl_bake.wgsl.
//! The split sum (Karis 2013; Frostbite section 4.9.2) pre-integrates, for ⟨n·v⟩ = μ and α = r²,
//! DFG1 = ∫ (1 − Fc) V D ⟨n·l⟩ dl and DFG2 = ∫ Fc V D ⟨n·l⟩ dl, Fc = (1 − ⟨l·h⟩)⁵, and the
//! Burley albedo ∫ Fd ⟨n·l⟩ dl, here as quadratures over the Hammersley set.
#![allow(non_snake_case)]

use crate::brdf::{Fd_Burley, V_SmithGGXCorrelated, D_GGX};
use crate::ibl::sh9_basis;
use crate::sampling::{circle_point, hammersley, orthonormal_tangent};
use std::f64::consts::PI;
use wgsl_cpu::texture::cubemap::{face_direction, normalize, texel_solid_angle, Cubemap};
use wgsl_cpu::vec3::{cross, dot, Vec3};
use wgsl_cpu::Real;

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

/// A GGX visible normal of the view v (in the xz-plane) for the point (ξ, y), and its azimuth's
/// weight (Heitz 2018, "Sampling the GGX Distribution of Visible Normals"): the normals visible
/// from v, of density D_v(h) = G1(v) ⟨v·h⟩⁺ D(h) / ⟨n·v⟩, are the projections of a uniform point
/// of the unit disk onto the hemisphere seen from v stretched by α, its disk squeezed towards
/// the visible half (t₂ ← (1 − s)√(1 − t₁²) + s t₂, s = (1 + v'_z)/2), then unstretched. The
/// disk point's angle is circle_point's, re-weighted as in `ggx_half_vector`.
pub fn ggx_visible_normal<R: Real>(v: Vec3<R>, u: (R, R), a: R) -> (Vec3<R>, R) {
    let (xi, y) = u;
    let stretched = Vec3::new(a * v.x, R::zero(), v.z);
    let vh = stretched.scale(R::one() / dot(stretched, stretched).sqrt());
    // (0, 1, 0) is perpendicular to every view in the xz-plane; the second tangent is vh × it.
    let t2_axis = Vec3::new(-vh.z, R::zero(), vh.x);
    let disk = circle_point(y);
    let radius = xi.sqrt();
    let t1 = radius * disk.x;
    let s = (R::one() + vh.z) / R::c(2.0);
    let t2 = (R::one() - s) * (R::one() - t1.sqr()).max(R::zero()).sqrt() + s * radius * disk.y;
    let lift = (R::one() - t1.sqr() - t2.sqr()).max(R::zero()).sqrt();
    let nh = Vec3::new(R::zero(), t1, R::zero()) + t2_axis.scale(t2) + vh.scale(lift);
    let unstretched = Vec3::new(a * nh.x, a * nh.y, nh.z.max(R::zero()));
    let h = unstretched.scale(R::one() / dot(unstretched, unstretched).sqrt());
    (h, disk.z / R::c(2.0 * PI))
}

/// (DFG1, DFG2, Burley albedo) at ⟨n·v⟩ = NoV. With h a visible normal of v and l the mirror of
/// v about it, pdf(l) = G1(v) D / (4 ⟨n·v⟩), so each specular sample is V D ⟨n·l⟩ / pdf =
/// G2/G1(v) with G1(v) = 2⟨n·v⟩ / (⟨n·v⟩ + √(α² + (1 − α²)⟨n·v⟩²)) (Heitz 2014, eq. 72), counted
/// where l is above the surface; each diffuse sample of pdf ⟨n·l⟩/π is π Fd, with
/// ⟨l·h⟩ = cos(½∠(v, l)) = √((1 + ⟨v·l⟩)/2). Normalized by the sum of the azimuth weights (a
/// ratio estimator): exact in φ for integrands that do not depend on it.
pub fn dfg_integrals<R: Real>(NoV: R, perceptual_roughness: R, sample_count: R) -> Vec3<R> {
    let a = perceptual_roughness.sqr();
    let v = Vec3::new((R::one() - NoV.sqr()).max(R::zero()).sqrt(), R::zero(), NoV);
    let G1 = R::c(2.0) * NoV / (NoV + (a.sqr() + (R::one() - a.sqr()) * NoV.sqr()).sqrt());
    let n = sample_count.hi() as u32;
    let mut dfg = Vec3::new(R::zero(), R::zero(), R::zero());
    let mut weight_sum = R::zero();
    for i in 0..n {
        let u = hammersley::<R>(i, n);
        let (h, w) = ggx_visible_normal(v, u, a);
        weight_sum = weight_sum + w;
        let VoH = dot(v, h);
        let NoL = R::c(2.0) * VoH * h.z - NoV;
        let above = NoL.gt(R::zero()).and(VoH.gt(R::zero()));
        let G2 = R::c(4.0) * V_SmithGGXCorrelated(NoV, NoL, a) * NoV * NoL;
        let specular = G2 / G1 * w;
        let Fc = (R::one() - VoH).pow5();
        dfg.x = dfg.x + R::select(above, (R::one() - Fc) * specular, R::zero());
        dfg.y = dfg.y + R::select(above, Fc * specular, R::zero());
        let (l, w) = cosine_direction(u);
        let LoH = ((R::one() + dot(v, l)) / R::c(2.0)).sqrt();
        dfg.z = dfg.z + R::c(PI) * Fd_Burley(NoV, l.z, LoH, perceptual_roughness) * w;
    }
    dfg.scale(R::one() / weight_sum)
}

/// The GGX lobe's samples for prefiltered radiance around n (v = n): each direction lₖ, the level
/// filtered importance sampling reads it at (Křivánek & Colbert 2008: ½ log₂(Ωs/Ωp), Ωs =
/// 1/(N pdf(l)) the sample's share of the lobe, pdf(l) = D(h)/4 when v = n, Ωp = 4π/(6w²) a
/// level-0 texel's mean solid angle), and its weight ⟨n·lₖ⟩ times its azimuth's. For r > 0.
fn lobe_samples(
    n: [f64; 3],
    perceptual_roughness: f64,
    sample_count: f64,
    face_width: usize,
) -> Vec<([f64; 3], f64, f64)> {
    let a = perceptual_roughness * perceptual_roughness;
    let w = face_width as f64;
    let nv = Vec3::new(n[0], n[1], n[2]);
    let t1 = orthonormal_tangent(nv);
    let t2 = cross(nv, t1);
    let count = sample_count as u32;
    (0..count)
        .filter_map(|i| {
            let u = hammersley::<f64>(i, count);
            let (h, azimuth_weight) = ggx_half_vector(u, a);
            let NoL = 2.0 * h.z * h.z - 1.0;
            if NoL <= 0.0 {
                return None;
            }
            let l = (t1.scale(h.x) + t2.scale(h.y) + nv.scale(h.z)).scale(2.0 * h.z) - nv;
            let omega_s = 4.0 / (sample_count * D_GGX(h.z, a));
            let omega_p = 4.0 * PI / (6.0 * w * w);
            let lod = (0.5 * (omega_s / omega_p).log2()).max(0.0);
            Some((l.to_array(), lod, NoL * azimuth_weight))
        })
        .collect()
}

/// Prefiltered radiance LD(n, r) = Σ L(lₖ) ⟨n·lₖ⟩ / Σ ⟨n·lₖ⟩ over GGX-sampled lₖ with v = n
/// (Karis 2013), each lₖ read as the device filters the environment (`Cubemap::sample_level`) at
/// the level filtered importance sampling picks. For r > 0.
pub fn prefiltered_radiance(
    environment: &Cubemap,
    n: [f64; 3],
    perceptual_roughness: f64,
    sample_count: f64,
) -> [f64; 3] {
    let samples = lobe_samples(
        n,
        perceptual_roughness,
        sample_count,
        environment.face_width(),
    );
    let weight: f64 = samples.iter().map(|s| s.2).sum();
    let mut radiance = [0.0; 3];
    for &(l, lod, k) in &samples {
        let L = environment.sample_level(l, lod);
        (0..3).for_each(|c| radiance[c] += L[c] * k / weight);
    }
    radiance
}

/// How far a device's f32 evaluation of `prefiltered_radiance` may lie from this f64 one, per
/// channel: the weighted mean of each fetch's filtering error (`Cubemap::filtering_error` with the
/// device's precision bits; the lod carries log2's 2⁻²¹ and a few ULP), each fetch moved by its
/// direction's f32 error (≈ 16u, times the face width in texels, times twice the footprint's
/// range), and the f32 sums: N u relative to the largest term per unit weight, plus 8u for the
/// products and the final division.
pub fn prefiltered_radiance_error_bound(
    environment: &Cubemap,
    n: [f64; 3],
    perceptual_roughness: f64,
    sample_count: f64,
    sub_texel_bits: u32,
    mipmap_bits: u32,
) -> [f64; 3] {
    const U: f64 = f32::EPSILON as f64 / 2.0;
    let w = environment.face_width() as f64;
    let samples = lobe_samples(n, perceptual_roughness, sample_count, w as usize);
    let weight: f64 = samples.iter().map(|s| s.2).sum();
    let mut bound = [0.0; 3];
    let mut largest = [0f64; 3];
    for &(l, lod, k) in &samples {
        let lod_error = 2f64.powi(-21) + 4.0 * U * lod.abs();
        let e = environment.filtering_error(l, lod, sub_texel_bits, mipmap_bits, lod_error);
        let moved = environment.filtering_error(l, lod, 0, 64, 0.0);
        let L = environment.sample_level(l, lod);
        for c in 0..3 {
            bound[c] += (e[c] + 16.0 * U * w * moved[c]) * k / weight;
            largest[c] = largest[c].max(L[c].abs() * k / weight);
        }
    }
    let total = sample_count * U + 8.0 * U;
    [0, 1, 2].map(|c| bound[c] + total * largest[c] * sample_count)
}

/// The environment's projection onto the nine spherical harmonics of bands 0–2: Lₗₘ = ∫ L Yₗₘ dω
/// as the sum over level-0 texels of L Yₗₘ(centre) times the texel's exact solid angle.
pub fn project_sh9(environment: &Cubemap) -> [[f64; 3]; 9] {
    let level = &environment.levels[0];
    let w = level.width;
    let mut c = [[0.0; 3]; 9];
    for (face, texels) in level.faces.iter().enumerate() {
        for (k, t) in texels.iter().enumerate() {
            let (i, j) = (k % w, k / w);
            let centre = |x: usize| (x as f64 + 0.5) / w as f64;
            let d = normalize(face_direction(face, centre(i), centre(j)));
            let y = sh9_basis(Vec3::new(d[0], d[1], d[2]));
            let omega = texel_solid_angle(w, i, j);
            for (m, ym) in y.iter().enumerate() {
                (0..3).for_each(|ch| c[m][ch] += t[ch] as f64 * ym * omega);
            }
        }
    }
    c
}

/// One face's share of the projection onto spherical harmonic k by the midpoint rule over its
/// level-0 texels: Σ L Yₖ(d) (2/w)² / (1 + x² + y²)^{3/2} (a texel's face area seen from the
/// cube's centre at distance √(1 + x² + y²), foreshortened by 1/√(1 + x² + y²)). Its error
/// against `project_sh9`'s exact solid angles is O(w⁻²).
pub fn sh9_projection(environment: &Cubemap, face: usize, coefficient: usize) -> [f64; 3] {
    let level = &environment.levels[0];
    let w = level.width;
    let mut sum = [0.0; 3];
    for (k, t) in level.faces[face].iter().enumerate() {
        let centre = |x: usize| (x as f64 + 0.5) / w as f64;
        let (s, u) = (centre(k % w), centre(k / w));
        let (x, y) = (2.0 * s - 1.0, 2.0 * u - 1.0);
        let solid_angle = 4.0 / (w * w) as f64 / (1.0 + x * x + y * y).powf(1.5);
        let d = normalize(face_direction(face, s, u));
        let basis = sh9_basis(Vec3::new(d[0], d[1], d[2]))[coefficient];
        (0..3).for_each(|c| sum[c] += t[c] as f64 * basis * solid_angle);
    }
    sum
}
