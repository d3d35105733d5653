//! Reports: the terminal table, index.html, summary.json and junit.xml.

mod html;
mod junit;
pub mod plot;

use crate::gpu::AdapterReport;
use crate::verdict::KernelStats;
use std::path::Path;

pub use html::{escape, ibl_page, lights_page};

/// Write `contents` to `dir/name` through a temporary file and a rename, so an interrupted run
/// never leaves half a file.
pub fn write_atomic(dir: &Path, name: &str, contents: &[u8]) -> std::io::Result<()> {
    std::fs::create_dir_all(dir)?;
    let tmp = dir.join(format!(".{name}.tmp-{}", std::process::id()));
    std::fs::write(&tmp, contents)?;
    std::fs::rename(&tmp, dir.join(name))
}

fn fmt_ulp(x: f64) -> String {
    if x.is_infinite() {
        "inf".into()
    } else if x >= 100.0 {
        format!("{x:.0}")
    } else {
        format!("{x:.2}")
    }
}

fn fmt_width(x: f64) -> String {
    if x.is_infinite() {
        "inf".into()
    } else if x == 0.0 {
        "0".into()
    } else {
        format!("{x:.1e}")
    }
}

const HEADER: &str = "kernel                              cases  in domain  unjudged  conform  correct   stable  nonfin  indet   ulp max  ulp med  width max  width med  verdict";

/// One kernel's row: conformance and correctness count over the judged cases (all but
/// `unjudged`), stability over the cases in the documented domain.
pub fn table_row(s: &KernelStats) -> String {
    format!(
        "{:<34} {:>9} {:>10} {:>9} {:>8} {:>8} {:>8} {:>7} {:>6} {:>9} {:>8} {:>10} {:>10}  {}",
        s.kernel,
        s.cases,
        s.in_domain,
        s.unjudged,
        s.conformance,
        s.correctness,
        s.stability,
        s.nonfinite,
        s.indeterminate,
        fmt_ulp(s.ulp_max),
        fmt_ulp(s.ulp_median),
        fmt_width(s.width_max),
        fmt_width(s.width_median),
        if s.pass() { "PASS" } else { "FAIL" }
    )
}

/// The verdict table, one row per kernel, then each failing kernel's worst case.
pub fn table(all: &[KernelStats]) -> String {
    let mut out = String::from(HEADER);
    out.push('\n');
    for s in all {
        out.push_str(&table_row(s));
        out.push('\n');
    }
    for s in all {
        if let Some(a) = &s.approximation {
            out.push_str(&format!(
                "{}: approximates {}; relative error max {:.2e}, p95 {:.2e}, median {:.2e}\n",
                s.kernel, a.exact, a.rel_error_max, a.rel_error_p95, a.rel_error_median
            ));
        }
    }
    for s in all.iter().filter(|s| !s.pass()) {
        if let Some(w) = &s.worst {
            out.push_str(&format!(
                "{} worst case: args {:?} gpu {:?} envelope {:?} shader math {:?} reference {:?} ({})\n",
                s.kernel,
                w.args,
                w.gpu,
                w.envelope,
                w.math,
                w.reference,
                failed_verdicts(&w.verdict)
            ));
        }
    }
    out
}

pub fn failed_verdicts(v: &crate::verdict::Verdict) -> String {
    let mut f = Vec::new();
    if !v.conformance {
        f.push("conformance");
    }
    if !v.correctness {
        f.push("correctness");
    }
    if !v.stability {
        f.push(if v.indeterminate {
            "stability: indeterminate envelope"
        } else {
            "stability: envelope wider than budget"
        });
    }
    if f.is_empty() {
        "passes".into()
    } else {
        format!("fails {}", f.join(", "))
    }
}

/// What a check report shows beside the kernels: the bakes checked GPU against CPU, and what the
/// approximations' accuracy costs.
#[derive(Default)]
pub struct Extras<'a> {
    pub bakes: &'a [crate::bake::BakeCheck],
    pub lights: Option<&'a crate::approximation::LightsCost>,
    pub ibl: Option<&'a crate::ibl_cost::IblCost>,
}

/// index.html, summary.json, junit.xml and one CSV per kernel with its worst case (the input of
/// the `pbrcheck eval` command that reproduces it).
pub fn write_check_report(
    dir: &Path,
    all: &[KernelStats],
    adapter: &AdapterReport,
    command: &str,
    seed: u64,
    extras: &Extras,
) -> std::io::Result<()> {
    let kernels = crate::kernel::registry();
    for s in all {
        let kernel = kernels
            .iter()
            .find(|k| k.name == s.kernel && k.in_stride() > 0);
        if let (Some(w), Some(k)) = (&s.worst, kernel) {
            let mut csv = k.param_columns().join(",");
            csv.push('\n');
            let vals: Vec<String> = w.args.iter().map(|x| format!("{x:e}")).collect();
            csv.push_str(&vals.join(","));
            csv.push('\n');
            write_atomic(dir, &format!("worst-{}.csv", s.kernel), csv.as_bytes())?;
        }
    }
    let summary = serde_json::json!({
        "tool": "pbrcheck",
        "version": env!("CARGO_PKG_VERSION"),
        "command": command,
        "seed": seed,
        "adapter": adapter,
        "pass": all.iter().all(|s| s.pass()) && extras.bakes.iter().all(|b| b.pass()),
        "kernels": all,
        "bakes": extras.bakes,
        "lights": extras.lights,
        "ibl": extras.ibl,
    });
    write_atomic(
        dir,
        "summary.json",
        serde_json::to_string_pretty(&summary).unwrap().as_bytes(),
    )?;
    write_atomic(dir, "junit.xml", junit::junit(all).as_bytes())?;
    write_atomic(
        dir,
        "index.html",
        html::check_page(all, adapter, command, extras).as_bytes(),
    )
}
