//! index.html: opens with no server and no network (inline CSS, no scripts from elsewhere).

use super::plot::{heat_map_svg, pareto_svg, CostPoint};
use super::text::{escape, failed_verdicts, fmt_ulp, fmt_width};
use crate::bake::BakeCheck;
use crate::check::KernelStats;
use crate::gpu::AdapterReport;
use crate::study::ibl::IblCost;
use crate::study::lights_cost::LightsCost;

/// What a check report shows beside the kernels: the bakes checked GPU against CPU, and what the
/// approximations' accuracy costs.
#[derive(Default)]
pub struct Extras<'a> {
    /// The `--shader` flags of the program checked (`Source::shader_flags`).
    pub shader_flags: &'a str,
    pub bakes: &'a [BakeCheck],
    pub lights: Option<&'a LightsCost>,
    pub ibl: Option<&'a IblCost>,
    pub scenes: &'a [SceneEntry],
}

/// A scene rendered by the check: what the report's summary, junit.xml and index.html say of
/// it. Its own folder (scene::output) is scenes/`folder`/ in the report.
pub struct SceneEntry {
    pub name: String,
    pub folder: String,
    pub passed: bool,
    /// One line: size, effects, the verdicts' counts.
    pub line: String,
    /// Why it failed and the command that reproduces its worst pixel.
    pub failure: Option<String>,
    /// The scene's summary.json.
    pub summary: serde_json::Value,
}

const STYLE: &str = "body{font:14px/1.4 system-ui,sans-serif;margin:2em;max-width:1200px}\
table{border-collapse:collapse;margin:1em 0}td,th{border:1px solid #ccc;padding:3px 8px;text-align:right}\
th{background:#f3f3f3}td.l,th.l{text-align:left}.pass{color:#060;font-weight:bold}.fail{color:#b00;font-weight:bold}\
code,pre{background:#f6f6f6;padding:1px 4px}pre{padding:8px;overflow-x:auto}.bar{display:inline-block;height:10px;background:#69c}";

/// A domain's description, its derivation folded behind its first clause when it runs long:
/// the condition is what a reader scans for, the reason is there when they want it.
pub fn folded(text: &str) -> String {
    match text.split_once(": ") {
        Some((head, tail)) if text.chars().count() > 100 => format!(
            "<details><summary>{}</summary>{}</details>",
            escape(head),
            escape(tail)
        ),
        _ => escape(text),
    }
}

fn pct(a: u64, n: u64) -> String {
    if n == 0 {
        "–".into()
    } else if a == n {
        format!("{a}")
    } else {
        format!("<span class=fail>{a}</span>")
    }
}

