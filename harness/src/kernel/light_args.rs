//! What the light kernels' arguments share: the material, a rectangle's and a sphere's
//! arguments, f32 vector helpers, and an area light's scene white.

#![allow(non_snake_case)]

use super::entry::{cat, F, V};
use crate::cases::{Light, Surface};
use crate::shader::Ty;

/// An area light's: its own luminance, what a white Lambertian surface reflects when the light
/// fills its sky, and what the eye sees looking at the light.
pub(super) const AREA_WHITE: fn(&Surface, &Light) -> f64 =
    |_, light| (light.intensity() as f64).max(1.0);

/// The material arguments every light kernel takes after its geometry.
pub(super) fn material(s: &Surface) -> super::entry::Args {
    cat(&[&s.base_color(), &[s.metallic(), s.r(), s.reflectance()]])
}

pub(super) fn norm3(v: [f32; 3]) -> [f32; 3] {
    let k = 1.0 / (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    [v[0] * k, v[1] * k, v[2] * k]
}

pub(super) fn sqr_len(v: [f32; 3]) -> f32 {
    v[0] * v[0] + v[1] * v[1] + v[2] * v[2]
}

/// A tube's length |p1 − p0| in f32, as the kernels get it.
pub(super) fn tube_length(light: &Light) -> f32 {
    let d = [
        light.tube_ends().1[0] - light.tube_ends().0[0],
        light.tube_ends().1[1] - light.tube_ends().0[1],
        light.tube_ends().1[2] - light.tube_ends().0[2],
    ];
    sqr_len(d).sqrt()
}

/// The corners of a rectangle light in the winding area.wgsl uses.
pub fn rectangle_corners(light: &Light) -> [[f32; 3]; 4] {
    let c = light.to_light();
    let w = light.orientation().right.map(|x| x * light.half_width());
    let h = light.orientation().up.map(|x| x * light.half_height());
    let p = |sw: f32, sh: f32| {
        [
            c[0] + sw * w[0] + sh * h[0],
            c[1] + sw * w[1] + sh * h[1],
            c[2] + sw * w[2] + sh * h[2],
        ]
    };
    [p(-1.0, 1.0), p(1.0, 1.0), p(1.0, -1.0), p(-1.0, -1.0)]
}

pub(super) const SPHERE_SPECULAR_PARAMS: &[(&str, Ty)] = &[
    ("n", V),
    ("v", V),
    ("to_light", V),
    ("radius", F),
    ("luminance", F),
    ("f0", V),
    ("f90", F),
    ("perceptual_roughness", F),
];

pub(super) fn sphere_specular_args(s: &Surface, light: &Light) -> super::entry::Args {
    cat(&[
        &s.n(),
        &s.v(),
        &light.to_light(),
        &[light.radius(), light.intensity()],
        &s.f0(),
        &[s.f90(), s.r()],
    ])
}

pub(super) const RECTANGLE_PARAMS: &[(&str, Ty)] = &[
    ("n", V),
    ("to_light", V),
    ("right", V),
    ("up", V),
    ("half_width", F),
    ("half_height", F),
    ("luminance", F),
];

pub(super) fn rectangle_args(s: &Surface, light: &Light) -> super::entry::Args {
    cat(&[
        &s.n(),
        &light.to_light(),
        &light.orientation().right,
        &light.orientation().up,
        &[light.half_width(), light.half_height(), light.intensity()],
    ])
}
