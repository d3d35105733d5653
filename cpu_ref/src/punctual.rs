//! Punctual lights in photometric units, from Frostbite section 4.1 (Lagarde & de Rousiers 2014):
//! the twin of shaders/punctual.wgsl.
#![allow(clippy::too_many_arguments)]

use crate::brdf::brdf_standard;
use std::f64::consts::PI;
use wgsl_cpu::vec3::{dot, normalize, Vec3};
use wgsl_cpu::Real;

/// A point light radiates Φ evenly over 4π sr: I = Φ / 4π [cd].
pub fn point_light_intensity<R: Real>(luminous_power: R) -> R {
    luminous_power / R::c(4.0 * PI)
}

/// Frostbite's spot: I = Φ / π, whatever the cone (eq. 17).
pub fn spot_light_intensity<R: Real>(luminous_power: R) -> R {
    luminous_power / R::c(PI)
}

/// The window saturate(1 − (d/R)⁴)² (eq. 26).
pub fn smooth_distance_att<R: Real>(sqr_distance: R, inv_sqr_att_radius: R) -> R {
    (R::one() - (sqr_distance * inv_sqr_att_radius).sqr())
        .saturate()
        .sqr()
}

/// The inverse square law, windowed, d taken as at least 1 cm.
pub fn get_distance_att<R: Real>(unnormalized_light_vector: Vec3<R>, inv_sqr_att_radius: R) -> R {
    let d2 = dot(unnormalized_light_vector, unnormalized_light_vector);
    smooth_distance_att(d2, inv_sqr_att_radius) / d2.max(R::c(1e-4))
}

/// The cone: saturate(cos ψ · scale + offset)², ψ the angle off the spot's axis.
pub fn get_angle_att<R: Real>(
    normalized_light_vector: Vec3<R>,
    spot_dir: Vec3<R>,
    light_angle_scale: R,
    light_angle_offset: R,
) -> R {
    let cos_psi = -dot(spot_dir, normalized_light_vector);
    (cos_psi * light_angle_scale + light_angle_offset)
        .saturate()
        .sqr()
}

/// L = f(v, l) · E, E = I · att / d² · ⟨n·l⟩.
pub fn point_light<R: Real>(
    n: Vec3<R>,
    v: Vec3<R>,
    to_light: Vec3<R>,
    base_color: Vec3<R>,
    metallic: R,
    perceptual_roughness: R,
    reflectance: R,
    intensity: R,
    inv_sqr_att_radius: R,
) -> Vec3<R> {
    let l = normalize(to_light);
    let e = intensity * get_distance_att(to_light, inv_sqr_att_radius) * dot(n, l).saturate();
    brdf_standard(
        n,
        v,
        l,
        base_color,
        metallic,
        perceptual_roughness,
        reflectance,
    )
    .scale(e)
}

pub fn spot_light<R: Real>(
    n: Vec3<R>,
    v: Vec3<R>,
    to_light: Vec3<R>,
    base_color: Vec3<R>,
    metallic: R,
    perceptual_roughness: R,
    reflectance: R,
    intensity: R,
    inv_sqr_att_radius: R,
    spot_dir: Vec3<R>,
    light_angle_scale: R,
    light_angle_offset: R,
) -> Vec3<R> {
    let l = normalize(to_light);
    let cone = get_angle_att(l, spot_dir, light_angle_scale, light_angle_offset);
    point_light(
        n,
        v,
        to_light,
        base_color,
        metallic,
        perceptual_roughness,
        reflectance,
        intensity * cone,
        inv_sqr_att_radius,
    )
}

/// The sun: E = E⊥ ⟨n·l⟩.
pub fn directional_light<R: Real>(
    n: Vec3<R>,
    v: Vec3<R>,
    l: Vec3<R>,
    base_color: Vec3<R>,
    metallic: R,
    perceptual_roughness: R,
    reflectance: R,
    illuminance: R,
) -> Vec3<R> {
    brdf_standard(
        n,
        v,
        l,
        base_color,
        metallic,
        perceptual_roughness,
        reflectance,
    )
    .scale(illuminance * dot(n, l).saturate())
}

/// Light adds: a point, a spot and the sun.
pub fn punctual_lights<R: Real>(
    n: Vec3<R>,
    v: Vec3<R>,
    base_color: Vec3<R>,
    metallic: R,
    perceptual_roughness: R,
    reflectance: R,
    to_point: Vec3<R>,
    point_intensity: R,
    to_spot: Vec3<R>,
    spot_dir: Vec3<R>,
    spot_intensity: R,
    sun_dir: Vec3<R>,
    sun_illuminance: R,
    inv_sqr_att_radius: R,
    light_angle_scale: R,
    light_angle_offset: R,
) -> Vec3<R> {
    let m = (base_color, metallic, perceptual_roughness, reflectance);
    let point = point_light(
        n,
        v,
        to_point,
        m.0,
        m.1,
        m.2,
        m.3,
        point_intensity,
        inv_sqr_att_radius,
    );
    let spot = spot_light(
        n,
        v,
        to_spot,
        m.0,
        m.1,
        m.2,
        m.3,
        spot_intensity,
        inv_sqr_att_radius,
        spot_dir,
        light_angle_scale,
        light_angle_offset,
    );
    let sun = directional_light(n, v, sun_dir, m.0, m.1, m.2, m.3, sun_illuminance);
    point + spot + sun
}