pub fn check_page(
    all: &[KernelStats],
    adapter: &AdapterReport,
    command: &str,
    extras: &Extras,
) -> String {
    let pass = all.iter().all(|s| s.pass())
        && extras.bakes.iter().all(|b| b.pass())
        && extras.scenes.iter().all(|s| s.passed);
    let mut h = format!(
        "<!doctype html><html><head><meta charset=utf-8><title>pbrcheck report</title><style>{STYLE}</style></head><body>\
<h1>pbrcheck: {}</h1>\
<p>Adapter <b>{}</b> ({}, driver {} {}), wgpu {}, naga {}. Command: <code>{}</code></p>",
        if pass { "<span class=pass>all checks pass</span>" } else { "<span class=fail>checks fail</span>" },
        escape(&adapter.name),
        escape(&adapter.device_type),
        escape(&adapter.driver),
        escape(&adapter.driver_info),
        adapter.wgpu,
        adapter.naga,
        escape(command)
    );
    h.push_str(
        "<p>Per case: <b>conformance</b>, the GPU value is finite and inside the f32 envelope that \
WGSL's accuracy rules allow for this exact shader; <b>correctness</b>, the shader's mathematics (a tight \
f64 interval of its IR) overlaps the independent reference's; <b>stability</b>, the envelope is \
determinate and its relative width within the kernel's budget (2<sup>−11</sup>: one f16 step); \
<b>accuracy</b>, the GPU's distance in f32 ULPs from the reference's f64 value. Stability is judged \
inside each kernel's documented domain; conformance and correctness everywhere the kernel is defined, \
except cases outside the domain whose envelope or intervals are indeterminate (<i>unjudged</i>, counted \
apart, never as passes).</p>",
    );
    h.push_str("<table><tr><th class=l>kernel</th><th>cases</th><th>in domain</th><th>unjudged</th><th>conformance</th><th>correctness</th><th>stability</th><th>NaN/Inf</th><th>indeterminate</th><th>ULP max</th><th>ULP median</th><th>width max</th><th>width median</th><th class=l>verdict</th></tr>");
    for s in all {
        h.push_str(&format!(
            "<tr><td class=l><a href=\"#{k}\">{k}</a></td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td class=l>{}</td></tr>",
            s.cases,
            s.in_domain,
            s.unjudged,
            pct(s.conformance, s.judged()),
            pct(s.correctness, s.judged()),
            pct(s.stability, s.in_domain),
            s.nonfinite,
            s.indeterminate,
            unbounded(s.ulp_max, fmt_ulp),
            unbounded(s.ulp_median, fmt_ulp),
            unbounded(s.width_max, fmt_width),
            unbounded(s.width_median, fmt_width),
            if s.pass() { "<span class=pass>PASS</span>" } else { "<span class=fail>FAIL</span>" },
            k = escape(&s.kernel),
        ));
    }
    h.push_str("</table>");
    let infinite = |s: &KernelStats| {
        [s.ulp_max, s.ulp_median, s.width_max, s.width_median]
            .iter()
            .any(|x| x.is_infinite())
    };
    if all.iter().any(infinite) {
        h.push_str(
            "<p>∞ in the ULP and width columns: some case had no finite value or its \
envelope no bound (the NaN/Inf and indeterminate columns count them); such cases fail a verdict \
only where they are judged, inside the documented domain.</p>",
        );
    }
    if !extras.scenes.is_empty() {
        h.push_str(
            "<h2>Scenes</h2><p>Each scene rendered on the GPU, by the CPU reference (every \
pixel judged like a kernel's case) and by the Monte Carlo truth; each links to its own page.</p>",
        );
        for sc in extras.scenes {
            h.push_str(&format!(
                "<h3><a href=\"scenes/{f}/index.html\">{n}</a>: {v}</h3><p>{line}</p><p>\
<a href=\"scenes/{f}/index.html\"><img src=\"scenes/{f}/gpu.png\" alt=\"GPU\" height=128> \
<img src=\"scenes/{f}/truth.png\" alt=\"truth\" height=128> \
<img src=\"scenes/{f}/verdicts.png\" alt=\"verdicts\" height=128></a></p>",
                f = escape(&sc.folder),
                n = escape(&sc.name),
                v = if sc.passed {
                    "<span class=pass>PASS</span>"
                } else {
                    "<span class=fail>FAIL</span>"
                },
                line = escape(&sc.line),
            ));
        }
    }
    let approx: Vec<&KernelStats> = all.iter().filter(|s| s.approximation.is_some()).collect();
    if !approx.is_empty() {
        h.push_str("<h2>What approximations cost</h2><table><tr><th class=l>approximation</th><th class=l>of</th><th>rel. error max</th><th>p95</th><th>median</th></tr>");
        for s in approx {
            let a = s.approximation.as_ref().unwrap();
            h.push_str(&format!(
                "<tr><td class=l>{}</td><td class=l>{}</td><td>{:.2e}</td><td>{:.2e}</td><td>{:.2e}</td></tr>",
                escape(&s.kernel),
                escape(&a.exact),
                a.rel_error_max,
                a.rel_error_p95,
                a.rel_error_median
            ));
        }
        h.push_str("</table>");
    }
    for s in all {
        h.push_str(&format!(
            "<h2 id=\"{k}\">{k}</h2><p><code>{}</code></p><div>Documented domain: {}</div><p>Budget: relative envelope width ≤ {:.1e}.</p>",
            escape(&s.signature),
            folded(&s.domain),
            s.budget,
            k = escape(&s.kernel)
        ));
        let columns = crate::kernel::find(&s.kernel).map(|k| k.param_columns());
        let args = |a: &[f32]| match &columns {
            Some(c) if c.len() == a.len() => c
                .iter()
                .zip(a)
                .map(|(n, x)| format!("{} = {}", escape(n), number(*x as f64)))
                .collect::<Vec<_>>()
                .join(", "),
            _ => numbers(a),
        };
        if let Some(w) = &s.worst {
            let what = if !w.verdict.judged {
                "outside the documented domain, where WGSL gives this envelope no bound: not \
                 judged, counted as unjudged"
                    .to_string()
            } else if w.verdict.pass() {
                "every verdict passes".to_string()
            } else {
                format!("fails {}", failed_verdicts(&w.verdict))
            };
            h.push_str(&format!(
                "<p><b>Worst case</b> ({what}): {}.</p><table><tr><th class=l></th><th class=l>per \
                 channel</th></tr><tr><td class=l>GPU</td><td class=l>{}</td></tr>\
                 <tr><td class=l>envelope</td><td class=l>{}</td></tr>\
                 <tr><td class=l>shader mathematics</td><td class=l>{}</td></tr>\
                 <tr><td class=l>reference</td><td class=l>{}</td></tr></table>\
                 <p>Reproduce: <code>pbrcheck eval {k} --backend gpu --input worst-{k}.csv{flags}</code> (and <code>--backend cpu</code> for the envelope, <code>--backend ref</code> for the reference).</p>",
                args(&w.args),
                numbers(&w.gpu),
                ranges(&w.envelope),
                ranges(&w.math),
                ranges(&w.reference),
                k = escape(&s.kernel),
                flags = escape(extras.shader_flags),
            ));
        }
        if !s.failures.is_empty() {
            h.push_str("<table><tr><th class=l>failing case</th><th class=l>GPU</th><th class=l>envelope</th><th class=l>verdicts</th></tr>");
            // a case that fails several verdicts is kept once for each: shown once
            let mut shown: Vec<&[f32]> = Vec::new();
            for f in &s.failures {
                if shown.contains(&f.args.as_slice()) {
                    continue;
                }
                shown.push(&f.args);
                h.push_str(&format!(
                    "<tr><td class=l>{}</td><td class=l>{}</td><td class=l>{}</td><td class=l>{}</td></tr>",
                    args(&f.args),
                    numbers(&f.gpu),
                    ranges(&f.envelope),
                    failed_verdicts(&f.verdict)
                ));
            }
            h.push_str("</table>");
        }
    }
    if !extras.bakes.is_empty() {
        h.push_str(&bakes_section(extras.bakes));
    }
    if let Some(l) = extras.lights {
        h.push_str(&lights_section(l));
    }
    if let Some(c) = extras.ibl {
        h.push_str(&ibl_section(c));
    }
    h.push_str("</body></html>\n");
    h
}

