//! Area lights from Frostbite section 4.7 (Lagarde & de Rousiers 2014), Snyder (1996), Lambert's
//! polygon form factor (Arvo 1995) and Karis (2013): the twin of shaders/area.wgsl. Where the
//! shader and this file compute the same quantity they do it by different routes (Girard's
//! theorem against Van Oosterom and Strackee's triangle formula for a solid angle, edge-by-edge
//! horizon bookkeeping against Sutherland–Hodgman clipping), so that an error in either shows.
#![allow(clippy::too_many_arguments, non_snake_case)]

use crate::brdf::{
    half_vector, D_GGX_Lagrange, F_Schlick, V_SmithGGXCorrelated, MIN_PERCEPTUAL_ROUGHNESS,
};
use std::f64::consts::{FRAC_PI_2, PI};
use wgsl_cpu::vec3::{cross, dot, length, normalize, reflect, Vec3};
use wgsl_cpu::Real;

/// Φ = L π A for a Lambertian emitter of area A.
pub fn sphere_light_luminance<R: Real>(luminous_power: R, radius: R) -> R {
    luminous_power / (R::c(PI) * R::c(4.0 * PI) * radius.sqr())
}
pub fn disk_light_luminance<R: Real>(luminous_power: R, radius: R) -> R {
    luminous_power / (R::c(PI) * R::c(PI) * radius.sqr())
}
pub fn rectangle_light_luminance<R: Real>(luminous_power: R, width: R, height: R) -> R {
    luminous_power / (R::c(PI) * width * height)
}
/// A capsule: A = 2π r ℓ + 4π r².
pub fn tube_light_luminance<R: Real>(luminous_power: R, radius: R, length: R) -> R {
    let area = R::c(2.0 * PI) * radius * length + R::c(4.0 * PI) * radius.sqr();
    luminous_power / (R::c(PI) * area)
}

/// Frostbite's limit on sin²σ (4.7.2).
pub const MAX_SIN_SIGMA_SQR: f64 = 0.9999;

/// E / L of a cap of angular radius σ centred at θ from n, above the horizon (Snyder 1996):
/// π sin²σ cos θ when θ + σ ≤ π/2; 0 when θ − σ ≥ π/2; across the horizon
/// sin²σ cos θ acos(−cot σ cot θ) − cos σ sin σ w + atan(tan σ · w), w = sin θ √(1 − cot²σ cot²θ).
pub fn illuminance_sphere_or_disk<R: Real>(cos_theta: R, sin_sigma_sqr: R) -> R {
    let theta = cos_theta.clamp(-R::one(), R::one()).acos();
    let sin_sigma = sin_sigma_sqr.sqrt();
    let sigma = sin_sigma.asin();
    let above = (theta + sigma).le(R::c(FRAC_PI_2));
    let below = (theta - sigma).ge(R::c(FRAC_PI_2));
    let whole = R::c(PI) * sin_sigma_sqr * cos_theta;
    let cos_sigma = (R::one() - sin_sigma_sqr).sqrt();
    let sin_theta = (R::one() - cos_theta.sqr()).max(R::c(1e-300)).sqrt();
    let cot_product = (cos_sigma / sin_sigma) * (cos_theta / sin_theta);
    let y = (-cot_product).clamp(-R::one(), R::one());
    let w = sin_theta * (R::one() - y.sqr()).max(R::zero()).sqrt();
    let across = sin_sigma_sqr * cos_theta * y.acos() - cos_sigma * sin_sigma * w
        + (sin_sigma * w / cos_sigma).atan();
    let partial = R::select(below, R::zero(), across.max(R::zero()));
    R::select(above, whole, partial)
}

/// E of a sphere light; π L inside it.
pub fn sphere_light_illuminance<R: Real>(
    n: Vec3<R>,
    to_light: Vec3<R>,
    radius: R,
    luminance: R,
) -> R {
    let d = length(to_light);
    let inside = d.le(radius);
    let sin_sigma_sqr = (radius / d).sqr().min(R::c(MAX_SIN_SIGMA_SQR));
    let outside = luminance * illuminance_sphere_or_disk(dot(n, to_light) / d, sin_sigma_sqr);
    R::select(inside, R::c(PI) * luminance, outside)
}

