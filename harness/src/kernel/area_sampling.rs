//! The kernels of shaders/area_sampling.wgsl: Monte Carlo illuminance on a shifted grid, checked
//! at 2 × 2 strata (the same loops run at any count; `bench lights` times 2² to 16²).

use super::domains::{f64s, U};
use super::entry::{cat, twin, v3, Domain, Kernel, Twin, F, HALF_FLOAT_BUDGET, V};
use super::light_args::{rectangle_args, sqr_len, AREA_WHITE};
use crate::cases::{Light, Surface};
use crate::shader::Ty;
use cpu_ref::area_sampling::*;

const SAMPLING: &[&str] = &[
    "common.wgsl",
    "brdf.wgsl",
    "area.wgsl",
    "sampling.wgsl",
    "area_sampling.wgsl",
];

/// Strata per side in the checks.
pub const CHECK_STRATA: f32 = 2.0;

/// The grid's random offset for a case: two numbers in [0, 1) hashed from the bits of its
/// geometry (fixed per case, so a failure reproduces; varied across cases).
fn offset(s: &Surface, light: &Light) -> [f32; 2] {
    let h = |x: f32, k: u32| {
        let b = x.to_bits().wrapping_mul(0x9E37_79B9).rotate_left(k) ^ s.r().to_bits();
        (b >> 8) as f32 / 16_777_216.0
    };
    [
        h(light.to_light()[0] + s.v()[0], 7),
        h(light.to_light()[1] + s.v()[2], 13),
    ]
}

fn grid(s: &Surface, light: &Light) -> [f32; 3] {
    let [u0, u1] = offset(s, light);
    [CHECK_STRATA, u0, u1]
}

/// Where the shifted grid's point (a, b) ∈ [−1, 1]² is clear of the unit disk's rim, for every
/// point. a = 2(i + u0)/k − 1: i + u0 < 2 rounds (4u absolute: the envelope may move a result by a
/// whole ULP, 2u relative), doubling it 8u more, the division by k 2.5 ULP and its rounding
/// (7u relative of a value below 2), the subtraction 2u: 24u absolute. a² carries 2|a| 24u + 2u,
/// a² + b² ≈ 1 so 104u absolute: within 128u of 1 the inside test may go either way, and a whole
/// term enters or leaves.
fn grid_clear_of_rim(strata: f32, u0: f32, u1: f32) -> bool {
    let k = strata as usize;
    (0..k).all(|i| {
        (0..k).all(|j| {
            let a = 2.0 * (i as f64 + u0 as f64) / k as f64 - 1.0;
            let b = 2.0 * (j as f64 + u1 as f64) / k as f64 - 1.0;
            (a * a + b * b - 1.0).abs() > 128.0 * U
        })
    })
}

/// The error budget of an estimate E = L Σ wᵢ cᵢ dᵢ / rᵢ², every term non-negative. Each term is
/// a handful of products, a division and an inverse root: 20u relative, and the running sum of k²
/// terms k²u more. Each cosine c, d also carries an absolute error δc from the direction l to its
/// point: the point p = c + offset is a sum of terms up to |c| + size (4u of that), l = p/|p|
/// adds 6u, a basis built across an axis (orthonormal_tangent, then a cross product) 30u more:
/// δl = 4u (|c| + size)/d_min + 6u + basis, and δc = √3 δl + 10u (the dot product). Bounding
/// the other cosine by 1, those add at most 2 δc L Ω, Ω ≥ Σ wᵢ/rᵢ² the light's solid angle.
/// `normal` is the absolute error of the emitter's normal where the estimator computes it (it
/// moves the point by size × that, and enters the facing cosine directly); `extra` adds
/// shape-specific terms: (relative, absolute per unit L). The envelope, twice this half-width,
/// must stay within 2⁻¹¹ of E.
struct Budget {
    omega: f64,
    extent: f64,
    d_min: f64,
    basis: bool,
    normal: (f64, f64),
    extra: (f64, f64),
}

impl Budget {
    /// An emitter whose points and normals the estimator takes from its inputs.
    fn area(omega: f64, extent: f64, d_min: f64, basis: bool) -> Budget {
        Budget {
            omega,
            extent,
            d_min,
            basis,
            normal: (0.0, 0.0),
            extra: (0.0, 0.0),
        }
    }
}

