//! The kernels of shaders/punctual.wgsl.

#![allow(non_snake_case)]

use super::domains::*;
use super::entry::{cat, twin, v3, Domain, Kernel, F, HALF_FLOAT_BUDGET, V};
use super::light_args::*;
use crate::cases::{Light, Surface};
use cpu_ref::punctual::*;

const PUNCTUAL: &[&str] = &["common.wgsl", "brdf.wgsl", "punctual.wgsl"];

/// A punctual light's scene white: what a white Lambertian surface facing it reflects,
/// E / π = I / (π d²) (d at least 1 cm, as get_distance_att takes it), at least 1.
const PUNCTUAL_WHITE: fn(&Surface, &Light) -> f64 =
    |_, light| punctual_white(light.intensity(), light.to_light());

fn punctual_white(intensity: f32, to_light: [f32; 3]) -> f64 {
    (intensity as f64 / (std::f64::consts::PI * (sqr_len(to_light) as f64).max(1e-4))).max(1.0)
}

/// A directional light's: E / π for a white surface facing it.
const SUN_WHITE: fn(&Surface, &Light) -> f64 =
    |_, light| (light.intensity() as f64 / std::f64::consts::PI).max(1.0);

/// punctual_lights' (a point light at to_light, a spot at tube_p0, the sun): the brightest of
/// the three lights' whites, as an exposure for the scene they light together would set it.
const PUNCTUAL_LIGHTS_WHITE: fn(&Surface, &Light) -> f64 = |s, light| {
    PUNCTUAL_WHITE(s, light)
        .max(punctual_white(light.intensity(), light.tube_ends().0))
        .max(SUN_WHITE(s, light))
};

