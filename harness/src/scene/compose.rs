//! A scene's shading function, composed from the library's kernels for the lights it has, and
//! its twin composed the same way from cpu_ref's: only the effects a scene calls for are in it.
//!
//! A pixel is a case of `shade_scene(n, v, p, base_color, metallic, perceptual_roughness,
//! reflectance)`: the sum over the scene's lights of each light's kernel, times its colour, and
//! with an environment the split sum's terms (then with the prefiltered cube, the DFG table and
//! their sampler as parameters); a pixel that sees no object is a case of
//! `shade_background(d, environment, environment_sampler)`.

use super::area::{AreaLight, Shape};
use super::file::{normalize, right_and_up, Light, Scene, SpecularFetch};
use cpu_ref::brdf::{f0_from_reflectance, f90_micro_occlusion};
use cpu_ref::ibl::{
    dfg_lookup, energy_compensation, ibl_diffuse_radiance, ibl_specular_radiance,
    ibl_specular_radiance_mirror,
};
use cpu_ref::punctual::{
    directional_light, point_light, point_light_intensity, spot_light, spot_light_intensity,
};
use wgsl_cpu::texture::cubemap::Cubemap;
use wgsl_cpu::texture::texture2d::Texture2d;
use wgsl_cpu::{Real, Vec3};

/// The composed function's name.
pub const SHADE: &str = "shade_scene";

/// The parameters of `shade_scene`, as the G-buffer gives them per pixel (f32 columns).
pub const SHADE_INPUTS: usize = 3 + 3 + 3 + 3 + 1 + 1 + 1;

/// The background's function: the environment seen along a camera ray `d`.
pub const BACKGROUND: &str = "shade_background";

/// The environment's term: the split sum under `intensity` × the map, with the map's nine SH
/// coefficients as f32 literals (projected from the map in f64 by cpu_ref's `project_sh9`, the
/// twin of the GPU bake that `check` verifies).
#[derive(Clone, Debug)]
pub struct EnvironmentTerm {
    pub intensity: f32,
    pub sh: [[f32; 3]; 9],
    pub specular: SpecularFetch,
    pub background: bool,
    pub energy_compensation: bool,
}

/// The scene's environment term, if it has an environment.
pub fn environment_term(scene: &Scene) -> Option<EnvironmentTerm> {
    let e = scene.environment.as_ref()?;
    let sh = cpu_ref::ibl_bake::project_sh9(&e.cube);
    Some(EnvironmentTerm {
        intensity: e.intensity,
        sh: sh.map(|c| c.map(|x| x as f32)),
        specular: e.specular,
        background: e.background,
        energy_compensation: e.energy_compensation,
    })
}

