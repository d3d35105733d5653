//! Ground truth for area lights: the light's reflected luminance ∫ L f(v, l) ⟨n·l⟩ dl by Monte
//! Carlo, sampling the light by solid angle (a cone for a sphere, Ureña et al.'s spherical
//! rectangle, the disk by area) and the BRDF (cosine, or GGX visible normals), combined by
//! multiple importance sampling with the balance heuristic (Veach 1997, one sample of each per
//! iteration). Every estimate carries its standard error. Frame: n = +z, the shading point at
//! the origin.

use super::sampling::{
    frame, ggx_visible_pdf, sample_cone, sample_cosine, sample_ggx_visible, sample_sphere, Rng,
    SphericalRectangle,
};
use crate::brdf::{half_vector, F_Schlick, V_SmithGGXCorrelated, D_GGX};
use std::f64::consts::PI;
use wgsl_cpu::vec3::{cross, dot, length, normalize, Vec3};

type V = Vec3<f64>;

/// An emitter of uniform luminance, relative to the shading point.
#[derive(Clone, Copy, Debug)]
pub enum Emitter {
    Sphere {
        center: V,
        radius: f64,
    },
    /// One-sided: emits along `normal`.
    Disk {
        center: V,
        normal: V,
        radius: f64,
    },
    /// One-sided: emits along right × up.
    Rectangle {
        center: V,
        right: V,
        up: V,
        half_width: f64,
        half_height: f64,
    },
    /// A capsule: the cylinder of `radius` about the segment p0 p1 and two half-spheres.
    Tube {
        p0: V,
        p1: V,
        radius: f64,
    },
}

/// Where the ray from the origin along the unit vector d first meets the capsule, with the
/// outward normal there.
fn capsule_hit(p0: V, p1: V, radius: f64, d: V) -> Option<(f64, V)> {
    let along = p1 - p0;
    let len = length(along);
    let mut best: Option<(f64, V)> = None;
    let mut keep = |t: f64, normal: V| {
        if t > 0.0 && best.is_none_or(|(b, _)| t < b) {
            best = Some((t, normal));
        }
    };
    // the cylinder: |(t d − p0) − ((t d − p0)·a) a|² = r², with 0 ≤ (t d − p0)·a ≤ len
    if len > 0.0 {
        let a = along.scale(1.0 / len);
        let (dd, o) = (d - a.scale(dot(d, a)), -p0 - a.scale(dot(-p0, a)));
        let (qa, qb, qc) = (dot(dd, dd), 2.0 * dot(dd, o), dot(o, o) - radius * radius);
        let disc = qb * qb - 4.0 * qa * qc;
        if qa > 0.0 && disc >= 0.0 {
            for sign in [-1.0, 1.0] {
                let t = (-qb + sign * disc.sqrt()) / (2.0 * qa);
                let x = d.scale(t) - p0;
                let s = dot(x, a);
                if (0.0..=len).contains(&s) {
                    keep(t, normalize(x - a.scale(s)));
                }
            }
        }
    }
    // the caps: the sphere about each end, on its outer side
    for (c, outward) in [(p0, -1.0), (p1, 1.0)] {
        let b = dot(d, c);
        let disc = b * b - (dot(c, c) - radius * radius);
        if disc >= 0.0 {
            for sign in [-1.0, 1.0] {
                let t = b + sign * disc.sqrt();
                let x = d.scale(t);
                let side = if len > 0.0 {
                    dot(x - c, along) * outward
                } else {
                    1.0
                };
                if side >= 0.0 {
                    keep(t, (x - c).scale(1.0 / radius));
                }
            }
        }
    }
    best
}

