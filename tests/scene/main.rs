//! Scenes: the shipped scenes render with every pixel passing; the G-buffer sees what an
//! independent ray caster sees; a wrong shading function fails the scene where it is wrong; a
//! scene file with errors names its line and column; a scene composes only what its lights
//! need; `render` and `check --scene` write what they say. Area lights and the truth in
//! area.rs, the report in a browser in browser.rs.

mod area;
mod browser;
#[path = "../common/mod.rs"]
mod common;
mod environment;
mod gltf;

use harness::scene::{compose, render, Scene};
use harness::shader::{mutated_library, Source};
use std::collections::BTreeSet;
use std::path::Path;

/// The truth's iterations per area light and pixel in these tests: its standard error is then
/// a few percent of a pixel's value, which the tests that use it take into account.
const SAMPLES: usize = 64;

fn shipped_scene(name: &str) -> Scene {
    Scene::load(
        &Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("scenes")
            .join(name),
    )
    .unwrap()
}

/// `scene` at w × h pixels: the tests render the shipped scenes smaller than they ship.
fn at_size(mut scene: Scene, w: u32, h: u32) -> Scene {
    scene.camera.size = [w, h];
    scene
}

fn roughness_scene() -> Scene {
    shipped_scene("roughness.toml")
}

/// The nearest hit of the pixel (x, y)'s ray in f64, with how far the GPU's f32 cast of it may
/// be from it (`Hit::bound`), and by how much the ray clears the nearest silhouette (its
/// distance from a sphere's edge over the radius, from a face's edge over its size, or the
/// cosine of a plane's horizon): None where it sees nothing.
fn ray_cast(scene: &Scene, x: usize, y: usize) -> (Option<(f64, f64)>, f64) {
    const U: f64 = 1.0 / (1u64 << 24) as f64;
    let c = &scene.camera;
    let f64v = |a: [f32; 3]| a.map(|v| v as f64);
    let sub = |a: [f64; 3], b: [f64; 3]| [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
    let dot = |a: [f64; 3], b: [f64; 3]| a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    let norm = |a: [f64; 3]| {
        let l = dot(a, a).sqrt();
        a.map(|v| v / l)
    };
    let cross = |a: [f64; 3], b: [f64; 3]| {
        [
            a[1] * b[2] - a[2] * b[1],
            a[2] * b[0] - a[0] * b[2],
            a[0] * b[1] - a[1] * b[0],
        ]
    };
    // a plane's hit: the f32 ray direction is off by at most a few 2⁻²⁴ radians (a normalize of
    // three scaled unit vectors), which moves the hit along the ray by t · 4 · 2⁻²⁴ / |cos|, and
    // the hit point's rounding adds 2⁻²⁴ t; four times that
    let plane_bound = |t: f64, cos: f64| U * t * (4.0 + 16.0 / cos.abs());
    let eye = f64v(c.position);
    let forward = norm(sub(f64v(c.target), eye));
    let right = norm(cross(forward, f64v(c.up)));
    let up = cross(right, forward);
    let t = ((c.fov as f64).to_radians() * 0.5).tan();
    let aspect = c.size[0] as f64 / c.size[1] as f64;
    let nx = 2.0 * (x as f64 + 0.5) / c.size[0] as f64 - 1.0;
    let ny = 1.0 - 2.0 * (y as f64 + 0.5) / c.size[1] as f64;
    let d = norm([0, 1, 2].map(|i| forward[i] + nx * t * aspect * right[i] + ny * t * up[i]));
    let mut best: Option<(f64, f64)> = None;
    let mut clearance = f64::INFINITY;
    for s in &scene.spheres {
        let oc = sub(eye, f64v(s.center));
        let r = s.radius as f64;
        let b = dot(oc, d);
        let miss = (dot(oc, oc) - b * b).sqrt();
        clearance = clearance.min((miss - r).abs() / r);
        let disc = b * b - (dot(oc, oc) - r * r);
        if disc >= 0.0 {
            let hit = -b - disc.sqrt();
            // the GPU's t = −b − √(b² − (|oc|² − r²)) in f32, |oc| ≈ t: b carries ≈ 7u t (its
            // dot product and the ray direction's 4u), the discriminant ≈ 20u t², its root that
            // over 2√disc; four times the sum
            let bound = U * (32.0 * hit + 40.0 * hit * hit / disc.sqrt().max(1e-12));
            if hit > 0.0 && best.is_none_or(|(t, _)| hit < t) {
                best = Some((hit, bound));
            }
        }
    }
    for p in &scene.planes {
        let n = f64v(p.normal);
        let denom = dot(d, n);
        clearance = clearance.min(denom.abs());
        let hit = dot(sub(f64v(p.point), eye), n) / denom;
        if hit > 0.0 && hit.is_finite() && best.is_none_or(|(t, _)| hit < t) {
            best = Some((hit, plane_bound(hit, denom)));
        }
    }
    // a face of the plane through c with normal n, inside where `inside(q)` (q relative to c)
    // says by how much (its distance to the edge over the face's size; negative outside)
    let mut face = |c: [f64; 3], n: [f64; 3], inside: &dyn Fn([f64; 3]) -> f64| {
        let denom = dot(d, n);
        let hit = dot(sub(c, eye), n) / denom;
        if !(hit > 0.0 && hit.is_finite()) {
            return;
        }
        let q = sub([0, 1, 2].map(|i| eye[i] + hit * d[i]), c);
        let margin = inside(q);
        clearance = clearance.min(margin.abs()).min(denom.abs());
        if margin > 0.0 && best.is_none_or(|(t, _)| hit < t) {
            best = Some((hit, plane_bound(hit, denom)));
        }
    };
    for k in &scene.disks {
        let r = k.radius as f64;
        face(f64v(k.center), f64v(k.normal), &|q| {
            (r - dot(q, q).sqrt()) / r
        });
    }
    for k in &scene.rectangles {
        let (x, y) = (f64v(k.right), f64v(k.up));
        let (hw, hh) = (0.5 * k.size[0] as f64, 0.5 * k.size[1] as f64);
        let inside = |q: [f64; 3]| ((hw - dot(q, x).abs()) / hw).min((hh - dot(q, y).abs()) / hh);
        face(f64v(k.center), norm(cross(x, y)), &inside);
    }
    for b in &scene.boxes {
        // its six faces, each a rectangle
        let h = b.size.map(|v| 0.5 * v as f64);
        for axis in 0..3 {
            for side in [-1.0, 1.0] {
                let mut n = [0.0; 3];
                n[axis] = side;
                let mut c = f64v(b.center);
                c[axis] += side * h[axis];
                let (u, v) = ((axis + 1) % 3, (axis + 2) % 3);
                face(c, n, &|q| {
                    ((h[u] - q[u].abs()) / h[u]).min((h[v] - q[v].abs()) / h[v])
                });
            }
        }
    }
    (best, clearance)
}

#[test]
fn the_shipped_scenes_g_buffer_is_what_a_ray_caster_sees() {
    for scene in [roughness_scene(), shipped_scene("objects.toml")] {
        g_buffer_is_what_a_ray_caster_sees(scene);
    }
}

fn g_buffer_is_what_a_ray_caster_sees(scene: Scene) {
    let r = render(common::gpu(), &Source::shipped(), &scene, 1, &|_| {}).unwrap();
    let c = r.counts();
    assert!(r.passed() && r.stable(), "{c:?}");
    // Which pixels see an object, and how far away, as an f64 ray caster finds them. The GPU
    // casts in f32: its ray direction is off by a few 1e-7 radians, which moves a hit by
    // under 1e-5 of the size at these distances (under 8 m), so a pixel whose ray clears
    // every silhouette by more than 1e-3 (of the size, or in the cosine of a plane's horizon)
    // must agree; the rest are the edges.
    let mut edges = 0;
    for y in 0..r.height {
        for x in 0..r.width {
            let (hit, clearance) = ray_cast(&scene, x, y);
            let got = &r.pixels[y * r.width + x];
            if clearance <= 1e-3 {
                edges += 1;
                continue;
            }
            match (hit, got) {
                (None, None) => {}
                (Some((t, bound)), Some(p)) => {
                    // the hit point's distance from the eye, within the f32 cast's bound
                    let e = scene.camera.position.map(|v| v as f64);
                    let q = [p.inputs[6], p.inputs[7], p.inputs[8]];
                    let dist = (0..3)
                        .map(|i| (q[i] as f64 - e[i]).powi(2))
                        .sum::<f64>()
                        .sqrt();
                    assert!(
                        (dist - t).abs() <= bound,
                        "({x}, {y}): {dist} vs {t} ± {bound}"
                    );
                }
                (a, b) => panic!(
                    "({x}, {y}): the ray caster sees {a:?}, the G-buffer {:?}",
                    b.is_some()
                ),
            }
        }
    }
    assert!(edges < r.width * r.height / 20, "{edges} edge pixels");
    assert!(c.pixels > r.width * r.height / 2, "{c:?}");
}

#[test]
fn every_shipped_scene_passes() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/scenes");
    let mut seen = 0;
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "toml") {
            let scene = Scene::load(&path).unwrap();
            let [w, h] = scene.camera.size;
            let scene = at_size(scene, w / 2, h / 2);
            let r = render(common::gpu(), &Source::shipped(), &scene, SAMPLES, &|_| {}).unwrap();
            let c = r.counts();
            let name = path.file_name().unwrap().to_string_lossy();
            if name == "area_disk.toml" {
                // Frostbite's disk specular at the sharpest highlight, unstable in a general
                // frame only (the_disk_highlight_is_unstable_in_a_general_frame_only)
                assert!(
                    c.conformance_failures + c.correctness_failures == 0,
                    "{c:?}"
                );
                for p in r.failing() {
                    assert_eq!(p.inputs[13], 0.2, "{name} ({}, {})", p.x, p.y);
                }
            } else {
                assert!(r.passed() && r.stable(), "{name}: {c:?}");
            }
            if scene.environment.is_some() {
                // a filtered fetch is held to no f16 precision (kernel/ibl.rs, FILTERED)
                assert_eq!(c.in_domain, 0, "{name}: {c:?}");
            } else {
                // stability is judged somewhere: where a light has a stable domain, on most
                assert!(c.in_domain > 0, "{name}: {c:?}");
            }
            seen += 1;
        }
    }
    assert!(seen >= 6);
}