/// What accuracy costs for area lights: the table, the distributions, the heat maps.
pub fn lights_section(l: &LightsCost) -> String {
    let mut h = String::from(
        "<h2 id=lights>What accuracy costs: area lights</h2><p>Each approximation's relative error \
against the Monte Carlo ground truth of the integral it stands for (evaluated by its f64 twin on the \
kernel's own f32 arguments), and Monte Carlo itself at a few samples; the cost of one evaluation, the \
kernels on the GPU (resident buffers, wrapper load and store included) and Monte Carlo on one CPU \
thread. Errors are relative and count only beyond twice the ground truth's standard error (a \
difference inside that is noise); <i>truth SE</i> is the truth's median relative standard error. <i>dark</i> cases (true value below 10<sup>−6</sup> πL) have no relative \
error and are left out.</p>",
    );
    h.push_str("<table><tr><th class=l>shape</th><th class=l>integral</th><th class=l>method</th><th>mean rel. error</th><th>median</th><th>p95</th><th>truth SE</th><th>dark</th><th>GPU ns/eval</th><th>CPU ns/eval</th></tr>");
    for r in &l.rows {
        let e = &r.error;
        let ns = |x: Option<f64>| x.map(|v| format!("{v:.1}")).unwrap_or_else(|| "–".into());
        h.push_str(&format!(
            "<tr><td class=l>{:?}</td><td class=l>{:?}</td><td class=l>{}{}</td><td>{:.2e}</td><td>{:.2e}</td><td>{:.2e}</td><td>{:.1e}</td><td>{}</td><td>{}</td><td>{}</td></tr>",
            e.shape,
            e.lobe,
            escape(&e.label),
            if e.kernel.is_empty() { String::new() } else { format!(" <code>{}</code>", escape(&e.kernel)) },
            e.mean_rel_error,
            e.median_rel_error,
            e.p95_rel_error,
            e.truth_rel_std_error,
            e.dark,
            ns(r.gpu_ns),
            ns(r.cpu_ns),
        ));
    }
    h.push_str(&format!(
        "</table><p>{} cases per shape; truth at {} samples (multiple importance sampling). GPU floor \
(wrapper I/O and dispatch, <code>f0_from_reflectance</code>): {:.1} ns per evaluation.</p><ul>",
        l.cases_per_shape, l.truth_samples, l.gpu_floor_ns
    ));
    for (s, d) in &l.distributions {
        h.push_str(&format!("<li><b>{s:?}</b>: {}</li>", escape(d)));
    }
    h.push_str(&format!(
        "</ul><p>Error against cost per integral: the Pareto front (red, joined) holds the \
methods nothing beats at their cost. Hollow points are Monte Carlo on one CPU thread, a front of \
their own (dashed): CPU and GPU nanoseconds do not compare.</p><div>{}</div>",
        cost_plots(&l.rows)
    ));
    h.push_str("<p>Heat maps: the specular map is on the mirror direction (view and light centre at 0.6 rad, opposite), the illuminance maps with the view at 0.6 rad and a tilt of 0.5 rad; grey cells are dark.</p>");
    for m in &l.heat_maps {
        h.push_str("<div>");
        h.push_str(&heat_map_svg(m));
        h.push_str("</div>");
    }
    h
}

