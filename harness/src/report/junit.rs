//! junit.xml for CI: one test case per kernel, per bake check and per scene.

use super::html::SceneEntry;
use super::text::{escape, failed_verdicts};
use crate::bake::BakeCheck;
use crate::check::KernelStats;

pub fn junit(all: &[KernelStats], bakes: &[BakeCheck], scenes: &[SceneEntry]) -> String {
    let failures = all.iter().filter(|s| !s.pass()).count()
        + bakes.iter().filter(|b| !b.pass()).count()
        + scenes.iter().filter(|s| !s.passed).count();
    let mut x = format!(
        "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<testsuites>\n<testsuite name=\"pbrcheck\" tests=\"{}\" failures=\"{}\">\n",
        all.len() + bakes.len() + scenes.len(),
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
    for b in bakes {
        x.push_str(&format!(
            "  <testcase classname=\"pbrcheck.bake\" name=\"{} {} {}\">",
            escape(&b.function),
            escape(&b.environment),
            escape(&b.part)
        ));
        if !b.pass() {
            x.push_str(&format!(
                "<failure message=\"{} of {} values outside the bound, worst {:.2e} of it\"/>",
                b.outside, b.values, b.worst_ratio
            ));
        }
        x.push_str("</testcase>\n");
    }
    for sc in scenes {
        x.push_str(&format!(
            "  <testcase classname=\"pbrcheck.scene\" name=\"{}\">",
            escape(&sc.name)
        ));
        if let Some(why) = &sc.failure {
            x.push_str(&format!(
                "<failure message=\"{}\">{}</failure>",
                escape(&sc.line),
                escape(why)
            ));
        }
        x.push_str("</testcase>\n");
    }
    x.push_str("</testsuite>\n</testsuites>\n");
    x
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_failing_bake_is_a_failing_test_case() {
        let bake = |outside| BakeCheck {
            function: "prefiltered_radiance".into(),
            environment: "sunset".into(),
            part: "level 2".into(),
            values: 96,
            outside,
            worst_ratio: if outside > 0 { 3.5 } else { 0.5 },
            worst: ("texel (0, 0)".into(), 1.0, 1.1, 0.02),
            image: None,
        };
        let x = junit(&[], &[bake(0), bake(2)], &[]);
        assert!(x.contains("tests=\"2\" failures=\"1\""), "{x}");
        assert_eq!(x.matches("<failure").count(), 1);
        assert!(x.contains("2 of 96 values outside the bound"), "{x}");
    }
}
