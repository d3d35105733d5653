//! A scene's render as a folder people look at: the GPU's image, the reference's and the
//! truth's, the GPU's distance from the reference in units of the envelope, its error against
//! the truth, the verdict of every pixel, summary.json and index.html.

use super::render::{PixelCounts, SceneRender};
use super::truth::{relative_error, relative_scale};
use super::viewer::{pixels_js, VIEWER_JS};
use super::Scene;
use crate::kernel::HALF_FLOAT_BUDGET;
use crate::report::{escape, write_folder_with};
use images::{luminance, to_srgb8, write_exr, write_png, Image};
use std::path::Path;

/// The linear factor that maps the scene's EV100 to the previews' [0, 1]: 1/(1.2 · 2^EV100), the
/// saturation-based exposure of Lagarde & de Rousiers 2014, §5.1.
pub fn exposure(ev100: f32) -> f32 {
    1.0 / (1.2 * 2f32.powf(ev100))
}

/// The colours of the verdict map.
pub const PASS: [u8; 3] = [40, 150, 60];
pub const CONFORMANCE: [u8; 3] = [230, 30, 30];
pub const CORRECTNESS: [u8; 3] = [220, 40, 220];
pub const STABILITY: [u8; 3] = [250, 160, 20];
pub const BACKGROUND: [u8; 3] = [0, 0, 0];
/// Where the GPU's difference from the truth is within three of the truth's standard errors.
pub const NOT_SIGNIFICANT: [u8; 3] = [40, 60, 140];

/// The relative error against the truth below which the real-time value counts as the truth's:
/// an f16 step of the pixel's white (`HALF_FLOAT_BUDGET`), what an HDR target can show.
pub fn truth_floor(white: f64) -> f64 {
    HALF_FLOAT_BUDGET * white
}

/// What the truth says of the render: over the pixels where the real-time value differs
/// significantly from it, the mean and largest relative error.
#[derive(Clone, Copy, Debug, Default, serde::Serialize)]
pub struct TruthSummary {
    pub samples: usize,
    pub significant: usize,
    pub not_significant: usize,
    pub mean_relative_error: f64,
    pub max_relative_error: f64,
    /// The largest standard error of the truth relative to its value (the worst channel).
    pub max_relative_std_error: f64,
}

pub fn truth_summary(r: &SceneRender) -> TruthSummary {
    let mut t = TruthSummary {
        samples: r.samples,
        ..TruthSummary::default()
    };
    let mut sum = 0.0;
    // the background's truth is the map itself, the twin's value
    for p in r.pixels.iter().flatten().filter(|p| !p.background) {
        let floor = truth_floor(p.white);
        let (e, significant) = relative_error(p.gpu, &p.truth, floor);
        if significant {
            t.significant += 1;
            sum += e;
            t.max_relative_error = t.max_relative_error.max(e);
        } else {
            t.not_significant += 1;
        }
        for c in 0..3 {
            let scale = relative_scale(p.truth.radiance[c], floor);
            t.max_relative_std_error = t.max_relative_std_error.max(p.truth.std_error[c] / scale);
        }
    }
    if t.significant > 0 {
        t.mean_relative_error = sum / t.significant as f64;
    }
    t
}

/// One material's pixels against the truth: the mean luminance of each, the truth's standard
/// error of that mean, and how far the GPU is from it, relative.
#[derive(Clone, Debug, serde::Serialize)]
pub struct MaterialSummary {
    pub name: String,
    pub pixels: usize,
    pub gpu: f64,
    pub truth: f64,
    pub truth_std_error: f64,
    pub relative_difference: f64,
}

