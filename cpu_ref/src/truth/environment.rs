//! Ground truth for image based lighting: the reflected radiance ∫ L(l) f(v, l) ⟨n·l⟩⁺ dl of a
//! cubemap environment, L(l) the level-0 bilinear, seamless lookup a GPU fetch at lod 0 returns.
//! Monte Carlo with two strategies: the environment, sampled by texel luminance × solid angle from
//! a cumulative table (piecewise-constant 2D sampling, Pharr, Jakob & Humphreys, "Physically Based
//! Rendering", 4th ed., sections A.5 and 12.5), and the BRDF (cosine, or GGX visible normals),
//! combined by multiple importance sampling with the balance heuristic (Veach 1997, "Robust Monte
//! Carlo Methods for Light Transport Simulation", chapter 9; one sample of each per iteration).
//! Every estimate carries its standard error. The environment, n, v and l are in world space; the
//! BRDF side works in the frame (t, b, n) that `frame` completes.

use super::lights::{specular_lobe, BrdfSampling, McEstimate, Strategy};
use super::sampling::{frame, Rng};
use crate::brdf::{half_vector, Fd_Burley, Fd_Lambert};
use std::f64::consts::PI;
use wgsl_cpu::texture::cubemap::{
    face_coordinates, face_direction, normalize, texel_solid_angle, Cubemap, Level,
};
use wgsl_cpu::vec3::{dot, Vec3};

type V = Vec3<f64>;

/// The share of environment samples drawn by solid angle alone. It keeps the density at least a
/// tenth of solid-angle sampling's everywhere, so L f ⟨n·l⟩ / pdf stays bounded for
/// environment-only sampling even where the luminance table sees no radiance that the fetch
/// returns (colours whose luminance is ≤ 0 but with a positive channel), at a cost of at most
/// 1 / 0.9 ≈ 1.11 in the second moment where the table fits the integrand (pdf ≥ 0.9 p_table).
const DEFENSIVE_SHARE: f64 = 0.1;

/// Samples directions from a cubemap's level 0: a texel with probability ∝ luminance × solid
/// angle (mixed with `DEFENSIVE_SHARE` ∝ solid angle), then a uniform point of its (s, t) square.
///
/// A texel's luminance is that of the bilinear radiance averaged over the texel, not the texel's
/// own value: the filter spreads a texel half a texel into its neighbours, and a sun smaller than
/// a texel would otherwise leave its bright fringe in black texels, sampled only by the defensive
/// share (the fringe then dominates the variance). A bilinear function's mean over a rectangle is
/// its value at the centre, so the mean over the texel is the mean of its four quadrants' centres,
/// at ±¼ texel: taps weighted (1, 6, 1)/8 along each axis over the 3 × 3 neighbourhood. Within a
/// texel the radiance is then at most 16 times the table's (a corner tap: ¼ against 1/64), so
/// L / pdf is bounded.
#[derive(Clone, Debug)]
pub struct EnvironmentSampler {
    width: usize,
    /// Per texel (face-major, then row-major as in `Level::faces`), its probability.
    prob: Vec<f64>,
    /// The running sums of `prob`, for the binary search.
    cdf: Vec<f64>,
}

/// Rec. 709 luminance of linear RGB; negative or non-finite radiance counts as none.
fn luminance(c: [f64; 3]) -> f64 {
    let y = 0.2126 * c[0] + 0.7152 * c[1] + 0.0722 * c[2];
    if y.is_finite() {
        y.max(0.0)
    } else {
        0.0
    }
}

/// The luminance of the bilinear radiance averaged over texel (i, j) of a face.
fn texel_mean_luminance(level: &Level, face: usize, i: usize, j: usize) -> f64 {
    const TAP: [f64; 3] = [0.125, 0.75, 0.125];
    let mut sum = 0.0;
    for (dj, wj) in TAP.iter().enumerate() {
        for (di, wi) in TAP.iter().enumerate() {
            let (x, y) = (i as i64 + di as i64 - 1, j as i64 + dj as i64 - 1);
            sum += wi * wj * luminance(level.texel(face, x, y));
        }
    }
    sum
}