/// E of a one-sided disk: its head-on cap, sin²σ = r² / (r² + d²), times ⟨n_light·(−l)⟩⁺.
pub fn disk_light_illuminance<R: Real>(
    n: Vec3<R>,
    to_light: Vec3<R>,
    light_normal: Vec3<R>,
    radius: R,
    luminance: R,
) -> R {
    let d = length(to_light);
    let facing = (-dot(light_normal, to_light) / d).saturate();
    let sin_sigma_sqr = (radius.sqr() / (radius.sqr() + d.sqr())).min(R::c(MAX_SIN_SIGMA_SQR));
    luminance * facing * illuminance_sphere_or_disk(dot(n, to_light) / d, sin_sigma_sqr)
}

/// Solid angle of the triangle (a, b, c) seen from the origin (Van Oosterom & Strackee 1983):
/// tan(Ω/2) = |a·(b×c)| / (|a||b||c| + (a·b)|c| + (a·c)|b| + (b·c)|a|).
fn triangle_solid_angle<R: Real>(a: Vec3<R>, b: Vec3<R>, c: Vec3<R>) -> R {
    let (la, lb, lc) = (length(a), length(b), length(c));
    let num = dot(a, cross(b, c)).abs();
    let den = la * lb * lc + dot(a, b) * lc + dot(a, c) * lb + dot(b, c) * la;
    R::c(2.0) * num.atan2(den)
}

/// Solid angle of the quadrilateral p0..p3, as two triangles.
pub fn rectangle_solid_angle<R: Real>(p0: Vec3<R>, p1: Vec3<R>, p2: Vec3<R>, p3: Vec3<R>) -> R {
    triangle_solid_angle(p0, p1, p2) + triangle_solid_angle(p0, p2, p3)
}

/// The corners of the rectangle (centre c, axes right, up, half extents) counter-clockwise seen
/// from the side right × up faces.
fn corners<R: Real>(c: Vec3<R>, right: Vec3<R>, up: Vec3<R>, hw: R, hh: R) -> [Vec3<R>; 4] {
    let (w, h) = (right.scale(hw), up.scale(hh));
    [c - w + h, c + w + h, c + w - h, c - w - h]
}

/// Whether the point sees the emitting side: ⟨right × up, −c⟩ > 0.
fn facing<R: Real>(c: Vec3<R>, right: Vec3<R>, up: Vec3<R>) -> wgsl_cpu::Tri {
    dot(cross(right, up), c).lt(R::zero())
}

/// Frostbite's rectangle: Ω · ⅕ (Σ corners ⟨n·l⟩⁺ + centre ⟨n·l⟩⁺) · L.
pub fn rectangle_light_illuminance<R: Real>(
    n: Vec3<R>,
    to_light: Vec3<R>,
    right: Vec3<R>,
    up: Vec3<R>,
    half_width: R,
    half_height: R,
    luminance: R,
) -> R {
    let p = corners(to_light, right, up, half_width, half_height);
    let omega = rectangle_solid_angle(p[0], p[1], p[2], p[3]);
    let mut cosines = dot(n, normalize(to_light)).saturate();
    for q in p {
        cosines = cosines + dot(n, normalize(q)).saturate();
    }
    let e = luminance * omega * cosines / R::c(5.0);
    R::select(facing(to_light, right, up), e, R::zero())
}

/// The polygon clipped to n·x ≥ 0 (Sutherland & Hodgman 1974). The side of each vertex is decided
/// by the midpoint of its interval: the inputs are exact f32 values, so only a vertex within
/// rounding of the horizon could go either way, and there both sides give the same form factor.
fn clip_to_horizon<R: Real>(n: Vec3<R>, poly: &[Vec3<R>]) -> Vec<Vec3<R>> {
    let mut out = Vec::with_capacity(poly.len() + 1);
    for i in 0..poly.len() {
        let (p, q) = (poly[i], poly[(i + 1) % poly.len()]);
        let (zp, zq) = (dot(n, p), dot(n, q));
        let (up_p, up_q) = (zp.mid() > 0.0, zq.mid() > 0.0);
        if up_p {
            out.push(p);
        }
        if up_p != up_q {
            let t = zp / (zp - zq);
            out.push(p + (q - p).scale(t));
        }
    }
    out
}

