//! The lights' hard cases on the GPU (docs/REFERENCE.md, "Hard cases seen in real engines"): the point inside and on a
//! sphere, lights wholly and partly below the horizon, a rectangle edge-on, zero size against the
//! punctual light, tiny and huge distances, a spot on its axis and outside its cone. Finite,
//! non-negative, inside the envelope, and continuous where the physics is.

mod common;

use harness::cases::{LightPhys, Phys};
use harness::check::{arguments, check_cases, cpu_side, prepare};
use harness::kernel::{find, Domain, Kernel};
use std::f64::consts::{FRAC_PI_2, PI};
use wgsl_cpu::Envelope;

/// GPU values and f32 envelopes of `kernel` on `cases`, component-major per case.
fn evaluate(kernel: Kernel, cases: &[Phys]) -> (Vec<f32>, Vec<Envelope>) {
    let (gpu, program) = (common::gpu(), common::shipped());
    let p = prepare(kernel, program, gpu).unwrap();
    let a = arguments(&p.kernel, cases);
    let n = a.kept.len();
    assert_eq!(
        n,
        cases.len(),
        "{}: a case outside where it is defined",
        p.kernel.name
    );
    let out = gpu.run(&p.gpu, &a.args, n);
    let cpu = cpu_side(program, &p.reflected, &p.kernel, &a.args, n).unwrap();
    (out, cpu.envelope)
}

fn light(f: impl Fn(&mut LightPhys)) -> Phys {
    let mut p = Phys {
        perceptual_roughness: 0.5,
        theta_v: 0.4,
        ..Phys::default()
    };
    f(&mut p.light);
    p
}

fn defined_everywhere(mut k: Kernel) -> Kernel {
    k.defined = Domain {
        contains: |_, _| true,
        describe: "everywhere (test)",
    };
    k
}

fn inside(e: &Envelope, x: f32) -> bool {
    !(e.lo.is_finite() && e.hi.is_finite()) || (e.lo <= x as f64 && x as f64 <= e.hi)
}

#[test]
fn inside_a_sphere_light_every_direction_sees_it() {
    // E = π L for any position strictly inside, whatever the direction of the centre.
    let cases: Vec<Phys> = [0.0, 0.5, 1.5, 2.5, PI]
        .iter()
        .map(|&theta| {
            light(|l| {
                l.theta = theta;
                l.distance = 0.2;
                l.size = 1.0;
                l.intensity = 7.0;
            })
        })
        .collect();
    let (out, env) = evaluate(find("sphere_light_illuminance").unwrap(), &cases);
    for (x, e) in out.iter().zip(&env) {
        assert!(inside(e, *x));
        // π L rounded once, times L once: within 2 ULP of the f64 value
        assert!(
            (*x as f64 - 7.0 * PI).abs() <= 2.0 * wgsl_cpu::rounding::ulp_f32(7.0 * PI),
            "{x}"
        );
    }
    let s = check_cases(
        find("sphere_light_illuminance").unwrap(),
        common::shipped(),
        common::gpu(),
        &cases,
    )
    .unwrap();
    assert!(s.pass() && s.in_domain == s.cases);
}

#[test]
fn lights_wholly_below_the_horizon_give_exactly_nothing() {
    let below = |theta: f64| {
        light(|l| {
            l.theta = theta;
            l.distance = 3.0;
            l.size = 0.5;
            l.tilt = 0.2;
            l.aspect = 1.0;
        })
    };
    // σ = asin(0.5 / 3) ≈ 0.167 for the sphere; the disk and rectangle are smaller still.
    let cases: Vec<Phys> = [FRAC_PI_2 + 0.6, 2.5, PI]
        .iter()
        .map(|&t| below(t))
        .collect();
    for name in [
        "point_light",
        "spot_light",
        "sphere_light_illuminance",
        "disk_light_illuminance",
        "rectangle_light_illuminance",
        "rectangle_light_illuminance_exact",
        "sphere_light_specular",
        "disk_light_specular",
        "rectangle_light_specular",
        "tube_light_specular",
    ] {
        let (out, env) = evaluate(find(name).unwrap(), &cases);
        assert!(out.iter().all(|&x| x == 0.0), "{name}: {out:?}");
        assert!(env.iter().zip(&out).all(|(e, x)| inside(e, *x)), "{name}");
    }
}

