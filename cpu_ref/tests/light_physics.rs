//! The light ground truth checks itself against closed forms, and the closed forms in cpu_ref
//! against it. Every tolerance is 4 standard errors of the Monte Carlo estimate (a normal tail of
//! 6e-5; seeds are fixed, so a pass is reproducible), plus 1e-12 relative for the closed form's
//! own f64 rounding.

use cpu_ref::area::{illuminance_sphere_or_disk, rectangle_light_illuminance_exact};
use cpu_ref::truth::lights::{
    illuminance, reflected_luminance, specular_lobe, BrdfSampling, Emitter, McEstimate, Strategy,
};
use std::f64::consts::{FRAC_PI_2, PI};
use wgsl_cpu::Vec3;

fn polar(theta: f64, phi: f64) -> Vec3<f64> {
    Vec3::new(
        theta.sin() * phi.cos(),
        theta.sin() * phi.sin(),
        theta.cos(),
    )
}

fn assert_within(e: &McEstimate, want: f64, what: &str) {
    let tol = 4.0 * e.std_error[0] + 1e-12 * want.abs();
    assert!(
        (e.value[0] - want).abs() <= tol,
        "{what}: Monte Carlo {} ± {} vs closed form {want}",
        e.value[0],
        e.std_error[0]
    );
}

#[test]
fn a_lambertian_surface_under_a_sphere_above_the_horizon() {
    // E = π L sin²σ cos θ when the whole cap is above the horizon.
    for &(d, r, theta) in &[(2.0, 0.5, 0.3), (1.0, 0.9, 0.0), (10.0, 0.1, 1.2)] {
        let e = illuminance(
            &Emitter::Sphere {
                center: polar(theta, 0.7).scale(d),
                radius: r,
            },
            3.0,
            200_000,
            1,
        );
        let s2 = r * r / (d * d);
        assert_within(
            &e,
            PI * 3.0 * s2 * theta.cos(),
            &format!("d {d} r {r} θ {theta}"),
        );
    }
}

#[test]
fn inside_a_sphere_light_the_illuminance_is_pi_l() {
    let e = illuminance(
        &Emitter::Sphere {
            center: polar(0.4, 1.0).scale(0.3),
            radius: 1.0,
        },
        2.0,
        100_000,
        2,
    );
    assert_within(&e, 2.0 * PI, "inside");
}

#[test]
fn snyders_cap_across_the_horizon() {
    // The closed form for a cap the horizon cuts (cpu_ref's twin of illuminance_sphere_or_disk).
    for &(d, r, theta) in &[
        (2.0, 1.0, 1.3),
        (2.0, 1.0, FRAC_PI_2),
        (2.0, 1.0, 2.0),
        (1.2, 1.0, 2.3),
        (5.0, 0.2, 1.6),
    ] {
        let e = illuminance(
            &Emitter::Sphere {
                center: polar(theta, 0.0).scale(d),
                radius: r,
            },
            1.0,
            400_000,
            3,
        );
        let want = illuminance_sphere_or_disk(theta.cos(), r * r / (d * d));
        assert_within(&e, want, &format!("d {d} r {r} θ {theta}"));
    }
}

#[test]
fn a_disk_seen_head_on_is_a_cap() {
    for &(d, r, theta) in &[(2.0, 0.5, 0.4), (1.0, 1.0, 1.4), (1.0, 2.0, 1.9)] {
        let c = polar(theta, 0.3).scale(d);
        let disk = Emitter::Disk {
            center: c,
            normal: -c.scale(1.0 / d),
            radius: r,
        };
        let e = illuminance(&disk, 1.0, 400_000, 4);
        let want = illuminance_sphere_or_disk(theta.cos(), r * r / (r * r + d * d));
        assert_within(&e, want, &format!("d {d} r {r} θ {theta}"));
    }
}

#[test]
fn a_rectangle_is_lamberts_form_factor_even_across_the_horizon() {
    // (centre polar angle, tilt of its normal): wholly above, straddling the horizon, mostly below.
    for &(theta, tilt, hw, hh) in &[
        (0.2f64, 0.3f64, 0.5, 0.3),
        (1.45, 0.6, 0.8, 0.4),
        (1.7, 0.2, 1.0, 1.0),
        (0.9, 1.2, 0.3, 2.0),
    ] {
        let c = polar(theta, 0.5).scale(2.0);
        let back = -c.scale(0.5);
        let (a, b) = cpu_ref::truth::sampling::frame(back);
        let normal = back.scale(tilt.cos()) + a.scale(tilt.sin());
        let (r0, r1) = cpu_ref::truth::sampling::frame(normal);
        let right = r0.scale(0.8f64.cos()) + r1.scale(0.8f64.sin());
        let up = wgsl_cpu::vec3::cross(normal, right);
        let _ = b;
        let rect = Emitter::Rectangle {
            center: c,
            right,
            up,
            half_width: hw,
            half_height: hh,
        };
        let e = illuminance(&rect, 1.0, 400_000, 5);
        let n = Vec3::new(0.0, 0.0, 1.0);
        let want = rectangle_light_illuminance_exact(n, c, right, up, hw, hh, 1.0);
        assert_within(&e, want, &format!("θ {theta} tilt {tilt}"));
    }
}