/// E = L · ½ Σ θᵢ ⟨n, (vᵢ × vᵢ₊₁)/|vᵢ × vᵢ₊₁|⟩ over the clipped polygon (Lambert; Arvo 1995).
pub fn rectangle_light_illuminance_exact<R: Real>(
    n: Vec3<R>,
    to_light: Vec3<R>,
    right: Vec3<R>,
    up: Vec3<R>,
    half_width: R,
    half_height: R,
    luminance: R,
) -> R {
    let p = corners(to_light, right, up, half_width, half_height);
    let poly = clip_to_horizon(n, &p);
    let mut sum = R::zero();
    for i in 0..poly.len() {
        let a = normalize(poly[i]);
        let b = normalize(poly[(i + 1) % poly.len()]);
        let c = cross(a, b);
        let s = length(c);
        // θ / sin θ → 1 for a vanishing arc
        let theta = dot(a, b).clamp(-R::one(), R::one()).acos();
        let k = R::select(s.gt(R::c(1e-7)), theta / s.max(R::c(1e-300)), R::one());
        sum = sum + k * dot(c, n);
    }
    let e = luminance * (sum / R::c(2.0)).max(R::zero());
    R::select(facing(to_light, right, up), e, R::zero())
}

/// The nearest point to the origin of the segment p0 p1: p0 + t (p1 − p0), t the projection
/// clamped to [0, 1] (t = 0 for a zero-length segment).
pub fn closest_point_on_segment<R: Real>(p0: Vec3<R>, p1: Vec3<R>) -> Vec3<R> {
    let ab = p1 - p0;
    let len2 = dot(ab, ab);
    let t = (-dot(p0, ab) / len2.max(R::c(1e-30))).saturate();
    p0 + ab.scale(t)
}

/// Frostbite's tube: a rectangle of the tube's length and diameter facing the point, plus a sphere
/// of its radius at the axis point nearest the shading point (for the two caps). The rectangle's
/// plane holds the axis and is perpendicular to the direction to the tube's centre.
pub fn tube_light_illuminance<R: Real>(
    n: Vec3<R>,
    p0: Vec3<R>,
    p1: Vec3<R>,
    radius: R,
    luminance: R,
) -> R {
    let caps = sphere_light_illuminance(n, closest_point_on_segment(p0, p1), radius, luminance);
    let along = p1 - p0;
    let centre = (p0 + p1).scale(R::c(0.5));
    let side = cross(along, centre);
    let seen_side_on = dot(side, side).gt(R::c(1e-30) * dot(along, along) * dot(centre, centre));
    let right = normalize(along);
    let up = normalize(side);
    let half_length = length(along) / R::c(2.0);
    let body = rectangle_light_illuminance(n, centre, right, up, half_length, radius, luminance);
    R::select(seen_side_on, body + caps, caps)
}

/// Frostbite's dominant direction for area lights (4.7.5): normalize(lerp(n, r, 1 − α)).
pub fn specular_dominant_dir_area<R: Real>(n: Vec3<R>, r_dir: Vec3<R>, a: R) -> Vec3<R> {
    let t = R::one() - a;
    normalize(n.scale(R::one() - t) + r_dir.scale(t))
}

/// The direction to the point of a sphere nearest the ray along `ray_dir` (Karis 2013): the
/// closest point of the ray to the centre, and the sphere's point towards it.
pub fn sphere_representative_direction<R: Real>(
    ray_dir: Vec3<R>,
    to_light: Vec3<R>,
    radius: R,
) -> Vec3<R> {
    let to_ray = ray_dir.scale(dot(to_light, ray_dir)) - to_light;
    let dist_to_ray = length(to_ray);
    let t = (radius / dist_to_ray.max(R::c(1e-15))).saturate();
    normalize(to_light + to_ray.scale(t))
}

/// Karis 2013's energy normalization: a light of radius R at distance d widens the lobe to
/// α' = saturate(α + R / 2d); (α/α')² keeps the lobe's energy.
pub fn sphere_normalization<R: Real>(a: R, radius: R, sqr_distance: R) -> R {
    let a_widened = (a + radius / (R::c(2.0) * sqr_distance.sqrt())).saturate();
    (a / a_widened).sqr()
}

/// The specular lobe f(v, l) (Cook-Torrance: D V F) at the representative direction l, times the
/// illuminance e of the whole light, times the lobe's energy normalization.
pub fn representative_point_specular<R: Real>(
    n: Vec3<R>,
    v: Vec3<R>,
    l: Vec3<R>,
    illuminance: R,
    f0: Vec3<R>,
    f90: R,
    a: R,
    normalization: R,
) -> Vec3<R> {
    let h = half_vector(n, v, l);
    let NoV = dot(n, v).abs() + R::c(1e-5);
    let NoL = dot(n, l).saturate();
    let NoH = dot(n, h).saturate();
    let LoH = dot(l, h).saturate();
    let lobe = D_GGX_Lagrange(NoH, cross(n, h), a) * V_SmithGGXCorrelated(NoV, NoL, a);
    F_Schlick(f0, f90, LoH).scale(lobe * normalization * illuminance)
}