impl Emitter {
    /// Whether the ray from the origin along the unit vector d meets the emitting side.
    pub fn hits(&self, d: V) -> bool {
        match *self {
            Emitter::Sphere { center, radius } => {
                // |t d − c|² = r² has a root t > 0
                let b = dot(d, center);
                let c = dot(center, center) - radius * radius;
                c < 0.0 || (b > 0.0 && b * b >= c)
            }
            Emitter::Disk {
                center,
                normal,
                radius,
            } => {
                let dn = dot(d, normal);
                if dn >= 0.0 {
                    return false;
                }
                let t = dot(center, normal) / dn;
                t > 0.0 && length(d.scale(t) - center) <= radius
            }
            Emitter::Rectangle {
                center,
                right,
                up,
                half_width,
                half_height,
            } => {
                let normal = cross(right, up);
                let dn = dot(d, normal);
                if dn >= 0.0 {
                    return false;
                }
                let t = dot(center, normal) / dn;
                let q = d.scale(t) - center;
                t > 0.0 && dot(q, right).abs() <= half_width && dot(q, up).abs() <= half_height
            }
            Emitter::Tube { p0, p1, radius } => capsule_hit(p0, p1, radius, d).is_some(),
        }
    }

    /// A direction to the light drawn by solid angle, and its density; None where the sample
    /// sees no emitting surface (the back of a one-sided light).
    pub fn sample(&self, u1: f64, u2: f64) -> Option<(V, f64)> {
        match *self {
            Emitter::Sphere { center, radius } => {
                let d2 = dot(center, center);
                if d2 <= radius * radius {
                    return Some(sample_sphere(u1, u2));
                }
                let cos_max = (1.0 - radius * radius / d2).max(0.0).sqrt();
                Some(sample_cone(normalize(center), cos_max, u1, u2))
            }
            Emitter::Disk {
                center,
                normal,
                radius,
            } => {
                let (a, b) = frame(normal);
                let (r, phi) = (radius * u1.sqrt(), 2.0 * PI * u2);
                let p = center + a.scale(r * phi.cos()) + b.scale(r * phi.sin());
                let d = normalize(p);
                let cos_l = -dot(normal, d);
                (cos_l > 0.0).then(|| (d, dot(p, p) / (PI * radius * radius * cos_l)))
            }
            Emitter::Rectangle { .. } => {
                let (sr, front) = self.spherical_rectangle();
                if !front || sr.solid_angle <= 0.0 {
                    return None;
                }
                Some((normalize(sr.sample(u1, u2)), 1.0 / sr.solid_angle))
            }
            Emitter::Tube { p0, p1, radius } => {
                // uniform over the capsule's area: the body with probability 2πrℓ / A, else a
                // point of the sphere put on the cap on its side
                let along = p1 - p0;
                let len = length(along);
                let body = 2.0 * PI * radius * len;
                let area = body + 4.0 * PI * radius * radius;
                let (a, b) = frame(if len > 0.0 {
                    along.scale(1.0 / len)
                } else {
                    Vec3::new(0.0, 0.0, 1.0)
                });
                let pick = u1 * area;
                let p = if pick < body {
                    let (s, phi) = (pick / body, 2.0 * PI * u2);
                    let radial = a.scale(phi.cos()) + b.scale(phi.sin());
                    p0 + along.scale(s) + radial.scale(radius)
                } else {
                    let (w, _) = sample_sphere((pick - body) / (area - body), u2);
                    let c = if dot(w, along) < 0.0 { p0 } else { p1 };
                    c + w.scale(radius)
                };
                let d = normalize(p);
                // the sample counts only where the ray from the point reaches it first
                let (t, normal) = capsule_hit(p0, p1, radius, d)?;
                if (t - length(p)).abs() > 1e-9 * t.max(1.0) {
                    return None;
                }
                let cos_l = -dot(normal, d);
                (cos_l > 0.0).then(|| (d, t * t / (area * cos_l)))
            }
        }
    }