#[test]
fn a_wrong_distribution_fails_the_scene_in_correctness() {
    // D_GGX_Lagrange without its 1/π: every lit specular pixel is off by a factor of π
    let program = mutated_library("brdf.wgsl", "return k * k * INV_PI;", "return k * k;").unwrap();
    let r = render(
        common::gpu(),
        &program.source,
        &roughness_scene(),
        SAMPLES,
        &|_| {},
    )
    .unwrap();
    let c = r.counts();
    assert!(!r.passed());
    assert!(c.correctness_failures > c.pixels / 4, "{c:?}");
    // the GPU still runs the WGSL it was given: conformance holds
    assert_eq!(c.conformance_failures, 0, "{c:?}");
}

#[test]
fn a_scene_file_with_errors_names_its_line_and_column() {
    let base = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/scenes/roughness.toml"
    ))
    .unwrap();
    for (edit, line, what) in [
        // an unknown key, in the camera table
        (("fov = 30.0", "fov = 30.0\nzoom = 2"), 8, "zoom"),
        // a material that is not defined: the sweep's table
        (
            (
                "material = \"red plastic\"\n\n[[light]]",
                "material = \"blue\"\n\n[[light]]",
            ),
            26,
            "no material \"blue\"",
        ),
        // a size that is not a size
        (
            ("size = [320, 120]", "size = [320, 0]"),
            4,
            "camera size 320 × 0",
        ),
        // a light of a kind pbrcheck does not have
        (("kind = \"point\"", "kind = \"laser\""), 37, "laser"),
    ] {
        let text = base.replacen(edit.0, edit.1, 1);
        assert_ne!(text, base, "{:?} not in the scene", edit.0);
        let e = Scene::parse(Path::new("bad.toml"), &text)
            .unwrap_err()
            .to_string();
        assert!(
            e.starts_with(&format!("bad.toml:{line}:")) && e.contains(what),
            "{e}"
        );
    }
}

