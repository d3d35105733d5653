//! Scenes lit by an environment: baked only where a scene has one, the background judged like
//! the objects, a wrong split-sum term or skybox failing where it is wrong, the truth's
//! integral over the map agreeing with an independent quadrature, and a bad environment table
//! named by line and column.

use super::{at_size, common, defined_functions, floor_scene, shipped_scene, SAMPLES};
use cpu_ref::brdf::MIN_PERCEPTUAL_ROUGHNESS;
use cpu_ref::truth::albedo::specular_albedo;
use harness::scene::{compose, render, Scene};
use harness::shader::{mutated_library, Source};
use std::collections::BTreeSet;
use std::path::Path;

/// A shipped scene rendered at w × h by the shipped library.
fn rendered(name: &str, w: u32, h: u32) -> harness::scene::SceneRender {
    let scene = at_size(shipped_scene(name), w, h);
    render(common::gpu(), &Source::shipped(), &scene, SAMPLES, &|_| {}).unwrap()
}

const POINT: &str = "[[light]]\nkind = \"point\"\nposition = [0.0, 2.0, 0.0]\npower = 1000.0\n";

#[test]
fn an_environment_is_baked_drawn_and_judged_only_where_a_scene_has_one() {
    let r = rendered("furnace.toml", 40, 40);
    let c = r.counts();
    assert!(r.passed(), "{c:?}");
    // the background is judged, and the spheres
    assert!(c.background > 0 && c.background < c.pixels, "{c:?}");
    // a filtered fetch is held to no f16 precision: no pixel has a stability domain
    assert_eq!(c.in_domain, 0, "{c:?}");
    assert_eq!(r.bakes.len(), 2, "{:?}", r.bakes);
    for k in [
        "ibl_specular_radiance",
        "ibl_diffuse_radiance",
        "skybox_radiance",
    ] {
        assert!(r.effects.contains(&k), "{:?}", r.effects);
    }
    // a scene without an environment bakes nothing
    let point = render(
        common::gpu(),
        &Source::shipped(),
        &floor_scene(POINT, [8, 8]),
        SAMPLES,
        &|_| {},
    )
    .unwrap();
    assert!(point.bakes.is_empty());
    assert_eq!(point.counts().background, 0);
}

#[test]
fn an_environment_adds_exactly_the_split_sum_and_the_skybox() {
    let composed = |extra: &str| {
        compose(
            &Source::shipped(),
            &floor_scene(&format!("{POINT}\n{extra}"), [8, 8]),
        )
        .unwrap()
    };
    let names = |c: &harness::scene::Composed| c.functions.iter().cloned().collect::<BTreeSet<_>>();
    let added = |extra: &str| -> BTreeSet<String> {
        names(&composed(extra))
            .difference(&names(&composed("")))
            .cloned()
            .collect()
    };
    // ibl.wgsl's run-time functions the split sum calls (the dominant direction, the lod, the
    // table's lookup, the two factors, the SH irradiance), the skybox and the background's
    // composed function; nothing of ibl_bake.wgsl or sampling.wgsl, which only the bakes run
    let split_sum = [
        "ibl_specular_radiance",
        "specular_dominant_direction",
        "prefiltered_lod",
        "dfg_lookup",
        "ibl_specular",
        "ibl_diffuse_radiance",
        "irradiance_sh9",
    ];
    let with_background: BTreeSet<String> = split_sum
        .iter()
        .chain(&["skybox_radiance", "shade_background"])
        .map(|s| s.to_string())
        .collect();
    assert_eq!(
        added("[environment]\nmap = \"white\"\nsize = 4\n"),
        with_background
    );
    let without: BTreeSet<String> = split_sum.iter().map(|s| s.to_string()).collect();
    assert_eq!(
        added("[environment]\nmap = \"white\"\nsize = 4\nbackground = false\n"),
        without
    );
    // energy compensation adds its one function (the table's lookup is the split sum's already)
    let compensated =
        added("[environment]\nmap = \"white\"\nsize = 4\nenergy_compensation = true\n");
    assert_eq!(
        compensated.difference(&with_background).collect::<Vec<_>>(),
        ["energy_compensation"]
    );
    // the mirror fetch has no dominant direction
    let mirror = added("[environment]\nmap = \"white\"\nsize = 4\nspecular = \"mirror\"\n");
    assert!(mirror.contains("ibl_specular_radiance_mirror"));
    assert!(!mirror.contains("specular_dominant_direction"));
    for (file, text) in harness::shader::SHIPPED {
        if file.contains("ibl_bake") || file.ends_with("sampling.wgsl") {
            for name in defined_functions(text) {
                assert!(!with_background.contains(&name), "{name} of {file}");
            }
        }
    }
}

fn skybox_at(w: u32, h: u32) -> Scene {
    at_size(shipped_scene("skybox.toml"), w, h)
}

