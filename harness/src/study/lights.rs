//! What accuracy costs, for lights: each real-time approximation of an area light against the
//! Monte Carlo ground truth of the integral it stands for (cpu_ref::truth::lights), over a stated
//! parameter distribution, and the same for Monte Carlo itself at small sample counts.
//!
//! The approximations are evaluated by their cpu_ref twins in f64 on the very f32 arguments the
//! GPU kernels take, so the error measured is the approximation's, not f32's (which `check`
//! bounds separately). A case whose true value is below 10⁻⁶ of the light's brightest possible
//! illuminance π L (a light all but below the horizon) has no meaningful relative error and is
//! left out of the statistics; the count is reported.

use crate::cases::{Light, LightPhys, Phys, Surface};
use crate::kernel::{find, Kernel};
use cpu_ref::truth::lights::{illuminance, specular_luminance, Emitter, McEstimate};
use cpu_ref::truth::sampling::Rng;
use rayon::prelude::*;
use serde::Serialize;
use std::f64::consts::{FRAC_PI_2, PI};
use wgsl_cpu::Vec3;

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize)]
pub enum Shape {
    Sphere,
    Disk,
    Rectangle,
    Tube,
}

/// The integral an approximation stands for.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize)]
pub enum Lobe {
    /// The illuminance E = ∫ L ⟨n·l⟩ dl (the diffuse kernels; a Lambertian surface reflects E/π).
    Illuminance,
    /// The specular luminance ∫ L D V F ⟨n·l⟩ dl, summed over the three channels.
    Specular,
    /// The same with F = 1 (f0 = f90 = 1): what LTC approximates before its Fresnel factor.
    SpecularNoFresnel,
}

/// A real-time approximation: the kernel that computes it and the integral it approximates.
#[derive(Clone, Copy, Debug)]
pub struct Method {
    pub label: &'static str,
    pub kernel: &'static str,
    pub shape: Shape,
    pub lobe: Lobe,
    /// What the kernel's (channel-summed) result is multiplied by to give the integral.
    pub scale: fn(&Surface, &Light) -> f64,
}

const AS_IS: fn(&Surface, &Light) -> f64 = |_, _| 1.0;

/// LTC gives the fraction of the lobe on the light: times the luminance, the lobe's albedo (from
/// the same table) and the three channels of F = 1.
const LTC_SCALE: fn(&Surface, &Light) -> f64 = |s, light| {
    let (_, albedo) =
        crate::kernel::ltc_table().lookup(s.r() as f64, s.v()[2].clamp(0.0, 1.0) as f64);
    3.0 * light.intensity() as f64 * albedo
};

pub const METHODS: &[Method] = &[
    Method {
        label: "Snyder's cap (Frostbite)",
        kernel: "sphere_light_illuminance",
        shape: Shape::Sphere,
        lobe: Lobe::Illuminance,
        scale: AS_IS,
    },
    Method {
        label: "head-on cap × facing (Frostbite)",
        kernel: "disk_light_illuminance",
        shape: Shape::Disk,
        lobe: Lobe::Illuminance,
        scale: AS_IS,
    },
    Method {
        label: "Ω × mean of 5 cosines (Frostbite)",
        kernel: "rectangle_light_illuminance",
        shape: Shape::Rectangle,
        lobe: Lobe::Illuminance,
        scale: AS_IS,
    },
    Method {
        label: "Lambert's form factor, clipped",
        kernel: "rectangle_light_illuminance_exact",
        shape: Shape::Rectangle,
        lobe: Lobe::Illuminance,
        scale: AS_IS,
    },
    Method {
        label: "rectangle + sphere (Frostbite)",
        kernel: "tube_light_illuminance",
        shape: Shape::Tube,
        lobe: Lobe::Illuminance,
        scale: AS_IS,
    },
    Method {
        label: "LTC, pbrcheck's 16² fit",
        kernel: "ltc_rectangle",
        shape: Shape::Rectangle,
        lobe: Lobe::SpecularNoFresnel,
        scale: LTC_SCALE,
    },
    Method {
        label: "rep. point on the dominant dir. (Frostbite)",
        kernel: "sphere_light_specular_dominant",
        shape: Shape::Sphere,
        lobe: Lobe::Specular,
        scale: AS_IS,
    },
    Method {
        label: "representative point (Karis)",
        kernel: "sphere_light_specular",
        shape: Shape::Sphere,
        lobe: Lobe::Specular,
        scale: AS_IS,
    },
    Method {
        label: "rep. point on the dominant dir. (Frostbite)",
        kernel: "disk_light_specular",
        shape: Shape::Disk,
        lobe: Lobe::Specular,
        scale: AS_IS,
    },
    Method {
        label: "rep. point on the dominant dir. (Frostbite)",
        kernel: "rectangle_light_specular",
        shape: Shape::Rectangle,
        lobe: Lobe::Specular,
        scale: AS_IS,
    },
    Method {
        label: "rep. point on the axis (Karis)",
        kernel: "tube_light_specular",
        shape: Shape::Tube,
        lobe: Lobe::Specular,
        scale: AS_IS,
    },
];