    /// The density `sample` gives the unit direction d (0 where d misses the emitting side).
    pub fn pdf(&self, d: V) -> f64 {
        if !self.hits(d) {
            return 0.0;
        }
        match *self {
            Emitter::Sphere { center, radius } => {
                let d2 = dot(center, center);
                if d2 <= radius * radius {
                    return 1.0 / (4.0 * PI);
                }
                let cos_max = (1.0 - radius * radius / d2).max(0.0).sqrt();
                1.0 / (2.0 * PI * (1.0 - cos_max))
            }
            Emitter::Disk {
                center,
                normal,
                radius,
            } => {
                let cos_l = -dot(normal, d);
                let t = dot(center, normal) / dot(d, normal);
                t * t / (PI * radius * radius * cos_l)
            }
            Emitter::Rectangle { .. } => 1.0 / self.spherical_rectangle().0.solid_angle,
            Emitter::Tube { p0, p1, radius } => {
                let len = length(p1 - p0);
                let area = 2.0 * PI * radius * len + 4.0 * PI * radius * radius;
                let (t, normal) = capsule_hit(p0, p1, radius, d).expect("hits");
                t * t / (area * -dot(normal, d))
            }
        }
    }

    /// A rectangle's sampler, and whether the origin sees its emitting side.
    fn spherical_rectangle(&self) -> (SphericalRectangle, bool) {
        let Emitter::Rectangle {
            center,
            right,
            up,
            half_width,
            half_height,
        } = *self
        else {
            unreachable!()
        };
        let (w, h) = (right.scale(half_width), up.scale(half_height));
        let corner = center - w - h;
        let sr = SphericalRectangle::new(corner, w.scale(2.0), h.scale(2.0));
        (sr, dot(cross(right, up), center) < 0.0)
    }
}

/// How the BRDF side of the estimator draws directions.
#[derive(Clone, Copy, Debug)]
pub enum BrdfSampling {
    /// Cosine-weighted: for a Lambertian integrand.
    Cosine,
    /// GGX visible normals of v for roughness α, mixed with cosine sampling for the diffuse lobe
    /// with probability `diffuse`.
    Ggx { v: V, a: f64, diffuse: f64 },
}

impl BrdfSampling {
    /// A direction and its density; None where the lobe draws nothing (a reflection below the
    /// horizon, or a view below it: its visible normals have no density).
    pub(crate) fn sample(&self, rng: &mut Rng) -> Option<(V, f64)> {
        let (u0, u1, u2) = (rng.uniform(), rng.uniform(), rng.uniform());
        let d = match *self {
            BrdfSampling::Cosine => sample_cosine(u1, u2).0,
            BrdfSampling::Ggx { v, a, diffuse } => {
                if u0 < diffuse {
                    sample_cosine(u1, u2).0
                } else if v.z <= 0.0 {
                    return None;
                } else {
                    sample_ggx_visible(v, a, u1, u2)?.0
                }
            }
        };
        Some((d, self.pdf(d)))
    }
    pub(crate) fn pdf(&self, d: V) -> f64 {
        if d.z <= 0.0 {
            return 0.0;
        }
        match *self {
            BrdfSampling::Cosine => d.z / PI,
            BrdfSampling::Ggx { v, a, diffuse } => {
                diffuse * d.z / PI + (1.0 - diffuse) * ggx_visible_pdf(v, d, a)
            }
        }
    }
}

/// Which strategies the estimator uses.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Strategy {
    Light,
    Brdf,
    /// Both, weighted by the balance heuristic.
    Mis,
}

/// A Monte Carlo estimate per colour channel with its standard error.
#[derive(Clone, Copy, Debug)]
pub struct McEstimate {
    pub value: [f64; 3],
    pub std_error: [f64; 3],
    pub samples: usize,
}

impl McEstimate {
    /// The mean and its standard error from the sums of `samples` draws and of their squares.
    pub(crate) fn from_sums(s: [f64; 3], s2: [f64; 3], samples: usize) -> McEstimate {
        let nf = samples as f64;
        let mean = s.map(|x| x / nf);
        McEstimate {
            value: mean,
            std_error: [0, 1, 2].map(|c| ((s2[c] / nf - mean[c] * mean[c]).max(0.0) / nf).sqrt()),
            samples,
        }
    }
}