/// Rotating the light by Δθ about the point turns each direction to it by Δθ, so ⟨n·l⟩ changes
/// by at most Δθ and E = L ∫ ⟨n·l⟩⁺ dω by at most L Ω Δθ. On the GPU each value may also be
/// anywhere in its envelope: consecutive values may differ by L Ω Δθ plus both envelope widths.
fn assert_continuous(name: &str, omega: f64, luminance: f64, make: impl Fn(f64) -> Phys) {
    let steps = 400;
    let (t0, t1) = (FRAC_PI_2 - 0.4, FRAC_PI_2 + 0.4);
    let dt = (t1 - t0) / steps as f64;
    let cases: Vec<Phys> = (0..=steps).map(|i| make(t0 + i as f64 * dt)).collect();
    let (out, env) = evaluate(defined_everywhere(find(name).unwrap()), &cases);
    for i in 0..steps {
        let w = |e: &Envelope| {
            if e.lo.is_finite() && e.hi.is_finite() {
                e.hi - e.lo
            } else {
                0.0
            }
        };
        let bound = luminance * omega * dt + w(&env[i]) + w(&env[i + 1]);
        let jump = (out[i + 1] as f64 - out[i] as f64).abs();
        assert!(
            jump <= bound,
            "{name}: jump {jump} > {bound} at θ {}",
            t0 + i as f64 * dt
        );
        assert!(
            out[i].is_finite() && out[i] >= 0.0 && inside(&env[i], out[i]),
            "{name} at step {i}"
        );
    }
}

#[test]
fn illuminance_is_continuous_across_the_horizon() {
    let (d, r): (f64, f64) = (2.0, 0.5);
    let cap = 2.0 * PI * (1.0 - (1.0 - r * r / (d * d)).sqrt());
    let at = |theta: f64| {
        light(|l| {
            l.theta = theta;
            l.distance = d;
            l.size = r;
            l.tilt = 0.0;
            l.aspect = 1.0;
            l.intensity = 1.0;
        })
    };
    assert_continuous("sphere_light_illuminance", cap, 1.0, at);
    let disk_cap = 2.0 * PI * (1.0 - (d * d / (r * r + d * d)).sqrt());
    assert_continuous("disk_light_illuminance", disk_cap, 1.0, at);
    // a square of side 2r seen head-on subtends less than the disk of radius r√2
    let square = 2.0 * PI * (1.0 - (d * d / (2.0 * r * r + d * d)).sqrt());
    assert_continuous("rectangle_light_illuminance_exact", square, 1.0, at);
}

#[test]
fn an_edge_on_rectangle_is_finite_non_negative_and_inside_its_envelope() {
    let cases: Vec<Phys> = [FRAC_PI_2 - 1e-6, FRAC_PI_2, FRAC_PI_2 + 1e-6]
        .iter()
        .flat_map(|&tilt| {
            [0.3, 1.2].map(|theta| {
                light(|l| {
                    l.tilt = tilt;
                    l.theta = theta;
                    l.aspect = 0.5;
                })
            })
        })
        .collect();
    for name in [
        "rectangle_solid_angle",
        "rectangle_light_illuminance",
        "rectangle_light_illuminance_exact",
    ] {
        let (out, env) = evaluate(defined_everywhere(find(name).unwrap()), &cases);
        for (x, e) in out.iter().zip(&env) {
            assert!(
                x.is_finite() && *x >= 0.0 && inside(e, *x),
                "{name}: {x} in {e:?}"
            );
        }
    }
}

