//! Area lights in scenes: the truth against a closed form, a wrong light failing its scene, bad
//! light tables, and the disk's highlight that is unstable in a general frame only.

use super::*;

#[test]
fn the_truth_of_a_sphere_light_on_lambert_is_its_closed_form() {
    // Wholly above the horizon a sphere light of luminance L casts E = π L sin²σ cos θ
    // (Lagarde & de Rousiers 2014, eq. 44; sin σ = r/d), so a Lambertian floor of albedo ρ has
    // radiance ρ L r² cos θ / d². The Monte Carlo truth must agree within its standard errors.
    // One pixel's estimate (64 draws) is skewed, rare bright draws above many dim ones, so its
    // error in σ has heavy tails (measured: 1.8 mean square). A row's pooled error,
    // Σ (truth − closed form) / √Σ σ², sums 48 pixels' independent streams, 3 072 draws: by the
    // central limit theorem it is Gaussian, and beyond 4 with probability 6·10⁻⁵, 2·10⁻³ over
    // the 32 rows. A bias of 1% (a wrong frame, luminance or density) shows: measured, 5.1σ in
    // the row nearest the light.
    let (power, r, c) = (5000.0f64, 0.25f64, [0.3f64, 1.2, -0.2]);
    let scene = floor_scene(
        &format!(
            "[[light]]\nkind = \"sphere\"\nposition = [{}, {}, {}]\nradius = {r}\npower = {power}\n",
            c[0], c[1], c[2]
        ),
        [48, 32],
    );
    let r32 = render(common::gpu(), &Source::shipped(), &scene, SAMPLES, &|_| {}).unwrap();
    let luminance = power / (4.0 * std::f64::consts::PI.powi(2) * r * r);
    let mut rows = vec![(0.0f64, 0.0f64); 32];
    let mut gpu_agrees = 0;
    for p in r32.pixels.iter().flatten() {
        let q = [p.inputs[6], p.inputs[7], p.inputs[8]].map(|x| x as f64);
        let to = [0, 1, 2].map(|i| c[i] - q[i]);
        let d2: f64 = to.iter().map(|x| x * x).sum();
        let cos = to[1] / d2.sqrt();
        let expected = 0.5 * luminance * r * r * cos / d2;
        // one channel: the floor is grey, the three are the same draws
        let (t, s) = (p.truth.radiance[0], p.truth.std_error[0]);
        rows[p.y].0 += t - expected;
        rows[p.y].1 += s * s;
        // and the GPU's closed form is the truth's, within its noise
        let (_, significant) = harness::scene::truth::relative_error(
            p.gpu,
            &p.truth,
            harness::scene::output::truth_floor(p.white),
        );
        gpu_agrees += !significant as usize;
    }
    for (y, (d, v)) in rows.iter().enumerate() {
        let z = d / v.sqrt();
        assert!(z.abs() <= 4.0, "row {y}: pooled error {z} σ");
    }
    assert!(r32.passed(), "{:?}", r32.counts());
    // the GPU is the closed form: its difference from the truth is the truth's noise, beyond
    // 3σ in about 1% of pixels by the tails measured above; 5% allowed
    assert!(gpu_agrees >= 48 * 32 * 95 / 100, "{gpu_agrees} of 1 536");
}

#[test]
fn a_wrong_area_light_fails_its_scene_in_correctness() {
    // the sphere light's luminance over r instead of r²: 1/0.3 times too bright
    let program = mutated_library(
        "area.wgsl",
        "return luminous_power / (4.0 * PI_SQR * radius * radius);",
        "return luminous_power / (4.0 * PI_SQR * radius);",
    )
    .unwrap();
    let scene = at_size(shipped_scene("area_sphere.toml"), 64, 32);
    let r = render(common::gpu(), &program.source, &scene, 1, &|_| {}).unwrap();
    let c = r.counts();
    assert!(c.correctness_failures > c.pixels / 2, "{c:?}");
    assert_eq!(c.conformance_failures, 0, "{c:?}");
}

#[test]
fn area_lights_with_errors_name_their_line_and_column() {
    let base = "[camera]\nposition = [0.0, 1.0, 5.0]\ntarget = [0.0, 0.0, 0.0]\nsize = [8, 8]\n\n\
                [[material]]\nname = \"m\"\nbase_color = [0.5, 0.5, 0.5]\nroughness = 0.5\n\n\
                [[plane]]\npoint = [0.0, 0.0, 0.0]\nnormal = [0.0, 1.0, 0.0]\nmaterial = \"m\"\n\n";
    for (light, what) in [
        // up along right: no rectangle
        (
            "kind = \"rectangle\"\nposition = [0.0, 2.0, 0.0]\nright = [1.0, 0.0, 0.0]\n\
             up = [2.0, 0.0, 0.0]\nsize = [1.0, 1.0]\npower = 100.0",
            "up not along",
        ),
        // a tube of no length
        (
            "kind = \"tube\"\nfrom = [0.0, 2.0, 0.0]\nto = [0.0, 2.0, 0.0]\nradius = 0.1\n\
             power = 100.0",
            "ends apart",
        ),
        // a method pbrcheck does not have
        (
            "kind = \"disk\"\nposition = [0.0, 2.0, 0.0]\ndirection = [0.0, -1.0, 0.0]\n\
             radius = 0.1\npower = 100.0\nmethod = \"ltc\"",
            "ltc",
        ),
        // a sphere of negative radius
        (
            "kind = \"sphere\"\nposition = [0.0, 2.0, 0.0]\nradius = -0.1\npower = 100.0",
            "radii",
        ),
    ] {
        let text = format!("{base}[[light]]\n{light}\n");
        let e = Scene::parse(Path::new("bad.toml"), &text)
            .unwrap_err()
            .to_string();
        assert!(e.starts_with("bad.toml:") && e.contains(what), "{e}");
        let line: usize = e.split(':').nth(1).unwrap().parse().unwrap();
        assert!(line >= 16, "{e}");
    }
}

