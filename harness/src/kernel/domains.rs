//! Where each light kernel is defined and where it is stable, derived from WGSL's accuracy rules
//! (docs/REFERENCE.md, "WGSL f32 accuracy") by following each error through the kernel's arithmetic.

use super::entry::{Domain, HALF_FLOAT_BUDGET};
use super::light_args::{norm3, rectangle_corners, sqr_len};
use crate::cases::{Light, Surface};
use cpu_ref::brdf::MIN_PERCEPTUAL_ROUGHNESS;

/// u = 2⁻²⁴, f32's unit roundoff: the stability domains below are derived from it. The envelope
/// rounds each correctly rounded result outward to the f32 grid, which may move it by a whole ULP:
/// up to 2u relative on each side per operation. The counts below are half-widths (one side); an
/// envelope is twice as wide.
pub(super) const U: f64 = 1.0 / 16_777_216.0;

/// Frostbite's window 1 − f², f = d²/R²: d² is a 3-term dot product (WGSL: (n + 1) ULP of the
/// sum, 8u, and its rounding, 10u relative), f one product more (12u), f² 26u, 1 − f² 28u
/// absolute, the squared window 56u/(1 − f²) relative, and the division by d² and its roundings
/// about 20u more: an envelope 112u/(1 − f²) + 40u wide. Within `share` of the budget where
/// |1 − f²| ≥ 112u / (share − 40u): 0.0138 for the whole 2⁻¹¹, 0.056 for 2⁻¹³. Nearer the window's
/// edge no f32 evaluation keeps the precision.
///
/// `share` is the part of the budget the window may take: all of it (2⁻¹¹) alone, 2⁻¹³ inside a
/// light kernel, which also spends up to 2.1e-4 in brdf_standard (measured: `pbrcheck check`) and
/// as much again in the cone.
pub(super) fn window_stable(sqr_distance: f64, inv_sqr_att_radius: f64, share: f64) -> bool {
    let f = sqr_distance * inv_sqr_att_radius;
    (1.0 - f * f).abs() >= 112.0 * U / (share - 40.0 * U)
}

/// The share of the budget a light kernel's window and cone may each take (see window_stable).
pub(super) const LIGHT_SHARE: f64 = 1.0 / 8192.0;

/// The spot's ramp t = s cos ψ + o: cos ψ is a 3-term dot product of unit vectors (8u, rounded:
/// 10u absolute), s cos ψ 12us, + o rounded relative to t; t² doubles the relative error, an
/// envelope 48us/t wide: within 2⁻¹¹ where |t| ≥ 48 u s 2¹¹ = s / 171. A spot whose cone edge is
/// sharp (s large) has no stable ramp at all; outside and inside the cones t is clamped and exact.
/// Inside a light kernel l is normalized there, with NORMALIZED_L_ERROR per component: cos ψ
/// carries √3 · 25u = 43u more, t 55us, an envelope 220us/t wide, held to LIGHT_SHARE.
pub(super) fn cone_stable(
    light: &Light,
    to_light: [f32; 3],
    width_per_us: f64,
    share: f64,
) -> bool {
    let l = norm3(to_light);
    let cd = -(0..3)
        .map(|i| light.spot().dir[i] as f64 * l[i] as f64)
        .sum::<f64>();
    let (s, o) = (light.spot().scale as f64, light.spot().offset as f64);
    let t = cd * s + o;
    let m = width_per_us * U * s / share;
    t <= -m || t >= 1.0 + m || (t >= m && t <= 1.0 - m)
}

pub(super) fn f64s(v: [f32; 3]) -> [f64; 3] {
    v.map(|x| x as f64)
}