/// ∫ L f(l) dl over the directions that see the emitter, f the BRDF times ⟨n·l⟩ (0 below the
/// horizon), from `n` iterations with a fixed seed.
pub fn reflected_luminance(
    emitter: &Emitter,
    luminance: f64,
    f: &dyn Fn(V) -> [f64; 3],
    brdf: BrdfSampling,
    strategy: Strategy,
    n: usize,
    seed: u64,
) -> McEstimate {
    let mut rng = Rng::new(seed);
    let (mut s, mut s2) = ([0.0; 3], [0.0; 3]);
    let light_pdf_weight = if strategy == Strategy::Brdf { 0.0 } else { 1.0 };
    let brdf_pdf_weight = if strategy == Strategy::Light {
        0.0
    } else {
        1.0
    };
    for _ in 0..n {
        let mut x = [0.0; 3];
        let mut add = |d: V, value: [f64; 3], pdf_sum: f64| {
            if pdf_sum > 0.0 && d.z > 0.0 {
                for c in 0..3 {
                    x[c] += luminance * value[c] / pdf_sum;
                }
            }
        };
        if strategy != Strategy::Brdf {
            let (u1, u2) = (rng.uniform(), rng.uniform());
            if let Some((d, pl)) = emitter.sample(u1, u2) {
                add(d, f(d), pl + brdf_pdf_weight * brdf.pdf(d));
            }
        }
        if strategy != Strategy::Light {
            if let Some((d, pb)) = brdf.sample(&mut rng) {
                if emitter.hits(d) {
                    add(d, f(d), pb + light_pdf_weight * emitter.pdf(d));
                }
            }
        }
        for c in 0..3 {
            s[c] += x[c];
            s2[c] += x[c] * x[c];
        }
    }
    McEstimate::from_sums(s, s2, n)
}

/// The illuminance E = ∫ L ⟨n·l⟩ dl (what the diffuse kernels approximate), by MIS with cosine
/// sampling; the estimate's three channels are equal.
pub fn illuminance(emitter: &Emitter, luminance: f64, n: usize, seed: u64) -> McEstimate {
    let cos = |d: V| [d.z.max(0.0); 3];
    reflected_luminance(
        emitter,
        luminance,
        &cos,
        BrdfSampling::Cosine,
        Strategy::Mis,
        n,
        seed,
    )
}

/// The specular lobe D V F ⟨n·l⟩ of the standard model with α = r² and Frostbite's ⟨n·v⟩ guard,
/// the integrand of the specular kernels' ground truth.
pub fn specular_lobe(v: V, l: V, f0: V, f90: f64, a: f64) -> [f64; 3] {
    if l.z <= 0.0 {
        return [0.0; 3];
    }
    let n = Vec3::new(0.0, 0.0, 1.0);
    let h = half_vector(n, v, l);
    let nov = v.z.abs() + 1e-5;
    let lobe = D_GGX(h.z.clamp(0.0, 1.0), a) * V_SmithGGXCorrelated(nov, l.z, a);
    F_Schlick(f0, f90, dot(l, h).clamp(0.0, 1.0))
        .scale(lobe * l.z)
        .to_array()
}

/// The specular luminance of an emitter: ∫ L D V F ⟨n·l⟩ dl, by MIS with GGX visible normals.
#[allow(clippy::too_many_arguments)]
pub fn specular_luminance(
    emitter: &Emitter,
    luminance: f64,
    v: V,
    f0: V,
    f90: f64,
    a: f64,
    n: usize,
    seed: u64,
) -> McEstimate {
    let f = |d: V| specular_lobe(v, d, f0, f90, a);
    let sampling = BrdfSampling::Ggx { v, a, diffuse: 0.0 };
    reflected_luminance(emitter, luminance, &f, sampling, Strategy::Mis, n, seed)
}
