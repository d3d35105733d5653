//! Cases: physical parameter sets, the proptest strategies that generate them, the hard-case
//! catalog, and the derivation of a kernel's f32 arguments from them.
#![allow(non_snake_case)]

use proptest::prelude::*;
use serde::Serialize;
use std::f64::consts::{FRAC_PI_2, PI};

/// One physical parameter set. Every kernel's arguments are derived from it in f32.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Phys {
    /// r ∈ [0, 1]; α = r².
    pub perceptual_roughness: f64,
    /// Index of refraction of a dielectric, ∈ [1, 3].
    pub ior: f64,
    /// Whether f0 is a metal's colour (`f0_metal`) rather than derived from `ior`.
    pub metal: bool,
    pub f0_metal: [f64; 3],
    pub base_color: [f64; 3],
    pub metallic: f64,
    pub reflectance: f64,
    /// Polar angle of v from n, ∈ [0, π/2].
    pub theta_v: f64,
    /// Polar angle of l from n, ∈ [0, π/2].
    pub theta_l: f64,
    /// Azimuth of l from the plane of n and v, ∈ [0, 2π).
    pub phi: f64,
}

impl Default for Phys {
    fn default() -> Self {
        Phys {
            perceptual_roughness: 0.5,
            ior: 1.5,
            metal: false,
            f0_metal: [1.0, 0.782, 0.344],
            base_color: [0.8, 0.8, 0.8],
            metallic: 0.0,
            reflectance: 0.5,
            theta_v: 0.5,
            theta_l: 0.5,
            phi: PI,
        }
    }
}

/// The shading geometry in tangent space (n = +z, v in the xz plane), all in f32.
#[derive(Clone, Copy, Debug)]
pub struct Geometry {
    pub n: [f32; 3],
    pub v: [f32; 3],
    pub l: [f32; 3],
    pub h: [f32; 3],
    pub NxH: [f32; 3],
    pub NoV: f32,
    /// Frostbite's guarded view cosine |n·v| + 1e-5, as brdf_standard passes it on.
    pub NoV_guarded: f32,
    pub NoL: f32,
    pub NoH: f32,
    pub LoH: f32,
    pub r: f32,
    pub a: f32,
    pub ior: f32,
    pub f0: [f32; 3],
    pub f90: f32,
    pub base_color: [f32; 3],
    pub metallic: f32,
    pub reflectance: f32,
}

fn dot(a: [f32; 3], b: [f32; 3]) -> f32 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

pub fn geometry(p: &Phys) -> Geometry {
    let f = |x: f64| x as f32;
    let n = [0.0f32, 0.0, 1.0];
    let v = [f(p.theta_v.sin()), 0.0, f(p.theta_v.cos())];
    let st = p.theta_l.sin();
    let l = [f(st * p.phi.cos()), f(st * p.phi.sin()), f(p.theta_l.cos())];
    let s = [v[0] + l[0], v[1] + l[1], v[2] + l[2]];
    let s2 = dot(s, s);
    let h = if s2 > 1e-12 {
        let k = 1.0 / s2.sqrt();
        [s[0] * k, s[1] * k, s[2] * k]
    } else {
        n
    };
    let NxH = [
        n[1] * h[2] - n[2] * h[1],
        n[2] * h[0] - n[0] * h[2],
        n[0] * h[1] - n[1] * h[0],
    ];
    let r = f(p.perceptual_roughness);
    let ior = f(p.ior);
    let f0 = if p.metal {
        [f(p.f0_metal[0]), f(p.f0_metal[1]), f(p.f0_metal[2])]
    } else {
        let q = (ior - 1.0) / (ior + 1.0);
        [q * q; 3]
    };
    let f90 = (50.0 * dot(f0, [0.33; 3])).clamp(0.0, 1.0);
    Geometry {
        n,
        v,
        l,
        h,
        NxH,
        NoV: v[2],
        NoV_guarded: v[2].abs() + 1e-5,
        NoL: l[2].clamp(0.0, 1.0),
        NoH: h[2].clamp(0.0, 1.0),
        LoH: dot(l, h).clamp(0.0, 1.0),
        r,
        a: r * r,
        ior,
        f0,
        f90,
        base_color: [f(p.base_color[0]), f(p.base_color[1]), f(p.base_color[2])],
        metallic: f(p.metallic),
        reflectance: f(p.reflectance),
    }
}

// ------------------------------------------------------------------ strategies

/// Perceptual roughness over [0, 1], with a quarter of the cases spread log-uniformly over
/// [1e-6, 1] so that the small values where precision is lost are reached, and the exact ends.
pub fn roughness() -> impl Strategy<Value = f64> {
    prop_oneof![
        6 => 0.0f64..=1.0,
        2 => (-6.0f64..0.0).prop_map(|e| 10f64.powf(e)),
        1 => Just(0.0),
        1 => Just(1.0),
    ]
}

