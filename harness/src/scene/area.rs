//! A scene's area lights as terms of `shade_scene`: the diffuse lobe lit by the light's
//! illuminance (Lambert), the specular lobe by its representative point (Frostbite 4.7), each a
//! call of the library's kernels in WGSL and of their cpu_ref twins on the same f32 values; and
//! the light as the ground truth's emitter.

use super::compose::{lit, vec3};
use cpu_ref::area::{
    disk_light_illuminance, disk_light_luminance, disk_light_specular, rectangle_light_illuminance,
    rectangle_light_luminance, rectangle_light_specular, sphere_light_illuminance,
    sphere_light_luminance, sphere_light_specular, tube_light_illuminance, tube_light_luminance,
    tube_light_specular,
};
use cpu_ref::area_sampling::{
    disk_light_illuminance_mc, rectangle_light_illuminance_mc, sphere_light_illuminance_mc,
    tube_light_illuminance_mc,
};
use cpu_ref::truth::lights::Emitter;
use serde::Deserialize;
use wgsl_cpu::{Real, Vec3};

/// How the diffuse lobe's illuminance is computed; the specular lobe is Frostbite's
/// representative point in both.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Deserialize, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Method {
    /// Frostbite's closed forms and approximations (area.wgsl).
    #[default]
    Frostbite,
    /// area_sampling.wgsl's stratified estimate on a STRATA × STRATA grid at the grid's centres.
    MonteCarlo,
}

/// The grid of `Method::MonteCarlo`: 8 × 8 points, the size area_sampling.wgsl's cost rows use
/// as their smallest.
pub const STRATA: f32 = 8.0;

/// An area light's shape, in world space, as the kernels take it.
#[derive(Clone, Copy, Debug)]
pub enum Shape {
    Sphere {
        center: [f32; 3],
        radius: f32,
    },
    /// One-sided, emitting along `normal`.
    Disk {
        center: [f32; 3],
        normal: [f32; 3],
        radius: f32,
    },
    /// One-sided, emitting along right × up.
    Rectangle {
        center: [f32; 3],
        right: [f32; 3],
        up: [f32; 3],
        half_width: f32,
        half_height: f32,
    },
    /// The capsule of `radius` about the segment p0 p1.
    Tube {
        p0: [f32; 3],
        p1: [f32; 3],
        radius: f32,
    },
}

/// One area light: its shape, luminous power [lm], method and colour.
#[derive(Clone, Copy, Debug)]
pub struct AreaLight {
    pub shape: Shape,
    pub power: f32,
    pub method: Method,
    pub color: [f32; 3],
}

fn rel(q: [f32; 3]) -> String {
    format!("({} - p)", vec3(q))
}

impl AreaLight {
    /// The kernels this light's term calls.
    pub fn kernels(&self) -> [&'static str; 3] {
        let (luminance, illuminance, specular) = match self.shape {
            Shape::Sphere { .. } => (
                "sphere_light_luminance",
                "sphere_light_illuminance",
                "sphere_light_specular",
            ),
            Shape::Disk { .. } => (
                "disk_light_luminance",
                "disk_light_illuminance",
                "disk_light_specular",
            ),
            Shape::Rectangle { .. } => (
                "rectangle_light_luminance",
                "rectangle_light_illuminance",
                "rectangle_light_specular",
            ),
            Shape::Tube { .. } => (
                "tube_light_luminance",
                "tube_light_illuminance",
                "tube_light_specular",
            ),
        };
        let illuminance = match (self.method, self.shape) {
            (Method::Frostbite, _) => illuminance,
            (Method::MonteCarlo, Shape::Sphere { .. }) => "sphere_light_illuminance_mc",
            (Method::MonteCarlo, Shape::Disk { .. }) => "disk_light_illuminance_mc",
            (Method::MonteCarlo, Shape::Rectangle { .. }) => "rectangle_light_illuminance_mc",
            (Method::MonteCarlo, Shape::Tube { .. }) => "tube_light_illuminance_mc",
        };
        [luminance, illuminance, specular]
    }