fn estimate_stable(e: f64, luminance: f64, strata: f32, b: Budget) -> bool {
    if !(b.d_min > 0.0 && e > 0.0) {
        return false;
    }
    let k = strata as f64;
    let basis = if b.basis { 30.0 * U } else { 0.0 };
    let (normal, size) = b.normal;
    let dl = 4.0 * U * b.extent / b.d_min + 6.0 * U + basis + normal * size / b.d_min;
    let dc = 3f64.sqrt() * dl + 10.0 * U + normal;
    let half_width =
        e * (20.0 * U + k * k * U + b.extra.0) + luminance * (2.0 * dc * b.omega + b.extra.1);
    2.0 * half_width <= HALF_FLOAT_BUDGET * e
}

/// The estimate by the f64 twin on the kernel's own arguments.
fn estimate(
    twin: Twin,
    args: fn(&Surface, &Light) -> super::entry::Args,
    s: &Surface,
    light: &Light,
) -> f64 {
    let a: Vec<f64> = args(s, light).iter().map(|&x| x as f64).collect();
    (twin.f64)(&a)[0]
}

/// The sphere: outside it and off its surface (the inside test), w = c/|c| clear of the basis's
/// switch at w.z = 0 (its sign picks one of two bases: w.z carries 8u), the grid clear of the rim,
/// and the estimate within budget with Ω = 2π sin²σ. The cap's weight 1/z, z = √(1 − s² r²), adds
/// its own: s² = R²/d² carries 19u (a product, a 3-term dot product, a division), r² = a² + b²
/// 104u absolute (grid_clear_of_rim), so z² 125u absolute and z, 1/z 64u/z² relative, z² ≥ 1 − s²:
/// every term 66u/(1 − s²) more, and through l's axial component (64u/z absolute) times the
/// weight 1/z, Σ wᵢ 64u/zᵢ² ≤ 4 s² 64u/(1 − s²) per unit L.
const SPHERE_MC_STABLE: Domain = Domain {
    contains: |s, light| {
        let c = f64s(light.to_light());
        let d2 = c.iter().map(|x| x * x).sum::<f64>();
        let r2 = (light.radius() as f64).powi(2);
        let [k, u0, u1] = grid(s, light);
        if !((d2 - r2).abs() > 8.0 * U * d2 && d2 > r2) {
            return false;
        }
        let s2 = (r2 / d2).min(cpu_ref::area::MAX_SIN_SIGMA_SQR);
        let e = estimate(SPHERE_TWIN, sphere_args, s, light);
        (c[2] / d2.sqrt()).abs() > 8.0 * U
            && grid_clear_of_rim(k, u0, u1)
            && estimate_stable(
                e,
                light.intensity() as f64,
                k,
                Budget {
                    omega: 2.0 * std::f64::consts::PI * s2,
                    extent: d2.sqrt(),
                    d_min: d2.sqrt(),
                    basis: true,
                    normal: (0.0, 0.0),
                    extra: (66.0 * U / (1.0 - s2), 256.0 * U * s2 / (1.0 - s2)),
                },
            )
    },
    describe: "the point off the sphere's surface (inside: E = πL), the grid's points clear of the unit disk's rim and the axis clear of the basis's switch at w.z = 0, and the f32 error of the cosines (times the light's solid angle) and of the cap's weight 1/cos (which grows as the point nears the sphere) within 2⁻¹¹ of E: not for a cap mostly below the horizon",
};

fn sphere_args(s: &Surface, light: &Light) -> super::entry::Args {
    cat(&[
        &s.n(),
        &light.to_light(),
        &[light.radius(), light.intensity()],
        &grid(s, light),
    ])
}

fn disk_args(s: &Surface, light: &Light) -> super::entry::Args {
    cat(&[
        &s.n(),
        &light.to_light(),
        &light.orientation().normal,
        &[light.radius(), light.intensity()],
        &grid(s, light),
    ])
}

fn rectangle_mc_args(s: &Surface, light: &Light) -> super::entry::Args {
    cat(&[&rectangle_args(s, light), &grid(s, light)])
}

fn tube_args(s: &Surface, light: &Light) -> super::entry::Args {
    cat(&[
        &s.n(),
        &light.tube_ends().0,
        &light.tube_ends().1,
        &[light.radius(), light.intensity()],
        &grid(s, light),
    ])
}