#[test]
fn a_wrong_diffuse_term_fails_the_objects_and_a_wrong_skybox_the_background() {
    // Burley's diffuse without its 1/π: every pixel of the one dielectric (the metals have no
    // diffuse lobe) is off by a factor of π
    let program = mutated_library(
        "ibl.wgsl",
        "return e * (albedo * INV_PI);",
        "return e * albedo;",
    )
    .unwrap();
    let scene = skybox_at(48, 24);
    let plastic = scene.material_index("white plastic");
    let r = render(common::gpu(), &program.source, &scene, SAMPLES, &|_| {}).unwrap();
    let c = r.counts();
    let seen = r
        .pixels
        .iter()
        .flatten()
        .filter(|p| p.material == Some(plastic))
        .count();
    assert!(!r.passed());
    assert!(c.correctness_failures > seen / 2, "{c:?} of {seen}");
    assert_eq!(c.conformance_failures, 0, "{c:?}");
    for p in r.failing() {
        assert_eq!(p.material, Some(plastic), "({}, {})", p.x, p.y);
    }
    // the skybox from the first mip level, a box filter of the map: the background fails
    let program =
        mutated_library("ibl.wgsl", "direction, 0.0).rgb", "direction, 1.0).rgb").unwrap();
    let r = render(common::gpu(), &program.source, &scene, SAMPLES, &|_| {}).unwrap();
    let c = r.counts();
    assert!(c.correctness_failures > c.background / 2, "{c:?}");
    for p in r.failing() {
        assert!(p.background, "({}, {})", p.x, p.y);
    }
}

#[test]
fn hdr_flip_sees_a_diffuse_term_off_by_pi() {
    // the mutant of the test above: the white plastic π times too bright is plain to see, the
    // shipped library's remaining error (the SH, the lod) is not
    let scene = skybox_at(48, 24);
    let flip = |source: &Source| {
        let r = render(common::gpu(), source, &scene, SAMPLES, &|_| {}).unwrap();
        r.flip.expect("the courtyard has light").1
    };
    let shipped = flip(&Source::shipped());
    let program = mutated_library(
        "ibl.wgsl",
        "return e * (albedo * INV_PI);",
        "return e * albedo;",
    )
    .unwrap();
    let wrong = flip(&program.source);
    assert!(
        wrong.mean > 2.0 * shipped.mean && wrong.p99 > 0.5,
        "shipped {shipped:?}, wrong {wrong:?}"
    );
}