/// Per material seen, in the scene's order: the GPU's and the truth's mean luminance over its
/// pixels. In the white furnace, 1 − truth is the energy the BRDF loses, and GPU − truth what
/// the split sum adds to that.
pub fn material_summaries(scene: &Scene, r: &SceneRender) -> Vec<MaterialSummary> {
    let mut sums = vec![(0usize, 0.0, 0.0, 0.0); scene.materials.len()];
    for p in r.pixels.iter().flatten() {
        if let Some(m) = p.material {
            let s = &mut sums[m];
            s.0 += 1;
            s.1 += luminance(p.gpu.map(|c| c as f64));
            s.2 += luminance(p.truth.radiance);
            // the channels' errors are of one estimate: add them as correlated
            s.3 += luminance(p.truth.std_error).powi(2);
        }
    }
    scene
        .materials
        .iter()
        .zip(sums)
        .filter(|(_, s)| s.0 > 0)
        .map(|(m, (n, g, t, v))| {
            let (g, t) = (g / n as f64, t / n as f64);
            MaterialSummary {
                name: m.name.clone(),
                pixels: n,
                gpu: g,
                truth: t,
                truth_std_error: v.sqrt() / n as f64,
                relative_difference: (g - t) / t.abs().max(f64::MIN_POSITIVE),
            }
        })
        .collect()
}

/// The grey of a relative error on a log scale: black at 10⁻⁴ or less, white at 1 or more.
fn log_grey(e: f64) -> [u8; 3] {
    let g = ((e.max(1e-4).log10() + 4.0) / 4.0).clamp(0.0, 1.0);
    let g = (255.0 * g) as u8;
    [g, g, g]
}

/// How far the GPU's value is from the reference's, in widths of the envelope (the worst
/// channel); 0 where both are 0.
pub fn distance_in_envelopes(p: &super::render::Pixel) -> f64 {
    (0..3)
        .map(|c| {
            let (lo, hi) = p.envelope[c];
            let d = (p.gpu[c] as f64 - p.reference[c]).abs();
            if d == 0.0 {
                0.0
            } else {
                d / (hi - lo).max(f64::MIN_POSITIVE)
            }
        })
        .fold(0.0, f64::max)
}

/// The linear images and the coloured maps of a render.
struct Images {
    gpu: Image,
    reference: Image,
    truth: Image,
    truth_std_error: Image,
    distance: Vec<u8>,
    verdicts: Vec<u8>,
    truth_error: Vec<u8>,
}

fn images(r: &SceneRender) -> Images {
    let n = r.width * r.height;
    let mut distance = vec![0u8; n * 3];
    let mut verdicts = vec![0u8; n * 3];
    let mut truth_error = vec![0u8; n * 3];
    for (i, p) in r.pixels.iter().enumerate() {
        let Some(p) = p else {
            verdicts[3 * i..3 * i + 3].copy_from_slice(&BACKGROUND);
            continue;
        };
        let (e, significant) = relative_error(p.gpu, &p.truth, truth_floor(p.white));
        let c = if p.background {
            BACKGROUND
        } else if significant {
            log_grey(e)
        } else {
            NOT_SIGNIFICANT
        };
        truth_error[3 * i..3 * i + 3].copy_from_slice(&c);
        // grey up to one envelope width, then red: the GPU is outside what WGSL allows
        let d = distance_in_envelopes(p);
        let c = if d <= 1.0 {
            let g = (255.0 * d.sqrt()) as u8;
            [g, g, g]
        } else {
            [255, 0, 0]
        };
        distance[3 * i..3 * i + 3].copy_from_slice(&c);
        let v = &p.verdict;
        let colour = if v.judged && !v.conformance {
            CONFORMANCE
        } else if v.judged && !v.correctness {
            CORRECTNESS
        } else if v.in_domain && !v.stability {
            STABILITY
        } else {
            PASS
        };
        verdicts[3 * i..3 * i + 3].copy_from_slice(&colour);
    }
    Images {
        gpu: r.image(|p| p.gpu),
        reference: r.image(|p| p.reference.map(|x| x as f32)),
        truth: r.image(|p| p.truth.radiance.map(|x| x as f32)),
        truth_std_error: r.image(|p| p.truth.std_error.map(|x| x as f32)),
        distance,
        verdicts,
        truth_error,
    }
}

/// The command that shows one pixel's inputs, values and verdicts again (at the size rendered,
/// which `--size` may have changed from the camera's).
pub fn reproduce(scene: &Scene, x: usize, y: usize, shader_flags: &str) -> String {
    let [w, h] = scene.camera.size;
    format!(
        "pbrcheck render {} --size {w} {h} --pixel {x},{y}{shader_flags}",
        scene.path.display()
    )
}

