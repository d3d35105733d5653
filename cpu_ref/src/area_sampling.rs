//! Monte Carlo illuminance of area lights on a shifted stratified grid: the twin of
//! shaders/area_sampling.wgsl. E = L ∫ ⟨n·l⟩⁺ over the light, as an average over the points
//! ((i + u0)/k, (j + u1)/k) of the unit square mapped onto the light, times the map's measure:
//! unbiased over the random offset (u0, u1) (Cranley and Patterson 1976), stratified by the grid.
//! The maps (the basis across an axis, the circle's rational parametrization) are the shader's
//! own, since the estimate depends on them; the measures are derived here.
#![allow(clippy::too_many_arguments)]

use crate::area::MAX_SIN_SIGMA_SQR;
use crate::sampling::{circle_point, orthonormal_tangent};
use std::f64::consts::PI;
use wgsl_cpu::vec3::{cross, dot, Vec3};
use wgsl_cpu::Real;

/// ⟨n·l⟩⁺ ⟨−m·l⟩⁺ / |p|², l = p/|p|: a point p of an emitter of outward normal m, per unit area
/// and luminance (the second cosine is also the visibility of a convex emitter's own surface).
pub fn area_element_illuminance<R: Real>(n: Vec3<R>, p: Vec3<R>, emitter_normal: Vec3<R>) -> R {
    let d2 = dot(p, p);
    let d = d2.sqrt();
    let cos_n = (dot(n, p) / d).max(R::zero());
    let cos_m = (-dot(emitter_normal, p) / d).max(R::zero());
    cos_n * cos_m / d2
}

/// The point (2x − 1, 2y − 1) of [−1, 1]² for (x, y) of the unit square.
fn centred<R: Real>(x: R, y: R) -> (R, R) {
    (R::c(2.0) * x - R::one(), R::c(2.0) * y - R::one())
}

/// Σ f(x, y) over the grid points of the unit square, divided by their number k².
fn grid_mean<R: Real>(strata: R, u0: R, u1: R, mut f: impl FnMut(R, R) -> R) -> R {
    let k = strata.hi().ceil().max(0.0) as usize;
    let mut sum = R::zero();
    for i in 0..k {
        for j in 0..k {
            let x = (R::c(i as f64) + u0) / strata;
            let y = (R::c(j as f64) + u1) / strata;
            sum = sum + f(x, y);
        }
    }
    sum / strata.sqr()
}

/// The sphere's cap of directions, projected onto the plane across its axis w: a disk of radius
/// sin σ, where dω = dx dy / z with z = √(1 − x² − y²) the cosine to the axis. Over the unit disk
/// (a, b) ∈ [−1, 1]², (x, y) = sin σ (a, b): E = L sin²σ · 4 · mean of [a² + b² ≤ 1] ⟨n·l⟩⁺/z.
pub fn sphere_light_illuminance_mc<R: Real>(
    n: Vec3<R>,
    to_light: Vec3<R>,
    radius: R,
    luminance: R,
    strata: R,
    u0: R,
    u1: R,
) -> R {
    let d2 = dot(to_light, to_light);
    let w = to_light.scale(R::one() / d2.sqrt());
    let t1 = orthonormal_tangent(w);
    let t2 = cross(w, t1);
    let s2 = (radius.sqr() / d2).min(R::c(MAX_SIN_SIGMA_SQR));
    let s = s2.sqrt();
    let mean = grid_mean(strata, u0, u1, |x, y| {
        let (a, b) = centred(x, y);
        let r2 = a.sqr() + b.sqr();
        let z = (R::one() - s2 * r2).max(R::zero()).sqrt();
        let l = (t1.scale(a) + t2.scale(b)).scale(s) + w.scale(z);
        R::select(r2.le(R::one()), dot(n, l).max(R::zero()) / z, R::zero())
    });
    let outside = luminance * R::c(4.0) * s2 * mean;
    R::select(d2.le(radius.sqr()), R::c(PI) * luminance, outside)
}

/// The disk by its area: dA = R² da db over the unit disk in [−1, 1]².
pub fn disk_light_illuminance_mc<R: Real>(
    n: Vec3<R>,
    to_light: Vec3<R>,
    light_normal: Vec3<R>,
    radius: R,
    luminance: R,
    strata: R,
    u0: R,
    u1: R,
) -> R {
    let t1 = orthonormal_tangent(light_normal);
    let t2 = cross(light_normal, t1);
    let mean = grid_mean(strata, u0, u1, |x, y| {
        let (a, b) = centred(x, y);
        let p = to_light + (t1.scale(a) + t2.scale(b)).scale(radius);
        let inside = (a.sqr() + b.sqr()).le(R::one());
        R::select(
            inside,
            area_element_illuminance(n, p, light_normal),
            R::zero(),
        )
    });
    luminance * R::c(4.0) * radius.sqr() * mean
}

/// The rectangle by its area: dA = w h dx dy over [−1, 1]², for half sizes w and h.
pub fn rectangle_light_illuminance_mc<R: Real>(
    n: Vec3<R>,
    to_light: Vec3<R>,
    right: Vec3<R>,
    up: Vec3<R>,
    half_width: R,
    half_height: R,
    luminance: R,
    strata: R,
    u0: R,
    u1: R,
) -> R {
    let m = cross(right, up);
    let mean = grid_mean(strata, u0, u1, |x, y| {
        let (a, b) = centred(x, y);
        let (a, b) = (a * half_width, b * half_height);
        area_element_illuminance(n, to_light + right.scale(a) + up.scale(b), m)
    });
    luminance * R::c(4.0) * half_width * half_height * mean
}

/// The capsule by its area: the body p0 + x (p1 − p0) + R ν(θ), dA = |p1 − p0| R dx dθ, and the
/// end caps p1 + R (ν √(1 − x²) + w x) and p0 + R (ν √(1 − x²) − w x), dA = R² dx dθ (Archimedes:
/// a sphere's area is uniform in height), θ from y by circle_point.
pub fn tube_light_illuminance_mc<R: Real>(
    n: Vec3<R>,
    p0: Vec3<R>,
    p1: Vec3<R>,
    radius: R,
    luminance: R,
    strata: R,
    u0: R,
    u1: R,
) -> R {
    let along = p1 - p0;
    let len2 = dot(along, along);
    let len = len2.sqrt();
    let unit = along.scale(R::one() / len.max(R::c(1e-300)));
    // below a length of 1e-15 the capsule is a sphere: its frame is arbitrary, and z is taken
    let w = Vec3::select(
        len2.gt(R::c(1e-30)),
        unit,
        Vec3::new(R::zero(), R::zero(), R::one()),
    );
    let t1 = orthonormal_tangent(w);
    let t2 = cross(w, t1);
    let mean = grid_mean(strata, u0, u1, |x, y| {
        let c = circle_point(y);
        let nu = t1.scale(c.x) + t2.scale(c.y);
        let body = area_element_illuminance(n, p0 + along.scale(x) + nu.scale(radius), nu);
        let rim = (R::one() - x.sqr()).max(R::zero()).sqrt();
        let cap1 = nu.scale(rim) + w.scale(x);
        let cap0 = nu.scale(rim) - w.scale(x);
        let caps = area_element_illuminance(n, p1 + cap1.scale(radius), cap1)
            + area_element_illuminance(n, p0 + cap0.scale(radius), cap0);
        (len * body + radius * caps) * c.z
    });
    luminance * radius * mean
}