/// Every kernel of punctual.wgsl.
pub fn punctual_kernels() -> Vec<Kernel> {
    vec![
        Kernel {
            name: "point_light_intensity",
            files: PUNCTUAL,
            params: &[("luminous_power", F)],
            result: F,
            args: |_, light| cat(&[&[light.intensity()]]),
            twin: twin!(|a| point_light_intensity(a[0])),
            ..Kernel::DEFAULTS
        },
        Kernel {
            name: "spot_light_intensity",
            files: PUNCTUAL,
            params: &[("luminous_power", F)],
            result: F,
            args: |_, light| cat(&[&[light.intensity()]]),
            twin: twin!(|a| spot_light_intensity(a[0])),
            ..Kernel::DEFAULTS
        },
        Kernel {
            name: "smooth_distance_att",
            files: PUNCTUAL,
            params: &[("sqr_distance", F), ("inv_sqr_att_radius", F)],
            result: F,
            args: |_, light| cat(&[&[sqr_len(light.to_light()), light.inv_sqr_att_radius()]]),
            twin: twin!(|a| smooth_distance_att(a[0], a[1])),
            domain: WINDOW_STABLE,
            ..Kernel::DEFAULTS
        },
        Kernel {
            name: "get_distance_att",
            files: PUNCTUAL,
            params: &[("unnormalized_light_vector", V), ("inv_sqr_att_radius", F)],
            result: F,
            args: |_, light| cat(&[&light.to_light(), &[light.inv_sqr_att_radius()]]),
            twin: twin!(|a| get_distance_att(v3(a, 0), a[3])),
            domain: WINDOW_STABLE,
            ..Kernel::DEFAULTS
        },
        Kernel {
            name: "get_angle_att",
            files: PUNCTUAL,
            params: &[
                ("normalized_light_vector", V),
                ("spot_dir", V),
                ("light_angle_scale", F),
                ("light_angle_offset", F),
            ],
            result: F,
            args: |_, light| {
                cat(&[
                    &norm3(light.to_light()),
                    &light.spot().dir,
                    &[light.spot().scale, light.spot().offset],
                ])
            },
            twin: twin!(|a| get_angle_att(v3(a, 0), v3(a, 3), a[6], a[7])),
            domain: Domain {
                contains: |_, light| cone_stable(light, light.to_light(), 48.0, HALF_FLOAT_BUDGET),
                describe: "the ramp t = s cos ψ + o at |t| ≥ s/171 or clamped: a sharper ramp keeps < 11 bits",
            },
            ..Kernel::DEFAULTS
        },
        Kernel {
            name: "point_light",
            files: PUNCTUAL,
            params: &[
                ("n", V),
                ("v", V),
                ("to_light", V),
                ("base_color", V),
                ("metallic", F),
                ("perceptual_roughness", F),
                ("reflectance", F),
                ("intensity", F),
                ("inv_sqr_att_radius", F),
            ],
            result: V,
            args: |s, light| {
                cat(&[
                    &s.n(),
                    &s.v(),
                    &light.to_light(),
                    &material(s),
                    &[light.intensity(), light.inv_sqr_att_radius()],
                ])
            },
            twin: twin!(|a| point_light(
                v3(a, 0),
                v3(a, 3),
                v3(a, 6),
                v3(a, 9),
                a[12],
                a[13],
                a[14],
                a[15],
                a[16]
            )),
            white: PUNCTUAL_WHITE,
            domain: PUNCTUAL_STABLE,
            ..Kernel::DEFAULTS
        },
        Kernel {
            name: "spot_light",
            files: PUNCTUAL,
            params: &[
                ("n", V),
                ("v", V),
                ("to_light", V),
                ("base_color", V),
                ("metallic", F),
                ("perceptual_roughness", F),
                ("reflectance", F),
                ("intensity", F),
                ("inv_sqr_att_radius", F),
                ("spot_dir", V),
                ("light_angle_scale", F),
                ("light_angle_offset", F),
            ],
            result: V,
            args: |s, light| {
                cat(&[
                    &s.n(),
                    &s.v(),
                    &light.to_light(),
                    &material(s),
                    &[light.intensity(), light.inv_sqr_att_radius()],
                    &light.spot().dir,
                    &[light.spot().scale, light.spot().offset],
                ])
            },
            twin: twin!(|a| spot_light(
                v3(a, 0),
                v3(a, 3),
                v3(a, 6),
                v3(a, 9),
                a[12],
                a[13],
                a[14],
                a[15],
                a[16],
                v3(a, 17),
                a[20],
                a[21]
            )),
            white: PUNCTUAL_WHITE,
            domain: SPOT_STABLE,
            ..Kernel::DEFAULTS
        },
        Kernel {
            name: "directional_light",
            files: PUNCTUAL,
            params: &[
                ("n", V),
                ("v", V),
                ("l", V),
                ("base_color", V),
                ("metallic", F),
                ("perceptual_roughness", F),
                ("reflectance", F),
                ("illuminance", F),
            ],
            result: V,
            args: |s, light| cat(&[&s.n(), &s.v(), &s.l(), &material(s), &[light.intensity()]]),
            twin: twin!(|a| directional_light(
                v3(a, 0),
                v3(a, 3),
                v3(a, 6),
                v3(a, 9),
                a[12],
                a[13],
                a[14],
                a[15]
            )),
            white: SUN_WHITE,
            ..Kernel::DEFAULTS
        },
        Kernel {
            name: "punctual_lights",
            files: PUNCTUAL,
            params: &[
                ("n", V),
                ("v", V),
                ("base_color", V),
                ("metallic", F),
                ("perceptual_roughness", F),
                ("reflectance", F),
                ("to_point", V),
                ("point_intensity", F),
                ("to_spot", V),
                ("spot_dir", V),
                ("spot_intensity", F),
                ("sun_dir", V),
                ("sun_illuminance", F),
                ("inv_sqr_att_radius", F),
                ("light_angle_scale", F),
                ("light_angle_offset", F),
            ],
            result: V,
            // the spot sits at the tube's first end, the sun shines along l
            args: |s, light| {
                cat(&[
                    &s.n(),
                    &s.v(),
                    &material(s),
                    &light.to_light(),
                    &[light.intensity()],
                    &light.tube_ends().0,
                    &light.spot().dir,
                    &[light.intensity()],
                    &s.l(),
                    &[light.intensity(), light.inv_sqr_att_radius(), light.spot().scale, light.spot().offset],
                ])
            },
            twin: twin!(|a| punctual_lights(
                v3(a, 0),
                v3(a, 3),
                v3(a, 6),
                a[9],
                a[10],
                a[11],
                v3(a, 12),
                a[15],
                v3(a, 16),
                v3(a, 19),
                a[22],
                v3(a, 23),
                a[26],
                a[27],
                a[28],
                a[29]
            )),
            white: PUNCTUAL_LIGHTS_WHITE,
            defined: Domain {
                contains: |_, light| sqr_len(light.tube_ends().0) >= f32::MIN_POSITIVE,
                describe: "the spot not at the shading point (|d|² a normal f32: a subnormal may be flushed to 0)",
            },
            domain: Domain {
                contains: |s, light| {
                    let inv = light.inv_sqr_att_radius() as f64;
                    sqr_len(light.tube_ends().0) >= f32::MIN_POSITIVE
                        && window_stable(sqr_len(light.to_light()) as f64, inv, LIGHT_SHARE)
                        && window_stable(sqr_len(light.tube_ends().0) as f64, inv, LIGHT_SHARE)
                        && cone_stable(light, light.tube_ends().0, 220.0, LIGHT_SHARE)
                        && brdf_stable_from(s, light.to_light())
                        && brdf_stable_from(s, light.tube_ends().0)
                },
                describe: "each light's window and the spot's ramp as for point_light and spot_light",
            },
            ..Kernel::DEFAULTS
        },
    ]
}