impl EnvironmentTerm {
    /// The split sum's specular kernel for this fetch direction.
    pub fn specular_kernel(&self) -> &'static str {
        match self.specular {
            SpecularFetch::Dominant => "ibl_specular_radiance",
            SpecularFetch::Mirror => "ibl_specular_radiance_mirror",
        }
    }

    /// The library kernels the environment's terms call.
    pub fn kernels(&self) -> Vec<&'static str> {
        let mut k = vec![self.specular_kernel(), "ibl_diffuse_radiance"];
        if self.energy_compensation {
            k.extend(["dfg_lookup", "energy_compensation"]);
        }
        if self.background {
            k.push("skybox_radiance");
        }
        k
    }

    /// The map's mean radiance, the largest channel (c₀ Y₀₀: ∫ Y₀₀ dω / 4π = Y₀₀), times the
    /// intensity: what a white Lambertian surface under a uniform sky of that mean reflects.
    pub fn white(&self) -> f64 {
        let y00 = 0.5 / std::f64::consts::PI.sqrt();
        let c0 = self.sh[0].iter().fold(0f32, |m, &c| m.max(c)) as f64;
        self.intensity as f64 * c0 * y00
    }

    /// The WGSL of `shade_background`.
    pub fn background_wgsl(&self) -> String {
        format!(
            "\n// ---- composed by pbrcheck: the environment where no object is seen\n\
             fn {BACKGROUND}(d: vec3<f32>, environment: texture_cube<f32>, environment_sampler: \
             sampler) -> vec3<f32> {{\n    return {} * skybox_radiance(environment, \
             environment_sampler, d);\n}}\n",
            lit(self.intensity)
        )
    }

    /// The twin of the environment's terms in `shade_scene`, in f64 on the textures the GPU
    /// samples (cpu_ref's sampled twins; `x` in `shade_scene`'s parameter order).
    pub fn twin(&self, prefiltered: &Cubemap, dfg: &Texture2d, x: &[f64]) -> [f64; 3] {
        let v3 = |i: usize| Vec3::new(x[i], x[i + 1], x[i + 2]);
        let (n, v, base_color) = (v3(0), v3(3), v3(9));
        let (metallic, roughness, reflectance) = (x[12], x[13], x[14]);
        let (diffuse_color, f0, f90) = lobes(base_color, metallic, reflectance);
        let specular = match self.specular {
            SpecularFetch::Dominant => ibl_specular_radiance,
            SpecularFetch::Mirror => ibl_specular_radiance_mirror,
        };
        let mut s = specular(prefiltered, dfg, n, v, f0.to_array(), f90, roughness);
        if self.energy_compensation {
            let [dfg1, dfg2, _] = dfg_lookup(dfg, wgsl_cpu::vec3::dot(n, v), roughness);
            let c = energy_compensation(f0, dfg1, dfg2).to_array();
            s = [0, 1, 2].map(|i| c[i] * s[i]);
        }
        let sh = self
            .sh
            .map(|c| Vec3::new(c[0] as f64, c[1] as f64, c[2] as f64));
        let d = ibl_diffuse_radiance(dfg, n, v, roughness, sh);
        let c = diffuse_color.to_array();
        let k = self.intensity as f64;
        [0, 1, 2].map(|i| k * (s[i] + c[i] * d[i]))
    }

    /// The twin of `shade_background`.
    pub fn background_twin(&self, environment: &Cubemap, d: [f64; 3]) -> [f64; 3] {
        let l = cpu_ref::ibl::skybox_radiance(environment, Vec3::new(d[0], d[1], d[2]));
        l.map(|c| self.intensity as f64 * c)
    }
}

/// One light's parameters as the kernel takes them, each an f32 the WGSL and the twin share.
#[derive(Clone, Copy, Debug)]
pub enum LightTerm {
    Point {
        position: [f32; 3],
        power: f32,
        inv_sqr_att_radius: f32,
        color: [f32; 3],
    },
    Spot {
        position: [f32; 3],
        spot_dir: [f32; 3],
        power: f32,
        inv_sqr_att_radius: f32,
        light_angle_scale: f32,
        light_angle_offset: f32,
        color: [f32; 3],
    },
    Directional {
        l: [f32; 3],
        illuminance: f32,
        color: [f32; 3],
    },
    Area(AreaLight),
}

impl LightTerm {
    /// The library kernels that compute this light's term.
    pub fn kernels(&self) -> Vec<&'static str> {
        match self {
            LightTerm::Point { .. } => vec!["point_light"],
            LightTerm::Spot { .. } => vec!["spot_light"],
            LightTerm::Directional { .. } => vec!["directional_light"],
            LightTerm::Area(a) => a.kernels().to_vec(),
        }
    }

    /// Whether this light leaves a pixel stable, from the envelope (lo, hi) of its
    /// `scene_cosine_k` there (`cosines_wgsl`).
    pub fn stable(&self, lo: f64, hi: f64) -> bool {
        match self {
            LightTerm::Area(a) => match a.shape {
                // the kernels' derived domains (kernel/domains.rs, NOWHERE_GIRARD): a rectangle's
                // and a long tube's illuminance has Girard's acos, which WGSL bounds only to
                // 4096 ULP, so they have no stable domain where they shine
                Shape::Rectangle { .. } | Shape::Tube { .. } => hi <= -(a.bounds().1 as f64),
                Shape::Sphere { .. } | Shape::Disk { .. } => {
                    horizon_stable(lo, hi, a.bounds().1 as f64)
                }
            },
            _ => cosine_stable(lo, hi),
        }
    }
}