impl EnvironmentSampler {
    pub fn new(cube: &Cubemap) -> Self {
        let level = &cube.levels[0];
        let w = level.width;
        assert!(w > 0, "an environment of empty faces");
        let omega: Vec<f64> = (0..6 * w * w)
            .map(|k| texel_solid_angle(w, k % w, (k / w) % w))
            .collect();
        let power: Vec<f64> = (0..6 * w * w)
            .map(|k| texel_mean_luminance(level, k / (w * w), k % w, (k / w) % w) * omega[k])
            .collect();
        let total: f64 = power.iter().sum();
        // a black (or unusable) map is sampled by solid angle alone
        let share = if total > 0.0 && total.is_finite() {
            DEFENSIVE_SHARE
        } else {
            1.0
        };
        let prob: Vec<f64> = power
            .iter()
            .zip(&omega)
            .map(|(&p, &o)| {
                let lum = if share < 1.0 { p / total } else { 0.0 };
                (1.0 - share) * lum + share * o / (4.0 * PI)
            })
            .collect();
        let cdf = prob
            .iter()
            .scan(0.0, |acc, &p| {
                *acc += p;
                Some(*acc)
            })
            .collect();
        EnvironmentSampler {
            width: w,
            prob,
            cdf,
        }
    }

    /// The solid-angle density of texel k's probability at face coordinates (s, t).
    ///
    /// The point is uniform over the texel's square of area 1 / w² in (s, t), so its density there
    /// is p_k w². The face plane is at distance 1 along the major axis, with plane coordinates
    /// x = 2s − 1, y = 2t − 1 ∈ [−1, 1], so dA = dx dy = 4 ds dt. Seen from the centre, a patch
    /// dA at distance r = √(1 + x² + y²) whose normal makes the angle θ with the ray, cos θ = 1/r,
    /// subtends dω = dA cos θ / r² = dA / (1 + x² + y²)^{3/2}. Hence ds dt / dω =
    /// (1 + x² + y²)^{3/2} / 4 and pdf(ω) = p_k w² (1 + x² + y²)^{3/2} / 4.
    fn density(&self, k: usize, s: f64, t: f64) -> f64 {
        let (x, y) = (2.0 * s - 1.0, 2.0 * t - 1.0);
        let w2 = (self.width * self.width) as f64;
        self.prob[k] * w2 * (1.0 + x * x + y * y).powf(1.5) / 4.0
    }

    /// The texel of a face under (s, t), as `sample` places its points: ⌊s w⌋, ⌊t w⌋ (s = 1 on
    /// the last texel).
    fn texel(&self, face: usize, s: f64, t: f64) -> usize {
        let w = self.width;
        let index = |x: f64| ((x * w as f64).floor().max(0.0) as usize).min(w - 1);
        (face * w + index(t)) * w + index(s)
    }

    /// A unit direction for u1, u2, u3 ∈ [0, 1), and its solid-angle density.
    pub fn sample(&self, u1: f64, u2: f64, u3: f64) -> ([f64; 3], f64) {
        let w = self.width;
        let last = self.cdf.len() - 1;
        let target = u1 * self.cdf[last];
        let k = self.cdf.partition_point(|&c| c <= target).min(last);
        let (face, j, i) = (k / (w * w), (k / w) % w, k % w);
        let (s, t) = ((i as f64 + u2) / w as f64, (j as f64 + u3) / w as f64);
        (normalize(face_direction(face, s, t)), self.density(k, s, t))
    }

    /// The density `sample` gives the direction d (any length), w.r.t. solid angle.
    pub fn pdf(&self, d: [f64; 3]) -> f64 {
        let (face, s, t) = face_coordinates(d);
        if !(s.is_finite() && t.is_finite()) {
            return 0.0;
        }
        self.density(self.texel(face, s, t), s, t)
    }
}

/// How the BRDF side draws directions: `lights::BrdfSampling` without its view, which the
/// integrator supplies in its local frame (so v is not given twice, in two frames).
#[derive(Clone, Copy, Debug)]
pub enum LobeSampling {
    /// Cosine-weighted: for a Lambertian integrand.
    Cosine,
    /// GGX visible normals for roughness α, mixed with cosine sampling for the diffuse lobe with
    /// probability `diffuse`.
    Ggx { a: f64, diffuse: f64 },
}

impl LobeSampling {
    /// The sampler for the local view v (with v below the horizon the visible normals draw
    /// nothing: their density is 0).
    fn with_view(self, v: V) -> BrdfSampling {
        match self {
            LobeSampling::Cosine => BrdfSampling::Cosine,
            LobeSampling::Ggx { a, diffuse } => BrdfSampling::Ggx { v, a, diffuse },
        }
    }
}

/// World ↔ local for the frame (t, b, n).
struct Frame {
    t: V,
    b: V,
    n: V,
}

