//! The kernels of shaders/punctual.wgsl and shaders/area.wgsl.
#![allow(non_snake_case)]

use super::light_domains::*;
use super::{cat, v3, Domain, Kernel, F, HALF_FLOAT_BUDGET, V};
use crate::cases::Geometry;
use crate::shader::Ty;
use cpu_ref::area::*;
use cpu_ref::punctual::*;

const PUNCTUAL: &[&str] = &["common.wgsl", "brdf.wgsl", "punctual.wgsl"];
const AREA: &[&str] = &["common.wgsl", "brdf.wgsl", "area.wgsl"];
const LTC: &[&str] = &["common.wgsl", "brdf.wgsl", "area.wgsl", "ltc.wgsl"];

/// pbrcheck's LTC table, fitted once per process on first use (16 × 16 over r ∈ [0.2, 1] and
/// ⟨n·v⟩, about 2 s on two cores).
pub fn ltc_table() -> &'static cpu_ref::ltc::LtcTable {
    static TABLE: std::sync::OnceLock<cpu_ref::ltc::LtcTable> = std::sync::OnceLock::new();
    TABLE.get_or_init(|| cpu_ref::ltc::LtcTable::fit(16, 0.2, 1024, 300))
}

/// The case's LTC (M's free entries) from the table, as a filtered lookup gives it.
pub(super) fn ltc_of(g: &Geometry) -> cpu_ref::ltc::Ltc {
    ltc_table()
        .lookup(g.r as f64, g.v[2].clamp(0.0, 1.0) as f64)
        .0
}

/// M⁻¹'s columns for the case, in f32.
pub(super) fn ltc_inverse(g: &Geometry) -> [[f32; 3]; 3] {
    ltc_of(g)
        .inverse_columns()
        .map(|c| [c.x as f32, c.y as f32, c.z as f32])
}

/// A punctual light's scene white: what a white Lambertian surface facing it reflects,
/// E / π = I / (π d²) (d at least 1 cm, as get_distance_att takes it), at least 1.
const PUNCTUAL_WHITE: fn(&Geometry) -> f64 = |g| {
    (g.intensity as f64 / (std::f64::consts::PI * (sqr_len(g.to_light) as f64).max(1e-4))).max(1.0)
};

/// A directional light's: E / π for a white surface facing it.
const SUN_WHITE: fn(&Geometry) -> f64 = |g| (g.intensity as f64 / std::f64::consts::PI).max(1.0);

/// punctual_lights' (a point light at to_light, a spot at tube_p0, the sun): the brightest of
/// the three lights' whites, as an exposure for the scene they light together would set it.
const PUNCTUAL_LIGHTS_WHITE: fn(&Geometry) -> f64 = |g| {
    let spot = Geometry {
        to_light: g.tube_p0,
        ..*g
    };
    PUNCTUAL_WHITE(g)
        .max(PUNCTUAL_WHITE(&spot))
        .max(SUN_WHITE(g))
};

/// An area light's: its own luminance, what a white Lambertian surface reflects when the light
/// fills its sky, and what the eye sees looking at the light.
pub(super) const AREA_WHITE: fn(&Geometry) -> f64 = |g| (g.intensity as f64).max(1.0);

/// The material arguments every light kernel takes after its geometry.
fn material(g: &Geometry) -> super::Args {
    cat(&[&g.base_color, &[g.metallic, g.r, g.reflectance]])
}