/// The scene's lights in the kernels' parameters: spot cones by Frostbite's scale and offset
/// (Lagarde & de Rousiers 2014, listing 4), attenuation radii as 1/r².
pub fn light_terms(scene: &Scene) -> Vec<LightTerm> {
    let inv_sqr = |r: Option<f32>| r.map_or(0.0, |r| 1.0 / (r * r));
    scene
        .lights
        .iter()
        .map(|l| match *l {
            Light::Point {
                position,
                power,
                radius,
                color,
            } => LightTerm::Point {
                position,
                power,
                inv_sqr_att_radius: inv_sqr(radius),
                color,
            },
            Light::Spot {
                position,
                direction,
                power,
                inner,
                outer,
                radius,
                color,
            } => {
                let (ci, co) = (inner.to_radians().cos(), outer.to_radians().cos());
                let scale = 1.0 / (ci - co).max(1e-4);
                LightTerm::Spot {
                    position,
                    spot_dir: normalize(direction),
                    power,
                    inv_sqr_att_radius: inv_sqr(radius),
                    light_angle_scale: scale,
                    light_angle_offset: -co * scale,
                    color,
                }
            }
            Light::Directional {
                direction,
                illuminance,
                color,
            } => LightTerm::Directional {
                l: normalize(direction),
                illuminance,
                color,
            },
            Light::Sphere {
                position,
                radius,
                power,
                color,
                method,
            } => LightTerm::Area(AreaLight {
                shape: Shape::Sphere {
                    center: position,
                    radius,
                },
                power,
                method,
                color,
            }),
            Light::Disk {
                position,
                direction,
                radius,
                power,
                color,
                method,
            } => LightTerm::Area(AreaLight {
                shape: Shape::Disk {
                    center: position,
                    normal: normalize(direction),
                    radius,
                },
                power,
                method,
                color,
            }),
            Light::Rectangle {
                position,
                right,
                up,
                size,
                power,
                color,
                method,
            } => {
                let (right, up) = right_and_up(right, up);
                LightTerm::Area(AreaLight {
                    shape: Shape::Rectangle {
                        center: position,
                        right,
                        up,
                        half_width: 0.5 * size[0],
                        half_height: 0.5 * size[1],
                    },
                    power,
                    method,
                    color,
                })
            }
            Light::Tube {
                from,
                to,
                radius,
                power,
                color,
                method,
            } => LightTerm::Area(AreaLight {
                shape: Shape::Tube {
                    p0: from,
                    p1: to,
                    radius,
                },
                power,
                method,
                color,
            }),
        })
        .collect()
}

/// An f32 as a WGSL f32 literal that reads back as the same value (Rust's shortest
/// round-trip form, suffixed, so that it is not first an abstract float).
pub(super) fn lit(x: f32) -> String {
    let s = format!("{x:?}");
    if s.starts_with('-') {
        format!("({s}f)")
    } else {
        format!("{s}f")
    }
}

pub(super) fn vec3(v: [f32; 3]) -> String {
    format!("vec3<f32>({}, {}, {})", lit(v[0]), lit(v[1]), lit(v[2]))
}

