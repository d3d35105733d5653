//! A scene's render as a folder people look at: the GPU's image and the reference's, their
//! difference in units of the envelope, the verdict of every pixel, summary.json and index.html.

use super::render::{PixelCounts, SceneRender};
use super::Scene;
use crate::report::{escape, write_folder_with};
use images::{to_srgb8, write_exr, write_png, Image};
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

fn images(r: &SceneRender) -> (Image, Image, Vec<u8>, Vec<u8>) {
    let n = r.width * r.height;
    let mut gpu = vec![[0f32; 3]; n];
    let mut reference = vec![[0f32; 3]; n];
    let mut distance = vec![0u8; n * 3];
    let mut verdicts = vec![0u8; n * 3];
    for (i, p) in r.pixels.iter().enumerate() {
        let Some(p) = p else {
            verdicts[3 * i..3 * i + 3].copy_from_slice(&BACKGROUND);
            continue;
        };
        gpu[i] = p.gpu;
        reference[i] = p.reference.map(|x| x as f32);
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
    let image = |rgb| Image {
        width: r.width,
        height: r.height,
        rgb,
    };
    (image(gpu), image(reference), distance, verdicts)
}

/// The command that shows one pixel's inputs, values and verdicts again.
pub fn reproduce(scene: &Scene, x: usize, y: usize, shader_flags: &str) -> String {
    format!(
        "pbrcheck render {} --pixel {x},{y}{shader_flags}",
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
        "command": command,
        "scene": scene.path.display().to_string(),
        "size": [r.width, r.height],
        "effects": r.effects,
        "pass": r.passed(),
        "pixels": r.counts(),
        "failing_pixels": failing,
    })
}

fn page(scene: &Scene, r: &SceneRender, c: &PixelCounts, command: &str) -> String {
    let verdict = if r.passed() { "PASS" } else { "FAIL" };
    let row = |name: &str, n: usize| format!("<tr><td>{name}</td><td>{n}</td></tr>");
    format!(
        "<!doctype html><html><head><meta charset=\"utf-8\"><title>pbrcheck: {title}</title>\
         <style>body{{font:14px system-ui,sans-serif;margin:2em}} figure{{display:inline-block;\
         margin:0 1em 1em 0}} img{{image-rendering:pixelated;width:{w2}px;border:1px solid #ccc}}\
         td{{padding:2px 12px}} .key span{{display:inline-block;width:1em;height:1em;\
         vertical-align:middle;margin:0 4px 0 12px}}</style></head><body>\
         <h1>{title}: {verdict}</h1><p><code>{command}</code></p>\
         <p>{w} × {h} pixels; effects: {effects}. Every pixel that sees an object is a case of \
         <code>shade_scene</code>: the GPU's value against the f32 envelope of its WGSL, the \
         WGSL's mathematics against the cpu_ref twins composed the same way.</p>\
         <table>{rows}</table><p>worst ULP error: {ulp:.1}</p>\
         <figure><img src=\"gpu.png\"><figcaption>GPU</figcaption></figure>\
         <figure><img src=\"reference.png\"><figcaption>CPU reference</figcaption></figure>\
         <figure><img src=\"distance.png\"><figcaption>|GPU − reference| in envelope widths: \
         black 0, white 1 (square root scale), red beyond</figcaption></figure>\
         <figure><img src=\"verdicts.png\"><figcaption class=\"key\">verdicts:\
         <span style=\"background:rgb{pass:?}\"></span>pass\
         <span style=\"background:rgb{conf:?}\"></span>conformance\
         <span style=\"background:rgb{corr:?}\"></span>correctness\
         <span style=\"background:rgb{stab:?}\"></span>stability</figcaption></figure>\
         <p>Linear radiance: gpu.exr, reference.exr; the previews at EV100 {ev}.</p>\
         </body></html>",
        title = escape(&scene.path.display().to_string()),
        command = escape(command),
        w = r.width,
        h = r.height,
        w2 = (r.width * 2).min(640),
        effects = r.effects.join(", "),
        rows = [
            row("pixels that see an object", c.pixels),
            row(
                "stability judged (every light's ⟨n·l⟩ within its share)",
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
        pass = (PASS[0], PASS[1], PASS[2]),
        conf = (CONFORMANCE[0], CONFORMANCE[1], CONFORMANCE[2]),
        corr = (CORRECTNESS[0], CORRECTNESS[1], CORRECTNESS[2]),
        stab = (STABILITY[0], STABILITY[1], STABILITY[2]),
        ev = scene.camera.ev100,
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
    let (gpu, reference, distance, verdicts) = images(r);
    let k = exposure(scene.camera.ev100);
    let summary = serde_json::to_string_pretty(&summary(scene, r, command, shader_flags))
        .map_err(std::io::Error::other)?;
    let page = page(scene, r, &r.counts(), command);
    let io = |e: images::ImageError| std::io::Error::other(e.to_string());
    write_folder_with(dir, |d| {
        write_exr(&d.join("gpu.exr"), &gpu).map_err(io)?;
        write_exr(&d.join("reference.exr"), &reference).map_err(io)?;
        write_png(&d.join("gpu.png"), r.width, r.height, &to_srgb8(&gpu, k)).map_err(io)?;
        write_png(
            &d.join("reference.png"),
            r.width,
            r.height,
            &to_srgb8(&reference, k),
        )
        .map_err(io)?;
        write_png(&d.join("distance.png"), r.width, r.height, &distance).map_err(io)?;
        write_png(&d.join("verdicts.png"), r.width, r.height, &verdicts).map_err(io)?;
        std::fs::write(d.join("summary.json"), summary)?;
        std::fs::write(d.join("scene.wgsl"), &r.wgsl)?;
        std::fs::write(d.join("index.html"), page)
    })
}