pub(super) fn norm3(v: [f32; 3]) -> [f32; 3] {
    let k = 1.0 / (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    [v[0] * k, v[1] * k, v[2] * k]
}

pub(super) fn sqr_len(v: [f32; 3]) -> f32 {
    v[0] * v[0] + v[1] * v[1] + v[2] * v[2]
}

/// A tube's length |p1 − p0| in f32, as the kernels get it.
fn tube_length(g: &Geometry) -> f32 {
    let d = [
        g.tube_p1[0] - g.tube_p0[0],
        g.tube_p1[1] - g.tube_p0[1],
        g.tube_p1[2] - g.tube_p0[2],
    ];
    sqr_len(d).sqrt()
}

/// The corners of a rectangle light in the winding area.wgsl uses.
pub fn rectangle_corners(g: &Geometry) -> [[f32; 3]; 4] {
    let c = g.to_light;
    let w = g.light_right.map(|x| x * g.half_width);
    let h = g.light_up.map(|x| x * g.half_height);
    let p = |sw: f32, sh: f32| {
        [
            c[0] + sw * w[0] + sh * h[0],
            c[1] + sw * w[1] + sh * h[1],
            c[2] + sw * w[2] + sh * h[2],
        ]
    };
    [p(-1.0, 1.0), p(1.0, 1.0), p(1.0, -1.0), p(-1.0, -1.0)]
}

/// Every light kernel of punctual.wgsl and area.wgsl.
pub fn light_kernels() -> Vec<Kernel> {
    vec![
        Kernel {
            name: "point_light_intensity",
            files: PUNCTUAL,
            params: &[("luminous_power", F)],
            result: F,
            args: |g| cat(&[&[g.intensity]]),
            twin: twin!(|a| point_light_intensity(a[0])),
            ..Kernel::DEFAULTS
        },
        Kernel {
            name: "spot_light_intensity",
            files: PUNCTUAL,
            params: &[("luminous_power", F)],
            result: F,
            args: |g| cat(&[&[g.intensity]]),
            twin: twin!(|a| spot_light_intensity(a[0])),
            ..Kernel::DEFAULTS
        },
        Kernel {
            name: "smooth_distance_att",
            files: PUNCTUAL,
            params: &[("sqr_distance", F), ("inv_sqr_att_radius", F)],
            result: F,
            args: |g| cat(&[&[sqr_len(g.to_light), g.inv_sqr_att_radius]]),
            twin: twin!(|a| smooth_distance_att(a[0], a[1])),
            domain: WINDOW_STABLE,
            ..Kernel::DEFAULTS
        },
        Kernel {
            name: "get_distance_att",
            files: PUNCTUAL,
            params: &[("unnormalized_light_vector", V), ("inv_sqr_att_radius", F)],
            result: F,
            args: |g| cat(&[&g.to_light, &[g.inv_sqr_att_radius]]),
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
            args: |g| {
                cat(&[
                    &norm3(g.to_light),
                    &g.spot_dir,
                    &[g.spot_scale, g.spot_offset],
                ])
            },
            twin: twin!(|a| get_angle_att(v3(a, 0), v3(a, 3), a[6], a[7])),
            domain: Domain {
                contains: |_, g| cone_stable(g, g.to_light, 48.0, HALF_FLOAT_BUDGET),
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
            args: |g| {
                cat(&[
                    &g.n,
                    &g.v,
                    &g.to_light,
                    &material(g),
                    &[g.intensity, g.inv_sqr_att_radius],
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
            args: |g| {
                cat(&[
                    &g.n,
                    &g.v,
                    &g.to_light,
                    &material(g),
                    &[g.intensity, g.inv_sqr_att_radius],
                    &g.spot_dir,
                    &[g.spot_scale, g.spot_offset],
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
            args: |g| cat(&[&g.n, &g.v, &g.l, &material(g), &[g.intensity]]),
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
            args: |g| {
                cat(&[
                    &g.n,
                    &g.v,
                    &material(g),
                    &g.to_light,
                    &[g.intensity],
                    &g.tube_p0,
                    &g.spot_dir,
                    &[g.intensity],
                    &g.l,
                    &[g.intensity, g.inv_sqr_att_radius, g.spot_scale, g.spot_offset],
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
                contains: |_, g| sqr_len(g.tube_p0) >= f32::MIN_POSITIVE,
                describe: "the spot not at the shading point (|d|² a normal f32: a subnormal may be flushed to 0)",
            },
            domain: Domain {
                contains: |_, g| {
                    let inv = g.inv_sqr_att_radius as f64;
                    sqr_len(g.tube_p0) >= f32::MIN_POSITIVE
                        && window_stable(sqr_len(g.to_light) as f64, inv, LIGHT_SHARE)
                        && window_stable(sqr_len(g.tube_p0) as f64, inv, LIGHT_SHARE)
                        && cone_stable(g, g.tube_p0, 220.0, LIGHT_SHARE)
                        && brdf_stable_from(g, g.to_light)
                        && brdf_stable_from(g, g.tube_p0)
                },
                describe: "each light's window and the spot's ramp as for point_light and spot_light",
            },
            ..Kernel::DEFAULTS
        },
        Kernel {
            name: "sphere_light_luminance",
            files: AREA,
            params: &[("luminous_power", F), ("radius", F)],
            result: F,
            args: |g| cat(&[&[g.intensity, g.light_radius]]),
            twin: twin!(|a| sphere_light_luminance(a[0], a[1])),
            defined: HAS_SIZE,
            ..Kernel::DEFAULTS
        },
        Kernel {
            name: "disk_light_luminance",
            files: AREA,
            params: &[("luminous_power", F), ("radius", F)],
            result: F,
            args: |g| cat(&[&[g.intensity, g.light_radius]]),
            twin: twin!(|a| disk_light_luminance(a[0], a[1])),
            defined: HAS_SIZE,
            ..Kernel::DEFAULTS
        },
        Kernel {
            name: "rectangle_light_luminance",
            files: AREA,
            params: &[("luminous_power", F), ("width", F), ("height", F)],
            result: F,
            args: |g| cat(&[&[g.intensity, 2.0 * g.half_width, 2.0 * g.half_height]]),
            twin: twin!(|a| rectangle_light_luminance(a[0], a[1], a[2])),
            defined: HAS_AREA,
            ..Kernel::DEFAULTS
        },
        Kernel {
            name: "tube_light_luminance",
            files: AREA,
            params: &[("luminous_power", F), ("radius", F), ("length", F)],
            result: F,
            args: |g| cat(&[&[g.intensity, g.light_radius, tube_length(g)]]),
            twin: twin!(|a| tube_light_luminance(a[0], a[1], a[2])),
            defined: HAS_SIZE,
            ..Kernel::DEFAULTS
        },
        Kernel {
            name: "tube_light_illuminance",
            files: AREA,
            params: &[
                ("n", V),
                ("p0", V),
                ("p1", V),
                ("radius", F),
                ("luminance", F),
            ],
            result: F,
            args: |g| {
                cat(&[
                    &g.n,
                    &g.tube_p0,
                    &g.tube_p1,
                    &[g.light_radius, g.intensity],
                ])
            },
            twin: twin!(|a| tube_light_illuminance(v3(a, 0), v3(a, 3), v3(a, 6), a[9], a[10])),
            white: AREA_WHITE,
            defined: OUTSIDE_TUBE,
            domain: TUBE_STABLE,
            ..Kernel::DEFAULTS
        },
        Kernel {
            name: "illuminance_sphere_or_disk",
            files: AREA,
            params: &[("cos_theta", F), ("sin_sigma_sqr", F)],
            result: F,
            args: |g| {
                let d2 = sqr_len(g.to_light);
                let r2 = g.light_radius * g.light_radius;
                cat(&[&[norm3(g.to_light)[2], (r2 / d2).min(0.9999)]])
            },
            twin: twin!(|a| illuminance_sphere_or_disk(a[0], a[1])),
            defined: OUTSIDE_LIGHT,
            domain: CAP_STABLE,
            ..Kernel::DEFAULTS
        },
        Kernel {
            name: "sphere_light_illuminance",
            files: AREA,
            params: &[("n", V), ("to_light", V), ("radius", F), ("luminance", F)],
            result: F,
            args: |g| cat(&[&g.n, &g.to_light, &[g.light_radius, g.intensity]]),
            twin: twin!(|a| sphere_light_illuminance(v3(a, 0), v3(a, 3), a[6], a[7])),
            white: AREA_WHITE,
            defined: HAS_SIZE,
            domain: SPHERE_STABLE,
            ..Kernel::DEFAULTS
        },
        Kernel {
            name: "disk_light_illuminance",
            files: AREA,
            params: &[
                ("n", V),
                ("to_light", V),
                ("light_normal", V),
                ("radius", F),
                ("luminance", F),
            ],
            result: F,
            args: |g| {
                cat(&[
                    &g.n,
                    &g.to_light,
                    &g.light_normal,
                    &[g.light_radius, g.intensity],
                ])
            },
            twin: twin!(|a| disk_light_illuminance(v3(a, 0), v3(a, 3), v3(a, 6), a[9], a[10])),
            white: AREA_WHITE,
            defined: HAS_SIZE,
            domain: DISK_STABLE,
            ..Kernel::DEFAULTS
        },
        Kernel {
            name: "rectangle_solid_angle",
            files: AREA,
            params: &[("p0", V), ("p1", V), ("p2", V), ("p3", V)],
            result: F,
            args: |g| {
                let p = rectangle_corners(g);
                cat(&[&p[0], &p[1], &p[2], &p[3]])
            },
            twin: twin!(|a| rectangle_solid_angle(v3(a, 0), v3(a, 3), v3(a, 6), v3(a, 9))),
            defined: RECTANGLE,
            domain: Domain {
                contains: |_, _| false,
                describe: NOWHERE_GIRARD,
            },
            ..Kernel::DEFAULTS
        },
        Kernel {
            name: "rectangle_light_illuminance",
            files: AREA,
            params: RECTANGLE_PARAMS,
            result: F,
            args: rectangle_args,
            twin: twin!(|a| rectangle_light_illuminance(
                v3(a, 0),
                v3(a, 3),
                v3(a, 6),
                v3(a, 9),
                a[12],
                a[13],
                a[14]
            )),
            white: AREA_WHITE,
            defined: RECTANGLE,
            domain: RECTANGLE_BEHIND,
            approximates: Some("rectangle_light_illuminance_exact"),
            ..Kernel::DEFAULTS
        },
        Kernel {
            name: "rectangle_light_illuminance_exact",
            files: AREA,
            params: RECTANGLE_PARAMS,
            result: F,
            args: rectangle_args,
            twin: twin!(|a| rectangle_light_illuminance_exact(
                v3(a, 0),
                v3(a, 3),
                v3(a, 6),
                v3(a, 9),
                a[12],
                a[13],
                a[14]
            )),
            white: AREA_WHITE,
            defined: RECTANGLE,
            domain: RECTANGLE_BEHIND,
            ..Kernel::DEFAULTS
        },
        Kernel {
            name: "ltc_rectangle",
            files: LTC,
            params: LTC_PARAMS,
            result: F,
            args: |g| {
                let m = ltc_inverse(g);
                cat(&[
                    &g.n,
                    &g.v,
                    &g.to_light,
                    &g.light_right,
                    &g.light_up,
                    &[g.half_width, g.half_height],
                    &m[0],
                    &m[1],
                    &m[2],
                ])
            },
            twin: twin!(|a| cpu_ref::ltc::ltc_rectangle(
                v3(a, 0),
                v3(a, 3),
                v3(a, 6),
                v3(a, 9),
                v3(a, 12),
                a[15],
                a[16],
                v3(a, 17),
                v3(a, 20),
                v3(a, 23)
            )),
            defined: RECTANGLE,
            domain: LTC_BEHIND,
            ..Kernel::DEFAULTS
        },
        Kernel {
            name: "sphere_light_specular",
            files: AREA,
            params: SPHERE_SPECULAR_PARAMS,
            result: V,
            args: sphere_specular_args,
            twin: twin!(|a| sphere_light_specular(
                v3(a, 0),
                v3(a, 3),
                v3(a, 6),
                a[9],
                a[10],
                v3(a, 11),
                a[14],
                a[15]
            )),
            white: AREA_WHITE,
            defined: OUTSIDE_LIGHT,
            domain: SPHERE_SPECULAR_STABLE,
            ..Kernel::DEFAULTS
        },
        Kernel {
            name: "sphere_light_specular_dominant",
            files: AREA,
            params: SPHERE_SPECULAR_PARAMS,
            result: V,
            args: sphere_specular_args,
            twin: twin!(|a| sphere_light_specular_dominant(
                v3(a, 0),
                v3(a, 3),
                v3(a, 6),
                a[9],
                a[10],
                v3(a, 11),
                a[14],
                a[15]
            )),
            white: AREA_WHITE,
            defined: OUTSIDE_LIGHT,
            domain: SPHERE_SPECULAR_DOMINANT_STABLE,
            ..Kernel::DEFAULTS
        },
        Kernel {
            name: "disk_light_specular",
            files: AREA,
            params: &[
                ("n", V),
                ("v", V),
                ("to_light", V),
                ("light_normal", V),
                ("radius", F),
                ("luminance", F),
                ("f0", V),
                ("f90", F),
                ("perceptual_roughness", F),
            ],
            result: V,
            args: |g| {
                cat(&[
                    &g.n,
                    &g.v,
                    &g.to_light,
                    &g.light_normal,
                    &[g.light_radius, g.intensity],
                    &g.f0,
                    &[g.f90, g.r],
                ])
            },
            twin: twin!(|a| disk_light_specular(
                v3(a, 0),
                v3(a, 3),
                v3(a, 6),
                v3(a, 9),
                a[12],
                a[13],
                v3(a, 14),
                a[17],
                a[18]
            )),
            white: AREA_WHITE,
            defined: HAS_SIZE,
            domain: DISK_SPECULAR_STABLE,
            ..Kernel::DEFAULTS
        },
        Kernel {
            name: "rectangle_light_specular",
            files: AREA,
            params: &[
                ("n", V),
                ("v", V),
                ("to_light", V),
                ("right", V),
                ("up", V),
                ("half_width", F),
                ("half_height", F),
                ("luminance", F),
                ("f0", V),
                ("f90", F),
                ("perceptual_roughness", F),
            ],
            result: V,
            args: |g| {
                cat(&[
                    &g.n,
                    &g.v,
                    &g.to_light,
                    &g.light_right,
                    &g.light_up,
                    &[g.half_width, g.half_height, g.intensity],
                    &g.f0,
                    &[g.f90, g.r],
                ])
            },
            twin: twin!(|a| rectangle_light_specular(
                v3(a, 0),
                v3(a, 3),
                v3(a, 6),
                v3(a, 9),
                v3(a, 12),
                a[15],
                a[16],
                a[17],
                v3(a, 18),
                a[21],
                a[22]
            )),
            white: AREA_WHITE,
            defined: RECTANGLE,
            domain: RECTANGLE_SPECULAR_BEHIND,
            ..Kernel::DEFAULTS
        },
        Kernel {
            name: "tube_light_specular",
            files: AREA,
            params: &[
                ("n", V),
                ("v", V),
                ("p0", V),
                ("p1", V),
                ("radius", F),
                ("luminance", F),
                ("f0", V),
                ("f90", F),
                ("perceptual_roughness", F),
            ],
            result: V,
            args: |g| {
                cat(&[
                    &g.n,
                    &g.v,
                    &g.tube_p0,
                    &g.tube_p1,
                    &[g.light_radius, g.intensity],
                    &g.f0,
                    &[g.f90, g.r],
                ])
            },
            twin: twin!(|a| tube_light_specular(
                v3(a, 0),
                v3(a, 3),
                v3(a, 6),
                v3(a, 9),
                a[12],
                a[13],
                v3(a, 14),
                a[17],
                a[18]
            )),
            white: AREA_WHITE,
            defined: OUTSIDE_TUBE,
            domain: TUBE_SPECULAR_STABLE,
            ..Kernel::DEFAULTS
        },
    ]
}

const SPHERE_SPECULAR_PARAMS: &[(&str, Ty)] = &[
    ("n", V),
    ("v", V),
    ("to_light", V),
    ("radius", F),
    ("luminance", F),
    ("f0", V),
    ("f90", F),
    ("perceptual_roughness", F),
];

fn sphere_specular_args(g: &Geometry) -> super::Args {
    cat(&[
        &g.n,
        &g.v,
        &g.to_light,
        &[g.light_radius, g.intensity],
        &g.f0,
        &[g.f90, g.r],
    ])
}

const LTC_PARAMS: &[(&str, Ty)] = &[
    ("n", V),
    ("v", V),
    ("to_light", V),
    ("right", V),
    ("up", V),
    ("half_width", F),
    ("half_height", F),
    ("m_inv_x", V),
    ("m_inv_y", V),
    ("m_inv_z", V),
];

const RECTANGLE_PARAMS: &[(&str, Ty)] = &[
    ("n", V),
    ("to_light", V),
    ("right", V),
    ("up", V),
    ("half_width", F),
    ("half_height", F),
    ("luminance", F),
];

pub(super) fn rectangle_args(g: &Geometry) -> super::Args {
    cat(&[
        &g.n,
        &g.to_light,
        &g.light_right,
        &g.light_up,
        &[g.half_width, g.half_height, g.intensity],
    ])
}