/// The parameter distribution of each shape, as the report states it.
pub fn distribution(shape: Shape) -> &'static str {
    match shape {
        Shape::Sphere => "radius 1; distance/radius log-uniform in [1.05, 100]; centre at θ uniform in [0, π/2 + 0.5] (partly and wholly below the horizon), φ uniform; view θv uniform in [0, 1.3]; r uniform in [0.05, 1]; dielectric f0 = 0.04",
        Shape::Disk => "radius 1; distance/radius log-uniform in [0.5, 100]; centre θ uniform in [0, π/2 + 0.5]; normal tilted from the point by uniform [0, 1.3] rad",
        Shape::Rectangle => "half-width 1, height/width uniform in [0.25, 4]; distance/half-width log-uniform in [1, 100]; centre θ uniform in [0, π/2 + 0.5]; tilt uniform in [0, 1.3] rad, spin uniform",
        Shape::Tube => "radius 1, half-length/radius log-uniform in [2.5, 40]; distance/radius log-uniform in [2, 300] (the point outside the tube); centre θ uniform in [0, π/2 + 0.5]; axis in any direction",
    }
}

/// The distances a shape's cases span, in units of its size.
fn distance_range(shape: Shape) -> (f64, f64) {
    match shape {
        Shape::Sphere => (1.05, 100.0),
        Shape::Disk => (0.5, 100.0),
        Shape::Rectangle => (1.0, 100.0),
        Shape::Tube => (2.0, 300.0),
    }
}

/// The kernel whose `defined` domain a shape's cases must satisfy.
fn shape_kernel(shape: Shape) -> &'static str {
    match shape {
        Shape::Sphere => "sphere_light_illuminance",
        Shape::Disk => "disk_light_illuminance",
        Shape::Rectangle => "rectangle_light_illuminance",
        Shape::Tube => "tube_light_illuminance",
    }
}

/// The size a shape's distance is measured in.
fn base(shape: Shape) -> LightPhys {
    LightPhys {
        size: 1.0,
        intensity: 1.0,
        aspect: if matches!(shape, Shape::Rectangle | Shape::Tube) {
            1.0
        } else {
            0.0
        },
        ..LightPhys::default()
    }
}

/// `n` cases of a shape's distribution, fixed by `seed` (drawn again where the shape's kernel
/// is not defined: a point inside a tube).
pub fn light_cases(shape: Shape, n: usize, seed: u64) -> Vec<Phys> {
    let mut rng = Rng::new(seed);
    let mut u = move || rng.uniform();
    let defined = find(shape_kernel(shape)).expect("registered").defined;
    let mut out = Vec::with_capacity(n);
    while out.len() < n {
        let p = {
            let mut l = base(shape);
            let (lo, hi) = distance_range(shape);
            l.distance = lo * (hi / lo).powf(u());
            l.theta = u() * (FRAC_PI_2 + 0.5);
            l.phi = u() * 2.0 * PI;
            l.tilt = if shape == Shape::Sphere {
                0.0
            } else {
                u() * 1.3
            };
            l.spin = u() * 2.0 * PI;
            match shape {
                Shape::Rectangle => l.aspect = 0.25 * 16f64.powf(u()),
                Shape::Tube => l.aspect = 2.5 * 16f64.powf(u()),
                _ => {}
            }
            Phys {
                perceptual_roughness: 0.05 + 0.95 * u(),
                theta_v: 1.3 * u(),
                phi: 0.0,
                reflectance: 0.5,
                metallic: 0.0,
                light: l,
                ..Phys::default()
            }
        };
        if (defined.contains)(&p.surface(), &p.light()) {
            out.push(p);
        }
    }
    out
}