/// The WGSL of `shade_scene`, to append to the library.
pub fn shade_wgsl(scene: &Scene, terms: &[LightTerm], env: Option<&EnvironmentTerm>) -> String {
    let mut body = String::new();
    let material = "base_color, metallic, perceptual_roughness, reflectance";
    for t in terms {
        let call = match *t {
            LightTerm::Point {
                position,
                power,
                inv_sqr_att_radius,
                color,
            } => format!(
                "{} * point_light(n, v, {} - p, {material}, point_light_intensity({}), {})",
                vec3(color),
                vec3(position),
                lit(power),
                lit(inv_sqr_att_radius)
            ),
            LightTerm::Spot {
                position,
                spot_dir,
                power,
                inv_sqr_att_radius,
                light_angle_scale,
                light_angle_offset,
                color,
            } => format!(
                "{} * spot_light(n, v, {} - p, {material}, spot_light_intensity({}), {}, {}, {}, {})",
                vec3(color),
                vec3(position),
                lit(power),
                lit(inv_sqr_att_radius),
                vec3(spot_dir),
                lit(light_angle_scale),
                lit(light_angle_offset)
            ),
            LightTerm::Directional {
                l,
                illuminance,
                color,
            } => format!(
                "{} * directional_light(n, v, {}, {material}, {})",
                vec3(color),
                vec3(l),
                lit(illuminance)
            ),
            LightTerm::Area(a) => a.wgsl(),
        };
        body += &format!("    radiance += {call};\n");
    }
    let mut textures = "";
    if let Some(e) = env {
        let sh: Vec<String> = e.sh.iter().map(|&c| vec3(c)).collect();
        let compensation = if e.energy_compensation {
            body +=
                "    let albedo = dfg_lookup(dfg, ibl_sampler, dot(n, v), perceptual_roughness);\n";
            "energy_compensation(f0, albedo.x, albedo.y) * "
        } else {
            ""
        };
        body += &format!(
            "    radiance += {} * ({compensation}{}(n, v, f0, f90, perceptual_roughness, \
             prefiltered, dfg, ibl_sampler) + diffuse_color * ibl_diffuse_radiance(n, v, \
             perceptual_roughness, dfg, ibl_sampler, {}));\n",
            lit(e.intensity),
            e.specular_kernel(),
            sh.join(", ")
        );
        textures = ", prefiltered: texture_cube<f32>, dfg: texture_2d<f32>, ibl_sampler: sampler";
    }
    // the lobes' inputs the area lights' and the environment's kernels take, as brdf_standard
    // derives them
    let lobes = if env.is_some() || terms.iter().any(|t| matches!(t, LightTerm::Area(_))) {
        "    let diffuse_color = (1.0 - metallic) * base_color;\n\
         \x20   let f0 = vec3<f32>(f0_from_reflectance(reflectance) * (1.0 - metallic)) + \
         base_color * metallic;\n\
         \x20   let f90 = f90_micro_occlusion(f0);\n"
    } else {
        ""
    };
    format!(
        "\n// ---- composed by pbrcheck for {}: the sum of its lights\n\
         fn {SHADE}(n: vec3<f32>, v: vec3<f32>, p: vec3<f32>, base_color: vec3<f32>, \
         metallic: f32, perceptual_roughness: f32, reflectance: f32{textures}) -> vec3<f32> {{\n\
         {lobes}\x20   var radiance = vec3<f32>(0.0);\n{body}\x20   return radiance;\n}}\n",
        scene.path.display()
    )
}

/// The inputs of the area lights' lobes as `shade_scene` derives them from the material, as
/// brdf_standard does (Frostbite 3.2.1): the diffuse colour, f0 and f90.
pub fn lobes<R: Real>(base_color: Vec3<R>, metallic: R, reflectance: R) -> (Vec3<R>, Vec3<R>, R) {
    let dielectric = f0_from_reflectance(reflectance);
    let f0 = base_color.map(|c| dielectric * (R::one() - metallic) + c * metallic);
    (
        base_color.scale(R::one() - metallic),
        f0,
        f90_micro_occlusion(f0),
    )
}