/// The disk: the grid clear of the rim, and the estimate within budget with Ω = A / d_min²,
/// d_min ≥ |c| − R. (The basis's switch is on the input normal's own sign: exact.)
const DISK_MC_STABLE: Domain = Domain {
    contains: |s, light| {
        let [k, u0, u1] = grid(s, light);
        let d = (sqr_len(light.to_light()) as f64).sqrt();
        let radius = light.radius() as f64;
        let e = estimate(DISK_TWIN, disk_args, s, light);
        light.phys().size > 0.0
            && grid_clear_of_rim(k, u0, u1)
            && estimate_stable(
                e,
                light.intensity() as f64,
                k,
                Budget::area(std::f64::consts::PI * radius * radius / (d - radius).powi(2), d + radius, d - radius, true),
            )
    },
    describe: "radius > 0, the grid's points clear of the unit disk's rim, and the f32 error of the cosines (times the light's solid angle) within 2⁻¹¹ of E: not for a disk nearly edge-on or mostly below the horizon, nor nearer than its radius",
};

/// The rectangle: the estimate within budget with Ω = A / d_min², d_min ≥ |c| − half-diagonal.
const RECTANGLE_MC_STABLE: Domain = Domain {
    contains: |s, light| {
        let [k, _, _] = grid(s, light);
        let d = (sqr_len(light.to_light()) as f64).sqrt();
        let (hw, hh) = (light.half_width() as f64, light.half_height() as f64);
        let half_diagonal = (hw * hw + hh * hh).sqrt();
        let e = estimate(RECTANGLE_TWIN, rectangle_mc_args, s, light);
        light.phys().size > 0.0
            && light.phys().aspect > 0.0
            && estimate_stable(
                e,
                light.intensity() as f64,
                k,
                Budget::area(4.0 * hw * hh / (d - half_diagonal).powi(2), d + half_diagonal, d - half_diagonal, false),
            )
    },
    describe: "width and height > 0, farther than the half-diagonal, and the f32 error of the cosines (times the light's solid angle) within 2⁻¹¹ of E: not for a rectangle nearly edge-on or mostly below the horizon",
};

/// The tube: the axis w = (p1 − p0)/|p1 − p0| clear of the basis's switch (w.z carries
/// 4u (|p0| + |p1|)/|p1 − p0| + 6u), and the estimate within budget with Ω = A / d_min², A the
/// capsule's area 2πR len + 4πR², d_min = the distance to the axis less R. The surface normal
/// ν = t1 cos θ + t2 sin θ carries the basis's 30u and circle_point's 20u (a square, a
/// reciprocal, two products), and on the caps ν √(1 − x²) + w x the root's error too: 1 − x²
/// carries 4u absolute, its root 2u/√(1 − x²), largest at the grid's highest x.
const TUBE_MC_STABLE: Domain = Domain {
    contains: |s, light| {
        let [k, u0, _] = grid(s, light);
        let (p0, p1) = (f64s(light.tube_ends().0), f64s(light.tube_ends().1));
        let along = [p1[0] - p0[0], p1[1] - p0[1], p1[2] - p0[2]];
        let len = along.iter().map(|x| x * x).sum::<f64>().sqrt();
        let norm = |a: [f64; 3]| a.iter().map(|x| x * x).sum::<f64>().sqrt();
        let switch_clear = len == 0.0
            || (along[2] / len).abs() > 4.0 * U * (norm(p0) + norm(p1)) / len + 6.0 * U;
        let radius = light.radius() as f64;
        let x_max = ((k - 1.0) as f64 + u0 as f64) / k as f64;
        let normal_error = 50.0 * U + 2.0 * U / (1.0 - x_max * x_max).max(1e-300).sqrt();
        let axis = cpu_ref::area::closest_point_on_segment(
            wgsl_cpu::Vec3::new(p0[0], p0[1], p0[2]),
            wgsl_cpu::Vec3::new(p1[0], p1[1], p1[2]),
        );
        let d_min = wgsl_cpu::vec3::length(axis) - radius;
        let area = 2.0 * std::f64::consts::PI * radius * (len + 2.0 * radius);
        let e = estimate(TUBE_TWIN, tube_args, s, light);
        light.phys().size > 0.0
            && switch_clear
            && estimate_stable(
                e,
                light.intensity() as f64,
                k,
                Budget {
                    omega: area / (d_min * d_min),
                    extent: norm(p0).max(norm(p1)) + radius,
                    d_min,
                    basis: true,
                    normal: (normal_error, radius),
                    extra: (0.0, 0.0),
                },
            )
    },
    describe: "radius > 0, the axis clear of the basis's switch at w.z = 0, and the f32 error of the cosines (times the capsule's solid angle) within 2⁻¹¹ of E: not for a tube mostly below the horizon or nearly touching the point",
};

