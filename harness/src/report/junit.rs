//! junit.xml for CI: one test case per kernel.

use super::text::{escape, failed_verdicts};
use crate::check::KernelStats;

pub fn junit(all: &[KernelStats]) -> String {
    let failures = all.iter().filter(|s| !s.pass()).count();
    let mut x = format!(
        "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<testsuites>\n<testsuite name=\"pbrcheck\" tests=\"{}\" failures=\"{}\">\n",
        all.len(),
        failures
    );
    for s in all {
        x.push_str(&format!(
            "  <testcase classname=\"pbrcheck.kernel\" name=\"{}\">",
            escape(&s.kernel)
        ));
        if !s.pass() {
            let why = s
                .worst
                .as_ref()
                .map(|w| format!("args {:?}: {}", w.args, failed_verdicts(&w.verdict)))
                .unwrap_or_else(|| "no cases ran".into());
            x.push_str(&format!(
                "<failure message=\"conformance {} and correctness {} of {} judged, stability {} of {} in domain\">{}</failure>",
                s.conformance,
                s.correctness,
                s.judged(),
                s.stability,
                s.in_domain,
                escape(&why)
            ));
        }
        x.push_str("</testcase>\n");
    }
    x.push_str("</testsuite>\n</testsuites>\n");
    x
}
