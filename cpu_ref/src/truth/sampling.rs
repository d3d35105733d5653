//! Random numbers and the direction samplers the Monte Carlo ground truth draws from, each with
//! its solid-angle density. The shading frame has n = +z; the shading point is the origin.

use std::f64::consts::PI;
use wgsl_cpu::vec3::{cross, dot, length, normalize, Vec3};

type V = Vec3<f64>;

/// SplitMix64 (Steele, Lea & Flood 2014): a fixed seed gives the same numbers everywhere.
#[derive(Clone, Debug)]
pub struct Rng(u64);

impl Rng {
    pub fn new(seed: u64) -> Self {
        Rng(seed ^ 0x9E37_79B9_7F4A_7C15)
    }
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    /// Uniform in [0, 1), 53 random bits.
    pub fn uniform(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }
    /// Uniform in [0, 1], both ends included.
    pub fn closed_uniform(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / ((1u64 << 53) - 1) as f64
    }
    /// Uniform over 0..n (Lemire's multiply-shift; its bias is below n/2⁶⁴).
    pub fn below(&mut self, n: u32) -> u32 {
        ((self.next_u64() as u128 * n as u128) >> 64) as u32
    }
}

/// Two unit vectors completing w to an orthonormal frame (Duff et al. 2017).
pub fn frame(w: V) -> (V, V) {
    let s = 1f64.copysign(w.z);
    let a = -1.0 / (s + w.z);
    let b = w.x * w.y * a;
    (
        Vec3::new(1.0 + s * w.x * w.x * a, s * b, -s * w.x),
        Vec3::new(b, s + w.y * w.y * a, -w.y),
    )
}

/// Uniform over the cone of half-angle acos(cos_max) about the unit axis w; density
/// 1 / (2π (1 − cos_max)).
pub fn sample_cone(w: V, cos_max: f64, u1: f64, u2: f64) -> (V, f64) {
    let cos = 1.0 - u1 * (1.0 - cos_max);
    let sin = (1.0 - cos * cos).max(0.0).sqrt();
    let phi = 2.0 * PI * u2;
    let (a, b) = frame(w);
    let d = w.scale(cos) + a.scale(sin * phi.cos()) + b.scale(sin * phi.sin());
    (d, 1.0 / (2.0 * PI * (1.0 - cos_max)))
}

/// Uniform over the sphere; density 1 / 4π.
pub fn sample_sphere(u1: f64, u2: f64) -> (V, f64) {
    let z = 1.0 - 2.0 * u1;
    let s = (1.0 - z * z).max(0.0).sqrt();
    let phi = 2.0 * PI * u2;
    (Vec3::new(s * phi.cos(), s * phi.sin(), z), 1.0 / (4.0 * PI))
}

/// Cosine-weighted over the upper hemisphere; density ⟨n·l⟩ / π.
pub fn sample_cosine(u1: f64, u2: f64) -> (V, f64) {
    let s = u1.sqrt();
    let phi = 2.0 * PI * u2;
    let z = (1.0 - u1).max(0.0).sqrt();
    (Vec3::new(s * phi.cos(), s * phi.sin(), z), z / PI)
}

/// GGX's Smith Λ for a direction at cos θ from n: (√(1 + α² tan²θ) − 1) / 2 (Heitz 2014, eq. 72).
fn smith_lambda(cos: f64, a: f64) -> f64 {
    let c2 = (cos * cos).max(1e-300);
    let t2 = (1.0 - c2).max(0.0) / c2;
    0.5 * ((1.0 + a * a * t2).sqrt() - 1.0)
}

/// GGX's D(h) = α² / (π ((α² − 1) cos²θh + 1)²).
fn ggx_d(cos_h: f64, a: f64) -> f64 {
    let a2 = a * a;
    let t = (a2 - 1.0) * cos_h * cos_h + 1.0;
    a2 / (PI * t * t)
}