/// summary.json's contents.
pub fn summary(
    scene: &Scene,
    r: &SceneRender,
    command: &str,
    shader_flags: &str,
) -> serde_json::Value {
    let failing: Vec<_> = r
        .failing()
        .into_iter()
        .take(20)
        .map(|p| {
            let mut j = serde_json::json!(p);
            j["reproduce"] = reproduce(scene, p.x, p.y, shader_flags).into();
            j
        })
        .collect();
    serde_json::json!({
        "tool": "pbrcheck",
        "version": env!("CARGO_PKG_VERSION"),
        "format": 2,
        "command": command,
        "scene": scene.path.display().to_string(),
        "size": [r.width, r.height],
        "effects": r.effects,
        "functions": r.functions,
        "environment": scene.environment.as_ref().map(|e| serde_json::json!({
            "map": e.map,
            "intensity": e.intensity,
            "face_width": e.cube.face_width(),
            "specular": e.specular,
            "background": e.background,
            "energy_compensation": e.energy_compensation,
        })),
        "bakes": r.bakes,
        "materials": material_summaries(scene, r),
        "pass": r.passed(),
        "stable": r.stable(),
        "pixels": r.counts(),
        "truth": truth_summary(r),
        "flip": r.flip.as_ref().map(|(_, s)| s),
        // wall times, the one field that differs between two runs of the same scene
        "timings": r.timings,
        "failing_pixels": failing,
    })
}

/// One line on a render: size, effects and their GPU time, the verdicts' counts, the truth.
pub fn line(r: &SceneRender) -> String {
    let c = r.counts();
    let t = truth_summary(r);
    format!(
        "{} × {}; effects {} (G-buffer {:.0} ms, their shading on the GPU {:.0} ms); {} pixels: \
         conformance {} failing, correctness {}, stability {} of {} judged, worst {:.1} ULP; \
         against the truth ({} samples), mean relative error {:.2e} where it is beyond the \
         truth's noise ({} pixels){}",
        r.width,
        r.height,
        r.effects.join(", "),
        1e3 * r.timings.gbuffer_s,
        1e3 * r.timings.shade_s,
        c.pixels,
        c.conformance_failures,
        c.correctness_failures,
        c.stability_failures,
        c.in_domain,
        c.worst_ulp,
        t.samples,
        t.mean_relative_error,
        t.significant,
        r.flip.as_ref().map_or(String::new(), |(_, f)| format!(
            ", HDR-FLIP mean {:.4}",
            f.mean
        ))
    )
}

/// PASS or FAIL (conformance and correctness), and whether stability held where judged.
pub fn verdict(r: &SceneRender) -> &'static str {
    match (r.passed(), r.stable()) {
        (true, true) => "PASS",
        (true, false) => "PASS (unstable pixels)",
        (false, _) => "FAIL",
    }
}

/// The page's style: the viewer's stage, frame and layers; the maps' colour bars.
const STYLE: &str = "body{font:14px/1.4 system-ui,sans-serif;margin:2em;max-width:1200px}\
td{padding:2px 12px}figure{display:inline-block;margin:0 1em 1em 0;vertical-align:top}\
figure img{image-rendering:pixelated;width:384px;border:1px solid #ccc}\
.key span{display:inline-block;width:1em;height:1em;vertical-align:middle;margin:0 4px 0 12px}\
.toolbar{margin:0.5em 0}.toolbar button.on{background:#36c;color:#fff}\
#stage{position:relative;overflow:hidden;border:1px solid #ccc;background:#222;cursor:crosshair}\
#frame{position:relative;transform-origin:0 0}\
#frame img{position:absolute;left:0;top:0;width:100%;height:100%;image-rendering:pixelated}\
#pair{display:none;gap:4px}#pair img{image-rendering:pixelated}\
#readout{min-height:8em;background:#f6f6f6;padding:8px}\
.bar{display:inline-block;width:240px;height:12px;border:1px solid #999;vertical-align:middle}\
.ticks{display:flex;justify-content:space-between;width:244px;font-size:12px}\
body.only{margin:0}body.only>*{display:none}body.only>#stage{display:block}";

