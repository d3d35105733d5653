//! The command line against what a CI feeds it: options out of range, closed pipes, reports that
//! cannot be written, odd CSV and WGSL. Each is a clear refusal (exit 2, naming the option, file
//! or line:column) or the right answer; never a panic.

mod common;

use common::pbrcheck;
use std::process::{Command, Stdio};

fn tmp(name: &str, text: &[u8]) -> String {
    let dir = std::env::temp_dir().join(format!("pbrcheck-hostile-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p.to_string_lossy().into()
}

#[test]
fn options_out_of_range_are_exit_2_naming_the_option() {
    let out = std::env::temp_dir().join("pbrcheck-hostile-never-written");
    let out = out.to_string_lossy();
    for (args, option) in [
        (
            vec!["bake", "sunset", "--size", "16384", "--out", &out],
            "--size",
        ),
        (
            vec!["bake", "sunset", "--dfg-size", "99999", "--out", &out],
            "--dfg-size",
        ),
        (
            vec!["bake", "sunset", "--samples", "0", "--out", &out],
            "--samples",
        ),
        (vec!["fit-ltc", "--size", "100000", "--out", &out], "--size"),
        (
            vec!["fit-ltc", "--samples", "1", "--out", &out],
            "--samples",
        ),
        (vec!["fit-ltc", "--r-min", "0", "--out", &out], "--r-min"),
        (vec!["fit-ltc", "--r-min", "NaN", "--out", &out], "--r-min"),
        (vec!["bench", "throughput", "--cases", "0"], "--cases"),
        (
            vec!["bench", "throughput", "--cases", "99999999999999999999"],
            "--cases",
        ),
        (vec!["bench", "lights", "--heat", "0", "4"], "--heat"),
        (vec!["bench", "lights", "--heat", "4", "100000"], "--heat"),
        (vec!["bench", "ibl", "--size", "4096"], "--size"),
        (vec!["bench", "ibl", "--cases", "0"], "--cases"),
        (vec!["check", "--cases", "2000000000"], "--cases"),
    ] {
        let (code, _, err) = pbrcheck(&args);
        assert_eq!(code, 2, "{args:?}: {err}");
        assert!(
            err.contains(option) && !err.contains("panicked"),
            "{args:?}: {err}"
        );
    }
    assert!(!std::path::Path::new(&*out).exists());
}

#[test]
fn a_closed_standard_output_is_not_a_crash_and_loses_no_report() {
    // the reader is gone before pbrcheck prints: `pbrcheck kernels | head -0`
    let mut child = Command::new(env!("CARGO_BIN_EXE_pbrcheck"))
        .arg("kernels")
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take());
    let out = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(0), "{err}");
    assert!(!err.contains("panicked"), "{err}");
    // `pbrcheck check --report DIR | true`: the table goes nowhere, the report is written
    let dir = std::env::temp_dir().join(format!("pbrcheck-hostile-report-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let mut child = Command::new(env!("CARGO_BIN_EXE_pbrcheck"))
        .args(["check", "--kernel", "D_GGX", "--cases", "500", "--no-bakes"])
        .args(["--no-lights-cost", "--no-ibl-cost", "--report"])
        .arg(&dir)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take());
    let out = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(0), "{err}");
    assert!(dir.join("index.html").exists() && dir.join("summary.json").exists());
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_report_that_cannot_be_written_is_refused_before_the_work() {
    // a file where the folder should be; with no GPU to be had, so that exit 2 (not 3, and not
    // 1 after the work) shows the refusal came first
    let file = tmp("not-a-folder", b"x");
    let out = Command::new(env!("CARGO_BIN_EXE_pbrcheck"))
        .args([
            "check", "--kernel", "D_GGX", "--cases", "10", "--report", &file,
        ])
        .env("VK_ICD_FILENAMES", "/nonexistent.json")
        .env("VK_DRIVER_FILES", "/nonexistent.json")
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("not-a-folder"), "{err}");
    assert_eq!(std::fs::read(&file).unwrap(), b"x");
    // a folder of the user's own files (`--report .` in a project) is never replaced
    let project = std::path::Path::new(&file).with_file_name("a-project");
    std::fs::create_dir_all(&project).unwrap();
    std::fs::write(project.join("Cargo.toml"), b"[package]").unwrap();
    let (code, _, err) = pbrcheck(&[
        "check",
        "--kernel",
        "D_GGX",
        "--cases",
        "10",
        "--report",
        &project.to_string_lossy(),
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("Cargo.toml"), "{err}");
    assert_eq!(std::fs::read_dir(&project).unwrap().count(), 1);
}

#[test]
fn csv_inputs_that_are_not_what_they_say_are_refused_at_their_line_and_column() {
    for (name, text, want) in [
        (
            "twice.csv",
            "NoH,a,a\n1,0.5,0.5\n",
            "twice.csv:1:7: column \"a\" named twice",
        ),
        (
            "huge.csv",
            "NoH,a\n1, 1e39\n",
            "huge.csv:2:4: column a: 1e39 is outside f32's range",
        ),
        (
            "tiny.csv",
            "NoH,a\n1e-50,0.5\n",
            "tiny.csv:2:1: column NoH: 1e-50 is outside",
        ),
    ] {
        let csv = tmp(name, text.as_bytes());
        let (code, _, err) = pbrcheck(&["eval", "D_GGX", "--backend", "ref", "--input", &csv]);
        assert_eq!(code, 2, "{err}");
        assert!(err.contains(want), "{want} not in {err}");
    }
    // written infinities and zeros are what they say
    let csv = tmp("inf.csv", b"NoH,a\n0,inf\n");
    let (code, _, err) = pbrcheck(&["eval", "D_GGX", "--backend", "ref", "--input", &csv]);
    assert_eq!(code, 0, "{err}");
}

/// `eval --backend cpu` of D_GGX from `wgsl` at (NoH, a): its f32 value and envelope.
fn eval_cpu(wgsl: &str, rows: &str) -> Result<Vec<[f64; 3]>, String> {
    let csv = tmp("rows.csv", format!("NoH,a\n{rows}").as_bytes());
    let (code, out, err) = pbrcheck(&[
        "eval",
        "D_GGX",
        "--backend",
        "cpu",
        "--shader",
        wgsl,
        "--input",
        &csv,
    ]);
    if code != 0 {
        return Err(format!("exit {code}: {err}"));
    }
    Ok(out
        .lines()
        .skip(1)
        .map(|l| {
            let c: Vec<f64> = l.split(',').map(|c| c.parse().unwrap()).collect();
            [c[2], c[3], c[4]]
        })
        .collect())
}

#[test]
fn valid_wgsl_in_unusual_forms_is_read_right_or_refused_with_its_place() {
    let ggx = |body: &str| {
        format!(
            "const PI: f32 = 3.14159265358979;\n{body}\nfn D_GGX(NoH: f32, a: f32) -> f32 {{\n{}\n    let f = (NoH * a2 - NoH) * NoH + 1.0;\n    return a2 / (PI * f * f);\n}}\n",
            "    var a2: f32;\n    square_into(a, &a2);"
        )
    };
    let exact = |noh: f64, a: f64| {
        let a2 = a * a;
        let f = (noh * a2 - noh) * noh + 1.0;
        a2 / (std::f64::consts::PI * f * f)
    };
    let rows = "0.9,0.3\n1.0,0.5\n0.2,0.8\n";
    let points = [(0.9f32, 0.3f32), (1.0, 0.5), (0.2, 0.8)];
    // a helper that writes through a `ptr<function, f32>` and has no variable of its own
    let ptr = tmp(
        "ptr.wgsl",
        ggx("fn square_into(x: f32, out: ptr<function, f32>) {\n    *out = x * x;\n}").as_bytes(),
    );
    // the same file as an editor on Windows saves it, with a byte order mark
    let mut bom = vec![0xef, 0xbb, 0xbf];
    bom.extend(std::fs::read(&ptr).unwrap());
    let bom = tmp("bom.wgsl", &bom);
    for file in [&ptr, &bom] {
        let got = eval_cpu(file, rows).unwrap();
        for (&(noh, a), [value, lo, hi]) in points.iter().zip(&got) {
            let want = exact(noh as f64, a as f64);
            assert!(
                lo <= &want && &want <= hi,
                "{file}: {want} outside [{lo}, {hi}]"
            );
            assert!(
                lo <= value && value <= hi,
                "{file}: {value} outside [{lo}, {hi}]"
            );
        }
    }
    // a 20 000-term sum, on the CPU and on the GPU: the value, not a stack overflow
    let terms = vec!["a"; 20_000].join(" + ");
    let sum = tmp(
        "sum.wgsl",
        format!(
            "const PI: f32 = 3.14159265358979;\nfn D_GGX(NoH: f32, a: f32) -> f32 {{\n    let a2 = a * a + 0.0 * ({terms});\n    let f = (NoH * a2 - NoH) * NoH + 1.0;\n    return a2 / (PI * f * f);\n}}\n"
        )
        .as_bytes(),
    );
    let got = eval_cpu(&sum, rows).unwrap();
    for (&(noh, a), [value, lo, hi]) in points.iter().zip(&got) {
        let want = exact(noh as f64, a as f64);
        assert!(
            lo <= &want && &want <= hi && lo <= value && value <= hi,
            "{want} {value}"
        );
    }
    let csv = tmp("sum.csv", format!("NoH,a\n{rows}").as_bytes());
    let (code, out, err) = pbrcheck(&[
        "eval",
        "D_GGX",
        "--backend",
        "gpu",
        "--shader",
        &sum,
        "--input",
        &csv,
    ]);
    assert_eq!(code, 0, "{err}");
    assert_eq!(out.lines().count(), 4, "{out}");
    // a matrix product: refused with the place, not a panic
    let mat = tmp(
        "mat.wgsl",
        b"const PI: f32 = 3.14159265358979;\nfn D_GGX(NoH: f32, a: f32) -> f32 {\n    let m = mat2x2<f32>(vec2<f32>(1.0, 0.0), vec2<f32>(0.0, 1.0));\n    let v = m * vec2<f32>(a, 0.0);\n    let a2 = v.x * v.x;\n    let f = (NoH * a2 - NoH) * NoH + 1.0;\n    return a2 / (PI * f * f);\n}\n",
    );
    let err = eval_cpu(&mat, rows).unwrap_err();
    assert!(
        err.starts_with("exit 2") && err.contains("mat.wgsl:3:"),
        "{err}"
    );
    assert!(err.contains("matrices"), "{err}");
}

/// PBRCHECK_ISA names an instruction set or is refused before any work; a narrower one is used
/// (the bench's JSON names the path its loops ran on).
#[test]
fn the_instruction_set_variable_is_checked_and_obeyed() {
    let run = |value: &str, args: &[&str]| {
        Command::new(env!("CARGO_BIN_EXE_pbrcheck"))
            .args(args)
            .env("PBRCHECK_ISA", value)
            .output()
            .unwrap()
    };
    let out = run("avx3", &["kernels"]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("PBRCHECK_ISA") && err.contains("avx2"),
        "{err}"
    );
    assert!(out.stdout.is_empty());
    let out = run(
        "baseline",
        &[
            "bench",
            "throughput",
            "--cases",
            "256",
            "--repeat",
            "1",
            "--json",
        ],
    );
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let j: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(j["instruction_set"], "baseline");
}