/// One error-against-cost plot per (shape, integral) of the lights' table.
fn cost_plots(rows: &[crate::study::lights_cost::CostRow]) -> String {
    let mut groups: Vec<(String, Vec<CostPoint>)> = vec![];
    for r in rows {
        let e = &r.error;
        let key = format!("{:?}, {:?}", e.shape, e.lobe);
        let Some((ns, cpu)) = r.gpu_ns.map(|n| (n, false)).or(r.cpu_ns.map(|n| (n, true))) else {
            continue;
        };
        let point = CostPoint {
            label: e.label.clone(),
            cost: ns,
            error: e.mean_rel_error,
            cpu,
        };
        match groups.iter_mut().find(|(k, _)| *k == key) {
            Some((_, v)) => v.push(point),
            None => groups.push((key, vec![point])),
        }
    }
    groups
        .iter()
        .map(|(k, v)| pareto_svg(k, "ns per evaluation", v))
        .collect::<Vec<_>>()
        .join("")
}

/// A page of its own for `pbrcheck bench lights --report`.
pub fn lights_page(l: &LightsCost, adapter: &AdapterReport, command: &str) -> String {
    format!(
        "<!doctype html><html><head><meta charset=utf-8><title>pbrcheck: lights</title><style>{STYLE}</style></head><body>\
<h1>pbrcheck: what area lights cost</h1><p>Adapter <b>{}</b> ({}). Command: <code>{}</code></p>{}</body></html>\n",
        escape(&adapter.name),
        escape(&adapter.driver_info),
        escape(command),
        lights_section(l)
    )
}