#[test]
fn small_lights_tend_to_the_punctual_light() {
    // Mathematics (the f64 twins): with the intensity I = L · projected area held, a sphere wholly
    // above the horizon gives exactly I cos θ / d² at any radius; a head-on disk gives
    // I cos θ / (r² + d²), off by r²/d²; Lambert's rectangle converges to second order in its
    // size, so halving the size quarters the error (at least 3.5×, for the higher orders).
    use cpu_ref::area::*;
    use wgsl_cpu::Vec3;
    let n = Vec3::new(0.0, 0.0, 1.0);
    let (d, theta) = (2.0f64, 0.6f64);
    let c = Vec3::new(theta.sin(), 0.0, theta.cos()).scale(d);
    let i = 5.0;
    let point = i * theta.cos() / (d * d);
    for &r in &[0.1f64, 0.01, 1e-4] {
        let sphere = sphere_light_illuminance(n, c, r, i / (PI * r * r));
        assert!(
            (sphere - point).abs() <= 1e-12 * point,
            "sphere r {r}: {sphere} vs {point}"
        );
        let disk = disk_light_illuminance(n, c, -c.scale(1.0 / d), r, i / (PI * r * r));
        let rel = (disk - point).abs() / point;
        // plus a few f64 roundings of the two values (≈ 10 · 2⁻⁵³)
        assert!(rel <= r * r / (d * d) + 1e-15, "disk r {r}: {rel}");
    }
    let right = Vec3::new(0.0, 1.0, 0.0);
    let up = wgsl_cpu::vec3::cross(-c.scale(1.0 / d), right);
    let err = |s: f64| {
        let e = rectangle_light_illuminance_exact(n, c, right, up, s, s, i / (4.0 * s * s));
        (e - point).abs() / point
    };
    let errs: Vec<f64> = [0.2, 0.1, 0.05, 0.025].iter().map(|&s| err(s)).collect();
    for w in errs.windows(2) {
        assert!(w[0] >= 3.5 * w[1], "not second order: {errs:?}");
    }
    // On the GPU the small sphere's illuminance matches the point light's I cos θ / d² as well as
    // f32 allows: both inside their envelopes, and the envelopes overlap.
    let small = light(|l| {
        l.theta = theta;
        l.distance = d;
        l.size = 1e-3;
        l.intensity = i / (PI * 1e-6);
    });
    let (out, env) = evaluate(find("sphere_light_illuminance").unwrap(), &[small]);
    assert!(inside(&env[0], out[0]));
    assert!(env[0].lo <= point * (1.0 + 1e-6) && point * (1.0 - 1e-6) <= env[0].hi);
}

#[test]
fn tiny_and_huge_distances_stay_finite() {
    let cases: Vec<Phys> = [1e-4, 1e-3, 0.01, 1.0, 1e3, 1e4]
        .iter()
        .map(|&d| {
            light(|l| {
                l.distance = d;
                l.size = 0.0;
                l.reach = 4.0;
                l.theta = 0.3;
            })
        })
        .collect();
    for name in ["point_light", "spot_light", "get_distance_att"] {
        let s = check_cases(
            find(name).unwrap(),
            common::shipped(),
            common::gpu(),
            &cases,
        )
        .unwrap();
        assert!(
            s.pass() && s.nonfinite == 0 && s.cases == cases.len() as u64,
            "{name}"
        );
    }
    // Inside 1 cm the inverse square law stops: d = 0.1 mm and 1 mm give the 1 cm value.
    let (out, _) = evaluate(find("get_distance_att").unwrap(), &cases[..3]);
    for x in &out[..2] {
        let at_1cm = out[2] as f64;
        // the window differs only in its (d/R)⁴ term, below 1e-6 here
        assert!((*x as f64 - at_1cm).abs() <= 1e-5 * at_1cm, "{out:?}");
    }
}

#[test]
fn a_spot_on_its_axis_is_the_point_light_and_outside_its_cone_nothing() {
    let on_axis = light(|l| {
        l.spot_off_axis = 0.0;
        l.spot_outer = 0.6;
        l.spot_inner_fraction = 0.5;
    });
    let outside = light(|l| {
        l.spot_off_axis = 0.7;
        l.spot_outer = 0.6;
    });
    let (spot, spot_env) = evaluate(find("spot_light").unwrap(), &[on_axis, outside]);
    let (point, point_env) = evaluate(find("point_light").unwrap(), &[on_axis]);
    for c in 0..3 {
        let (a, b) = (&spot_env[c], &point_env[c]);
        assert!(a.lo <= b.hi && b.lo <= a.hi, "channel {c}: {a:?} vs {b:?}");
        assert!(inside(a, spot[c]) && inside(b, point[c]));
    }
    assert!(spot[3..].iter().all(|&x| x == 0.0), "{spot:?}");
}

#[test]
fn a_zero_length_tube_is_its_sphere() {
    let cases: Vec<Phys> = [0.3, 1.2, 1.9]
        .iter()
        .map(|&theta| {
            light(|l| {
                l.theta = theta;
                l.aspect = 0.0;
                l.distance = 2.0;
                l.size = 0.4;
            })
        })
        .collect();
    let (tube, tube_env) = evaluate(find("tube_light_illuminance").unwrap(), &cases);
    let (sphere, sphere_env) = evaluate(find("sphere_light_illuminance").unwrap(), &cases);
    for i in 0..cases.len() {
        let (a, b) = (&tube_env[i], &sphere_env[i]);
        assert!(inside(a, tube[i]) && inside(b, sphere[i]));
        assert!(a.lo <= b.hi && b.lo <= a.hi, "{a:?} vs {b:?}");
    }
}