fn v3(a: [f32; 3]) -> Vec3<f64> {
    Vec3::new(a[0] as f64, a[1] as f64, a[2] as f64)
}

/// The light of a case as the ground truth sees it: from the same f32 geometry as the kernels.
pub fn emitter(shape: Shape, light: &Light) -> Emitter {
    match shape {
        Shape::Sphere => Emitter::Sphere {
            center: v3(light.to_light()),
            radius: light.radius() as f64,
        },
        Shape::Disk => Emitter::Disk {
            center: v3(light.to_light()),
            normal: v3(light.orientation().normal),
            radius: light.radius() as f64,
        },
        Shape::Rectangle => Emitter::Rectangle {
            center: v3(light.to_light()),
            right: v3(light.orientation().right),
            up: v3(light.orientation().up),
            half_width: light.half_width() as f64,
            half_height: light.half_height() as f64,
        },
        Shape::Tube => Emitter::Tube {
            p0: v3(light.tube_ends().0),
            p1: v3(light.tube_ends().1),
            radius: light.radius() as f64,
        },
    }
}

/// The ground truth of a case, as (value, standard error), channels summed.
pub fn truth(
    shape: Shape,
    lobe: Lobe,
    s: &Surface,
    light: &Light,
    samples: usize,
    seed: u64,
) -> (f64, f64) {
    let e = emitter(shape, light);
    let l = light.intensity() as f64;
    let est: McEstimate = match lobe {
        Lobe::Illuminance => illuminance(&e, l, samples, seed),
        Lobe::Specular | Lobe::SpecularNoFresnel => {
            let r = (s.r() as f64).clamp(cpu_ref::brdf::MIN_PERCEPTUAL_ROUGHNESS, 1.0);
            let (f0, f90) = if lobe == Lobe::Specular {
                (v3(s.f0()), s.f90() as f64)
            } else {
                (Vec3::new(1.0, 1.0, 1.0), 1.0)
            };
            specular_luminance(&e, l, v3(s.v()), f0, f90, r * r, samples, seed)
        }
    };
    match lobe {
        Lobe::Illuminance => (est.value[0], est.std_error[0]),
        Lobe::Specular | Lobe::SpecularNoFresnel => (
            est.value.iter().sum(),
            est.std_error.iter().map(|s| s * s).sum::<f64>().sqrt(),
        ),
    }
}

/// The method's value by its kernel's f64 twin on the kernel's own f32 arguments, channels summed,
/// times the method's scale.
pub fn approximation(m: &Method, kernel: &Kernel, s: &Surface, light: &Light) -> f64 {
    let a: Vec<f64> = (kernel.args)(s, light).iter().map(|&x| x as f64).collect();
    (kernel.twin.f64)(&a).iter().sum::<f64>() * (m.scale)(s, light)
}

/// Error statistics of one method over its distribution.
#[derive(Clone, Debug, Serialize)]
pub struct MethodError {
    pub label: String,
    pub kernel: String,
    pub shape: Shape,
    pub lobe: Lobe,
    pub cases: usize,
    /// Cases left out: true value below 10⁻⁶ π L.
    pub dark: usize,
    /// Mean and 95th percentile of the relative error beyond noise (beyond_noise).
    pub mean_rel_error: f64,
    pub median_rel_error: f64,
    pub p95_rel_error: f64,
    /// The ground truth's own median relative standard error: differences below about twice
    /// this are noise, not error.
    pub truth_rel_std_error: f64,
}