/// What accuracy costs for image based lighting: the tables and the heat maps.
pub fn ibl_section(c: &IblCost) -> String {
    let s = &c.settings;
    let mut h = format!(
        "<h2 id=ibl>What accuracy costs: image based lighting</h2><p>The split sum (prefiltered \
radiance times the DFG table, both baked on the GPU) and the SH irradiance, evaluated in f64 on the \
baked textures as a shader fetches them, against the environment's Monte Carlo ground truth at {} \
samples (MIS: the environment by luminance, the BRDF by GGX visible normals). A white metal \
(f0 = f90 = 1); relative error of the luminance, counted only beyond twice the truth's standard \
error; normals uniform on the sphere, {} cases in each of {} × {} cells over roughness × ⟨n·v⟩. \
Faces of {} px, {} prefiltered levels at {} samples, the DFG table {}² at {} samples.</p>",
        s.truth_samples, s.cases_per_cell, s.cells.0, s.cells.1, s.face_width, s.levels, s.ld_samples, s.dfg_size, s.dfg_samples
    );
    h.push_str("<table><tr><th class=l>environment</th><th class=l>method</th><th>cases</th><th>mean rel. error</th><th>median</th><th>p95</th><th>mean, r ≥ 0.8</th><th>truth SE</th></tr>");
    for e in &c.split_sum {
        h.push_str(&format!(
            "<tr><td class=l>{}</td><td class=l>{}</td><td>{}</td><td>{:.2e}</td><td>{:.2e}</td><td>{:.2e}</td><td>{:.2e}</td><td>{:.1e}</td></tr>",
            escape(&e.environment), escape(&e.method), e.cases, e.mean_rel_error, e.median_rel_error, e.p95_rel_error, e.mean_rel_error_rough, e.truth_rel_std_error
        ));
    }
    h.push_str(&format!(
        "</table><h3>Prefiltered radiance against its sample count</h3><p>Relative error of the luminance \
against the same estimator at {} samples, on {} random directions per level; bake times of all \
levels (GPU: median of 3 runs; CPU: the f64 twin on all cores).</p><table><tr><th class=l>environment</th><th>samples</th><th>mean rel. error</th><th>p95</th><th>GPU bake ms</th><th>CPU bake ms</th></tr>",
        c.ld_reference_samples, s.ld_probes
    ));
    for r in &c.ld {
        h.push_str(&format!(
            "<tr><td class=l>{}</td><td>{}</td><td>{:.2e}</td><td>{:.2e}</td><td>{:.1}</td><td>{:.1}</td></tr>",
            escape(&r.environment), r.samples, r.mean_rel_error, r.p95_rel_error, r.gpu_bake_ms, r.cpu_bake_ms
        ));
    }
    h.push_str("</table><p>Error against the GPU's bake time per environment, the Pareto front in red:</p><div>");
    let mut environments: Vec<&str> = c.ld.iter().map(|r| r.environment.as_str()).collect();
    environments.dedup();
    for e in environments {
        let points: Vec<CostPoint> =
            c.ld.iter()
                .filter(|r| r.environment == e)
                .map(|r| CostPoint {
                    label: format!("{} samples", r.samples),
                    cost: r.gpu_bake_ms,
                    error: r.mean_rel_error,
                    cpu: false,
                })
                .collect();
        h.push_str(&pareto_svg(
            &format!("prefiltered radiance, {e}"),
            "GPU ms per bake",
            &points,
        ));
    }
    h.push_str("</div>");
    h.push_str(&format!(
        "<h3>The DFG table against its resolution</h3><p>Absolute error of a bilinear fetch against \
<code>dfg_integrals</code> at {} points, over {} random (⟨n·v⟩, r) in [0.02, 1] × [0.05, 1]; the \
second coordinate linear in r or in α = r².</p><table><tr><th>size</th><th class=l>axis</th><th>mean DFG1</th><th>mean DFG2</th><th>mean Burley</th><th>max DFG1</th><th>max DFG2</th><th>max Burley</th><th>GPU bake ms</th></tr>",
        c.dfg_reference_samples, s.dfg_points
    ));
    for r in &c.dfg {
        h.push_str(&format!(
            "<tr><td>{}²</td><td class=l>{:?}</td><td>{:.1e}</td><td>{:.1e}</td><td>{:.1e}</td><td>{:.1e}</td><td>{:.1e}</td><td>{:.1e}</td><td>{:.1}</td></tr>",
            r.size, r.axis, r.mean_abs_error[0], r.mean_abs_error[1], r.mean_abs_error[2], r.max_abs_error[0], r.max_abs_error[1], r.max_abs_error[2], r.gpu_bake_ms
        ));
    }
    h.push_str(&format!(
        "</table><h3>Without the table</h3><p>An analytic fit in place of the DFG table, against the \
same {} points; GPU time of one evaluation beside a bilinear fetch of the table \
(<code>dfg_lookup</code> on the kernels' 16² table), measured one after the other (median of 5, wrapper I/O included).</p>\
<table><tr><th class=l>method</th><th>mean DFG1</th><th>mean DFG2</th><th>max DFG1</th><th>max DFG2</th><th>GPU ns</th><th>table's ns</th></tr>",
        s.dfg_points
    ));
    for r in &c.dfg_approx {
        h.push_str(&format!(
            "<tr><td class=l>{}</td><td>{:.1e}</td><td>{:.1e}</td><td>{:.1e}</td><td>{:.1e}</td><td>{:.2}</td><td>{:.2}</td></tr>",
            escape(r.method), r.mean_abs_error[0], r.mean_abs_error[1], r.max_abs_error[0], r.max_abs_error[1], r.gpu_ns, r.table_gpu_ns
        ));
    }
    h.push_str("</table><h3>A peer: Khronos' glTF-IBL-Sampler</h3>");
    if c.peer.is_empty() {
        h.push_str(&format!("<p>Not measured: {}.</p>", escape(&c.peer_status)));
    }
    for p in &c.peer {
        h.push_str(&format!(
            "<p>{} at {} px, {} levels, the peer's lodBias {:.3} ({}). Relative luminance error over {} texels per level above 0 against <code>prefiltered_radiance</code> at {} samples; the peer's time is its process's wall time, start-up included; its level 0 (its own resampling of the panorama) differs from pbrcheck's by {:.2e}.</p><table><tr><th>samples</th><th>peer s</th><th>peer error</th><th>peer p95</th><th>pbrcheck GPU s</th><th>pbrcheck error</th><th>pbrcheck p95</th></tr>",
            escape(&p.environment), p.face_width, p.levels, p.lod_bias,
            if p.lod_bias == 0.0 { "as shipped" } else { "matched to pbrcheck's lod" },
            p.probes_per_level, p.reference_samples, p.input_difference
        ));
        let o = |x: Option<f64>| x.map_or("–".into(), |v| format!("{v:.2e}"));
        for r in &p.rows {
            h.push_str(&format!(
                "<tr><td>{}</td><td>{:.3}</td><td>{:.2e}</td><td>{:.2e}</td><td>{}</td><td>{}</td><td>{}</td></tr>",
                r.samples, r.peer_seconds, r.peer_mean_rel_error, r.peer_p95_rel_error, o(r.pbrcheck_gpu_seconds), o(r.pbrcheck_mean_rel_error), o(r.pbrcheck_p95_rel_error)
            ));
        }
        h.push_str("</table>");
    }
    h.push_str("<h3>Where the split sum errs</h3>");
    for m in &c.heat_maps {
        h.push_str("<div>");
        h.push_str(&heat_map_svg(m));
        h.push_str("</div>");
    }
    h
}