#[test]
fn small_lights_specular_tends_to_the_point_lights() {
    // Mathematics (the f64 twins): a light of size s at distance d, its luminance set so that its
    // intensity I = L × (projected area) stays fixed, lights the specular lobe from a point within
    // s of its centre, with its lobe widened by O(s/d): the result tends to the point light's
    // D V F ⟨n·l⟩ I / d² (the ground truth's lobe, truth::lights::specular_lobe) to first order in
    // s/d, so halving s must at least about halve the error (1.6×, room for the second order).
    use cpu_ref::area::*;
    use cpu_ref::truth::lights::specular_lobe;
    use wgsl_cpu::vec3::{cross, normalize};
    use wgsl_cpu::Vec3;
    let n = Vec3::new(0.0, 0.0, 1.0);
    let v = Vec3::new(0.5f64.sin(), 0.0, 0.5f64.cos());
    let (d, theta) = (2.0f64, 0.6f64);
    let l = normalize(Vec3::new(-theta.sin(), 0.1, theta.cos()));
    let c = l.scale(d);
    let (f0, f90, r) = (Vec3::new(0.04, 0.5, 0.9), 1.0, 0.5);
    let i = 5.0;
    let point: f64 = specular_lobe(v, l, f0, f90, r * r)
        .iter()
        .map(|x| x * i / (d * d))
        .sum();
    let facing = -l;
    let right = normalize(cross(facing, Vec3::new(0.0, 1.0, 0.0)));
    let up = cross(facing, right);
    let sum = |x: Vec3<f64>| x.x + x.y + x.z;
    let shapes: [(&str, &dyn Fn(f64) -> f64); 5] = [
        ("sphere (Karis)", &|s| {
            sum(sphere_light_specular(
                n,
                v,
                c,
                s,
                i / (PI * s * s),
                f0,
                f90,
                r,
            ))
        }),
        ("sphere (dominant)", &|s| {
            sum(sphere_light_specular_dominant(
                n,
                v,
                c,
                s,
                i / (PI * s * s),
                f0,
                f90,
                r,
            ))
        }),
        ("disk", &|s| {
            sum(disk_light_specular(
                n,
                v,
                c,
                facing,
                s,
                i / (PI * s * s),
                f0,
                f90,
                r,
            ))
        }),
        ("rectangle", &|s| {
            let lum = i / (4.0 * s * s);
            sum(rectangle_light_specular(
                n, v, c, right, up, s, s, lum, f0, f90, r,
            ))
        }),
        ("tube", &|s| {
            // across the line of sight: seen from the side, 2s × 2s of body and a disk of caps
            let (p0, p1) = (c - right.scale(s), c + right.scale(s));
            let lum = i / ((4.0 + PI) * s * s);
            sum(tube_light_specular(n, v, p0, p1, s, lum, f0, f90, r))
        }),
    ];
    for (name, f) in shapes {
        let errs: Vec<f64> = [0.02, 0.01, 0.005, 0.0025]
            .iter()
            .map(|&s| (f(s) - point).abs() / point)
            .collect();
        for w in errs.windows(2) {
            assert!(w[0] >= 1.6 * w[1], "{name}: not first order: {errs:?}");
        }
    }
}

/// The three cases the main job (seed 1, 10⁷ cases per kernel) found in a domain derived from
/// angles rather than from the per-component boxes the envelope works with: an f0 = 0 channel
/// under a 10⁵ lx sun that punctual_lights' white had left out, and two representative points
/// whose boxes widened the lobe beyond the budget. Each is drawn as the main job drew it
/// (`cases::sample(2¹⁶, batch seed)[index]`) and must pass every verdict, stability included.
#[test]
fn the_main_jobs_stability_findings_pass() {
    for (name, seed, index) in [
        ("punctual_lights", 16631634213161397387u64, 22492),
        ("sphere_light_specular_dominant", 3657175511646082271, 8551),
        ("disk_light_specular", 9899046991279205452, 25642),
    ] {
        let case = harness::cases::sample(1 << 16, seed)[index];
        let s = check_cases(
            find(name).unwrap(),
            common::shipped(),
            common::gpu(),
            &[case],
        )
        .unwrap();
        assert!(s.cases == 1 && s.pass(), "{name}: {:?}", s.failures);
    }
}
