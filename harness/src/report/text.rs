//! The report's words and numbers: the terminal's verdict table, and how values are written.

use crate::check::KernelStats;

pub fn fmt_ulp(x: f64) -> String {
    if x.is_infinite() {
        "inf".into()
    } else if x >= 100.0 {
        format!("{x:.0}")
    } else {
        format!("{x:.2}")
    }
}

pub fn fmt_width(x: f64) -> String {
    if x.is_infinite() {
        "inf".into()
    } else if x == 0.0 {
        "0".into()
    } else {
        format!("{x:.1e}")
    }
}

pub const HEADER: &str = "kernel                              cases  in domain  unjudged  conform  correct   stable  nonfin  indet   ulp max  ulp med  width max  width med  verdict";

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

pub fn failed_verdicts(v: &crate::check::Verdict) -> String {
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

pub fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}