/// The density of l = reflect(−v, h) when h is drawn from GGX's visible normals of v (Heitz 2018):
/// D_v(h) / (4 ⟨v·h⟩), D_v(h) = G1(v) ⟨v·h⟩⁺ D(h) / ⟨n·v⟩.
pub fn ggx_visible_pdf(v: V, l: V, a: f64) -> f64 {
    if l.z <= 0.0 || v.z <= 0.0 {
        return 0.0;
    }
    let h = normalize(v + l);
    let vh = dot(v, h);
    if vh <= 0.0 {
        return 0.0;
    }
    let g1 = 1.0 / (1.0 + smith_lambda(v.z, a));
    let dv = g1 * vh * ggx_d(h.z, a) / v.z;
    dv / (4.0 * vh)
}

/// l from GGX's visible normals of v (Heitz 2018, "Sampling the GGX Distribution of Visible
/// Normals", section 2), or None when the reflection falls below the horizon.
pub fn sample_ggx_visible(v: V, a: f64, u1: f64, u2: f64) -> Option<(V, f64)> {
    // the view in the hemisphere configuration (stretched by α)
    let vh = normalize(Vec3::new(a * v.x, a * v.y, v.z));
    let len2 = vh.x * vh.x + vh.y * vh.y;
    let t1 = if len2 > 0.0 {
        Vec3::new(-vh.y, vh.x, 0.0).scale(1.0 / len2.sqrt())
    } else {
        Vec3::new(1.0, 0.0, 0.0)
    };
    let t2 = cross(vh, t1);
    // a point on the projected disk, squeezed towards the visible half
    let r = u1.sqrt();
    let phi = 2.0 * PI * u2;
    let p1 = r * phi.cos();
    let s = 0.5 * (1.0 + vh.z);
    let p2 = (1.0 - s) * (1.0 - p1 * p1).max(0.0).sqrt() + s * r * phi.sin();
    let nh = t1.scale(p1) + t2.scale(p2) + vh.scale((1.0 - p1 * p1 - p2 * p2).max(0.0).sqrt());
    // back to the ellipsoid configuration
    let h = normalize(Vec3::new(a * nh.x, a * nh.y, nh.z.max(0.0)));
    let l = h.scale(2.0 * dot(v, h)) - v;
    if l.z <= 0.0 {
        return None;
    }
    Some((l, ggx_visible_pdf(v, l, a)))
}

/// A rectangle prepared for uniform sampling of the solid angle it subtends (Ureña, Fajardo &
/// King 2013, "An Area-Preserving Parametrization for Spherical Rectangles").
pub struct SphericalRectangle {
    x: V,
    y: V,
    z: V,
    x0: f64,
    x1: f64,
    y0: f64,
    y1: f64,
    z0: f64,
    b0: f64,
    b1: f64,
    k: f64,
    /// The solid angle; the density of every sample is 1 / solid_angle.
    pub solid_angle: f64,
}

impl SphericalRectangle {
    /// The rectangle with corner s and edges ex, ey, seen from the origin.
    pub fn new(s: V, ex: V, ey: V) -> Self {
        let (exl, eyl) = (length(ex), length(ey));
        let x = ex.scale(1.0 / exl);
        let y = ey.scale(1.0 / eyl);
        let mut z = cross(x, y);
        let (x0, y0) = (dot(s, x), dot(s, y));
        let mut z0 = dot(s, z);
        if z0 > 0.0 {
            z0 = -z0;
            z = -z;
        }
        let (x1, y1) = (x0 + exl, y0 + eyl);
        let v00 = Vec3::new(x0, y0, z0);
        let v01 = Vec3::new(x0, y1, z0);
        let v10 = Vec3::new(x1, y0, z0);
        let v11 = Vec3::new(x1, y1, z0);
        let n0 = normalize(cross(v00, v10));
        let n1 = normalize(cross(v10, v11));
        let n2 = normalize(cross(v11, v01));
        let n3 = normalize(cross(v01, v00));
        let ang = |a: V, b: V| (-dot(a, b)).clamp(-1.0, 1.0).acos();
        let (g0, g1, g2, g3) = (ang(n0, n1), ang(n1, n2), ang(n2, n3), ang(n3, n0));
        let k = 2.0 * PI - g2 - g3;
        SphericalRectangle {
            x,
            y,
            z,
            x0,
            x1,
            y0,
            y1,
            z0,
            b0: n0.z,
            b1: n2.z,
            k,
            solid_angle: g0 + g1 - k,
        }
    }