fn page(scene: &Scene, r: &SceneRender, c: &PixelCounts, command: &str) -> String {
    let verdict = verdict(r);
    let t = truth_summary(r);
    let row = |name: &str, n: usize| format!("<tr><td>{name}</td><td>{n}</td></tr>");
    let rgb = |c: [u8; 3]| format!("rgb({},{},{})", c[0], c[1], c[2]);
    let layers = "<option value=gpu>GPU</option><option value=reference>reference</option>\
                  <option value=truth>truth</option>";
    let environment = match &scene.environment {
        Some(e) => {
            let bakes: Vec<String> = r
                .bakes
                .iter()
                .map(|b| {
                    let from = if b.cached { "from the cache" } else { "baked" };
                    format!("{} ({from}, {:.1} s)", escape(&b.what), b.seconds)
                })
                .collect();
            format!(
                "<p>Environment: {} × {}, resampled to {} px faces; specular fetched in the {} \
                 direction{}. {}: {}. Its pixels have no stability domain: Vulkan lets a \
                 filtered fetch blend with 4 bits, so none is held to f16 precision.</p>",
                escape(&e.map),
                e.intensity,
                e.cube.face_width(),
                match e.specular {
                    super::file::SpecularFetch::Dominant => "dominant",
                    super::file::SpecularFetch::Mirror => "mirror",
                },
                if e.background {
                    "; drawn where no object is seen, each such pixel a case of \
                     <code>shade_background</code>"
                } else {
                    ""
                },
                "Bakes",
                bakes.join("; ")
            )
        }
        None => String::new(),
    };
    let furnace = scene.environment.as_ref().filter(|e| e.map == "white");
    let materials: String = material_summaries(scene, r)
        .iter()
        .map(|m| {
            let lost = furnace.map_or(String::new(), |e| {
                format!("<td>{:.4}</td>", 1.0 - m.truth / e.intensity as f64)
            });
            format!(
                "<tr><td>{}</td><td>{}</td><td>{:.4}</td><td>{:.4} ± {:.1e}</td><td>{:+.2e}</td>{lost}</tr>",
                escape(&m.name),
                m.pixels,
                m.gpu,
                m.truth,
                3.0 * m.truth_std_error,
                m.relative_difference
            )
        })
        .collect();
    let materials = format!(
        "<h2>Per material</h2><p>Mean luminance over each material's pixels (the truth ± three \
         standard errors of its mean){}.</p><table><tr><th>material</th><th>pixels</th>\
         <th>GPU</th><th>truth</th><th>(GPU − truth) / truth</th>{}</tr>{materials}</table>",
        furnace.map_or(String::new(), |e| format!(
            "; in the white furnace an energy-conserving BRDF would reflect the environment's \
             radiance, so 1 − truth / radiance is the energy the {} loses",
            if e.energy_compensation {
                "model with its specular lobe compensated for multiple scattering"
            } else {
                "single-scattering model"
            }
        )),
        if furnace.is_some() {
            "<th>energy lost</th>"
        } else {
            ""
        }
    );
    format!(
        "<!doctype html><html><head><meta charset=\"utf-8\"><title>pbrcheck: {title}</title>\
         <style>{STYLE}</style></head><body>\
         <h1>{title}: {verdict}</h1><p><code>{command}</code></p>\
         <p>{w} × {h} pixels; effects: {effects}. Every pixel that sees an object is a case of \
         <code>shade_scene</code>: the GPU's value against the f32 envelope of its WGSL, the \
         WGSL's mathematics against the cpu_ref twins composed the same way. A pixel failing \
         conformance or correctness fails the scene; stability is judged where each light's \
         domain allows and reported.</p>{environment}\
         <table>{rows}</table><p>worst ULP error: {ulp:.1}</p>\
         <h2>GPU, reference and truth</h2>\
         <div class=toolbar><button data-mode=two-up>two-up</button>\
         <button data-mode=swipe>swipe</button><button data-mode=blend>blend</button>\
         <button data-mode=flicker>flicker</button><button data-mode=difference>difference</button>\
         &nbsp; A <select id=pick-a>{layers}</select> B <select id=pick-b>{layers}</select>\
         &nbsp; <input type=range id=split min=0 max=1 step=0.01 title=\"swipe position, blend \
         weight\"> &nbsp; <button id=zoom-out>−</button><button id=zoom-fit>fit</button>\
         <button id=zoom-in>+</button></div>\
         <div id=stage><div id=frame><img id=layer-a alt=A><img id=layer-b alt=B></div>\
         <div id=pair><img id=two-a alt=A><img id=two-b alt=B></div></div>\
         <p id=caption></p><pre id=readout>Move the pointer over the image for the pixel's \
         values; drag to pan, the wheel zooms.</pre>\
         <h2>Maps</h2>\
         <figure><img src=\"distance.png\" alt=\"distance\"><figcaption>|GPU − reference| in \
         envelope widths<br><span class=bar style=\"background:linear-gradient(to right,\
         #000,#fff)\"></span> \
         <span class=bar style=\"width:20px;background:#f00\"></span>\
         <div class=ticks><span>0</span><span>0.25</span><span>1</span></div>square root \
         scale; red: beyond 1, outside what WGSL allows</figcaption></figure>\
         <figure><img src=\"truth_error.png\" alt=\"truth error\"><figcaption>|GPU − truth| / \
         truth<br><span class=bar style=\"background:linear-gradient(to right,#000,#fff)\">\
         </span> <span class=bar style=\"width:20px;background:{ns}\"></span>\
         <div class=ticks><span>10⁻⁴</span><span>10⁻²</span><span>1</span></div>log scale; \
         blue: within 3 standard errors of the truth</figcaption></figure>\
         {flip}<figure><img src=\"verdicts.png\" alt=\"verdicts\"><figcaption class=\"key\">verdicts:\
         <span style=\"background:{pass}\"></span>pass\
         <span style=\"background:{conf}\"></span>conformance\
         <span style=\"background:{corr}\"></span>correctness\
         <span style=\"background:{stab}\"></span>stability</figcaption></figure>\
         <h2>Against the ground truth</h2><p>The truth integrates the BRDF (Lambert and the \
         GGX lobe) against each area light, and the GGX lobe and renormalized Burley against \
         the environment's map itself (not its prefiltered mips), by Monte Carlo, {samples} \
         samples per light and pixel (multiple importance sampling); a punctual light's term is \
         exact. Lighting is direct \
         and unoccluded, as the real-time terms' is. Where the GPU differs from the truth by \
         more than three standard errors: mean relative error {mean:.2e}, largest {max:.2e} \
         ({sig} pixels); {not_sig} pixels within the truth's noise. The truth's largest \
         relative standard error: {se:.2e}.</p>{materials}\
         <p>Linear radiance: gpu.exr, reference.exr, truth.exr and truth_stderr.exr; the \
         previews at EV100 {ev}. The composed module: scene.wgsl; what the GPU ran: \
         compute.wgsl.</p><script src=\"pixels.js\"></script><script src=\"viewer.js\"></script>\
         </body></html>",
        title = escape(&scene.path.display().to_string()),
        command = escape(command),
        w = r.width,
        h = r.height,
        effects = r.effects.join(", "),
        rows = [
            row("pixels judged", c.pixels),
            row("of them the background's", c.background),
            row(
                "stability judged (every light's domain: ⟨n·l⟩ or its horizon)",
                c.in_domain
            ),
            row("judged", c.judged),
            row("conformance failures", c.conformance_failures),
            row("correctness failures", c.correctness_failures),
            row("stability failures", c.stability_failures),
            row("envelope without a bound", c.indeterminate),
        ]
        .concat(),
        ulp = c.worst_ulp,
        pass = rgb(PASS),
        conf = rgb(CONFORMANCE),
        corr = rgb(CORRECTNESS),
        stab = rgb(STABILITY),
        ns = rgb(NOT_SIGNIFICANT),
        ev = scene.camera.ev100,
        samples = t.samples,
        mean = t.mean_relative_error,
        max = t.max_relative_error,
        sig = t.significant,
        not_sig = t.not_significant,
        se = t.max_relative_std_error,
        flip = r.flip.as_ref().map_or(String::new(), |(_, f)| flip_figure(f)),
    )
}

