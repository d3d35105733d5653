//! The kernels of shaders/area.wgsl.

#![allow(non_snake_case)]

use super::domains::*;
use super::entry::{cat, twin, v3, Domain, Kernel, F, V};
use super::light_args::*;
use cpu_ref::area::*;

const AREA: &[&str] = &["common.wgsl", "brdf.wgsl", "area.wgsl"];

/// Every kernel of area.wgsl.
pub fn area_kernels() -> Vec<Kernel> {
    vec![
        Kernel {
            name: "sphere_light_luminance",
            files: AREA,
            params: &[("luminous_power", F), ("radius", F)],
            result: F,
            args: |_, light| cat(&[&[light.intensity(), light.radius()]]),
            twin: twin!(|a| sphere_light_luminance(a[0], a[1])),
            defined: HAS_SIZE,
            ..Kernel::DEFAULTS
        },
        Kernel {
            name: "disk_light_luminance",
            files: AREA,
            params: &[("luminous_power", F), ("radius", F)],
            result: F,
            args: |_, light| cat(&[&[light.intensity(), light.radius()]]),
            twin: twin!(|a| disk_light_luminance(a[0], a[1])),
            defined: HAS_SIZE,
            ..Kernel::DEFAULTS
        },
        Kernel {
            name: "rectangle_light_luminance",
            files: AREA,
            params: &[("luminous_power", F), ("width", F), ("height", F)],
            result: F,
            args: |_, light| {
                cat(&[&[
                    light.intensity(),
                    2.0 * light.half_width(),
                    2.0 * light.half_height(),
                ]])
            },
            twin: twin!(|a| rectangle_light_luminance(a[0], a[1], a[2])),
            defined: HAS_AREA,
            ..Kernel::DEFAULTS
        },
        Kernel {
            name: "tube_light_luminance",
            files: AREA,
            params: &[("luminous_power", F), ("radius", F), ("length", F)],
            result: F,
            args: |_, light| cat(&[&[light.intensity(), light.radius(), tube_length(light)]]),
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
            args: |s, light| {
                cat(&[
                    &s.n(),
                    &light.tube_ends().0,
                    &light.tube_ends().1,
                    &[light.radius(), light.intensity()],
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
            args: |_, light| {
                let d2 = sqr_len(light.to_light());
                let r2 = light.radius() * light.radius();
                cat(&[&[norm3(light.to_light())[2], (r2 / d2).min(0.9999)]])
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
            args: |s, light| {
                cat(&[
                    &s.n(),
                    &light.to_light(),
                    &[light.radius(), light.intensity()],
                ])
            },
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
            args: |s, light| {
                cat(&[
                    &s.n(),
                    &light.to_light(),
                    &light.orientation().normal,
                    &[light.radius(), light.intensity()],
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
            args: |_, light| {
                let p = rectangle_corners(light);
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
            args: |s, light| {
                cat(&[
                    &s.n(),
                    &s.v(),
                    &light.to_light(),
                    &light.orientation().normal,
                    &[light.radius(), light.intensity()],
                    &s.f0(),
                    &[s.f90(), s.r()],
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
            args: |s, light| {
                cat(&[
                    &s.n(),
                    &s.v(),
                    &light.to_light(),
                    &light.orientation().right,
                    &light.orientation().up,
                    &[light.half_width(), light.half_height(), light.intensity()],
                    &s.f0(),
                    &[s.f90(), s.r()],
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
            args: |s, light| {
                cat(&[
                    &s.n(),
                    &s.v(),
                    &light.tube_ends().0,
                    &light.tube_ends().1,
                    &[light.radius(), light.intensity()],
                    &s.f0(),
                    &[s.f90(), s.r()],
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