#[test]
fn render_writes_the_images_and_exits_by_the_verdicts() {
    let dir = std::env::temp_dir().join(format!("pbrcheck-render-{}", std::process::id()));
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_pbrcheck"))
        .args([
            "render",
            concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/roughness.toml"),
            "--out",
        ])
        .arg(&dir)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(0), "{err}");
    for f in [
        "index.html",
        "summary.json",
        "gpu.png",
        "reference.png",
        "gpu.exr",
        "reference.exr",
        "distance.png",
        "verdicts.png",
        "scene.wgsl",
        "compute.wgsl",
        "truth.exr",
        "truth_stderr.exr",
        "truth.png",
        "truth_error.png",
    ] {
        assert!(dir.join(f).exists(), "{f}");
    }
    let gpu = images::read(&dir.join("gpu.exr")).unwrap();
    assert_eq!((gpu.width, gpu.height), (320, 120));
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["pass"], true);
    common::schema::assert_valid(&summary, "/$defs/scene");
    std::fs::remove_dir_all(&dir).unwrap();
    // one pixel again, as JSON: the centre of the middle sphere
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_pbrcheck"))
        .args([
            "render",
            concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/roughness.toml"),
        ])
        .args(["--pixel", "160,60"])
        .output()
        .unwrap();
    let pixel: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(
        (pixel["x"].as_u64(), pixel["y"].as_u64()),
        (Some(160), Some(60))
    );
    assert_eq!(pixel["inputs"].as_array().unwrap().len(), 15);
    assert_eq!(pixel["verdict"]["conformance"], true);
}