/// A page of its own for `pbrcheck bench ibl --report`.
pub fn ibl_page(c: &IblCost, adapter: &AdapterReport, command: &str) -> String {
    format!(
        "<!doctype html><html><head><meta charset=utf-8><title>pbrcheck: image based lighting</title><style>{STYLE}</style></head><body>\
<h1>pbrcheck: what image based lighting costs</h1><p>Adapter <b>{}</b> ({}). Command: <code>{}</code></p>{}</body></html>\n",
        escape(&adapter.name),
        escape(&adapter.driver_info),
        escape(command),
        ibl_section(c)
    )
}

/// The bakes checked GPU against CPU.
pub fn bakes_section(bakes: &[BakeCheck]) -> String {
    let mut h = String::from(
        "<h2 id=bakes>Bakes: GPU against CPU</h2><p>Each bake's output on the GPU (the prefiltered \
levels by <code>prefiltered_radiance</code>, each face's share of the SH projection by \
<code>sh9_projection</code>) against its f64 twin in cpu_ref on the same f32 inputs: every value \
must lie within the error bound derived from f32 arithmetic and the adapter's filtering precision \
(subTexelPrecisionBits, mipmapPrecisionBits).</p><table><tr><th class=l>bake</th><th class=l>environment</th>\
<th class=l>part</th><th>values</th><th>outside the bound</th><th>worst |GPU − CPU| / bound</th><th class=l>where: GPU, CPU, bound</th><th>verdict</th></tr>",
    );
    for b in bakes {
        let (at, g, c, e) = &b.worst;
        h.push_str(&format!(
            "<tr><td class=l><code>{}</code></td><td class=l>{}</td><td class=l>{}</td><td>{}</td><td>{}</td><td>{:.2e}</td><td class=l>{}: {g:.6e}, {c:.6e}, {e:.2e}</td><td>{}</td></tr>",
            escape(&b.function), escape(&b.environment), escape(&b.part), b.values, b.outside, b.worst_ratio, escape(at),
            if b.pass() { "<span class=pass>PASS</span>" } else { "<span class=fail>FAIL</span>" }
        ));
    }
    h.push_str("</table>");
    let pictured: Vec<&BakeCheck> = bakes.iter().filter(|b| b.image.is_some()).collect();
    if !pictured.is_empty() {
        h.push_str(
            "<p>Each prefiltered level as the GPU baked it (the six faces +x, −x, +y, −y, +z, −z \
side by side, exposed to a mean of middle grey), and beside it |GPU − CPU| / bound per texel \
(the worst channel; grey up to 1 on a square-root scale, red beyond: outside the bound).</p>",
        );
        for b in pictured {
            let stem = bake_file_stem(b);
            h.push_str(&format!(
                "<figure><img src=\"{stem}.png\" alt=\"{what}\" style=\"width:480px;image-rendering:pixelated\">\
<img src=\"{stem}-ratio.png\" alt=\"{what}: error over bound\" style=\"width:480px;image-rendering:pixelated\">\
<figcaption>{what}: worst |GPU − CPU| / bound {:.2e}</figcaption></figure>",
                b.worst_ratio,
                what = escape(&format!("{}, {}", b.environment, b.part)),
            ));
        }
    }
    h
}