impl Frame {
    fn new(n: V) -> Self {
        let (t, b) = frame(n);
        Frame { t, b, n }
    }
    fn local(&self, d: V) -> V {
        Vec3::new(dot(d, self.t), dot(d, self.b), dot(d, self.n))
    }
    fn world(&self, l: V) -> V {
        self.t.scale(l.x) + self.b.scale(l.y) + self.n.scale(l.z)
    }
}

fn vec(d: [f64; 3]) -> V {
    Vec3::new(d[0], d[1], d[2])
}

/// ∫ L(l) f(l) ⟨n·l⟩⁺ dl, L the cubemap at lod 0 and f(l) the BRDF f(v, l) for world-space l
/// (called only above the horizon), from `samples` iterations with a fixed seed. n and v are
/// world-space unit vectors; `env` must be built from `cube`. `Strategy::Light` samples the
/// environment only.
#[allow(clippy::too_many_arguments)]
pub fn reflected_radiance(
    cube: &Cubemap,
    env: &EnvironmentSampler,
    n: [f64; 3],
    v: [f64; 3],
    f: &dyn Fn([f64; 3]) -> [f64; 3],
    brdf: LobeSampling,
    strategy: Strategy,
    samples: usize,
    seed: u64,
) -> McEstimate {
    let fr = Frame::new(vec(n));
    let brdf = brdf.with_view(fr.local(vec(v)));
    let mut rng = Rng::new(seed);
    let (mut s, mut s2) = ([0.0; 3], [0.0; 3]);
    let (use_env, use_brdf) = (strategy != Strategy::Brdf, strategy != Strategy::Light);
    for _ in 0..samples {
        let mut x = [0.0; 3];
        // d world, l the same direction in the local frame
        let mut add = |d: V, l: V, pdf_sum: f64| {
            if pdf_sum > 0.0 && l.z > 0.0 {
                let d = d.to_array();
                let (radiance, value) = (cube.sample_level(d, 0.0), f(d));
                for c in 0..3 {
                    x[c] += radiance[c] * value[c] * l.z / pdf_sum;
                }
            }
        };
        if use_env {
            let (d, pe) = env.sample(rng.uniform(), rng.uniform(), rng.uniform());
            let (d, l) = (vec(d), fr.local(vec(d)));
            let pb = if use_brdf { brdf.pdf(l) } else { 0.0 };
            add(d, l, pe + pb);
        }
        if use_brdf {
            if let Some((l, pb)) = brdf.sample(&mut rng) {
                let d = fr.world(l);
                let pe = if use_env { env.pdf(d.to_array()) } else { 0.0 };
                add(d, l, pb + pe);
            }
        }
        for c in 0..3 {
            s[c] += x[c];
            s2[c] += x[c] * x[c];
        }
    }
    McEstimate::from_sums(s, s2, samples)
}

/// The specular radiance ∫ L D V F ⟨n·l⟩ dl of the standard model (α = r², `specular_lobe`'s
/// guards), by MIS of the environment and GGX visible normals.
#[allow(clippy::too_many_arguments)]
pub fn specular_radiance(
    cube: &Cubemap,
    env: &EnvironmentSampler,
    n: [f64; 3],
    v: [f64; 3],
    f0: [f64; 3],
    f90: f64,
    perceptual_roughness: f64,
    samples: usize,
    seed: u64,
) -> McEstimate {
    let a = perceptual_roughness * perceptual_roughness;
    let fr = Frame::new(vec(n));
    let v_local = fr.local(vec(v));
    // specular_lobe includes ⟨n·l⟩, which the integrator applies itself; f is called with l
    // above the horizon only, so the division is safe
    let f = |d: [f64; 3]| {
        let l = fr.local(vec(d));
        specular_lobe(v_local, l, vec(f0), f90, a).map(|c| c / l.z)
    };
    let sampling = LobeSampling::Ggx { a, diffuse: 0.0 };
    reflected_radiance(cube, env, n, v, &f, sampling, Strategy::Mis, samples, seed)
}

