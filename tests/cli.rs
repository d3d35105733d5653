//! The command line as a user meets it: exit codes, messages, files.

mod common;

use common::pbrcheck;
use std::process::Command;

fn tmp(name: &str, text: &str) -> String {
    let dir = std::env::temp_dir().join(format!("pbrcheck-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p.to_string_lossy().into()
}

#[test]
fn check_passes_and_writes_a_report() {
    let dir = std::env::temp_dir().join(format!("pbrcheck-report-{}", std::process::id()));
    let d = dir.to_string_lossy().to_string();
    let (code, out, err) = pbrcheck(&[
        "check",
        "--kernel",
        "D_GGX_Lagrange",
        "--cases",
        "5000",
        "--report",
        &d,
    ]);
    assert_eq!(code, 0, "{out}{err}");
    assert!(out.contains("D_GGX_Lagrange") && out.contains("PASS"));
    for f in [
        "index.html",
        "summary.json",
        "junit.xml",
        "worst-D_GGX_Lagrange.csv",
    ] {
        assert!(dir.join(f).exists(), "{f} missing");
    }
    let summary = std::fs::read_to_string(dir.join("summary.json")).unwrap();
    assert!(summary.contains("\"adapter\"") && summary.contains("\"pass\": true"));
    // as docs/summary.schema.json documents it; and the validator sees a summary that is not
    let json: serde_json::Value = serde_json::from_str(&summary).unwrap();
    common::schema::assert_valid(&json, "");
    let mut broken = json.clone();
    broken.as_object_mut().unwrap().remove("pass");
    broken["seed"] = "one".into();
    broken["kernels"][0]["cases"] = (-1).into();
    let root = common::schema::summary_schema();
    let found = common::schema::violations(&root, &root, &broken, "");
    assert_eq!(found.len(), 3, "{found:?}");
    // What the area lights' approximations and image based lighting cost, with their heat maps
    // (IBL: the mirror and the dominant direction for each environment), the lights' error
    // against cost, a plot per integral, and the prefiltered radiance's against its bake time.
    let index = std::fs::read_to_string(dir.join("index.html")).unwrap();
    let (light_plots, bake_plots) = (
        index.matches("ns per evaluation</text>").count(),
        index.matches("GPU ms per bake</text>").count(),
    );
    assert!(light_plots > 0 && bake_plots > 0);
    let cost_plots = light_plots + bake_plots;
    assert!(
        index.contains("What accuracy costs: area lights")
            && index.contains("What accuracy costs: image based lighting")
            && index.matches("<svg").count()
                == harness::study::lights::METHODS.len()
                    + 2 * harness::study::ibl::ENVIRONMENTS.len()
                    + cost_plots
    );
    // The worst case's CSV reproduces with eval.
    let csv = dir.join("worst-D_GGX_Lagrange.csv");
    let (code, out, _) = pbrcheck(&[
        "eval",
        "D_GGX_Lagrange",
        "--backend",
        "gpu",
        "--input",
        &csv.to_string_lossy(),
    ]);
    assert_eq!(code, 0);
    assert!(out.starts_with("NoH,NxH.x,NxH.y,NxH.z,a,out"));
}

#[test]
fn a_users_wrong_shader_fails_the_check_with_exit_1() {
    let wgsl = tmp(
        "mine.wgsl",
        "const PI: f32 = 3.14159265;\nfn D_GGX(NoH: f32, a: f32) -> f32 {\n    let a2 = a * a;\n    let f = (NoH * a2 - NoH) * NoH + 1.0;\n    return a2 / (f * f);\n}\n",
    );
    let dir = std::env::temp_dir().join(format!("pbrcheck-mine-{}", std::process::id()));
    let d = dir.to_string_lossy().to_string();
    let (code, out, err) = pbrcheck(&[
        "check", "--shader", &wgsl, "--cases", "2000", "--report", &d,
    ]);
    assert_eq!(code, 1, "{out}{err}");
    assert!(
        out.contains("D_GGX") && out.contains("FAIL") && out.contains("correctness"),
        "{out}"
    );
    // the report's reproduce command evaluates the user's file, not the shipped library, and a
    // case that fails several verdicts is listed once
    let index = std::fs::read_to_string(dir.join("index.html")).unwrap();
    assert!(
        index.contains(&format!("--input worst-D_GGX.csv --shader {wgsl}")),
        "{index}"
    );
    // the failing cases' rows, each naming the kernel's parameters
    let rows: Vec<&str> = index.split("<tr><td class=l>NoH = ").skip(1).collect();
    let mut unique = rows.clone();
    unique.sort();
    unique.dedup();
    assert!(
        !rows.is_empty() && unique.len() == rows.len(),
        "{} rows, {} unique",
        rows.len(),
        unique.len()
    );
    let junit = std::fs::read_to_string(dir.join("junit.xml")).unwrap();
    assert!(junit.contains("failures=\"1\""), "{junit}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_shader_that_does_not_parse_is_exit_2_with_its_location() {
    let wgsl = tmp(
        "broken.wgsl",
        "fn D_GGX(NoH: f32, a: f32) -> f32 {\n    return NoH * ;\n}\n",
    );
    let (code, _, err) = pbrcheck(&["check", "--shader", &wgsl]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("broken.wgsl:2:"), "{err}");
}

#[test]
fn a_wrong_signature_names_the_expected_one() {
    let wgsl = tmp(
        "sig.wgsl",
        "fn D_GGX(a: f32, NoH: f32) -> f32 {\n    return a * NoH;\n}\n",
    );
    let (code, _, err) = pbrcheck(&["check", "--shader", &wgsl, "--kernel", "D_GGX"]);
    assert_eq!(code, 2);
    assert!(err.contains("fn D_GGX(NoH: f32, a: f32) -> f32"), "{err}");
}

#[test]
fn eval_gives_gpu_cpu_and_reference_and_rejects_bad_rows() {
    let csv = tmp("in.csv", "a,NoH\n0.25,1.0\n0.5,0.7\n");
    let (code, out, err) = pbrcheck(&["eval", "D_GGX", "--backend", "cpu", "--input", &csv]);
    assert_eq!(code, 0, "{err}");
    let lines: Vec<&str> = out.lines().collect();
    assert_eq!(lines[0], "NoH,a,out,lo,hi");
    let cells: Vec<f64> = lines[1].split(',').map(|c| c.parse().unwrap()).collect();
    // D(1, α) = 1/(π α²): the envelope holds it and the f32 value.
    let exact = 1.0 / (std::f64::consts::PI * 0.25f64.powi(2));
    assert!(cells[3] <= exact && exact <= cells[4] && cells[3] <= cells[2] && cells[2] <= cells[4]);
    let (code, out, _) = pbrcheck(&["eval", "D_GGX", "--backend", "ref", "--input", &csv]);
    assert_eq!(code, 0);
    let r: f64 = out
        .lines()
        .nth(1)
        .unwrap()
        .split(',')
        .nth(2)
        .unwrap()
        .parse()
        .unwrap();
    assert!((r - exact).abs() < 1e-12 * exact);
    let bad = tmp("bad.csv", "NoH,a\n1.0,0.5\n0.3,oops\n");
    let (code, _, err) = pbrcheck(&["eval", "D_GGX", "--backend", "ref", "--input", &bad]);
    assert_eq!(code, 2);
    assert!(err.contains("bad.csv:3:") && err.contains("oops"), "{err}");
    let missing = tmp("missing.csv", "NoH\n1.0\n");
    let (code, _, err) = pbrcheck(&["eval", "D_GGX", "--backend", "ref", "--input", &missing]);
    assert_eq!(code, 2);
    assert!(err.contains("missing column \"a\""), "{err}");
}

#[test]
fn no_adapter_is_exit_3_with_the_install_command() {
    let out = Command::new(env!("CARGO_BIN_EXE_pbrcheck"))
        .args(["check", "--kernel", "D_GGX", "--cases", "10"])
        .env("VK_ICD_FILENAMES", "/nonexistent.json")
        .env("VK_DRIVER_FILES", "/nonexistent.json")
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(3), "{err}");
    assert!(err.contains("mesa-vulkan-drivers"), "{err}");
}

#[test]
fn bench_lights_measures_every_method_and_rejects_bad_sizes() {
    let dir = std::env::temp_dir().join(format!("pbrcheck-lights-{}", std::process::id()));
    let (code, out, err) = pbrcheck(&[
        "bench",
        "lights",
        "--cases",
        "20",
        "--samples",
        "256",
        "--heat",
        "2",
        "2",
        "--json",
        "--report",
        dir.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    let j: serde_json::Value = serde_json::from_str(&out).unwrap();
    let rows = j["lights"]["rows"].as_array().unwrap();
    // eleven approximations, the GPU's Monte Carlo at four sample counts for four shapes, and
    // the CPU's (MIS) at four sample counts for nine integrals
    assert_eq!(rows.len(), 11 + 4 * 4 + 9 * 4);
    assert!(rows.iter().all(|r| r["mean_rel_error"].as_f64().is_some()));
    assert_eq!(
        j["lights"]["heat_maps"].as_array().unwrap().len(),
        harness::study::lights::METHODS.len()
    );
    // one error-against-cost plot per integral the table measures, its front marked
    let page = std::fs::read_to_string(dir.join("lights.html")).unwrap();
    let integrals: std::collections::BTreeSet<String> = rows
        .iter()
        .map(|r| format!("{}{}", r["shape"], r["lobe"]))
        .collect();
    assert_eq!(
        page.matches("ns per evaluation</text>").count(),
        integrals.len()
    );
    assert!(
        page.contains("stroke=\"#c33\" stroke-width"),
        "no front drawn"
    );
    let (code, _, err) = pbrcheck(&["bench", "lights", "--samples", "1"]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("--samples"));
}

#[test]
fn bake_writes_exr_and_png_and_rejects_bad_input() {
    let dir = std::env::temp_dir().join(format!("pbrcheck-bake-{}", std::process::id()));
    let cache = dir.join("cache");
    let d = dir.join("out").to_string_lossy().to_string();
    let run = |args: &[&str]| {
        let out = Command::new(env!("CARGO_BIN_EXE_pbrcheck"))
            .args(args)
            .env("PBRCHECK_CACHE", &cache)
            .output()
            .unwrap();
        (
            out.status.code().unwrap_or(-1),
            String::from_utf8_lossy(&out.stderr).to_string(),
        )
    };
    let bake = [
        "bake",
        "sunset",
        "--size",
        "16",
        "--levels",
        "3",
        "--samples",
        "64",
        "--dfg-size",
        "16",
        "--out",
        &d,
    ];
    let (code, err) = run(&bake);
    assert_eq!(code, 0, "{err}");
    let out = std::path::Path::new(&d);
    for f in [
        "dfg.exr",
        "dfg.png",
        "sh9.json",
        "prefiltered-0.exr",
        "prefiltered-2.png",
        "skybox.exr",
        "skybox.png",
    ] {
        assert!(out.join(f).exists(), "{f} missing");
    }
    // the skybox view is 2:1, and its values are the environment's radiance (finite, ≥ 0)
    let sky = images::read(&out.join("skybox.exr")).unwrap();
    assert_eq!((sky.width, sky.height), (512, 256));
    assert!(sky.rgb.iter().flatten().all(|&x| x.is_finite() && x >= 0.0));
    // the DFG table reads back as EXR at its size, every texel an albedo share in [0, 1.031]:
    // Burley's renormalized albedo exceeds 1 at grazing views of rough surfaces, by 3.0% at
    // ⟨n·v⟩ = 0.001 and r = 1 (cpu_ref/tests/physics.rs), more than anywhere the table holds
    // (its first column is ⟨n·v⟩ = 1/16², where it is 1.026)
    let dfg = images::read(&out.join("dfg.exr")).unwrap();
    assert_eq!((dfg.width, dfg.height), (16, 16));
    assert!(dfg
        .rgb
        .iter()
        .flatten()
        .all(|&x| (0.0..=1.031).contains(&x)));
    // level 0 is the environment itself: 6 faces of 16 px side by side
    let level0 = images::read(&out.join("prefiltered-0.exr")).unwrap();
    assert_eq!((level0.width, level0.height), (96, 16));
    // the second run comes from the cache
    let (code, err) = run(&bake);
    assert_eq!(code, 0);
    assert!(err.contains("from the cache"), "{err}");
    // bad input: exit 2, naming the file and the problem
    let junk = tmp("junk.hdr", "not an image");
    let (code, err) = run(&["bake", &junk, "--out", &d]);
    assert_eq!(code, 2);
    assert!(
        err.contains("junk.hdr") && err.contains("unknown format"),
        "{err}"
    );
    // the default levels fit a small cube: its whole chain, 8 → 1 px
    let small = dir.join("small").to_string_lossy().to_string();
    let (code, err) = run(&[
        "bake",
        "sunset",
        "--size",
        "8",
        "--samples",
        "16",
        "--dfg-size",
        "8",
        "--out",
        &small,
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("4 prefiltered levels of 8 px"), "{err}");
    let (code, err) = run(&["bake", "sunset", "--size", "24", "--out", &d]);
    assert_eq!(code, 2);
    assert!(err.contains("--size 24"), "{err}");
}

#[test]
fn bench_ibl_measures_every_environment_and_method() {
    let (code, out, err) = pbrcheck(&[
        "bench",
        "ibl",
        "--size",
        "8",
        "--samples",
        "64",
        "--cases",
        "1",
        "--heat",
        "2",
        "2",
        "--json",
    ]);
    assert_eq!(code, 0, "{err}");
    let j: serde_json::Value = serde_json::from_str(&out).unwrap();
    let envs = harness::study::ibl::ENVIRONMENTS.len();
    // four methods per environment: the split sum on the mirror and the dominant direction, and
    // the SH diffuse for Lambert and Burley
    let rows = j["ibl"]["split_sum"].as_array().unwrap();
    assert_eq!(rows.len(), 4 * envs);
    assert!(rows.iter().all(|r| r["cases"].as_u64() == Some(4)));
    assert_eq!(j["ibl"]["heat_maps"].as_array().unwrap().len(), 2 * envs);
    // LD at four sample counts on two environments; the DFG table at five sizes, two axes
    assert_eq!(j["ibl"]["ld"].as_array().unwrap().len(), 8);
    assert_eq!(j["ibl"]["dfg"].as_array().unwrap().len(), 10);
    let (code, _, err) = pbrcheck(&["bench", "ibl", "--size", "12"]);
    assert_eq!(code, 2);
    assert!(err.contains("--size"), "{err}");
}

#[test]
fn mutate_scores_a_kernel_and_fails_below_the_score_asked_for() {
    let (code, out, err) = pbrcheck(&["mutate", "--kernel", "D_GGX", "--cases", "2000", "--json"]);
    assert_eq!(code, 0, "{out}{err}");
    let j: serde_json::Value = serde_json::from_str(&out).unwrap();
    let total = j["total"].as_u64().unwrap();
    assert!(total >= 10, "{j}");
    assert_eq!(
        j["killed"].as_u64().unwrap()
            + j["survivors"].as_u64().unwrap()
            + j["stillborn"].as_u64().unwrap(),
        total
    );
    assert_eq!(j["outcomes"].as_array().unwrap().len() as u64, total);
    // a branch no case reaches: its mutants survive, and a score of 1 is not met
    let shader = tmp(
        "dead_branch.wgsl",
        "const PI: f32 = 3.14159265358979;\nfn D_GGX(NoH: f32, a: f32) -> f32 {\n    \
         if (a > 2.0) { return 0.25 * a; }\n    let a2 = a * a;\n    \
         let f = (NoH * a2 - NoH) * NoH + 1.0;\n    return a2 / (PI * f * f);\n}\n",
    );
    let (code, out, err) = pbrcheck(&[
        "mutate",
        "--kernel",
        "D_GGX",
        "--cases",
        "2000",
        "--shader",
        &shader,
        "--min-score",
        "1",
    ]);
    assert_eq!(code, 1, "{out}{err}");
    assert!(
        out.contains("survived") && out.contains("dead_branch.wgsl:3:"),
        "{out}"
    );
    let (code, _, err) = pbrcheck(&["mutate", "--kernel", "D_GGX", "--min-score", "1.5"]);
    assert_eq!(code, 2, "{err}");
    let (code, _, err) = pbrcheck(&["mutate", "--kernel", "no_such_kernel"]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("no_such_kernel"), "{err}");
}