/// The specular lobe lit by a sphere from the representative direction l, with
/// E = L π sin²σ ⟨n·l⟩ as from a point light of the sphere's intensity.
pub fn sphere_light_specular_from<R: Real>(
    n: Vec3<R>,
    v: Vec3<R>,
    l: Vec3<R>,
    to_light: Vec3<R>,
    radius: R,
    luminance: R,
    f0: Vec3<R>,
    f90: R,
    a: R,
) -> Vec3<R> {
    let d2 = dot(to_light, to_light);
    let sin_sigma_sqr = (radius.sqr() / d2).min(R::c(MAX_SIN_SIGMA_SQR));
    let e = luminance * R::c(PI) * sin_sigma_sqr * dot(n, l).saturate();
    let normalization = sphere_normalization(a, radius, d2);
    representative_point_specular(n, v, l, e, f0, f90, a, normalization)
}

/// Karis's representative point on the mirror ray.
pub fn sphere_light_specular<R: Real>(
    n: Vec3<R>,
    v: Vec3<R>,
    to_light: Vec3<R>,
    radius: R,
    luminance: R,
    f0: Vec3<R>,
    f90: R,
    perceptual_roughness: R,
) -> Vec3<R> {
    let r = perceptual_roughness.clamp(R::c(MIN_PERCEPTUAL_ROUGHNESS), R::one());
    let l = sphere_representative_direction(reflect(-v, n), to_light, radius);
    sphere_light_specular_from(n, v, l, to_light, radius, luminance, f0, f90, r * r)
}

/// The representative point on Frostbite's dominant direction.
pub fn sphere_light_specular_dominant<R: Real>(
    n: Vec3<R>,
    v: Vec3<R>,
    to_light: Vec3<R>,
    radius: R,
    luminance: R,
    f0: Vec3<R>,
    f90: R,
    perceptual_roughness: R,
) -> Vec3<R> {
    let (ray, a) = dominant_ray(n, v, perceptual_roughness);
    let l = sphere_representative_direction(ray, to_light, radius);
    sphere_light_specular_from(n, v, l, to_light, radius, luminance, f0, f90, a)
}

/// The point where the ray along `ray_dir` meets the plane through c with unit normal m,
/// r (c·m)/(r·m), when that is ahead of the point and nearer than 2¹⁶ |c|. Otherwise the point
/// 2¹⁶ |c| along the ray's direction within the plane from the plane's foot, m (c·m) + (r − m
/// (r·m)) 2¹⁶ |c| (past it a bounded light's clamped point no longer moves); the two agree where
/// they meet.
pub fn ray_plane_point<R: Real>(ray_dir: Vec3<R>, c: Vec3<R>, m: Vec3<R>) -> Vec3<R> {
    let along = dot(ray_dir, m);
    let height = dot(c, m);
    let far = R::c(65536.0) * length(c);
    let meets = (along * height)
        .gt(R::zero())
        .and(height.abs().lt(far * along.abs()));
    let hit = ray_dir.scale(height / along);
    let beyond = m.scale(height) + (ray_dir - m.scale(along)).scale(far);
    Vec3::select(meets, hit, beyond)
}

/// Frostbite's representative point on a disk (4.7.5): the dominant direction's plane point,
/// pulled back to the disk, p = c + o min(1, R/|o|).
pub fn disk_representative_point<R: Real>(
    ray_dir: Vec3<R>,
    to_light: Vec3<R>,
    light_normal: Vec3<R>,
    radius: R,
) -> Vec3<R> {
    let o = ray_plane_point(ray_dir, to_light, light_normal) - to_light;
    let pull = (radius / length(o).max(R::c(1e-15))).min(R::one());
    to_light + o.scale(pull)
}

/// The same on a rectangle: the plane point clamped in the rectangle's own axes.
pub fn rectangle_representative_point<R: Real>(
    ray_dir: Vec3<R>,
    to_light: Vec3<R>,
    right: Vec3<R>,
    up: Vec3<R>,
    half_width: R,
    half_height: R,
) -> Vec3<R> {
    let o = ray_plane_point(ray_dir, to_light, cross(right, up)) - to_light;
    let x = dot(o, right).clamp(-half_width, half_width);
    let y = dot(o, up).clamp(-half_height, half_height);
    to_light + right.scale(x) + up.scale(y)
}