#[test]
fn the_sun_at_a_terminator_is_unstable_in_a_general_frame_only() {
    // Two pixels of scenes/roughness.toml where the sun meets a sphere (docs/FINDINGS.md, "What
    // the scenes found"): n, v and the material as the G-buffer gave them, l the sun's direction
    // as the scene composes it, 20 000 lx.
    use harness::check::{interpret, relative_width};
    use wgsl_cpu::Envelope;
    let program = common::shipped();
    let kernel = program.reflect("directional_light").unwrap();
    let l = harness::scene::file::normalize([-0.5, 0.8, 0.6]);
    let pixels: [([f32; 3], [f32; 3], f32, f64); 2] = [
        (
            [-0.618_214_9, -0.680_661_26, 0.393_078_3],
            [0.182_034_98, 0.150_433_14, 0.971_716_6],
            0.4,
            1.27e-3,
        ),
        (
            [-0.054_894_65, -0.620_389_76, 0.782_370_2],
            [-0.143_479_76, 0.151_406_33, 0.978_002_9],
            0.7,
            9.7e-4,
        ),
    ];
    let width = |n: [f32; 3], v: [f32; 3], l: [f32; 3], r: f32| {
        let mut args = Vec::new();
        args.extend(n);
        args.extend(v);
        args.extend(l);
        args.extend([0.8, 0.1, 0.05, 0.0, r, 0.5, 20_000.0]);
        let e = interpret::<Envelope>(program, &kernel, &args, 1).unwrap();
        // the red channel, judged as the kernel's stability judges it (its white: E/π)
        relative_width(e[0], 20_000.0 / std::f64::consts::PI, 0.0)
    };
    for (n, v, r, published) in pixels {
        // as published, to two digits, and over the budget
        let w = width(n, v, l, r);
        assert!(
            (w - published).abs() < 0.005 * published,
            "{w} vs {published}"
        );
        assert!(w > 1.0 / 2048.0);
        // the same cosine, view and light in the canonical frame the kernels' cases use
        // (n = z): l's z the pixel's ⟨n·l⟩, v's z its ⟨n·v⟩, l and v in their own planes
        let dot = |a: [f32; 3], b: [f32; 3]| (0..3).map(|i| a[i] as f64 * b[i] as f64).sum::<f64>();
        let (nol, nov) = (dot(n, l), dot(n, v));
        let lc = [(1.0 - nol * nol).sqrt() as f32, 0.0, nol as f32];
        let vc = [-(1.0 - nov * nov).sqrt() as f32, 0.0, nov as f32];
        let canonical = width([0.0, 0.0, 1.0], vc, lc, r);
        assert!(canonical < 1.0 / 2048.0, "{canonical}");
    }
}

/// A scene of `lights` (TOML [[light]] tables) over a grey floor of pure Lambert (reflectance 0
/// gives f0 = 0 and f90 = 0: Schlick's Fresnel, and with it the specular lobe, is exactly 0),
/// seen from above.
fn floor_scene(lights: &str, size: [u32; 2]) -> Scene {
    let text = format!(
        "[camera]\nposition = [0.0, 3.0, 3.0]\ntarget = [0.0, 0.0, 0.0]\nfov = 40.0\n\
         size = [{}, {}]\n\n[[material]]\nname = \"grey\"\nbase_color = [0.5, 0.5, 0.5]\n\
         roughness = 0.6\nreflectance = 0.0\n\n[[plane]]\npoint = [0.0, 0.0, 0.0]\n\
         normal = [0.0, 1.0, 0.0]\nmaterial = \"grey\"\n\n{lights}",
        size[0], size[1]
    );
    Scene::parse(Path::new("floor.toml"), &text).unwrap()
}