/// The orthonormal frame with n as z and v in the xz-plane, x toward v: the frame the kernels'
/// cases use (n = z, the view at azimuth 0).
fn canonical_frame(n: [f32; 3], v: [f32; 3]) -> impl Fn([f32; 3]) -> [f32; 3] {
    let (n, v) = (n.map(|x| x as f64), v.map(|x| x as f64));
    let dot = |a: [f64; 3], b: [f64; 3]| a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    let k = dot(v, n);
    let x = [v[0] - k * n[0], v[1] - k * n[1], v[2] - k * n[2]];
    let x = x.map(|c| c / dot(x, x).sqrt());
    let y = [
        n[1] * x[2] - n[2] * x[1],
        n[2] * x[0] - n[0] * x[2],
        n[0] * x[1] - n[1] * x[0],
    ];
    move |a: [f32; 3]| {
        let a = a.map(|c| c as f64);
        [dot(a, x) as f32, dot(a, y) as f32, dot(a, n) as f32]
    }
}

#[test]
fn the_disk_highlight_is_unstable_in_a_general_frame_only() {
    // scenes/area_disk.toml's failing pixels (docs/FINDINGS.md, "What the scenes found"): the
    // sharpest sphere's highlight, r = 0.2, where disk_light_specular's envelope is wider than
    // the budget; the same surface, view and light turned into the cases' frame are within it.
    use harness::check::interpret;
    use wgsl_cpu::Envelope;
    let scene = shipped_scene("area_disk.toml");
    let r = render(common::gpu(), &Source::shipped(), &scene, 1, &|_| {}).unwrap();
    let failing = r.failing();
    assert!((1..=32).contains(&failing.len()), "{}", failing.len());
    let program = common::shipped();
    let kernel = program.reflect("disk_light_specular").unwrap();
    let (center, radius) = ([0.0f32, 2.4, 1.5], 0.4f32);
    let normal = harness::scene::file::normalize([0.0, -1.0, -0.4]);
    let luminance = 4000.0 / (std::f32::consts::PI.powi(2) * radius * radius);
    let width = |n: [f32; 3], v: [f32; 3], to: [f32; 3], m: [f32; 3]| {
        let mut args = Vec::new();
        for a in [n, v, to, m] {
            args.extend(a);
        }
        // f0 of reflectance 0.5 (0.16 · 0.5²), f90 = saturate(50 · 0.33 · f0) = 1
        args.extend([radius, luminance, 0.04, 0.04, 0.04, 1.0, 0.2]);
        let e = interpret::<Envelope>(program, &kernel, &args, 1).unwrap();
        // the blue channel, the brightest: the pixel's white is far above every value here
        (e[2].hi - e[2].lo) / e[2].hi
    };
    let unit = |a: [f32; 3]| {
        let l = (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt();
        a.map(|x| x / l)
    };
    let mut worst = (0.0f64, 0.0f64);
    for p in failing {
        let x = &p.inputs;
        assert_eq!(x[13], 0.2);
        let (n, v, q) = ([x[0], x[1], x[2]], [x[3], x[4], x[5]], [x[6], x[7], x[8]]);
        let to = [0, 1, 2].map(|i| center[i] - q[i]);
        let general = width(n, v, to, normal);
        let turn = canonical_frame(n, v);
        let canonical = width(unit(turn(n)), unit(turn(v)), turn(to), unit(turn(normal)));
        assert!(general > 1.0 / 2048.0, "({}, {}): {general}", p.x, p.y);
        assert!(canonical < 1.0 / 2048.0, "({}, {}): {canonical}", p.x, p.y);
        if general > worst.0 {
            worst = (general, canonical);
        }
    }
    eprintln!(
        "worst: {:.2e} in the scene's frame, {:.2e} in the cases'",
        worst.0, worst.1
    );
}

#[test]
fn every_area_light_by_monte_carlo_passes_and_composes_its_grid() {
    // method = "monte_carlo": area_sampling.wgsl's 8 × 8 grid for the diffuse lobe, on the GPU
    // and in the twin; every shape's scene passes conformance and correctness, and its grid
    // estimate differs from the Frostbite form of the same light (a different function is
    // composed, so the two renders are not the same image)
    for shape in ["sphere", "disk", "rectangle", "tube"] {
        let path = Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("scenes")
            .join(format!("area_{shape}.toml"));
        let text = std::fs::read_to_string(&path).unwrap();
        let mc = Scene::parse(&path, &format!("{text}method = \"monte_carlo\"\n")).unwrap();
        let mc = at_size(mc, 48, 24);
        let r = render(common::gpu(), &Source::shipped(), &mc, 1, &|_| {}).unwrap();
        assert!(r.passed(), "{shape}: {:?}", r.counts());
        assert!(
            r.effects.iter().any(|e| e.ends_with("_illuminance_mc")),
            "{shape}: {:?}",
            r.effects
        );
        let fb = render(
            common::gpu(),
            &Source::shipped(),
            &at_size(shipped_scene(&format!("area_{shape}.toml")), 48, 24),
            1,
            &|_| {},
        )
        .unwrap();
        let differ = r
            .pixels
            .iter()
            .zip(&fb.pixels)
            .filter(|(a, b)| matches!((a, b), (Some(a), Some(b)) if a.gpu != b.gpu))
            .count();
        assert!(differ > 0, "{shape}");
    }
}
