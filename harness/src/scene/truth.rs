//! The third renderer: for the points the G-buffer sees, the exact integral of the BRDF against
//! each light, without the real-time terms' approximations. A punctual light has no integral:
//! its term is the f64 twin. An area light's is a Monte Carlo estimate of ∫ L f(v, l) ⟨n·l⟩ dl
//! over the directions that see it, by multiple importance sampling of the light and the BRDF
//! (cpu_ref::truth::lights), seeded per pixel and light, with its standard error. The BRDF is
//! the one the real-time terms integrate, Lambert plus the GGX lobe (area.rs); lighting is
//! direct and unoccluded, as theirs is. An environment's is ∫ L f ⟨n·l⟩ dl over the map itself
//! (its level 0, not the prefiltered mips the split sum reads), the GGX lobe and renormalized
//! Burley as the split sum's terms stand for them, by multiple importance sampling of the map
//! and the lobe (cpu_ref::truth::environment). With energy compensation, the lobe the truth
//! integrates is the compensated one, f (1 + f0 (1 − E)/E), with E(⟨n·v⟩, r) the lobe's own
//! directional albedo by quadrature (cpu_ref::truth::albedo), not the DFG table.

#![allow(non_snake_case)]

use super::area::AreaLight;
use super::compose::{lobes, shade_twin, LightTerm};
use cpu_ref::brdf::MIN_PERCEPTUAL_ROUGHNESS;
use cpu_ref::truth::albedo::specular_albedo;
use cpu_ref::truth::environment::{diffuse_radiance, specular_radiance, EnvironmentSampler};
use cpu_ref::truth::lights::{reflected_luminance, specular_lobe, BrdfSampling, Strategy};
use cpu_ref::truth::sampling::frame;
use wgsl_cpu::texture::cubemap::Cubemap;
use wgsl_cpu::Vec3;

/// An environment as the truth integrates it: the map, its sampling table and its intensity.
pub struct EnvironmentTruth<'a> {
    cube: &'a Cubemap,
    sampler: EnvironmentSampler,
    intensity: f64,
    energy_compensation: bool,
}

impl<'a> EnvironmentTruth<'a> {
    pub fn new(cube: &'a Cubemap, intensity: f32, energy_compensation: bool) -> Self {
        EnvironmentTruth {
            cube,
            sampler: EnvironmentSampler::new(cube),
            intensity: intensity as f64,
            energy_compensation,
        }
    }
}

/// Gauss–Legendre nodes per axis of the albedo quadrature behind the truth's compensation (with
/// 8 and 32 for its error estimate, which is carried into the pixel's standard error).
const ALBEDO_NODES: usize = 16;

/// The compensation 1 + f0 (1 − E)/E of the truth's lobe per channel, and its error from the
/// quadrature's: |d/dE| = f0/E².
fn compensation(f0: [f64; 3], NoV: f64, perceptual_roughness: f64) -> ([f64; 3], [f64; 3]) {
    let e = specular_albedo(perceptual_roughness, NoV, ALBEDO_NODES);
    (
        f0.map(|f| 1.0 + f * (1.0 - e.value) / e.value),
        f0.map(|f| f * e.error / (e.value * e.value)),
    )
}

/// One pixel's truth: radiance per channel and its standard error.
#[derive(Clone, Copy, Debug, Default, serde::Serialize)]
pub struct Estimate {
    pub radiance: [f64; 3],
    pub std_error: [f64; 3],
}

/// The seed of pixel `i`'s estimate of light `k`: one stream each, so that a pixel's truth does
/// not depend on which others are rendered or in what order.
fn stream(seed: u64, i: usize, k: usize) -> u64 {
    seed ^ ((i as u64) << 20 ^ k as u64).wrapping_mul(0x2545_F491_4F6C_DD1D)
}

/// The truth at pixel `i`, whose `shade_scene` inputs are `x`, from `samples` iterations of
/// each area light's estimator and of the environment's.
pub fn truth(
    terms: &[LightTerm],
    env: Option<&EnvironmentTruth>,
    i: usize,
    x: &[f32],
    samples: usize,
    seed: u64,
) -> Estimate {
    let xf: Vec<f64> = x.iter().map(|&v| v as f64).collect();
    let mut out = Estimate::default();
    let mut variance = [0.0; 3];
    if let Some(e) = env {
        let (value, err) = environment(e, &xf, samples, stream(seed, i, terms.len()));
        for c in 0..3 {
            out.radiance[c] += value[c];
            variance[c] += err[c] * err[c];
        }
    }
    for (k, t) in terms.iter().enumerate() {
        let (value, err) = match t {
            LightTerm::Area(a) => area(a, &xf, samples, stream(seed, i, k)),
            punctual => (
                shade_twin(std::slice::from_ref(punctual), &xf).to_array(),
                [0.0; 3],
            ),
        };
        for c in 0..3 {
            out.radiance[c] += value[c];
            variance[c] += err[c] * err[c];
        }
    }
    out.std_error = variance.map(f64::sqrt);
    out
}