/// The diffuse radiance ∫ L f_d ⟨n·l⟩ dl for albedo 1, f_d Frostbite's renormalized Burley (or
/// Lambert), with Frostbite's ⟨n·v⟩ = |n·v| + 1e-5, by MIS of the environment and cosine sampling.
#[allow(clippy::too_many_arguments)]
pub fn diffuse_radiance(
    cube: &Cubemap,
    env: &EnvironmentSampler,
    n: [f64; 3],
    v: [f64; 3],
    perceptual_roughness: f64,
    lambert: bool,
    samples: usize,
    seed: u64,
) -> McEstimate {
    let (nw, vw) = (vec(n), vec(v));
    let nov = dot(nw, vw).abs() + 1e-5;
    let f = |d: [f64; 3]| {
        if lambert {
            return [Fd_Lambert::<f64>(); 3];
        }
        let l = vec(d);
        let h = half_vector(nw, vw, l);
        let (nol, loh) = (dot(nw, l).clamp(0.0, 1.0), dot(l, h).clamp(0.0, 1.0));
        [Fd_Burley(nov, nol, loh, perceptual_roughness); 3]
    };
    reflected_radiance(
        cube,
        env,
        n,
        v,
        &f,
        LobeSampling::Cosine,
        Strategy::Mis,
        samples,
        seed,
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::truth::albedo::{burley_albedo, specular_albedo};
    use crate::truth::sampling::{mean_se, sample_sphere};

    // Tolerances are 4 standard errors of the estimates compared (a normal tail of 6e-5; the
    // seeds are fixed, so a pass is reproducible), plus any quadrature's own error estimate.

    /// A unit vector at angle θ from n, in the plane of n and the frame's first tangent.
    fn at_angle(n: [f64; 3], theta: f64) -> [f64; 3] {
        let fr = Frame::new(vec(n));
        (fr.n.scale(theta.cos()) + fr.t.scale(theta.sin())).to_array()
    }

    const SUN: [f64; 3] = [0.3, 0.8, 0.52];

    /// A sun of angular radius 2° and radiance 1e5 in a sky of 0.05.
    fn sun_sky() -> Cubemap {
        let (sun, cos_max) = (normalize(SUN), 2f64.to_radians().cos());
        Cubemap::from_function(32, 4, move |d| {
            let c = d[0] * sun[0] + d[1] * sun[1] + d[2] * sun[2];
            [if c >= cos_max { 1e5 } else { 0.05 }; 3]
        })
    }

    /// A smooth, coloured environment with a broad bright lobe and black regions.
    fn gradient() -> Cubemap {
        Cubemap::from_function(8, 2, |d| {
            let up = d[1].max(0.0);
            [3.0 * up * up, 1.0 + d[0], (-d[2]).max(0.0)]
        })
    }

    fn constant() -> Cubemap {
        Cubemap::from_function(16, 2, |_| [1.0; 3])
    }

    #[test]
    fn the_environment_density_is_normalized_and_matches_its_sampler() {
        for (name, cube) in [("sun", sun_sky()), ("gradient", gradient())] {
            let env = EnvironmentSampler::new(&cube);
            let mut rng = Rng::new(3);
            // ∫ pdf dω = 1: uniform directions, pdf × 4π
            let (m, se) = mean_se(400_000, || {
                let (d, p) = sample_sphere(rng.uniform(), rng.uniform());
                env.pdf(d.to_array()) / p
            });
            assert!((m - 1.0).abs() <= 4.0 * se, "{name}: ∫ pdf = {m} ± {se}");
            // E[1 / pdf] = 4π under the sampler: its samples are distributed as its pdf says
            // (and cover the sphere)
            let (m, se) = mean_se(400_000, || {
                let (_, p) = env.sample(rng.uniform(), rng.uniform(), rng.uniform());
                1.0 / p
            });
            assert!(
                (m - 4.0 * PI).abs() <= 4.0 * se,
                "{name}: E[1/pdf] = {m} ± {se}"
            );
            // pdf finds the texel sample used, and the same Jacobian
            for _ in 0..20_000 {
                let (d, p) = env.sample(rng.uniform(), rng.uniform(), rng.uniform());
                let q = env.pdf(d);
                assert!(
                    p > 0.0 && (p - q).abs() <= 1e-9 * p,
                    "{name}: {d:?} {p} vs {q}"
                );
            }
        }
    }

    #[test]
    fn white_furnace_specular_matches_the_albedo_quadrature() {
        let cube = constant();
        let env = EnvironmentSampler::new(&cube);
        let tilted = normalize([0.4, -0.5, 0.77]);
        let cases = [(1.0, 1.0), (1.0, 0.1), (0.75, 0.5), (0.5, 0.1), (0.3, 0.7)];
        for (k, &(r, nov)) in cases.iter().enumerate() {
            let q = specular_albedo(r, nov, 256);
            for n in [[0.0, 0.0, 1.0], tilted] {
                let v = at_angle(n, f64::acos(nov));
                let e = specular_radiance(&cube, &env, n, v, [1.0; 3], 1.0, r, 200_000, k as u64);
                // specular_lobe's guard ⟨n·v⟩ + ε (ε = 1e-5) lowers V by a relative ≤ 2ε/⟨n·v⟩:
                // V's denominator grows by ε(⟨n·l⟩ ⟨n·v⟩(1 − α²)/A + B), each part ≤ 1/⟨n·v⟩ of
                // the denominator since A ≥ ⟨n·v⟩
                let guard = 2e-5 / nov * q.value;
                let tol = 4.0 * e.std_error[0] + q.error + guard;
                assert!(
                    (e.value[0] - q.value).abs() <= tol,
                    "r {r} n·v {nov} n {n:?}: {:?} vs {q:?}",
                    e
                );
            }
        }
    }

    #[test]
    fn white_furnace_diffuse_matches_the_albedo_quadrature() {
        let cube = constant();
        let env = EnvironmentSampler::new(&cube);
        let n = normalize([-0.2, 0.9, 0.3]);
        for &(r, nov) in &[(0.5, 0.3), (1.0, 0.9)] {
            let v = at_angle(n, f64::acos(nov));
            let q = burley_albedo(r, nov, 64);
            let e = diffuse_radiance(&cube, &env, n, v, r, false, 200_000, 7);
            // the guard ⟨n·v⟩ + ε moves S(⟨n·v⟩) by ≤ 5 |F_D90 − 1| ε ≤ 7.5 ε, relative to
            // S ≥ min(1, F_D90) ≥ r / 2: a relative ≤ 15 ε / r
            let tol = 4.0 * e.std_error[0] + q.error + 15e-5 / r * q.value;
            assert!((e.value[0] - q.value).abs() <= tol, "r {r}: {e:?} vs {q:?}");
            // Lambert's albedo is 1 exactly
            let e = diffuse_radiance(&cube, &env, n, v, r, true, 200_000, 8);
            assert!((e.value[0] - 1.0).abs() <= 4.0 * e.std_error[0], "{e:?}");
        }
    }

    /// The three strategies' estimates of one integral agree within 4 combined standard errors.
    fn assert_strategies_agree(
        cube: &Cubemap,
        n: [f64; 3],
        v: [f64; 3],
        r: f64,
        samples: usize,
    ) -> [McEstimate; 3] {
        let env = EnvironmentSampler::new(cube);
        let a = r * r;
        let fr = Frame::new(vec(n));
        let v_local = fr.local(vec(v));
        let f = |d: [f64; 3]| {
            let l = fr.local(vec(d));
            specular_lobe(v_local, l, Vec3::new(0.9, 0.5, 0.1), 1.0, a).map(|c| c / l.z)
        };
        let sampling = LobeSampling::Ggx { a, diffuse: 0.0 };
        let e = [Strategy::Light, Strategy::Brdf, Strategy::Mis]
            .map(|s| reflected_radiance(cube, &env, n, v, &f, sampling, s, samples, 11));
        for (i, j) in [(0, 1), (0, 2), (1, 2)] {
            for c in 0..3 {
                let (x, y) = (e[i], e[j]);
                let tol = 4.0 * x.std_error[c].hypot(y.std_error[c]);
                assert!(
                    x.value[c].is_finite() && (x.value[c] - y.value[c]).abs() <= tol,
                    "channel {c}: {x:?} vs {y:?}"
                );
            }
        }
        e
    }

    #[test]
    fn the_strategies_agree_on_a_constant_environment() {
        let n = normalize([0.4, -0.5, 0.77]);
        assert_strategies_agree(&constant(), n, at_angle(n, 0.9), 0.6, 200_000);
    }

    #[test]
    fn environment_sampling_finds_the_sun() {
        let n = normalize(SUN);
        let e = assert_strategies_agree(&sun_sky(), n, at_angle(n, 0.35), 0.7, 200_000);
        let [light, brdf, mis] = e;
        assert!(
            mis.value[0].is_finite() && mis.std_error[0].is_finite(),
            "{mis:?}"
        );
        // the sun's radiance times its solid angle dwarfs the sky: the estimate must see it
        assert!(mis.value[0] > 1.0, "{mis:?}");
        // by luminance, most environment samples land on the sun; the lobe's rarely do
        assert!(
            light.std_error[0] < brdf.std_error[0],
            "environment {light:?} vs BRDF {brdf:?}"
        );
    }
}