pub fn quantile(v: &mut [f64], q: f64) -> f64 {
    if v.is_empty() {
        return f64::NAN;
    }
    v.sort_by(|a, b| a.total_cmp(b));
    v[((v.len() - 1) as f64 * q).round() as usize]
}

/// How far `x` is from the truth t ± se, relative to t, beyond twice the truth's standard error
/// (docs/DESIGN.md, "Ground truth": a comparison is a difference only where it exceeds the truth's own error; at 2 SE a
/// normal estimate strays that far 5% of the time).
pub fn beyond_noise(x: f64, t: f64, se: f64) -> f64 {
    ((x - t).abs() - 2.0 * se).max(0.0) / t
}

/// The ground truth of each case, (value, standard error), at `samples` samples, each case with
/// its own seed: computed once per shape and integral and shared by every row measured against it.
pub fn truths(shape: Shape, lobe: Lobe, cases: &[Phys], samples: usize) -> Vec<(f64, f64)> {
    cases
        .par_iter()
        .enumerate()
        .map(|(i, p)| {
            let (s, light) = (p.surface(), p.light());
            truth(shape, lobe, &s, &light, samples, 1000 + i as u64)
        })
        .collect()
}

/// Relative errors (beyond noise) of `value` against the cases' truths, and the truth's
/// relative standard errors; and how many cases were left out as dark.
fn relative_errors(
    cases: &[Phys],
    truths: &[(f64, f64)],
    value: &(dyn Fn(&Surface, &Light, usize) -> f64 + Sync),
) -> (Vec<f64>, Vec<f64>, usize) {
    let rows: Vec<Option<(f64, f64)>> = cases
        .par_iter()
        .zip(truths)
        .enumerate()
        .map(|(i, (p, &(t, se)))| {
            let (s, light) = (p.surface(), p.light());
            if t <= 1e-6 * PI * light.intensity() as f64 {
                return None;
            }
            Some((beyond_noise(value(&s, &light, i), t, se), se / t))
        })
        .collect();
    let dark = rows.iter().filter(|r| r.is_none()).count();
    let (errs, ses) = rows.into_iter().flatten().unzip();
    (errs, ses, dark)
}

pub fn method_error(m: &Method, cases: &[Phys], truths: &[(f64, f64)]) -> MethodError {
    let k = find(m.kernel).expect("a registered kernel");
    let errors = relative_errors(cases, truths, &|s, light, _| approximation(m, &k, s, light));
    summarize(
        m.label.into(),
        m.kernel.into(),
        m.shape,
        m.lobe,
        cases.len(),
        errors,
    )
}

fn summarize(
    label: String,
    kernel: String,
    shape: Shape,
    lobe: Lobe,
    cases: usize,
    (mut errs, mut ses, dark): (Vec<f64>, Vec<f64>, usize),
) -> MethodError {
    MethodError {
        label,
        kernel,
        shape,
        lobe,
        cases,
        dark,
        mean_rel_error: errs.iter().sum::<f64>() / errs.len().max(1) as f64,
        median_rel_error: quantile(&mut errs, 0.5),
        p95_rel_error: quantile(&mut errs, 0.95),
        truth_rel_std_error: quantile(&mut ses, 0.5),
    }
}

/// Monte Carlo itself with `n` samples (light and BRDF sampling, MIS) against the converged
/// truth, whose seeds differ.
pub fn monte_carlo_error(
    shape: Shape,
    lobe: Lobe,
    n: usize,
    cases: &[Phys],
    truths: &[(f64, f64)],
) -> MethodError {
    let errors = relative_errors(cases, truths, &|s, light, i| {
        truth(shape, lobe, s, light, n, 7_000_000 + i as u64).0
    });
    let label = format!("Monte Carlo, {n} samples");
    summarize(label, String::new(), shape, lobe, cases.len(), errors)
}

/// The Monte Carlo kernel of area_sampling.wgsl for a shape.
pub(super) fn sampling_kernel(shape: Shape) -> &'static str {
    match shape {
        Shape::Sphere => "sphere_light_illuminance_mc",
        Shape::Disk => "disk_light_illuminance_mc",
        Shape::Rectangle => "rectangle_light_illuminance_mc",
        Shape::Tube => "tube_light_illuminance_mc",
    }
}