    /// The point of the rectangle for (u, v) ∈ [0, 1)², uniform in solid angle.
    pub fn sample(&self, u: f64, v: f64) -> V {
        let au = u * self.solid_angle + self.k;
        let fu = (au.cos() * self.b0 - self.b1) / au.sin();
        let cu = (1.0f64.copysign(fu) / (fu * fu + self.b0 * self.b0).sqrt()).clamp(-1.0, 1.0);
        let xu = (-(cu * self.z0) / (1.0 - cu * cu).max(1e-300).sqrt()).clamp(self.x0, self.x1);
        let d = (xu * xu + self.z0 * self.z0).sqrt();
        let h0 = self.y0 / (d * d + self.y0 * self.y0).sqrt();
        let h1 = self.y1 / (d * d + self.y1 * self.y1).sqrt();
        let hv = h0 + v * (h1 - h0);
        let hv2 = hv * hv;
        let yv = if hv2 < 1.0 - 1e-12 {
            hv * d / (1.0 - hv2).sqrt()
        } else {
            self.y1
        };
        self.x.scale(xu) + self.y.scale(yv) + self.z.scale(self.z0)
    }
}

/// Mean and standard error of n draws (for the truth modules' tests).
#[cfg(test)]
pub(crate) fn mean_se(n: usize, mut draw: impl FnMut() -> f64) -> (f64, f64) {
    let (mut s, mut s2) = (0.0, 0.0);
    for _ in 0..n {
        let x = draw();
        s += x;
        s2 += x * x;
    }
    let m = s / n as f64;
    (m, ((s2 / n as f64 - m * m).max(0.0) / n as f64).sqrt())
}

#[cfg(test)]
mod tests {
    use super::*;

    // Tolerances are 4 standard errors of the estimates compared (a normal tail of 6e-5; the
    // seeds are fixed, so a pass is reproducible).

    #[test]
    fn the_uniform_sphere_density_measures_the_hemisphere() {
        let mut rng = Rng::new(1);
        let (m, se) = mean_se(200_000, || {
            let (d, pdf) = sample_sphere(rng.uniform(), rng.uniform());
            if d.z > 0.0 {
                1.0 / pdf
            } else {
                0.0
            }
        });
        assert!((m - 2.0 * PI).abs() <= 4.0 * se, "{m} ± {se}");
    }

    #[test]
    fn the_visible_normal_density_matches_its_sampler() {
        // ∫ pdf(l) dl over the upper hemisphere is the probability that a visible-normal sample
        // reflects above the horizon: estimate it by cosine-sampled l and by counting samples.
        let mut rng = Rng::new(2);
        for &(theta, a) in &[(0.6f64, 0.5f64), (1.3, 0.9), (0.2, 0.2)] {
            let v = Vec3::new(theta.sin(), 0.0, theta.cos());
            let (m1, se1) = mean_se(400_000, || {
                let (l, pdf) = sample_cosine(rng.uniform(), rng.uniform());
                ggx_visible_pdf(v, l, a) / pdf
            });
            let (m2, se2) = mean_se(400_000, || {
                sample_ggx_visible(v, a, rng.uniform(), rng.uniform()).map_or(0.0, |_| 1.0)
            });
            let tol = 4.0 * (se1 * se1 + se2 * se2).sqrt();
            assert!(
                (m1 - m2).abs() <= tol,
                "θ {theta} α {a}: {m1} ± {se1} vs {m2} ± {se2}"
            );
        }
    }

    #[test]
    fn spherical_rectangle_samples_lie_on_the_rectangle() {
        let s = Vec3::new(-0.5, -0.3, 1.0);
        let (ex, ey) = (Vec3::new(1.0, 0.0, 0.2), Vec3::new(0.0, 0.8, 0.0));
        let r = SphericalRectangle::new(s, ex, ey);
        let mut rng = Rng::new(2);
        let nrm = normalize(cross(ex, ey));
        for _ in 0..1000 {
            let p = r.sample(rng.uniform(), rng.uniform());
            // on the plane and within the edges
            assert!(dot(p - s, nrm).abs() < 1e-9);
            let (a, b) = (dot(p - s, ex) / dot(ex, ex), dot(p - s, ey) / dot(ey, ey));
            assert!((-1e-9..=1.0 + 1e-9).contains(&a) && (-1e-9..=1.0 + 1e-9).contains(&b));
        }
    }
}