/// The twin of `shade_scene`: the same sum over cpu_ref's kernels, on the pixel's inputs `x`
/// in `shade_scene`'s parameter order.
pub fn shade_twin<R: Real>(terms: &[LightTerm], x: &[R]) -> Vec3<R> {
    let v3 = |i: usize| Vec3::new(x[i], x[i + 1], x[i + 2]);
    let c3 = |a: [f32; 3]| Vec3::new(R::from_f32(a[0]), R::from_f32(a[1]), R::from_f32(a[2]));
    let c = |a: f32| R::from_f32(a);
    let (n, v, p, base_color) = (v3(0), v3(3), v3(6), v3(9));
    let (metallic, roughness, reflectance) = (x[12], x[13], x[14]);
    let (diffuse_color, f0, f90) = lobes(base_color, metallic, reflectance);
    let mut radiance = Vec3::new(R::zero(), R::zero(), R::zero());
    for t in terms {
        let term = match *t {
            LightTerm::Point {
                position,
                power,
                inv_sqr_att_radius,
                color,
            } => {
                point_light(
                    n,
                    v,
                    c3(position) - p,
                    base_color,
                    metallic,
                    roughness,
                    reflectance,
                    point_light_intensity(c(power)),
                    c(inv_sqr_att_radius),
                ) * c3(color)
            }
            LightTerm::Spot {
                position,
                spot_dir,
                power,
                inv_sqr_att_radius,
                light_angle_scale,
                light_angle_offset,
                color,
            } => {
                spot_light(
                    n,
                    v,
                    c3(position) - p,
                    base_color,
                    metallic,
                    roughness,
                    reflectance,
                    spot_light_intensity(c(power)),
                    c(inv_sqr_att_radius),
                    c3(spot_dir),
                    c(light_angle_scale),
                    c(light_angle_offset),
                ) * c3(color)
            }
            LightTerm::Directional {
                l,
                illuminance,
                color,
            } => {
                directional_light(
                    n,
                    v,
                    c3(l),
                    base_color,
                    metallic,
                    roughness,
                    reflectance,
                    c(illuminance),
                ) * c3(color)
            }
            LightTerm::Area(a) => a.twin(n, v, p, diffuse_color, f0, f90, roughness),
        };
        radiance = radiance + term;
    }
    radiance
}

/// What a white Lambertian surface facing each light would reflect (E/π, summed, without the
/// distance window): the radiance scale against which a pixel's envelope width is judged, as
/// each kernel's `white` is for its cases.
pub fn white(terms: &[LightTerm], p: [f32; 3]) -> f64 {
    let d2 = |q: [f32; 3]| {
        (0..3)
            .map(|i| (q[i] as f64 - p[i] as f64).powi(2))
            .sum::<f64>()
    };
    let pi = std::f64::consts::PI;
    terms
        .iter()
        .map(|t| match *t {
            LightTerm::Point {
                position, power, ..
            } => power as f64 / (4.0 * pi) / d2(position).max(1e-8) / pi,
            LightTerm::Spot {
                position, power, ..
            } => power as f64 / pi / d2(position).max(1e-8) / pi,
            LightTerm::Directional { illuminance, .. } => illuminance as f64 / pi,
            LightTerm::Area(a) => a.intensity() / d2(a.bounds().0).max(1e-8) / pi,
        })
        .sum()
}

/// The lighting cosine of light `k`, as its kernel computes it: `scene_cosine_k(n, p)`.
pub fn cosine_name(k: usize) -> String {
    format!("scene_cosine_{k}")
}

/// The name of spot light `k`'s cone ramp at a pixel: `scene_cone_k(p)`.
pub fn cone_name(k: usize) -> String {
    format!("scene_cone_{k}")
}

/// The cone ramp functions `cosines_wgsl` writes: one for each spot light, in light order.
pub fn cone_names(terms: &[LightTerm]) -> Vec<String> {
    (0..terms.len())
        .filter(|&k| matches!(terms[k], LightTerm::Spot { .. }))
        .map(cone_name)
        .collect()
}

/// The share of the pixel's budget a spot's cone may take: the kernels' (kernel/domains.rs,
/// LIGHT_SHARE in SPOT_STABLE).
pub const CONE_SHARE: f64 = 1.0 / 8192.0;