/// The HDR-FLIP map's figure: the map, FLIP's magma scale, the statistics and the exposures.
fn flip_figure(f: &super::flip::FlipSummary) -> String {
    let lut = nv_flip::magma_lut().to_vec();
    let stops: Vec<String> = (0..=8)
        .map(|k| {
            let i = 3 * (k * 255 / 8);
            format!("#{:02x}{:02x}{:02x}", lut[i], lut[i + 1], lut[i + 2])
        })
        .collect();
    format!(
        "<figure><img src=\"flip.png\" alt=\"HDR-FLIP\"><figcaption>HDR-FLIP, GPU against \
         truth<br><span class=bar style=\"background:linear-gradient(to right,{})\"></span>\
         <div class=ticks><span>0</span><span>0.5</span><span>1</span></div>mean {:.4}, median \
         {:.4}, 90th percentile {:.4}, 99th {:.4}, largest {:.4}; the largest LDR-FLIP over {} \
         exposures from {:+.2} to {:+.2} stops (ACES), {:.0} pixels per degree. The truth's \
         noise counts as error too.</figcaption></figure>",
        stops.join(","),
        f.mean,
        f.median,
        f.p90,
        f.p99,
        f.max,
        f.exposures,
        f.start_exposure,
        f.stop_exposure,
        f.pixels_per_degree
    )
}