#[test]
fn the_furnace_truth_is_the_lobe_albedo_by_quadrature() {
    // A white metal (f0 = f90 = 1, so F = 1) in the white furnace reflects the specular lobe's
    // directional albedo E(⟨n·v⟩), which truth::albedo integrates by a tensor rule: the
    // truth's Monte Carlo over the map, at the G-buffer's own n and v, must agree with it. Per
    // sphere, the pooled difference is within 4 standard errors of the pooled estimate (the
    // CLT over hundreds of independent pixel estimates; a normal tail of 6e-5) plus the
    // quadrature's own error estimate.
    let r = rendered("furnace.toml", 64, 64);
    let mut per_sphere: std::collections::BTreeMap<u32, (f64, f64, f64, usize)> =
        Default::default();
    for p in r.pixels.iter().flatten().filter(|p| !p.background) {
        let x = &p.inputs;
        if x[12] != 1.0 {
            continue;
        }
        let unit = |i: usize| {
            let a = [x[i], x[i + 1], x[i + 2]].map(|c| c as f64);
            let l = (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt();
            a.map(|c| c / l)
        };
        let (n, v) = (unit(0), unit(3));
        let nov = (n[0] * v[0] + n[1] * v[1] + n[2] * v[2]).clamp(0.0, 1.0);
        let r = (x[13] as f64).clamp(MIN_PERCEPTUAL_ROUGHNESS, 1.0);
        let q = specular_albedo(r, nov, 32);
        let s = per_sphere.entry(x[13].to_bits()).or_default();
        s.0 += p.truth.radiance[0] - q.value;
        s.1 += p.truth.std_error[0].powi(2);
        s.2 += q.error;
        s.3 += 1;
    }
    assert_eq!(per_sphere.len(), 7, "the top row's seven roughnesses");
    for (r, (d, var, qe, n)) in per_sphere {
        let r = f32::from_bits(r);
        assert!(n > 10, "r = {r}: {n} pixels");
        assert!(
            d.abs() <= 4.0 * var.sqrt() + qe,
            "r = {r}: Σ(truth − albedo) = {d:.3e} over {n} pixels, σ {:.3e}",
            var.sqrt()
        );
    }
}

#[test]
fn energy_compensation_gives_a_white_metal_back_all_the_light() {
    // With F = 1 the compensated lobe reflects E (1 + (1 − E)/E) = 1 of a uniform sky, at every
    // roughness and view: the truth (Monte Carlo over the map, E by quadrature) must give 1 per
    // white-metal sphere, pooled within 4 standard errors (as above), and so must the GPU's split
    // sum, whose compensation reads E from the DFG table (its bilinear error is a few 1e-4 of E,
    // docs/FINDINGS.md, within the truth's pooled error here). Without compensation, the rough
    // metal loses over half of the light.
    let lost = |scene: &str| {
        let r = rendered(scene, 48, 48);
        assert!(r.passed(), "{scene}: {:?}", r.counts());
        let mut per_sphere: std::collections::BTreeMap<u32, (f64, f64, f64, usize)> =
            Default::default();
        for p in r.pixels.iter().flatten().filter(|p| !p.background) {
            if p.inputs[12] == 1.0 {
                let s = per_sphere.entry(p.inputs[13].to_bits()).or_default();
                s.0 += 1.0 - p.truth.radiance[0];
                s.1 += 1.0 - p.gpu[0] as f64;
                s.2 += p.truth.std_error[0].powi(2);
                s.3 += 1;
            }
        }
        assert_eq!(
            per_sphere.len(),
            7,
            "{scene}: the top row's seven roughnesses"
        );
        per_sphere
            .into_iter()
            .map(|(r, (truth, gpu, var, n))| (f32::from_bits(r), truth, gpu, var.sqrt(), n))
            .collect::<Vec<_>>()
    };
    for (r, truth, gpu, sigma, n) in lost("furnace_compensated.toml") {
        assert!(
            truth.abs() <= 4.0 * sigma && gpu.abs() <= 4.0 * sigma,
            "r = {r}: Σ(1 − truth) = {truth:.3e}, Σ(1 − GPU) = {gpu:.3e} over {n} pixels, σ {sigma:.3e}"
        );
    }
    let (_, truth, _, sigma, n) = *lost("furnace.toml").last().unwrap();
    assert!(
        truth / n as f64 > 0.5 && truth > 4.0 * sigma,
        "{truth} of {n}"
    );
}

#[test]
fn a_compensation_from_the_wrong_albedo_fails_the_metals() {
    // E = DFG1 alone (Fresnel's bias term forgotten): the metals' specular too bright
    let program =
        mutated_library("ibl.wgsl", "1.0 / (dfg1 + dfg2) - 1.0", "1.0 / dfg1 - 1.0").unwrap();
    let scene = at_size(shipped_scene("furnace_compensated.toml"), 32, 32);
    let r = render(common::gpu(), &program.source, &scene, SAMPLES, &|_| {}).unwrap();
    let c = r.counts();
    assert!(!r.passed());
    assert!(c.correctness_failures > c.pixels / 4, "{c:?}");
    assert_eq!(c.conformance_failures, 0, "{c:?}");
}

#[test]
fn a_bad_environment_table_names_its_line_and_column() {
    let base = "[camera]\nposition = [0.0, 0.0, 5.0]\ntarget = [0.0, 0.0, 0.0]\nsize = [8, 8]\n\n\
                [[material]]\nname = \"m\"\nbase_color = [1.0, 1.0, 1.0]\nroughness = 0.5\n\n\
                [[sphere]]\ncenter = [0.0, 0.0, 0.0]\nradius = 1.0\nmaterial = \"m\"\n\n\
                [environment]\n";
    for (table, what) in [
        ("map = \"nowhere.exr\"", "no file"),
        ("map = \"white\"\nsize = 48", "power of two"),
        ("map = \"white\"\nintensity = -1.0", "intensity"),
        ("map = \"white\"\nspecular = \"sideways\"", "sideways"),
        ("map = \"white\"\nblur = 2", "blur"),
    ] {
        let e = Scene::parse(Path::new("bad.toml"), &format!("{base}{table}\n"))
            .unwrap_err()
            .to_string();
        // the table's header, or the offending key's line
        assert!(
            ["bad.toml:16:", "bad.toml:17:", "bad.toml:18:"]
                .iter()
                .any(|at| e.starts_with(at)),
            "{e}"
        );
        assert!(e.contains(what), "{e}");
    }
    // a map that is not an environment: a file of the wrong shape names the file
    let dir = std::env::temp_dir().join(format!("pbrcheck-env-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let pfm = dir.join("square.pfm");
    let mut bytes = b"PF\n2 2\n-1.0\n".to_vec();
    bytes.extend(std::iter::repeat_n(0u8, 2 * 2 * 3 * 4));
    std::fs::write(&pfm, bytes).unwrap();
    let e = Scene::parse(
        &dir.join("scene.toml"),
        &format!("{base}map = \"square.pfm\"\n"),
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("scene.toml:16:") && e.contains("neither"), "{e}");
    std::fs::remove_dir_all(&dir).unwrap();
}