/// Whether a spot's cone, whose ramp t = ⟨spot_dir·−l⟩ scale + offset has the envelope (lo, hi)
/// at a pixel, leaves it stable: the cone saturate(t)² is 0 there, or its envelope is within the
/// cone's share of its value. Near the outer cone the ramp is a small difference of large terms
/// and its rounding a large part of it.
pub fn cone_stable(lo: f64, hi: f64) -> bool {
    let (a, b) = (lo.clamp(0.0, 1.0).powi(2), hi.clamp(0.0, 1.0).powi(2));
    b == 0.0 || b - a <= CONE_SHARE * b
}

/// The WGSL of each light's lighting cosine ⟨n·l⟩ at a pixel (n, p), the expression its kernel
/// starts from (`dot(n, normalize(to_light))`, or `dot(n, l)` for the sun): interpreted with
/// the envelope, it says where the cosine keeps too few bits for the pixel to be stable.
pub fn cosines_wgsl(terms: &[LightTerm]) -> String {
    let mut out = String::from("\n// ---- composed by pbrcheck: each light's ⟨n·l⟩ at a pixel\n");
    for (k, t) in terms.iter().enumerate() {
        let l = match *t {
            LightTerm::Point { position, .. } => format!("normalize({} - p)", vec3(position)),
            LightTerm::Spot {
                position,
                spot_dir,
                light_angle_scale,
                light_angle_offset,
                ..
            } => {
                // the ramp as get_angle_att computes it, before its saturate
                out += &format!(
                    "fn {}(p: vec3<f32>) -> f32 {{\n    return dot({}, -normalize({} - p)) * {} + {};\n}}\n",
                    cone_name(k),
                    vec3(spot_dir),
                    vec3(position),
                    lit(light_angle_scale),
                    lit(light_angle_offset)
                );
                format!("normalize({} - p)", vec3(position))
            }
            LightTerm::Directional { l, .. } => vec3(l),
            // the height of the light's bounding sphere's centre over the tangent plane
            LightTerm::Area(a) => {
                out += &format!(
                    "fn {}(n: vec3<f32>, p: vec3<f32>) -> f32 {{\n    return dot(n, {} - p);\n}}\n",
                    cosine_name(k),
                    vec3(a.bounds().0)
                );
                continue;
            }
        };
        out += &format!(
            "fn {}(n: vec3<f32>, p: vec3<f32>) -> f32 {{\n    return dot(n, {l});\n}}\n",
            cosine_name(k)
        );
    }
    out
}

/// The share of the pixel's budget (2⁻¹¹) a light's cosine may take: half; the other half is
/// the BRDF's lobe and Fresnel, the share the light kernels' domains give them
/// (kernel/domains.rs, two LIGHT_SHAREs).
pub const COSINE_SHARE: f64 = 1.0 / 4096.0;

/// Whether light `k`'s cosine envelope `(lo, hi)` leaves the pixel stable: the light does not
/// reach it (hi ≤ 0: the kernel returns 0 there), or the cosine is surely positive and keeps
/// its share of the budget. At a terminator the cosine's rounding (a few 2⁻²⁴ absolute, more in
/// a general frame, where the products cancel) is a large part of a small cosine, and the
/// light's whole term inherits it.
pub fn cosine_stable(lo: f64, hi: f64) -> bool {
    hi <= 0.0 || (lo > 0.0 && hi - lo <= COSINE_SHARE * hi)
}

/// Whether an area light whose bounding sphere (radius `radius`) has its centre at height
/// (lo, hi) over a pixel's tangent plane leaves the pixel stable: the light is wholly below the
/// horizon (hi ≤ −radius), or wholly above it with the height's rounding within the cosine's
/// share of the lowest point's height. Between, the horizon clips the light, where the kernels'
/// own domains (kernel/domains.rs) band or exclude the cases; the scene does not judge there.
pub fn horizon_stable(lo: f64, hi: f64, radius: f64) -> bool {
    hi <= -radius || (lo > radius && hi - lo <= COSINE_SHARE * (lo - radius))
}