/// The GPU's Monte Carlo estimator (area_sampling.wgsl, by its f64 twin on the kernel's own
/// arguments) on a strata × strata grid, each case's offset drawn afresh, against the truth.
pub fn gpu_monte_carlo_error(
    shape: Shape,
    kernel: &Kernel,
    strata: f32,
    cases: &[Phys],
    truths: &[(f64, f64)],
) -> MethodError {
    let errors = relative_errors(cases, truths, &|s, light, i| {
        let mut a: Vec<f64> = (kernel.args)(s, light).iter().map(|&x| x as f64).collect();
        let k = a.len() - 3;
        let mut rng = Rng::new(3_000_000 + i as u64);
        a[k] = strata as f64;
        a[k + 1] = rng.uniform();
        a[k + 2] = rng.uniform();
        (kernel.twin.f64)(&a)[0]
    });
    let n = (strata * strata) as usize;
    let label = if shape == Shape::Tube {
        format!("GPU grid Monte Carlo, 3 × {n} samples")
    } else {
        format!("GPU grid Monte Carlo, {n} samples")
    };
    summarize(
        label,
        kernel.name.into(),
        shape,
        Lobe::Illuminance,
        cases.len(),
        errors,
    )
}

/// A grid of relative errors over two parameters, the others fixed, for the report's pictures.
#[derive(Clone, Debug, Serialize)]
pub struct HeatMap {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    /// Cell centres.
    pub x: Vec<f64>,
    pub y: Vec<f64>,
    /// Row-major, y outer: relative error beyond noise per cell (NaN where the light is dark).
    pub values: Vec<f64>,
}

/// Relative error of `m` over (x, y): roughness × distance/size for a specular method, centre
/// angle × distance/size for an illuminance method.
pub fn heat_map(m: &Method, nx: usize, ny: usize, samples: usize) -> HeatMap {
    let k = find(m.kernel).expect("a registered kernel");
    let specular = m.lobe != Lobe::Illuminance;
    let x: Vec<f64> = (0..nx)
        .map(|i| {
            let t = (i as f64 + 0.5) / nx as f64;
            if specular {
                0.05 + 0.95 * t
            } else {
                t * (FRAC_PI_2 + 0.5)
            }
        })
        .collect();
    let lo = if m.shape == Shape::Sphere {
        1.05f64
    } else {
        1.0
    };
    let y: Vec<f64> = (0..ny)
        .map(|j| lo * (100.0 / lo).powf((j as f64 + 0.5) / ny as f64))
        .collect();
    let cells: Vec<(f64, f64)> = y
        .iter()
        .flat_map(|&d| x.iter().map(move |&a| (a, d)))
        .collect();
    let values = cells
        .par_iter()
        .enumerate()
        .map(|(i, &(a, d))| {
            let mut l = base(m.shape);
            l.distance = d;
            l.theta = if specular { 0.6 } else { a };
            l.phi = PI;
            l.tilt = 0.5;
            l.spin = 0.3;
            l.aspect = match m.shape {
                Shape::Rectangle => 1.0,
                Shape::Tube => 10.0,
                _ => 0.0,
            };
            let p = Phys {
                perceptual_roughness: if specular { a } else { 0.5 },
                theta_v: 0.6,
                phi: 0.0,
                reflectance: 0.5,
                metallic: 0.0,
                light: l,
                ..Phys::default()
            };
            let (s, light) = (p.surface(), p.light());
            let (t, se) = truth(m.shape, m.lobe, &s, &light, samples, 50_000 + i as u64);
            if t <= 1e-6 * PI {
                f64::NAN
            } else {
                beyond_noise(approximation(m, &k, &s, &light), t, se)
            }
        })
        .collect();
    HeatMap {
        title: format!(
            "{} ({}): relative error beyond 2 SE of the truth",
            m.label, m.kernel
        ),
        x_label: if specular {
            "perceptual roughness r".into()
        } else {
            "angle of the light's centre from n [rad]".into()
        },
        y_label: "distance / size (log)".into(),
        x,
        y,
        values,
    }
}