/// The names of the functions a WGSL file defines, read from its text.
fn defined_functions(wgsl: &str) -> Vec<String> {
    wgsl.lines()
        .filter_map(|l| l.strip_prefix("fn "))
        .map(|l| l[..l.find('(').unwrap()].trim().to_string())
        .collect()
}

#[test]
fn a_scene_composes_only_the_functions_its_lights_need() {
    let point = "[[light]]\nkind = \"point\"\nposition = [0.0, 2.0, 0.0]\npower = 1000.0\n";
    let sphere =
        "[[light]]\nkind = \"sphere\"\nposition = [1.0, 2.0, 0.0]\nradius = 0.2\npower = 1000.0\n";
    let composed =
        |lights: &str| compose(&Source::shipped(), &floor_scene(lights, [8, 8])).unwrap();
    let with_point = composed(point);
    // absence: nothing of the area lights, LTC, IBL or sampling files, in the functions run or
    // in the module written
    for (file, text) in harness::shader::SHIPPED {
        if ["area", "ltc", "ibl", "sampling"]
            .iter()
            .any(|f| file.contains(f))
        {
            for name in defined_functions(text) {
                assert!(!with_point.functions.contains(&name), "{name} of {file}");
                assert!(
                    !with_point.module.contains(&format!("fn {name}(")),
                    "{name}"
                );
            }
        }
    }
    assert!(with_point.functions.contains(&"point_light".to_string()));
    // the module written is the library without test scaffolding, and compiles on its own
    assert!(
        !with_point.module.contains("scene_cosine") && !with_point.module.contains("scene_cone")
    );
    let alone = Source::one("scene.wgsl", &with_point.module);
    let program = harness::shader::Program::compile(alone).unwrap();
    assert!(program.function("shade_scene").is_some());
    // presence: a sphere light adds exactly its kernels and what they call (area.wgsl's sphere
    // light: the luminance, the cap's illuminance with its acos, the representative direction
    // and its normalization, the lobe at that direction (with brdf_standard's D_GGX_Lagrange,
    // already there); Lambert for its diffuse; its horizon test)
    let with_both = composed(&format!("{point}\n{sphere}"));
    let names = |c: &harness::scene::Composed| c.functions.iter().cloned().collect::<BTreeSet<_>>();
    let added: BTreeSet<String> = names(&with_both)
        .difference(&names(&with_point))
        .cloned()
        .collect();
    let expected: BTreeSet<String> = [
        "sphere_light_luminance",
        "sphere_light_illuminance",
        "illuminance_sphere_or_disk",
        "acos_from_atan",
        "sphere_light_specular",
        "sphere_representative_direction",
        "sphere_light_specular_from",
        "sphere_normalization",
        "representative_point_specular",
        "Fd_Lambert",
        "scene_cosine_1",
    ]
    .map(String::from)
    .into();
    assert_eq!(added, expected);
}