const SPHERE_TWIN: Twin =
    twin!(|a| sphere_light_illuminance_mc(v3(a, 0), v3(a, 3), a[6], a[7], a[8], a[9], a[10]));
const DISK_TWIN: Twin = twin!(|a| disk_light_illuminance_mc(
    v3(a, 0),
    v3(a, 3),
    v3(a, 6),
    a[9],
    a[10],
    a[11],
    a[12],
    a[13]
));
const RECTANGLE_TWIN: Twin = twin!(|a| rectangle_light_illuminance_mc(
    v3(a, 0),
    v3(a, 3),
    v3(a, 6),
    v3(a, 9),
    a[12],
    a[13],
    a[14],
    a[15],
    a[16],
    a[17]
));
const TUBE_TWIN: Twin = twin!(|a| tube_light_illuminance_mc(
    v3(a, 0),
    v3(a, 3),
    v3(a, 6),
    a[9],
    a[10],
    a[11],
    a[12],
    a[13]
));

const GRID_PARAMS: [(&str, Ty); 3] = [("strata", F), ("u0", F), ("u1", F)];

/// Every kernel of area_sampling.wgsl.
pub fn area_sampling_kernels() -> Vec<Kernel> {
    static SPHERE: [(&str, Ty); 7] = [
        ("n", V),
        ("to_light", V),
        ("radius", F),
        ("luminance", F),
        GRID_PARAMS[0],
        GRID_PARAMS[1],
        GRID_PARAMS[2],
    ];
    static DISK: [(&str, Ty); 8] = [
        ("n", V),
        ("to_light", V),
        ("light_normal", V),
        ("radius", F),
        ("luminance", F),
        GRID_PARAMS[0],
        GRID_PARAMS[1],
        GRID_PARAMS[2],
    ];
    static RECTANGLE: [(&str, Ty); 10] = [
        ("n", V),
        ("to_light", V),
        ("right", V),
        ("up", V),
        ("half_width", F),
        ("half_height", F),
        ("luminance", F),
        GRID_PARAMS[0],
        GRID_PARAMS[1],
        GRID_PARAMS[2],
    ];
    static TUBE: [(&str, Ty); 8] = [
        ("n", V),
        ("p0", V),
        ("p1", V),
        ("radius", F),
        ("luminance", F),
        GRID_PARAMS[0],
        GRID_PARAMS[1],
        GRID_PARAMS[2],
    ];
    vec![
        Kernel {
            name: "sphere_light_illuminance_mc",
            files: SAMPLING,
            params: &SPHERE,
            result: F,
            args: sphere_args,
            twin: SPHERE_TWIN,
            white: AREA_WHITE,
            defined: super::domains::HAS_SIZE,
            domain: SPHERE_MC_STABLE,
            approximates: Some("sphere_light_illuminance"),
            ..Kernel::DEFAULTS
        },
        Kernel {
            name: "disk_light_illuminance_mc",
            files: SAMPLING,
            params: &DISK,
            result: F,
            args: disk_args,
            twin: DISK_TWIN,
            white: AREA_WHITE,
            defined: super::domains::HAS_SIZE,
            domain: DISK_MC_STABLE,
            ..Kernel::DEFAULTS
        },
        Kernel {
            name: "rectangle_light_illuminance_mc",
            files: SAMPLING,
            params: &RECTANGLE,
            result: F,
            args: rectangle_mc_args,
            twin: RECTANGLE_TWIN,
            white: AREA_WHITE,
            defined: super::domains::RECTANGLE,
            domain: RECTANGLE_MC_STABLE,
            approximates: Some("rectangle_light_illuminance_exact"),
            ..Kernel::DEFAULTS
        },
        Kernel {
            name: "tube_light_illuminance_mc",
            files: SAMPLING,
            params: &TUBE,
            result: F,
            args: tube_args,
            twin: TUBE_TWIN,
            white: AREA_WHITE,
            defined: super::domains::OUTSIDE_TUBE,
            domain: TUBE_MC_STABLE,
            ..Kernel::DEFAULTS
        },
    ]
}