/// The point of the segment p0 + t d, t ∈ [0, 1], nearest the line along `ray_dir` through the
/// origin (Karis 2013): minimizing the distance gives t = ((r·p0)(r·d) − p0·d) / (|d|² − (r·d)²),
/// then clamped (a zero-length or parallel segment leaves t to the clamp).
pub fn tube_representative_point<R: Real>(ray_dir: Vec3<R>, p0: Vec3<R>, p1: Vec3<R>) -> Vec3<R> {
    let d = p1 - p0;
    let rd = dot(ray_dir, d);
    let t = (dot(ray_dir, p0) * rd - dot(p0, d)) / (dot(d, d) - rd.sqr()).max(R::c(1e-30));
    p0 + d.scale(t.saturate())
}

/// Frostbite's dominant direction for the perceptual roughness r (floored) and its α.
fn dominant_ray<R: Real>(n: Vec3<R>, v: Vec3<R>, perceptual_roughness: R) -> (Vec3<R>, R) {
    let r = perceptual_roughness.clamp(R::c(MIN_PERCEPTUAL_ROUGHNESS), R::one());
    let a = r * r;
    (specular_dominant_dir_area(n, reflect(-v, n), a), a)
}

/// Disk specular: the lobe at the disk's representative point, lit by the disk's illuminance,
/// normalized as for a sphere of the disk's radius.
pub fn disk_light_specular<R: Real>(
    n: Vec3<R>,
    v: Vec3<R>,
    to_light: Vec3<R>,
    light_normal: Vec3<R>,
    radius: R,
    luminance: R,
    f0: Vec3<R>,
    f90: R,
    perceptual_roughness: R,
) -> Vec3<R> {
    let (ray, a) = dominant_ray(n, v, perceptual_roughness);
    let l = normalize(disk_representative_point(
        ray,
        to_light,
        light_normal,
        radius,
    ));
    let e = disk_light_illuminance(n, to_light, light_normal, radius, luminance);
    let normalization = sphere_normalization(a, radius, dot(to_light, to_light));
    representative_point_specular(n, v, l, e, f0, f90, a, normalization)
}

/// Rectangle specular: lit by Frostbite's rectangle illuminance, normalized as for a sphere of the
/// rectangle's area (radius 2 √(wh/π) for half sizes w, h).
pub fn rectangle_light_specular<R: Real>(
    n: Vec3<R>,
    v: Vec3<R>,
    to_light: Vec3<R>,
    right: Vec3<R>,
    up: Vec3<R>,
    half_width: R,
    half_height: R,
    luminance: R,
    f0: Vec3<R>,
    f90: R,
    perceptual_roughness: R,
) -> Vec3<R> {
    let (ray, a) = dominant_ray(n, v, perceptual_roughness);
    let p = rectangle_representative_point(ray, to_light, right, up, half_width, half_height);
    let e = rectangle_light_illuminance(n, to_light, right, up, half_width, half_height, luminance);
    let radius = R::c(2.0) * (half_width * half_height / R::c(PI)).sqrt();
    let normalization = sphere_normalization(a, radius, dot(to_light, to_light));
    representative_point_specular(n, v, normalize(p), e, f0, f90, a, normalization)
}

/// Tube specular (Karis 2013): the axis point nearest the dominant direction, the sphere of the
/// tube's radius there, lit by the tube's illuminance; the lobe widened across the axis as by a
/// sphere, (α/α')², and along it in one dimension, α/α'' with α'' = saturate(α + len / 4d).
pub fn tube_light_specular<R: Real>(
    n: Vec3<R>,
    v: Vec3<R>,
    p0: Vec3<R>,
    p1: Vec3<R>,
    radius: R,
    luminance: R,
    f0: Vec3<R>,
    f90: R,
    perceptual_roughness: R,
) -> Vec3<R> {
    let (ray, a) = dominant_ray(n, v, perceptual_roughness);
    let on_axis = tube_representative_point(ray, p0, p1);
    let l = sphere_representative_direction(ray, on_axis, radius);
    let e = tube_light_illuminance(n, p0, p1, radius, luminance);
    let d2 = dot(on_axis, on_axis);
    let a_along = (a + length(p1 - p0) / (R::c(4.0) * d2.sqrt())).saturate();
    let normalization = sphere_normalization(a, radius, d2) * (a / a_along);
    representative_point_specular(n, v, l, e, f0, f90, a, normalization)
}