pub(super) fn dot3(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

pub(super) fn cross3(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// The absolute error per component of l = normalize(to_light), one side: 25u. length = sqrt(dot)
/// inherits 1/inverseSqrt: the dot product's 10u halved by the root, inverseSqrt's 2 ULP (4u) and
/// its rounding, 1/x's 2.5 ULP (5u) and rounding: 18u; the division x/length 5u more and its
/// rounding.
pub(super) const NORMALIZED_L_ERROR: f64 = 25.0 * U;

/// h = normalize(v + l) as the envelope sees it when l is known to δl per component.
struct HalfVector {
    /// |v + l|², against brdf_standard's switch to h = n at 1e-6.
    len2: f64,
    h: [f64; 3],
    /// The half-width of h's box, per component.
    dh: [f64; 3],
}

/// The envelope bounds each component of a vector on its own: interval arithmetic does not know
/// that |h| = 1, so the errors below are per component (boxes), not angles. A box of half-width
/// δl around l becomes, through h = (v + l) inverseSqrt(|v + l|²), a box of half-width
/// δh_i = (δl / |v + l|) (1 + |h_i| ‖h‖₁): k δl from the component itself, and |h_i| δs / (2s)
/// from the length, where s = |v + l|² moves by 2 ‖v + l‖₁ δl. Where brdf_standard takes h = n
/// (|v + l|² ≤ 1e-6) that h is exact.
fn half_vector_box(s: &Surface, l: [f64; 3], dl: f64) -> HalfVector {
    let v = f64s(s.v());
    let s = [v[0] + l[0], v[1] + l[1], v[2] + l[2]];
    let len2 = dot3(s, s);
    if len2 <= 1e-6 {
        return HalfVector {
            len2,
            h: [0.0, 0.0, 1.0],
            dh: [0.0; 3],
        };
    }
    let len = len2.sqrt();
    let h = s.map(|x| x / len);
    let h1 = h.iter().map(|x| x.abs()).sum::<f64>();
    let dh = h.map(|x| dl / len * (1.0 + x.abs() * h1));
    HalfVector { len2, h, dh }
}

/// A sharp GGX lobe magnifies the error δl of a light direction the kernel computes itself.
/// D_GGX_Lagrange's bracket b = |n × h|² + (α ⟨n·h⟩)² = h_x² + h_y² + α² h_z² (n = +z) moves by
/// δb = 2 (|h_x| δh_x + |h_y| δh_y + α² |h_z| δh_z) over h's box (half_vector_box), and D ∝ b⁻²
/// by 2 δb / b on each side: an envelope 4 δb / b wide, relative. Per component, this bites even
/// where D is flat in angle: the two squares move together on the sphere but not in the box.
/// (The brdf kernels take l as an exact argument and are not affected.)
fn lobe_width(s: &Surface, half: &HalfVector) -> f64 {
    // brdf_standard's switch to h = n at |v + l|² = 1e-6; its f32 test is uncertain only within
    // a few ULP of that, far inside this band
    if (half.len2 - 1e-6).abs() <= 1e-6 / 1024.0 {
        return f64::INFINITY;
    }
    let (h, dh) = (half.h, half.dh);
    let r = (s.r() as f64).clamp(MIN_PERCEPTUAL_ROUGHNESS, 1.0);
    let a2 = r.powi(4);
    let b = h[0] * h[0] + h[1] * h[1] + a2 * h[2] * h[2];
    let db = 2.0 * (h[0].abs() * dh[0] + h[1].abs() * dh[1] + a2 * h[2].abs() * dh[2]);
    4.0 * db / b
}

/// Schlick's F = f0 (1 − Fc) + f90 Fc, Fc = (1 − u)⁵, u = ⟨l·h⟩: over the boxes of l (δl) and
/// of h (half_vector_box) u moves by δu = Σ |h_i| δl + |l_i| δh_i, Fc by 5 δu / (1 − u)
/// relative, and F by (f90 − f0) Fc times that: an envelope 10 f90 Fc δu / ((1 − u) F) wide in
/// the worst channel. It bites where F is mostly f90 Fc (a channel with f0 ≈ 0) and where v and l
/// are nearly opposite, so that |v + l| is small.
fn fresnel_width(half: &HalfVector, l: [f64; 3], dl: f64, f0: [f64; 3], f90: f64) -> f64 {
    let (h, dh) = (half.h, half.dh);
    let u = dot3(l, h).clamp(0.0, 1.0);
    let fc = (1.0 - u).powi(5);
    let du = (0..3)
        .map(|i| h[i].abs() * dl + l[i].abs() * dh[i])
        .sum::<f64>();
    f0.iter()
        .map(|&c| {
            let f = c * (1.0 - fc) + f90 * fc;
            if f == 0.0 {
                0.0
            } else {
                10.0 * f90 * fc * du / ((1.0 - u).max(1e-300) * f)
            }
        })
        .fold(0.0, f64::max)
}

/// The per-component error of l = p / |p| where p is known to `relative` of |p|: as for h
/// (half_vector_box), (1 + |l_i| ‖l‖₁) times that on the worst component, plus normalize's own
/// 25u (NORMALIZED_L_ERROR).
fn normalized_error(l: [f64; 3], relative: f64) -> f64 {
    let l1 = l.iter().map(|x| x.abs()).sum::<f64>();
    let worst = l.iter().map(|x| x.abs()).fold(0.0, f64::max);
    relative * (1.0 + worst * l1) + NORMALIZED_L_ERROR
}

/// f0 and f90 as brdf_standard derives them from the material (Frostbite 3.2.1).
pub(super) fn material_fresnel(s: &Surface) -> ([f64; 3], f64) {
    let m = s.metallic() as f64;
    let dielectric = 0.16 * (s.reflectance() as f64).powi(2);
    let f0 = s
        .base_color()
        .map(|c| dielectric * (1.0 - m) + c as f64 * m);
    let f90 = (50.0 * 0.33 * (f0[0] + f0[1] + f0[2])).clamp(0.0, 1.0);
    (f0, f90)
}

/// brdf_standard lit from to_light: the lobe's and Fresnel's widths for normalize's error, held
/// together to two LIGHT_SHAREs (to first order the widths of a product's factors add).
pub(super) fn brdf_stable_from(s: &Surface, to_light: [f32; 3]) -> bool {
    let (l, dl) = (unit(to_light), NORMALIZED_L_ERROR);
    let (f0, f90) = material_fresnel(s);
    let half = half_vector_box(s, l, dl);
    lobe_width(s, &half) + fresnel_width(&half, l, dl, f0, f90) <= 2.0 * LIGHT_SHARE
}

pub(super) fn unit(v: [f32; 3]) -> [f64; 3] {
    let v = f64s(v);
    let k = 1.0 / (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    v.map(|x| x * k)
}

/// Where a light kernel's envelope stays within budget: the window and, for a spot, the cone.
pub(super) const PUNCTUAL_STABLE: Domain = Domain {
    contains: |s, light| {
        window_stable(
            sqr_len(light.to_light()) as f64,
            light.inv_sqr_att_radius() as f64,
            LIGHT_SHARE,
        ) && brdf_stable_from(s, light.to_light())
    },
    describe: "|1 − (d/R)⁴| ≥ 0.056 (nearer the window's edge 1 − (d/R)⁴ keeps too few bits in f32), and off the steep flanks of a sharp lobe and of Schlick's (1 − ⟨l·h⟩)⁵ (a channel with f0 ≈ 0, v and l nearly opposite), where the f32 error of normalize(to_light) would show",
};
pub(super) const WINDOW_STABLE: Domain = Domain {
    contains: |_, light| {
        window_stable(
            sqr_len(light.to_light()) as f64,
            light.inv_sqr_att_radius() as f64,
            HALF_FLOAT_BUDGET,
        )
    },
    describe: "|1 − (d/R)⁴| ≥ 0.014: nearer the window's edge 1 − (d/R)⁴ keeps < 11 bits in f32",
};
pub(super) const SPOT_STABLE: Domain = Domain {
    contains: |s, light| {
        window_stable(sqr_len(light.to_light()) as f64, light.inv_sqr_att_radius() as f64, LIGHT_SHARE)
            && cone_stable(light, light.to_light(), 220.0, LIGHT_SHARE)
            && brdf_stable_from(s, light.to_light())
    },
    describe: "the window as for point lights, and the ramp t = s cos ψ + o at |t| ≥ 0.11 s or clamped: a sharper ramp keeps too few bits",
};

/// Cap lights (sphere, disk): the cap wholly above or wholly below the horizon. Across it, the
/// closed form subtracts terms of size σ that differ at σ³ and WGSL's atan (4096 ULP) and acos
/// (6.77e-5 absolute) bounds exceed 2⁻¹¹ of the difference. The band 2⁻¹⁶ around the switch is
/// far wider than the f32 comparison's own uncertainty (a few ULP, 2⁻²¹ relative).
pub(super) fn cap_clear_of_horizon(cos_theta: f64, sin_sigma_sqr: f64) -> bool {
    let c2 = cos_theta * cos_theta;
    c2 >= sin_sigma_sqr * (1.0 + 1.0 / 65536.0)
}

/// A face (disk, rectangle) seen at cos ψ from its normal: ⟨n_light, −l⟩ / d carries ≈ 16u
/// absolute error (the dot product 10u, 1/d by inverseSqrt 4u and the roundings), an envelope
/// 32u / cos ψ wide relative, held to half the budget (the cap formula takes the rest): cos ψ ≥
/// 32u · 2¹² = 2⁻⁷. Behind it the result is an exact 0.
pub(super) fn not_edge_on(light: &Light) -> bool {
    light.phys().tilt.cos().abs() >= 1.0 / 128.0
}

pub(super) fn cap_geometry(light: &Light, disk: bool) -> (f64, f64) {
    let c = f64s(light.to_light());
    let d2 = c.iter().map(|x| x * x).sum::<f64>();
    let r2 = (light.radius() as f64).powi(2);
    let s2 = if disk { r2 / (r2 + d2) } else { r2 / d2 };
    (c[2] / d2.sqrt(), s2.min(0.9999))
}

/// The point outside a sphere light and off its surface, and the cap clear of the horizon.
pub(super) const SPHERE_STABLE: Domain = Domain {
    contains: |_, light| {
        let q = light.phys();
        let (c, s2) = cap_geometry(light, false);
        q.size > 0.0
            && (q.distance < q.size * (1.0 - 1.0 / 65536.0)
                || (q.distance > q.size * (1.0 + 1.0 / 65536.0) && cap_clear_of_horizon(c, s2)))
    },
    describe: "radius > 0, the point off the sphere's surface (inside: E = πL), the cap wholly above or below the horizon (across it WGSL's atan and acos bounds exceed 2⁻¹¹)",
};
pub(super) const DISK_STABLE: Domain = Domain {
    contains: |_, light| {
        let (c, s2) = cap_geometry(light, true);
        light.phys().size > 0.0 && not_edge_on(light) && cap_clear_of_horizon(c, s2)
    },
    describe: "radius > 0, not within 2⁻⁷ of edge-on, the cap wholly above or below the horizon (across it WGSL's atan and acos bounds exceed 2⁻¹¹)",
};
pub(super) const CAP_STABLE: Domain = Domain {
    contains: |_, light| {
        let (c, s2) = cap_geometry(light, false);
        light.phys().size > 0.0
            && light.phys().distance > light.phys().size
            && cap_clear_of_horizon(c, s2)
    },
    describe: "a cap (sin²σ ≤ 0.9999) wholly above or below the horizon",
};
/// The mirror ray (n = +z in the cases' frame), or Frostbite's dominant direction
/// normalize(lerp(n, r, 1 − α)).
fn specular_ray(s: &Surface, dominant: bool) -> [f64; 3] {
    let v = f64s(s.v());
    let r = [-v[0], -v[1], v[2]];
    if !dominant {
        return r;
    }
    let rough = (s.r() as f64).clamp(MIN_PERCEPTUAL_ROUGHNESS, 1.0);
    let t = 1.0 - rough * rough;
    let m = [t * r[0], t * r[1], (1.0 - t) + t * r[2]];
    let k = 1.0 / (m[0] * m[0] + m[1] * m[1] + m[2] * m[2]).sqrt();
    m.map(|x| x * k)
}

/// Where a representative direction l, known to δl per component, keeps the specular lobe
/// within budget. ⟨n·l⟩ enters through E and through V, each at most δl/⟨n·l⟩ relative on each
/// side (an envelope 4 δl/⟨n·l⟩ wide; below the horizon, saturated, an exact 0); the lobe and
/// Schlick's (1 − ⟨l·h⟩)⁵ as lobe_width and fresnel_width say. To first order the widths of a
/// product's factors add: together they may take three LIGHT_SHAREs, leaving the fourth quarter
/// of the budget to the illuminance's and the normalization's own roundings.
fn lobe_at_stable(s: &Surface, l: [f64; 3], dl: f64) -> bool {
    let f0 = f64s(s.f0());
    let cosine = if l[2] <= -dl {
        0.0
    } else if l[2] > 0.0 {
        4.0 * dl / l[2]
    } else {
        f64::INFINITY
    };
    let half = half_vector_box(s, l, dl);
    cosine + lobe_width(s, &half) + fresnel_width(&half, l, dl, f0, s.f90() as f64)
        <= 3.0 * LIGHT_SHARE
}

/// Karis's sphere specular computes l itself, from the representative point
/// p = c + t (r (c·r) − c): where the sphere nearly holds the mirror ray (t → 1) the two terms
/// cancel and p's relative error grows by κ = (|c| + t |r (c·r) − c|) / |p|: p carries a
/// relative error 30κu (the dot product and its rounding, the product, the subtraction and t's own
/// radius / length, each rounded), and l = p / |p| carries that per component as normalized_error
/// says. Then lobe_at_stable, with this δl (below the horizon the result is an exact 0).
fn sphere_specular_stable(s: &Surface, light: &Light, dominant: bool) -> bool {
    if !(light.phys().size > 0.0 && light.phys().distance > light.phys().size) {
        return false;
    }
    let c = f64s(light.to_light());
    let radius = light.radius() as f64;
    let norm = |a: [f64; 3]| (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt();
    let r = specular_ray(s, dominant);
    let cr = c[0] * r[0] + c[1] * r[1] + c[2] * r[2];
    let to_ray = [r[0] * cr - c[0], r[1] * cr - c[1], r[2] * cr - c[2]];
    let t = (radius / norm(to_ray).max(1e-15)).clamp(0.0, 1.0);
    let q = [
        c[0] + t * to_ray[0],
        c[1] + t * to_ray[1],
        c[2] + t * to_ray[2],
    ];
    let kappa = (norm(c) + t * norm(to_ray)) / norm(q);
    // the dominant direction's own lerp and normalize give the ray 25u, which enters the
    // representative point through (c·r) r and is amplified by the same κ
    let l = q.map(|x| x / norm(q));
    let dl = normalized_error(l, (30.0 + if dominant { 25.0 } else { 0.0 }) * kappa * U);
    lobe_at_stable(s, l, dl)
}

pub(super) const SPHERE_SPECULAR_STABLE: Domain = Domain {
    contains: |s, light| sphere_specular_stable(s, light, false),
    describe: "the point outside the sphere, and the representative direction l below the horizon or with the f32 error l carries (most where the sphere nearly holds the mirror ray) moving ⟨n·l⟩, the lobe and Schlick's (1 − ⟨l·h⟩)⁵ by at most 3/4 of the budget, each component bounded on its own as the envelope bounds it",
};
pub(super) const SPHERE_SPECULAR_DOMINANT_STABLE: Domain = Domain {
    contains: |s, light| sphere_specular_stable(s, light, true),
    describe: "as sphere_light_specular's, with the representative point on the dominant direction (whose own f32 error the point inherits)",
};

pub(super) const OUTSIDE_LIGHT: Domain = Domain {
    contains: |_, light| light.phys().size > 0.0 && light.phys().distance > light.phys().size,
    describe: "radius > 0 and the point outside the light",
};

/// A rectangle with an area, no corner at the shading point, not within 2⁻⁷ of edge-on. Nearer
/// edge-on the f32-rounded corners are no longer coplanar as the point sees them (the point is
/// within their rounding of the plane), and formulas that agree on a planar rectangle (Girard's
/// and Van Oosterom's solid angles) give different values, all near 0 (tests/light_cases.rs
/// checks the edge-on rectangle for conformance and sign).
pub(super) const RECTANGLE: Domain = Domain {
    contains: |_, light| {
        light.phys().size > 0.0
            && light.phys().aspect > 0.0
            && not_edge_on(light)
            && rectangle_corners(light).iter().all(|c| sqr_len(*c) > 0.0)
    },
    describe: "width and height > 0, no corner at the shading point, not within 2⁻⁷ of edge-on",
};

/// Girard's theorem and Lambert's form factor both need acos, and WGSL's acos inherits atan2's
/// 4096 ULP (2⁻¹¹ relative) wherever that is worse than 6.77e-5 absolute, which it is for every
/// angle above 0.28 rad. Girard's Ω = Σ γᵢ − 2π subtracts 2π from four such angles, so its
/// envelope is at least (2π + Ω) · 2⁻¹¹ wide on each side: more than 2⁻¹¹ of Ω for every
/// rectangle. Lambert's E/L = ½ Σ θᵢ cos βᵢ has terms of both signs, each known to 2⁻¹¹: the
/// envelope is 2⁻¹⁰ of Σ|θᵢ cos βᵢ| ≥ E/L wide, again beyond the budget. So neither has a stable
/// domain in front of the light under WGSL's rules (`pbrcheck check` still judges conformance
/// and correctness there, and reports the ULP error the device actually makes).
pub(super) const NOWHERE_GIRARD: &str = "nowhere: Girard's Ω subtracts 2π from four acos, each bounded by WGSL only to 4096 ULP (atan2's), so the envelope exceeds 2⁻¹¹ of Ω for every rectangle";
pub(super) const RECTANGLE_BEHIND: Domain = Domain {
    contains: |s, light| (RECTANGLE.contains)(s, light) && light.phys().tilt.cos() < 0.0,
    describe: "only seen from behind (E = 0, exact): in front, WGSL's acos (4096 ULP, inherited from atan2) exceeds 2⁻¹¹ of the result for every rectangle",
};

pub(super) const HAS_SIZE: Domain = Domain {
    contains: |_, light| light.phys().size > 0.0,
    describe: "radius > 0",
};
pub(super) const HAS_AREA: Domain = Domain {
    contains: |_, light| light.phys().size > 0.0 && light.phys().aspect > 0.0,
    describe: "width and height > 0",
};

/// The shading point outside the capsule: farther from the axis segment than the radius (inside,
/// Frostbite's construction has no meaning), by 2⁻¹⁶ of it.
pub(super) const OUTSIDE_TUBE: Domain = Domain {
    contains: |_, light| {
        let c = cpu_ref::area::closest_point_on_segment(
            wgsl_cpu::Vec3::new(
                light.tube_ends().0[0] as f64,
                light.tube_ends().0[1] as f64,
                light.tube_ends().0[2] as f64,
            ),
            wgsl_cpu::Vec3::new(
                light.tube_ends().1[0] as f64,
                light.tube_ends().1[1] as f64,
                light.tube_ends().1[2] as f64,
            ),
        );
        light.phys().size > 0.0
            && wgsl_cpu::vec3::length(c) > light.radius() as f64 * (1.0 + 1.0 / 65536.0)
    },
    describe: "radius > 0, the point outside the tube",
};

/// A tube of length 0 is a sphere (stable as SPHERE_STABLE); any longer one has Girard's
/// rectangle for its body, which WGSL's acos leaves without a stable domain (NOWHERE_GIRARD).
pub(super) const TUBE_STABLE: Domain = Domain {
    contains: |s, light| light.phys().aspect == 0.0 && (SPHERE_STABLE.contains)(s, light),
    describe: "only a zero-length tube (a sphere, with SPHERE_STABLE's conditions): a longer tube's body is Girard's rectangle, which WGSL's acos bound leaves with no stable domain",
};

/// The disk's representative point p = c + o min(1, R/|o|), o = q − c. Where the dominant ray r
/// meets the plane, q = r t, t = (c·m)/(r·m): r·m carries 10u and r's own 25u per component (the
/// dominant direction's normalize), √3 · 25u: 55u absolute; c·m 10u |c|; the division 5u: t is
/// known to δt = 55u/|r·m| + 10u|c|/|c·m| + 5u relative, and q to |q| (δt + 45u) absolute (r's
/// 43u in length, the product). Beyond, q = m (c·m) + (r − m (r·m)) F with F = 2¹⁶ length(c)
/// (20u): the in-plane direction carries 100u (r's 43u, r·m's 55u), q F (100u + 20u) + 12u|c|.
/// Pulled back to the disk, p carries R(2 δq/|o| + 10u) + 4u|c|; inside it, δq + 4u(|c| + |o|).
/// l = p/|p| carries that as normalized_error says. With the disk's illuminance held to 2⁻¹⁴
/// (its edge-on term 32u/cos ψ: cos ψ ≥ 2⁻⁵) and the cap clear of the horizon, the lobe takes
/// the rest, as lobe_at_stable says.
fn disk_specular_stable(s: &Surface, light: &Light) -> bool {
    let (cos_theta, s2) = cap_geometry(light, true);
    light.phys().size > 0.0
        && light.phys().tilt.cos().abs() >= 1.0 / 32.0
        && cap_clear_of_horizon(cos_theta, s2)
        && {
            let (l, dl) = representative_direction(s, light, Face::Disk);
            lobe_at_stable(s, l, dl)
        }
}

enum Face {
    Disk,
    Rectangle,
}

/// A face's representative direction l and its error δl per component (disk_specular_stable).
/// A rectangle clamps o in its own axes, which moves no error more than the plane point's own.
fn representative_direction(s: &Surface, light: &Light, face: Face) -> ([f64; 3], f64) {
    let (dot, norm) = (dot3, |a: [f64; 3]| dot3(a, a).sqrt());
    let c = f64s(light.to_light());
    let m = match face {
        Face::Disk => unit(light.orientation().normal),
        Face::Rectangle => cross3(
            f64s(light.orientation().right),
            f64s(light.orientation().up),
        ),
    };
    let r = specular_ray(s, true);
    let (along, height, dc) = (dot(r, m), dot(c, m), norm(c));
    let far = 65536.0 * dc;
    let (q, eq) = if along * height > 0.0 && height.abs() < far * along.abs() {
        let t = height / along;
        let dt = 55.0 * U / along.abs() + 10.0 * U * dc / height.abs() + 5.0 * U;
        (r.map(|x| x * t), t * (dt + 45.0 * U))
    } else {
        let w = [
            r[0] - m[0] * along,
            r[1] - m[1] * along,
            r[2] - m[2] * along,
        ];
        let q = [0, 1, 2].map(|i| m[i] * height + w[i] * far);
        (q, far * 120.0 * U + 12.0 * U * dc)
    };
    let o = [q[0] - c[0], q[1] - c[1], q[2] - c[2]];
    let no = norm(o);
    let (pt, ep) = match face {
        Face::Disk if no > light.radius() as f64 => {
            let radius = light.radius() as f64;
            let k = radius / no;
            (
                [0, 1, 2].map(|i| c[i] + o[i] * k),
                radius * (2.0 * eq / no + 10.0 * U) + 4.0 * U * dc,
            )
        }
        Face::Disk => (q, eq + 4.0 * U * (dc + no)),
        Face::Rectangle => {
            let (r, u) = (
                f64s(light.orientation().right),
                f64s(light.orientation().up),
            );
            let (hw, hh) = (light.half_width() as f64, light.half_height() as f64);
            let x = dot(o, r).clamp(-hw, hw);
            let y = dot(o, u).clamp(-hh, hh);
            (
                [0, 1, 2].map(|i| c[i] + r[i] * x + u[i] * y),
                eq + 6.0 * U * (dc + hw + hh),
            )
        }
    };
    let np = norm(pt);
    let l = pt.map(|x| x / np);
    (l, normalized_error(l, ep / np))
}

/// Where v + l, l known to δl, is clearly on one side of brdf's switch to h = n at
/// |v + l|² = 1e-6: on the other side normalize(v + l) of a possible zero has no bound.
fn half_vector_determinate(s: &Surface, l: [f64; 3], dl: f64) -> bool {
    let s = half_vector_box(s, l, dl).len2.sqrt();
    let e = 2.0 * 3f64.sqrt() * dl;
    s > 1e-3 + e || s + e < 1e-3
}

/// Seen from behind the rectangle casts an exact 0, and the specular is 0 wherever the lobe it
/// multiplies has a bound.
pub(super) const RECTANGLE_SPECULAR_BEHIND: Domain = Domain {
    contains: |s, light| {
        (RECTANGLE_BEHIND.contains)(s, light) && {
            let (l, dl) = representative_direction(s, light, Face::Rectangle);
            half_vector_determinate(s, l, dl)
        }
    },
    describe: "only seen from behind (E = 0, exact), where v + l is clear of brdf's switch to h = n for the representative point's f32 error: in front, Frostbite's rectangle illuminance has Girard's acos, which WGSL bounds only to 4096 ULP",
};

pub(super) const DISK_SPECULAR_STABLE: Domain = Domain {
    contains: disk_specular_stable,
    describe: "radius > 0, not within 2⁻⁵ of edge-on, the cap wholly above or below the horizon, and the lobe stable at the representative point for the f32 error that point carries (grows as the dominant direction grazes the disk's plane)",
};

/// A zero-length tube is a sphere light lit through the sphere's cap illuminance: stable where
/// that is (SPHERE_STABLE) and where the sphere's dominant-direction specular is. A longer tube's
/// illuminance has Girard's rectangle in it (NOWHERE_GIRARD).
pub(super) const TUBE_SPECULAR_STABLE: Domain = Domain {
    contains: |s, light| {
        light.phys().aspect == 0.0
            && (SPHERE_STABLE.contains)(s, light)
            && (SPHERE_SPECULAR_DOMINANT_STABLE.contains)(s, light)
    },
    describe: "only a zero-length tube, where sphere_light_specular_dominant is stable and the cap is clear of the horizon: a longer tube's illuminance has Girard's rectangle in it, which WGSL's acos bound leaves with no stable domain",
};