/// ∫ L f ⟨n·l⟩ dl of one area light at the pixel with inputs `x` (f64 of the f32 G-buffer):
/// the value and its standard error per channel.
fn area(a: &AreaLight, x: &[f64], samples: usize, seed: u64) -> ([f64; 3], [f64; 3]) {
    let v3 = |i: usize| [x[i], x[i + 1], x[i + 2]];
    let n = unit_at(x, 0);
    let (t, b) = frame(Vec3::new(n[0], n[1], n[2]));
    let basis = [t.to_array(), b.to_array(), n];
    let local = |d: [f64; 3]| {
        let dot = |f: [f64; 3]| f[0] * d[0] + f[1] * d[1] + f[2] * d[2];
        Vec3::new(dot(basis[0]), dot(basis[1]), dot(basis[2]))
    };
    let v = local(unit_at(x, 3));
    let base = v3(9);
    let (metallic, roughness, reflectance) = (x[12], x[13], x[14]);
    let r = roughness.clamp(MIN_PERCEPTUAL_ROUGHNESS, 1.0);
    let alpha = r * r;
    let (diffuse_color, f0, f90) =
        lobes(Vec3::new(base[0], base[1], base[2]), metallic, reflectance);
    let diffuse = diffuse_color.to_array().map(|c| c / std::f64::consts::PI);
    let f = |l: Vec3<f64>| {
        let s = specular_lobe(v, l, f0, f90, alpha);
        let cos = l.z.max(0.0);
        [0, 1, 2].map(|c| s[c] + diffuse[c] * cos)
    };
    let sampling = BrdfSampling::Ggx {
        v,
        a: alpha,
        diffuse: if metallic < 1.0 { 0.5 } else { 0.0 },
    };
    let emitter = a.emitter(v3(6), basis);
    let e = reflected_luminance(
        &emitter,
        a.luminance(),
        &f,
        sampling,
        Strategy::Mis,
        samples,
        seed,
    );
    let color = a.color.map(|c| c as f64);
    (
        [0, 1, 2].map(|c| e.value[c] * color[c]),
        [0, 1, 2].map(|c| e.std_error[c] * color[c]),
    )
}

/// ∫ L f ⟨n·l⟩ dl of the environment at the pixel with inputs `x`: the GGX lobe's and
/// renormalized Burley's, each by its own estimator (two streams from `seed`). Roughness is
/// clamped as brdf_standard clamps it: a mirror's lobe has no density to sample.
fn environment(e: &EnvironmentTruth, x: &[f64], samples: usize, seed: u64) -> ([f64; 3], [f64; 3]) {
    let (n, v) = (unit_at(x, 0), unit_at(x, 3));
    let (metallic, roughness, reflectance) = (x[12], x[13], x[14]);
    let r = roughness.clamp(MIN_PERCEPTUAL_ROUGHNESS, 1.0);
    let (diffuse_color, f0, f90) = lobes(Vec3::new(x[9], x[10], x[11]), metallic, reflectance);
    let mut s = specular_radiance(
        e.cube,
        &e.sampler,
        n,
        v,
        f0.to_array(),
        f90,
        r,
        samples,
        seed,
    );
    if e.energy_compensation {
        // ⟨n·v⟩ as the split sum clamps it; E(0) is not defined, and a view that grazing is a
        // silhouette's last pixel
        let NoV = (0..3).map(|i| n[i] * v[i]).sum::<f64>().clamp(1e-3, 1.0);
        let (c, dc) = compensation(f0.to_array(), NoV, r);
        for i in 0..3 {
            s.std_error[i] = (c[i] * s.std_error[i]).hypot(dc[i] * s.value[i]);
            s.value[i] *= c[i];
        }
    }
    let d = diffuse_radiance(
        e.cube,
        &e.sampler,
        n,
        v,
        roughness,
        false,
        samples,
        seed ^ 1,
    );
    let c = diffuse_color.to_array();
    let k = e.intensity;
    (
        [0, 1, 2].map(|i| k * (s.value[i] + c[i] * d.value[i])),
        [0, 1, 2].map(|i| k * (s.std_error[i].hypot(c[i] * d.std_error[i]))),
    )
}

/// The unit vector along the pixel inputs x[i..i + 3] (n or v, f64 of the G-buffer's f32).
fn unit_at(x: &[f64], i: usize) -> [f64; 3] {
    let a = [x[i], x[i + 1], x[i + 2]];
    let l = (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt();
    a.map(|c| c / l)
}

/// What a difference from the truth `truth` is relative to: the truth, or `floor` where the
/// truth is smaller.
pub fn relative_scale(truth: f64, floor: f64) -> f64 {
    truth.abs().max(floor).max(f64::MIN_POSITIVE)
}

/// How far the real-time value `gpu` is from the truth, relative to it or to `floor` where
/// the truth is smaller (the worst channel), and whether the difference is significant: larger
/// than three standard errors in some channel. Where it is not, the truth cannot say whether
/// the real-time term is wrong.
pub fn relative_error(gpu: [f32; 3], t: &Estimate, floor: f64) -> (f64, bool) {
    let mut worst = 0.0f64;
    let mut significant = false;
    for ((&g, &truth), &std_error) in gpu.iter().zip(&t.radiance).zip(&t.std_error) {
        let d = (g as f64 - truth).abs();
        if d > 3.0 * std_error {
            significant = true;
            worst = worst.max(d / relative_scale(truth, floor));
        }
    }
    (worst, significant)
}