/// The files a pictured bake part is written to, without their extension: bake-ENV-PART.
pub fn bake_file_stem(b: &BakeCheck) -> String {
    let slug: String = format!("{}-{}", b.environment, b.part)
        .chars()
        .map(|c| if c.is_ascii_alphanumeric() { c } else { '-' })
        .collect();
    let parts: Vec<&str> = slug.split('-').filter(|p| !p.is_empty()).collect();
    format!("bake-{}", parts.join("-"))
}

/// A value to six decimals (in exponent form below 10⁻³ and from 10⁵), in words where it is not
/// a number.
fn number(x: f64) -> String {
    if x.is_nan() {
        "NaN (not a number)".into()
    } else if x.is_infinite() {
        if x > 0.0 {
            "+∞".into()
        } else {
            "−∞".into()
        }
    } else if x != 0.0 && (x.abs() < 1e-3 || x.abs() >= 1e5) {
        format!("{x:.5e}")
    } else {
        format!("{}", (x * 1e6).round() / 1e6)
    }
}

/// f32 values as `number` writes them, comma separated.
fn numbers(v: &[f32]) -> String {
    v.iter()
        .map(|&x| number(x as f64))
        .collect::<Vec<_>>()
        .join(", ")
}

/// Per-channel ranges [lo, hi], "no bound" where an end is infinite.
fn ranges(r: &[(f64, f64)]) -> String {
    r.iter()
        .map(|&(lo, hi)| {
            if lo.is_infinite() || hi.is_infinite() || lo.is_nan() || hi.is_nan() {
                "no bound".to_string()
            } else {
                format!("[{}, {}]", number(lo), number(hi))
            }
        })
        .collect::<Vec<_>>()
        .join("; ")
}

/// A table cell: the value as `fmt` writes it, or ∞ with what it means.
fn unbounded(x: f64, fmt: fn(f64) -> String) -> String {
    if x.is_infinite() {
        "<span title=\"a case without a finite value or an envelope without a bound\">∞</span>"
            .into()
    } else {
        fmt(x)
    }
}