#[test]
fn render_emits_the_composed_module_and_refuses_bad_sizes() {
    let dir = std::env::temp_dir().join(format!("pbrcheck-emit-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("shade.wgsl");
    let scene = concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/area_tube.toml");
    let (code, _, err) =
        common::pbrcheck(&["render", scene, "--emit-wgsl", file.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    let module = std::fs::read_to_string(&file).unwrap();
    assert!(module.contains("fn shade_scene(") && module.contains("fn tube_light_specular("));
    assert!(!module.contains("fn sphere_light_specular(") && !module.contains("fn point_light("));
    // a user's files without the light kernels the scene needs: named, exit 2
    let brdf_only = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/examples/user-shader/shaders/brdf.wgsl"
    );
    let (code, _, err) = common::pbrcheck(&[
        "render",
        scene,
        "--shader",
        brdf_only,
        "--emit-wgsl",
        "x.wgsl",
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("its lights need tube_light_illuminance"),
        "{err}"
    );
    let never = dir.join("never");
    for bad in [
        &["--size", "0", "10"][..],
        &["--size", "4096", "4096"],
        &["--samples", "0"],
    ] {
        let mut args = vec!["render", scene, "--out", never.to_str().unwrap()];
        args.extend(bad);
        let (code, _, err) = common::pbrcheck(&args);
        assert_eq!(code, 2, "{bad:?}: {err}");
        assert!(!never.exists());
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn check_renders_scenes_into_its_report_and_fails_by_their_pixels() {
    let dir = std::env::temp_dir().join(format!("pbrcheck-check-scene-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let report = dir.join("report");
    let scene = concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/area_sphere.toml");
    let small = [
        "--size",
        "32",
        "16",
        "--samples",
        "4",
        "--no-bakes",
        "--no-lights-cost",
        "--no-ibl-cost",
    ];
    let run = |shader: &[&str]| {
        let mut args = vec![
            "check", "--kernel", "D_GGX", "--cases", "100", "--scene", scene,
        ];
        args.extend(small);
        args.extend(shader);
        args.extend(["--report", report.to_str().unwrap()]);
        common::pbrcheck(&args)
    };
    // twice into one folder: the second replaces the first whole
    for _ in 0..2 {
        let (code, _, err) = run(&[]);
        assert_eq!(code, 0, "{err}");
    }
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(report.join("summary.json")).unwrap())
            .unwrap();
    common::schema::assert_valid(&summary, "");
    assert_eq!(summary["scenes"][0]["pass"], true);
    assert_eq!(summary["scenes"][0]["size"], serde_json::json!([32, 16]));
    let junit = std::fs::read_to_string(report.join("junit.xml")).unwrap();
    assert!(junit.contains("classname=\"pbrcheck.scene\"") && junit.contains("failures=\"0\""));
    for f in [
        "index.html",
        "gpu.png",
        "truth.png",
        "truth.exr",
        "verdicts.png",
    ] {
        assert!(report.join("scenes/area_sphere").join(f).exists(), "{f}");
    }
    let index = std::fs::read_to_string(report.join("index.html")).unwrap();
    assert!(index.contains("scenes/area_sphere/gpu.png"));
    // the library with the sphere light's luminance wrong, as a user's files: the scene fails,
    // and junit.xml names the pixel with the command that shows it, --shader flags included
    let files: Vec<String> = harness::shader::SHIPPED
        .iter()
        .map(|(path, text)| {
            let f = dir.join(Path::new(path).file_name().unwrap());
            let text = text.replace(
                "return luminous_power / (4.0 * PI_SQR * radius * radius);",
                "return luminous_power / (4.0 * PI_SQR * radius);",
            );
            std::fs::write(&f, text).unwrap();
            f.to_str().unwrap().to_string()
        })
        .collect();
    let mut shader = Vec::new();
    for f in &files {
        shader.extend(["--shader", f.as_str()]);
    }
    let (code, _, err) = run(&shader);
    assert_eq!(code, 1, "{err}");
    let junit = std::fs::read_to_string(report.join("junit.xml")).unwrap();
    assert!(junit.contains("failures=\"1\""), "{junit}");
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(report.join("summary.json")).unwrap())
            .unwrap();
    assert!(!summary["scenes"][0]["failing_pixels"]
        .as_array()
        .unwrap()
        .is_empty());
    common::schema::assert_valid(&summary, "");
    assert!(
        junit.contains("pbrcheck render")
            && junit.contains("--pixel")
            && junit.contains("--shader"),
        "{junit}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn bench_scenes_measures_each_renderer() {
    let scene = concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/area_sphere.toml");
    let (code, out, err) = common::pbrcheck(&[
        "bench",
        "scenes",
        scene,
        "--size",
        "24",
        "12",
        "--samples",
        "2",
        "--json",
    ]);
    assert_eq!(code, 0, "{err}");
    let j: serde_json::Value = serde_json::from_str(&out).unwrap();
    let row = &j["scenes"][0];
    assert_eq!(row["size"], serde_json::json!([24, 12]));
    assert!(row["pixels"].as_u64().unwrap() > 0, "{row}");
    for k in ["gbuffer_ms", "gpu_shade_ms", "reference_ms", "truth_ms"] {
        assert!(row[k].as_f64().unwrap() > 0.0, "{k}: {row}");
    }
    assert!(row["checked_pixels_per_s"].as_f64().unwrap() > 0.0);
    assert!(row["per_effect"].is_null() && row["convergence"].is_null());
    // each effect's GPU time: one entry per light and for the environment
    let sun = concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/sun_environment.toml");
    let (code, out, err) = common::pbrcheck(&[
        "bench",
        "scenes",
        scene,
        sun,
        "--size",
        "16",
        "8",
        "--per-effect",
        "--json",
    ]);
    assert_eq!(code, 0, "{err}");
    let j: serde_json::Value = serde_json::from_str(&out).unwrap();
    let effects = |k: usize| -> Vec<String> {
        j["scenes"][k]["per_effect"]["effects"]
            .as_array()
            .unwrap()
            .iter()
            .map(|e| e["effect"].as_str().unwrap().to_string())
            .collect()
    };
    assert_eq!(effects(0), ["light 1 (sphere)"]);
    assert_eq!(effects(1), ["environment"]);
    assert!(j["scenes"][0]["per_effect"]["shade_ms"].as_f64().unwrap() > 0.0);
    let (code, _, _) = common::pbrcheck(&["bench", "scenes", scene, "--size", "0", "12"]);
    assert_eq!(code, 2);
}

#[test]
fn the_truths_rmse_falls_as_one_over_the_root_of_its_samples() {
    // Each pixel's estimator is seeded alike at every count, so at n samples it shares its first
    // n with the reference's 16 × 64: its squared error is σ² (1/n − 1/1024), and the RMSE at 8
    // samples over the RMSE at 64 is √((1/8 − 1/1024) / (1/64 − 1/1024)) = 2.91 whatever each
    // pixel's σ. The band: four of the ratio's relative sampling error over N lit pixels,
    // √2 · ½√(2/N_eff) each, with N_eff = N/4 for pixels of unequal variance: 8/√N.
    let scene = concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/furnace.toml");
    let (code, out, err) = common::pbrcheck(&[
        "bench",
        "scenes",
        scene,
        "--size",
        "48",
        "48",
        "--samples",
        "64",
        "--convergence",
        "--json",
    ]);
    assert_eq!(code, 0, "{err}");
    let j: serde_json::Value = serde_json::from_str(&out).unwrap();
    let c = &j["scenes"][0]["convergence"];
    assert_eq!(c["reference_samples"], 1024);
    let n = c["lit_pixels"].as_f64().unwrap();
    assert!(n >= 500.0, "{c}");
    let rmse: Vec<f64> = c["points"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| p["relative_rmse"].as_f64().unwrap())
        .collect();
    assert_eq!(rmse.len(), 4);
    assert!(rmse.windows(2).all(|w| w[1] < w[0]), "{rmse:?}");
    let expected = ((1.0f64 / 8.0 - 1.0 / 1024.0) / (1.0 / 64.0 - 1.0 / 1024.0)).sqrt();
    let ratio = rmse[0] / rmse[3];
    let band = 8.0 / n.sqrt();
    assert!(
        (ratio / expected - 1.0).abs() <= band,
        "ratio {ratio:.3}, expected {expected:.3} ± {:.0}%",
        100.0 * band
    );
}

#[test]
fn objects_with_errors_name_their_line_and_column() {
    let base = "[camera]\nposition = [0.0, 1.0, 5.0]\ntarget = [0.0, 0.0, 0.0]\nsize = [8, 8]\n\n\
                [[material]]\nname = \"m\"\nbase_color = [0.5, 0.5, 0.5]\nroughness = 0.5\n\n";
    for (object, what) in [
        ("[[box]]\ncenter = [0.0, 0.0, 0.0]\nsize = [1.0, 0.0, 1.0]\nmaterial = \"m\"", "box:"),
        (
            "[[disk]]\ncenter = [0.0, 0.0, 0.0]\nnormal = [0.0, 0.0, 0.0]\nradius = 1.0\nmaterial = \"m\"",
            "disk:",
        ),
        (
            "[[rectangle]]\ncenter = [0.0, 0.0, 0.0]\nright = [1.0, 0.0, 0.0]\nup = [1.0, 0.0, 0.0]\n\
             size = [1.0, 1.0]\nmaterial = \"m\"",
            "rectangle:",
        ),
        ("[[box]]\ncenter = [0.0, 0.0, 0.0]\nsize = [1.0, 1.0, 1.0]\nmaterial = \"n\"", "no material"),
    ] {
        let e = Scene::parse(Path::new("bad.toml"), &format!("{base}{object}\n"))
            .unwrap_err()
            .to_string();
        assert!(e.starts_with("bad.toml:11:1:") && e.contains(what), "{e}");
    }
}