#[test]
fn light_and_brdf_sampling_agree_on_a_specular_integrand() {
    // One integral, three estimators: each unbiased, so they agree within their combined error.
    let v = polar(0.7, 0.0);
    let f0 = Vec3::new(0.04, 0.5, 0.9);
    for &(r, radius) in &[(0.5, 0.3), (0.2, 0.8)] {
        let a = r * r;
        let sphere = Emitter::Sphere {
            center: polar(0.6, PI).scale(2.0),
            radius,
        };
        let f = |d: Vec3<f64>| specular_lobe(v, d, f0, 1.0, a);
        let sampling = BrdfSampling::Ggx { v, a, diffuse: 0.0 };
        let run = |s: Strategy| reflected_luminance(&sphere, 1.0, &f, sampling, s, 400_000, 6);
        let (l, b, m) = (
            run(Strategy::Light),
            run(Strategy::Brdf),
            run(Strategy::Mis),
        );
        for c in 0..3 {
            for (x, y) in [(&l, &b), (&l, &m), (&b, &m)] {
                let tol = 4.0 * (x.std_error[c].powi(2) + y.std_error[c].powi(2)).sqrt();
                assert!(
                    (x.value[c] - y.value[c]).abs() <= tol,
                    "r {r} radius {radius} channel {c}: {:?} vs {:?}",
                    x.value,
                    y.value
                );
            }
        }
    }
}

#[test]
fn a_tube_of_length_zero_is_a_sphere_and_far_away_its_projected_area() {
    let c = polar(0.5, 0.2).scale(2.0);
    let tube = Emitter::Tube {
        p0: c,
        p1: c,
        radius: 0.5,
    };
    let e = illuminance(&tube, 1.0, 400_000, 7);
    assert_within(
        &e,
        illuminance_sphere_or_disk(0.5f64.cos(), 0.0625),
        "zero-length tube",
    );
    // Far away a tube seen broadside is its silhouette: a 2r × ℓ rectangle and a disk of radius r,
    // E ≈ L A cos θ / d², to second order in its size over d: (ℓ/d)² = 1e-4 here, allowed 10 (ℓ/d)².
    let (d, r, l, theta) = (100.0f64, 0.1f64, 1.0f64, 0.4f64);
    let c = polar(theta, 0.0).scale(d);
    let axis = Vec3::new(0.0, 1.0, 0.0).scale(0.5 * l);
    let tube = Emitter::Tube {
        p0: c - axis,
        p1: c + axis,
        radius: r,
    };
    let e = illuminance(&tube, 1.0, 400_000, 8);
    let want = (2.0 * r * l + PI * r * r) * theta.cos() / (d * d);
    let tol = 4.0 * e.std_error[0] + 1e-3 * want;
    assert!((e.value[0] - want).abs() <= tol, "{e:?} vs {want}");
}

#[test]
fn a_tube_gives_the_same_illuminance_by_light_and_by_cosine_sampling() {
    let cos = |d: Vec3<f64>| [d.z.max(0.0); 3];
    for &(theta, len) in &[(0.6f64, 2.0f64), (1.45, 3.0), (1.0, 0.0)] {
        let c = polar(theta, 0.3).scale(1.5);
        let axis = Vec3::new(0.0, 0.6, 0.8).scale(0.5 * len);
        let tube = Emitter::Tube {
            p0: c - axis,
            p1: c + axis,
            radius: 0.3,
        };
        let run = |s: Strategy| {
            reflected_luminance(&tube, 1.0, &cos, BrdfSampling::Cosine, s, 400_000, 9)
        };
        let (a, b) = (run(Strategy::Light), run(Strategy::Brdf));
        let tol = 4.0 * (a.std_error[0].powi(2) + b.std_error[0].powi(2)).sqrt();
        assert!(
            (a.value[0] - b.value[0]).abs() <= tol,
            "θ {theta} ℓ {len}: {a:?} vs {b:?}"
        );
    }
}