/// A polar angle over [0, π/2], with a quarter of the cases within 1e-6..1e-1 of the horizon.
pub fn polar() -> impl Strategy<Value = f64> {
    prop_oneof![
        6 => 0.0f64..=FRAC_PI_2,
        2 => (-6.0f64..-1.0).prop_map(|e| FRAC_PI_2 - 10f64.powf(e)),
        1 => Just(0.0),
        1 => Just(FRAC_PI_2),
    ]
}

pub fn unit() -> impl Strategy<Value = f64> {
    prop_oneof![8 => 0.0f64..=1.0, 1 => Just(0.0), 1 => Just(1.0)]
}

pub fn phys() -> impl Strategy<Value = Phys> {
    (
        roughness(),
        1.0f64..=3.0,
        any::<bool>(),
        [unit(), unit(), unit()],
        [unit(), unit(), unit()],
        unit(),
        unit(),
        (polar(), polar(), 0.0f64..(2.0 * PI)),
    )
        .prop_map(
            |(r, ior, metal, f0_metal, base_color, metallic, reflectance, (tv, tl, phi))| Phys {
                perceptual_roughness: r,
                ior,
                metal,
                f0_metal,
                base_color,
                metallic,
                reflectance,
                theta_v: tv,
                theta_l: tl,
                phi,
            },
        )
}

/// A batch of parameter sets: one proptest case, run in one dispatch. Shrinking removes
/// elements until one failing set is left, then shrinks its values.
pub fn batch(size: usize) -> impl Strategy<Value = Vec<Phys>> {
    proptest::collection::vec(phys(), 1..=size)
}

/// Draw `n` parameter sets from the strategies with a fixed seed (the CLI's cases): the same
/// (n, seed) always gives the same sets. Drawn in parallel, in blocks with their own seeds.
pub fn sample(n: usize, seed: u64) -> Vec<Phys> {
    use proptest::strategy::ValueTree;
    use proptest::test_runner::{Config, RngAlgorithm, TestRng, TestRunner};
    use rayon::prelude::*;
    const BLOCK: usize = 4096;
    let blocks: Vec<usize> = (0..n.div_ceil(BLOCK)).collect();
    blocks
        .par_iter()
        .flat_map_iter(|&b| {
            let mut bytes = [0u8; 32];
            bytes[..8].copy_from_slice(&seed.to_le_bytes());
            bytes[8..16].copy_from_slice(&(b as u64).to_le_bytes());
            let rng = TestRng::from_seed(RngAlgorithm::ChaCha, &bytes);
            let mut runner = TestRunner::new_with_rng(Config::default(), rng);
            let s = phys();
            let m = BLOCK.min(n - b * BLOCK);
            (0..m)
                .map(|_| s.new_tree(&mut runner).expect("strategy").current())
                .collect::<Vec<_>>()
        })
        .collect()
}

// ------------------------------------------------------------------ the hard-case catalog

/// Boundary values of every parameter (REFERENCE.md, "Hard cases seen in real engines"):
/// roughness 0, tiny, the floor and 1; cosines 1, tiny and 0 (angles 0, near and at the horizon);
/// l = v (φ = 0, θl = θv), l = −v (both at the horizon, φ = π), the mirror direction (φ = π,
/// θl = θv); IoR 1 and 3; f0 0 and 1.
pub fn catalog() -> Vec<Phys> {
    let roughness = [0.0, 1e-4, 0.01, 0.045, 0.5, 1.0];
    let angles = [0.0, 1e-4, 0.25 * PI, FRAC_PI_2 - 1e-4, FRAC_PI_2];
    let phis = [0.0, FRAC_PI_2, PI];
    let fresnel: [(bool, f64, [f64; 3]); 4] = [
        (false, 1.0, [0.0; 3]),
        (false, 3.0, [0.0; 3]),
        (true, 1.5, [0.0; 3]),
        (true, 1.5, [1.0; 3]),
    ];
    let materials: [([f64; 3], f64, f64); 3] = [
        ([0.0; 3], 0.0, 0.0),
        ([1.0; 3], 1.0, 1.0),
        ([0.5, 0.2, 0.9], 0.5, 0.5),
    ];
    let mut out = Vec::new();
    for &r in &roughness {
        for &tv in &angles {
            for &tl in &angles {
                for &phi in &phis {
                    for &(metal, ior, f0_metal) in &fresnel {
                        for &(base_color, metallic, reflectance) in &materials {
                            out.push(Phys {
                                perceptual_roughness: r,
                                ior,
                                metal,
                                f0_metal,
                                base_color,
                                metallic,
                                reflectance,
                                theta_v: tv,
                                theta_l: tl,
                                phi,
                            });
                        }
                    }
                }
            }
        }
    }
    out
}