    /// The luminance's arguments after the power: the shape's size.
    fn size(&self) -> Vec<f32> {
        match self.shape {
            Shape::Sphere { radius, .. } | Shape::Disk { radius, .. } => vec![radius],
            Shape::Rectangle {
                half_width,
                half_height,
                ..
            } => vec![2.0 * half_width, 2.0 * half_height],
            Shape::Tube { p0, p1, radius } => {
                let d = super::file::sub(p1, p0);
                vec![radius, (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt()]
            }
        }
    }

    /// The WGSL of this light's geometry arguments, as every kernel of its shape takes them
    /// after `n` (and `v`): positions relative to the shading point p.
    fn geometry_wgsl(&self) -> String {
        match self.shape {
            Shape::Sphere { center, radius } => format!("{}, {}", rel(center), lit(radius)),
            Shape::Disk {
                center,
                normal,
                radius,
            } => format!("{}, {}, {}", rel(center), vec3(normal), lit(radius)),
            Shape::Rectangle {
                center,
                right,
                up,
                half_width,
                half_height,
            } => format!(
                "{}, {}, {}, {}, {}",
                rel(center),
                vec3(right),
                vec3(up),
                lit(half_width),
                lit(half_height)
            ),
            Shape::Tube { p0, p1, radius } => {
                format!("{}, {}, {}", rel(p0), rel(p1), lit(radius))
            }
        }
    }

    /// This light's term of `shade_scene`, which has `diffuse_color`, `f0` and `f90` in scope.
    pub fn wgsl(&self) -> String {
        let [luminance, illuminance, specular] = self.kernels();
        let size: Vec<String> = self.size().into_iter().map(lit).collect();
        let luminance = format!("{luminance}({}, {})", lit(self.power), size.join(", "));
        let g = self.geometry_wgsl();
        let mc = match self.method {
            Method::Frostbite => String::new(),
            Method::MonteCarlo => format!(", {}, 0.5f, 0.5f", lit(STRATA)),
        };
        format!(
            "{} * (diffuse_color * ({illuminance}(n, {g}, {luminance}{mc}) * Fd_Lambert()) + \
             {specular}(n, v, {g}, {luminance}, f0, f90, perceptual_roughness))",
            vec3(self.color)
        )
    }

    /// The twin of `wgsl()`: the same term from cpu_ref's kernels.
    #[allow(clippy::too_many_arguments)]
    pub fn twin<R: Real>(
        &self,
        n: Vec3<R>,
        v: Vec3<R>,
        p: Vec3<R>,
        diffuse_color: Vec3<R>,
        f0: Vec3<R>,
        f90: R,
        perceptual_roughness: R,
    ) -> Vec3<R> {
        let c = |a: f32| R::from_f32(a);
        let c3 = |a: [f32; 3]| Vec3::new(c(a[0]), c(a[1]), c(a[2]));
        let rel = |q: [f32; 3]| c3(q) - p;
        let size: Vec<R> = self.size().into_iter().map(c).collect();
        let power = c(self.power);
        let (strata, u) = (c(STRATA), c(0.5));
        let mc = self.method == Method::MonteCarlo;
        let (e, s) = match self.shape {
            Shape::Sphere { center, radius } => {
                let l = sphere_light_luminance(power, size[0]);
                let (to, r) = (rel(center), c(radius));
                let e = if mc {
                    sphere_light_illuminance_mc(n, to, r, l, strata, u, u)
                } else {
                    sphere_light_illuminance(n, to, r, l)
                };
                let s = sphere_light_specular(n, v, to, r, l, f0, f90, perceptual_roughness);
                (e, s)
            }
            Shape::Disk {
                center,
                normal,
                radius,
            } => {
                let l = disk_light_luminance(power, size[0]);
                let (to, m, r) = (rel(center), c3(normal), c(radius));
                let e = if mc {
                    disk_light_illuminance_mc(n, to, m, r, l, strata, u, u)
                } else {
                    disk_light_illuminance(n, to, m, r, l)
                };
                let s = disk_light_specular(n, v, to, m, r, l, f0, f90, perceptual_roughness);
                (e, s)
            }
            Shape::Rectangle {
                center,
                right,
                up,
                half_width,
                half_height,
            } => {
                let l = rectangle_light_luminance(power, size[0], size[1]);
                let (to, x, y) = (rel(center), c3(right), c3(up));
                let (hw, hh) = (c(half_width), c(half_height));
                let e = if mc {
                    rectangle_light_illuminance_mc(n, to, x, y, hw, hh, l, strata, u, u)
                } else {
                    rectangle_light_illuminance(n, to, x, y, hw, hh, l)
                };
                let s = rectangle_light_specular(
                    n,
                    v,
                    to,
                    x,
                    y,
                    hw,
                    hh,
                    l,
                    f0,
                    f90,
                    perceptual_roughness,
                );
                (e, s)
            }
            Shape::Tube { p0, p1, radius } => {
                let l = tube_light_luminance(power, size[0], size[1]);
                let (a, b, r) = (rel(p0), rel(p1), c(radius));
                let e = if mc {
                    tube_light_illuminance_mc(n, a, b, r, l, strata, u, u)
                } else {
                    tube_light_illuminance(n, a, b, r, l)
                };
                let s = tube_light_specular(n, v, a, b, r, l, f0, f90, perceptual_roughness);
                (e, s)
            }
        };
        let diffuse = diffuse_color.scale(e * cpu_ref::brdf::Fd_Lambert());
        (diffuse + s) * c3(self.color)
    }

    /// The luminance [cd/m²] in f64, from the f32 power and sizes the kernels get.
    pub fn luminance(&self) -> f64 {
        let size: Vec<f64> = self.size().into_iter().map(|x| x as f64).collect();
        let p = self.power as f64;
        match self.shape {
            Shape::Sphere { .. } => sphere_light_luminance(p, size[0]),
            Shape::Disk { .. } => disk_light_luminance(p, size[0]),
            Shape::Rectangle { .. } => rectangle_light_luminance(p, size[0], size[1]),
            Shape::Tube { .. } => tube_light_luminance(p, size[0], size[1]),
        }
    }

    /// The centre and radius of a sphere that holds the light.
    pub fn bounds(&self) -> ([f32; 3], f32) {
        match self.shape {
            Shape::Sphere { center, radius } | Shape::Disk { center, radius, .. } => {
                (center, radius)
            }
            Shape::Rectangle {
                center,
                half_width,
                half_height,
                ..
            } => (center, half_width.hypot(half_height)),
            Shape::Tube { p0, p1, radius } => {
                let mid = [0, 1, 2].map(|i| 0.5 * (p0[i] + p1[i]));
                let d = super::file::sub(p1, p0);
                (
                    mid,
                    0.5 * (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt() + radius,
                )
            }
        }
    }

    /// The on-axis intensity [cd] of the light seen broadside, an upper bound of what it sends
    /// any way: the luminance times the largest projected area (a sphere πr², a disk πr², a
    /// rectangle wh, a tube 2rℓ + πr²).
    pub fn intensity(&self) -> f64 {
        let l = self.luminance();
        let pi = std::f64::consts::PI;
        let size: Vec<f64> = self.size().into_iter().map(|x| x as f64).collect();
        l * match self.shape {
            Shape::Sphere { .. } | Shape::Disk { .. } => pi * size[0] * size[0],
            Shape::Rectangle { .. } => size[0] * size[1],
            Shape::Tube { .. } => 2.0 * size[0] * size[1] + pi * size[0] * size[0],
        }
    }

    /// The light as the ground truth's emitter in the frame (t, b, n) at p: positions relative
    /// to p, every vector in that frame's coordinates.
    pub fn emitter(&self, p: [f64; 3], frame: [[f64; 3]; 3]) -> Emitter {
        let dir = |a: [f32; 3]| {
            let a = a.map(|x| x as f64);
            let d = |f: [f64; 3]| f[0] * a[0] + f[1] * a[1] + f[2] * a[2];
            Vec3::new(d(frame[0]), d(frame[1]), d(frame[2]))
        };
        let pos = |q: [f32; 3]| {
            let r = [0, 1, 2].map(|i| q[i] as f64 - p[i]);
            let d = |f: [f64; 3]| f[0] * r[0] + f[1] * r[1] + f[2] * r[2];
            Vec3::new(d(frame[0]), d(frame[1]), d(frame[2]))
        };
        match self.shape {
            Shape::Sphere { center, radius } => Emitter::Sphere {
                center: pos(center),
                radius: radius as f64,
            },
            Shape::Disk {
                center,
                normal,
                radius,
            } => Emitter::Disk {
                center: pos(center),
                normal: dir(normal),
                radius: radius as f64,
            },
            Shape::Rectangle {
                center,
                right,
                up,
                half_width,
                half_height,
            } => Emitter::Rectangle {
                center: pos(center),
                right: dir(right),
                up: dir(up),
                half_width: half_width as f64,
                half_height: half_height as f64,
            },
            Shape::Tube { p0, p1, radius } => Emitter::Tube {
                p0: pos(p0),
                p1: pos(p1),
                radius: radius as f64,
            },
        }
    }
}