#[test]
fn an_ltc_fit_is_within_its_l1_error_on_any_rectangle() {
    // |∫_P D_ltc − ∫_P f| ≤ ∫ |D_ltc − f| for every region P: the fit's L1 error (itself estimated
    // on 1024 directions the fit did not use) bounds the error of the rectangle integral, up to
    // the ground truth's 4 standard errors.
    use cpu_ref::ltc::{ltc_rectangle, LtcTable};
    use cpu_ref::truth::lights::specular_luminance;
    let table = LtcTable::fit(6, 0.3, 1024, 300);
    let n = Vec3::new(0.0, 0.0, 1.0);
    for &(i, j, theta, size) in &[
        (2usize, 3usize, 0.7f64, 0.6f64),
        (5, 5, 0.2, 1.0),
        (3, 1, 1.2, 0.8),
        (4, 4, 0.5, 0.3),
    ] {
        let (r, mu) = (table.roughness(i), table.cos_view(j));
        let k = i * table.size + j;
        let v = Vec3::new((1.0 - mu * mu).sqrt(), 0.0, mu);
        // a rectangle near the mirror direction, facing the point
        let c = polar(theta, PI).scale(2.0);
        let back = -c.scale(0.5);
        let (right, _) = cpu_ref::truth::sampling::frame(back);
        let up = wgsl_cpu::vec3::cross(back, right);
        let inv = table.entries[k].inverse_columns();
        let fraction = ltc_rectangle(n, v, c, right, up, size, size, inv[0], inv[1], inv[2]);
        let rect = Emitter::Rectangle {
            center: c,
            right,
            up,
            half_width: size,
            half_height: size,
        };
        let ones = Vec3::new(1.0, 1.0, 1.0);
        let t = specular_luminance(&rect, 1.0, v, ones, 1.0, r * r, 200_000, 10 + k as u64);
        let (want, se) = (
            t.value[0] / table.albedo[k],
            t.std_error[0] / table.albedo[k],
        );
        let bound = table.fit_error[k] + 4.0 * se;
        assert!(
            (fraction - want).abs() <= bound,
            "r {r:.2} μ {mu:.2}: LTC {fraction} vs {want} ± {se}, fit error {}",
            table.fit_error[k]
        );
    }
}

/// The mean of the grid estimator over `m` random offsets of its grid, and the standard error of
/// that mean (from the offsets' spread: each offset gives an independent unbiased estimate).
fn over_offsets(m: usize, mut estimate: impl FnMut(f64, f64) -> f64) -> (f64, f64) {
    let mut rng = cpu_ref::truth::sampling::Rng::new(77);
    let xs: Vec<f64> = (0..m)
        .map(|_| {
            let (u0, u1) = (rng.uniform(), rng.uniform());
            estimate(u0, u1)
        })
        .collect();
    let mean = xs.iter().sum::<f64>() / m as f64;
    let var = xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (m - 1) as f64;
    (mean, (var / m as f64).sqrt())
}

fn assert_estimator(got: (f64, f64), want: f64, want_se: f64, what: &str) {
    let tol = 4.0 * (got.1 * got.1 + want_se * want_se).sqrt() + 1e-12 * want.abs();
    assert!(
        (got.0 - want).abs() <= tol,
        "{what}: grid estimator {} ± {} vs {want} ± {want_se}",
        got.0,
        got.1
    );
}

#[test]
fn the_gpu_grid_estimators_are_unbiased_over_their_offset() {
    use cpu_ref::area_sampling::*;
    let n = Vec3::new(0.0, 0.0, 1.0);
    let k = 16.0;
    // A sphere and a disk facing the point, above and across the horizon: the cap of directions
    // they subtend (sin²σ = R²/d², R²/(R² + d²)), integrated in closed form (Snyder 1996). Across
    // the horizon is where the cap's weight 1/z matters: above it, ⟨n·l⟩/z integrates to cos θ
    // for any z.
    let (d, r) = (2.0, 0.9);
    for theta in [0.4, 1.3] {
        let c = polar(theta, 0.7).scale(d);
        let got = over_offsets(256, |u0, u1| {
            sphere_light_illuminance_mc(n, c, r, 3.0, k, u0, u1)
        });
        let want = 3.0 * illuminance_sphere_or_disk(theta.cos(), r * r / (d * d));
        assert_estimator(got, want, 0.0, &format!("sphere at θ {theta}"));
        let facing = c.scale(-1.0 / d);
        let got = over_offsets(256, |u0, u1| {
            disk_light_illuminance_mc(n, c, facing, r, 3.0, k, u0, u1)
        });
        let want = 3.0 * illuminance_sphere_or_disk(theta.cos(), r * r / (r * r + d * d));
        assert_estimator(got, want, 0.0, &format!("disk at θ {theta}"));
    }
    // A long thin rectangle, tilted, facing the point (right × up towards it), above and partly
    // below the horizon: Lambert's form factor.
    let (right, up) = (Vec3::new(0.0, 1.0, 0.0), Vec3::new(0.6, 0.0, -0.8));
    for theta in [0.9, 1.4] {
        let rc = polar(theta, 0.2).scale(1.5);
        let got = over_offsets(256, |u0, u1| {
            rectangle_light_illuminance_mc(n, rc, right, up, 1.0, 0.2, 3.0, k, u0, u1)
        });
        let want = rectangle_light_illuminance_exact(n, rc, right, up, 1.0, 0.2, 3.0);
        assert_estimator(got, want, 0.0, &format!("rectangle at θ {theta}"));
    }
    // A tube: against the MIS ground truth and its standard error.
    let (p0, p1) = (Vec3::new(-1.0, 0.3, 0.8), Vec3::new(0.9, -0.2, 1.4));
    let got = over_offsets(256, |u0, u1| {
        tube_light_illuminance_mc(n, p0, p1, 0.25, 3.0, k, u0, u1)
    });
    let truth = illuminance(
        &Emitter::Tube {
            p0,
            p1,
            radius: 0.25,
        },
        3.0,
        400_000,
        5,
    );
    assert_estimator(got, truth.value[0], truth.std_error[0], "tube");
}