/// Write the render into `dir`, whole (`write_folder_with`); `shader_flags` are the program's
/// (`Source::shader_flags`), for the commands that reproduce a pixel.
pub fn write(
    dir: &Path,
    scene: &Scene,
    r: &SceneRender,
    command: &str,
    shader_flags: &str,
) -> std::io::Result<()> {
    write_folder_with(dir, |d| fill(d, scene, r, command, shader_flags))
}

/// Write the render's files into the folder `d` (made if missing): what `write` puts in its
/// folder, and a check's report under scenes/.
pub fn fill(
    d: &Path,
    scene: &Scene,
    r: &SceneRender,
    command: &str,
    shader_flags: &str,
) -> std::io::Result<()> {
    let im = images(r);
    let k = exposure(scene.camera.ev100);
    let summary = serde_json::to_string_pretty(&summary(scene, r, command, shader_flags))
        .map_err(std::io::Error::other)?;
    let page = page(scene, r, &r.counts(), command);
    let io = |e: images::ImageError| std::io::Error::other(e.to_string());
    let (w, h) = (r.width, r.height);
    std::fs::create_dir_all(d)?;
    {
        for (name, linear) in [
            ("gpu", &im.gpu),
            ("reference", &im.reference),
            ("truth", &im.truth),
        ] {
            write_exr(&d.join(format!("{name}.exr")), linear).map_err(io)?;
            write_png(&d.join(format!("{name}.png")), w, h, &to_srgb8(linear, k)).map_err(io)?;
        }
        write_exr(&d.join("truth_stderr.exr"), &im.truth_std_error).map_err(io)?;
        write_png(&d.join("distance.png"), w, h, &im.distance).map_err(io)?;
        write_png(&d.join("verdicts.png"), w, h, &im.verdicts).map_err(io)?;
        write_png(&d.join("truth_error.png"), w, h, &im.truth_error).map_err(io)?;
        if let Some((map, _)) = &r.flip {
            write_png(&d.join("flip.png"), w, h, &super::flip::magma(map, w, h)).map_err(io)?;
        }
        std::fs::write(d.join("summary.json"), summary)?;
        std::fs::write(d.join("pixels.js"), pixels_js(scene, r))?;
        std::fs::write(d.join("viewer.js"), VIEWER_JS)?;
        std::fs::write(d.join("scene.wgsl"), &r.module)?;
        std::fs::write(d.join("compute.wgsl"), &r.wgsl)?;
        std::fs::write(d.join("index.html"), page)
    }
}
