//! `pbrcheck bench scenes`: what each renderer of a scene costs, per scene, in one run.

use crate::cli_check::load_scenes;
use crate::{open_gpu, with_spinner, GpuArgs};
use harness::scene::render;
use harness::shader::Source;
use harness::Error;
use std::path::PathBuf;

#[derive(clap::Args)]
pub struct ScenesArgs {
    /// The scenes: files, or folders of .toml files.
    #[arg(value_name = "SCENE.toml|DIR", default_value = "scenes")]
    pub scenes: Vec<PathBuf>,
    /// Render at W × H pixels (at most 4 Mpx).
    #[arg(long, num_args = 2, value_names = ["W", "H"], default_values_t = [512, 512],
          value_parser = crate::count(1, 1 << 16))]
    pub size: Vec<usize>,
    /// The truth's iterations per area light and pixel (1 to 65536).
    #[arg(long, default_value_t = 64, value_parser = crate::count(1, 1 << 16))]
    pub samples: usize,
    /// Also measure the truth's convergence: its RMSE at 1/8, 1/4, 1/2 and all of --samples
    /// against a render at 16 times --samples, with each one's time (five more renders a scene).
    #[arg(long)]
    pub convergence: bool,
    /// Also measure what each effect costs the GPU: the shading pass's time (median of 3 renders)
    /// of the scene, and of the scene without each light and without its environment.
    #[arg(long)]
    pub per_effect: bool,
    /// Print JSON instead of a table.
    #[arg(long)]
    pub json: bool,
    #[command(flatten)]
    pub gpu: GpuArgs,
}

/// The process's peak resident memory so far, in MiB (Linux's VmHWM; None elsewhere).
fn peak_mib() -> Option<f64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kib: f64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kib / 1024.0)
}

/// Rec. 709 luminance of each pixel's truth that sees an object (0 elsewhere).
fn truth_luminance(r: &harness::scene::SceneRender) -> Vec<f64> {
    r.pixels
        .iter()
        .map(|p| {
            p.as_ref()
                .filter(|p| !p.background)
                .map_or(0.0, |p| images::luminance(p.truth.radiance))
        })
        .collect()
}

/// The truth's RMSE (luminance, relative to the reference's mean over the lit object pixels)
/// at 1/8, 1/4, 1/2 and 1 of `samples`, against the truth at 16 × `samples`, with each render's
/// truth time. Each pixel's estimator is seeded alike at every count, so an estimate at n
/// samples shares its first samples with the reference's: its expected squared error is
/// σ² (1/n − 1/16n) per pixel, and the RMSE falls as 1/√n down to the reference's own noise.
fn convergence(
    gpu: &harness::gpu::Gpu,
    library: &Source,
    scene: &harness::scene::Scene,
    samples: usize,
) -> Result<serde_json::Value, Error> {
    let reference = render(gpu, library, scene, 16 * samples, &|_| {})?;
    let y_ref = truth_luminance(&reference);
    let lit: Vec<usize> = (0..y_ref.len()).filter(|&i| y_ref[i] > 0.0).collect();
    let mean = lit.iter().map(|&i| y_ref[i]).sum::<f64>() / lit.len().max(1) as f64;
    let mut points = vec![];
    for k in [8, 4, 2, 1] {
        let n = (samples / k).max(1);
        let r = render(gpu, library, scene, n, &|_| {})?;
        let y = truth_luminance(&r);
        let sq = lit.iter().map(|&i| (y[i] - y_ref[i]).powi(2)).sum::<f64>();
        let rmse = (sq / lit.len().max(1) as f64).sqrt() / mean.max(f64::MIN_POSITIVE);
        points.push(serde_json::json!({
            "samples": n,
            "truth_ms": 1e3 * r.timings.truth_s,
            "relative_rmse": rmse,
        }));
    }
    Ok(serde_json::json!({
        "reference_samples": 16 * samples,
        "reference_truth_ms": 1e3 * reference.timings.truth_s,
        "lit_pixels": lit.len(),
        "points": points,
    }))
}

/// The GPU shading pass's time of `scene` in ms, median of three renders.
fn shade_ms(
    gpu: &harness::gpu::Gpu,
    library: &Source,
    scene: &harness::scene::Scene,
) -> Result<f64, Error> {
    let mut t = (0..3)
        .map(|_| render(gpu, library, scene, 1, &|_| {}).map(|r| 1e3 * r.timings.shade_s))
        .collect::<Result<Vec<_>, _>>()?;
    t.sort_by(f64::total_cmp);
    Ok(t[1])
}

/// Per effect, what removing it saves the GPU's shading pass: each light (by its kind and
/// place in the file) and the environment.
fn per_effect(
    gpu: &harness::gpu::Gpu,
    library: &Source,
    scene: &harness::scene::Scene,
) -> Result<serde_json::Value, Error> {
    let full = shade_ms(gpu, library, scene)?;
    let mut variants = vec![];
    for i in 0..scene.lights.len() {
        let mut without = scene.clone();
        let light = without.lights.remove(i);
        let kind = format!("{light:?}");
        let kind = kind.split([' ', '{']).next().unwrap_or("").to_lowercase();
        variants.push((format!("light {} ({kind})", i + 1), without));
    }
    if scene.environment.is_some() {
        let mut without = scene.clone();
        without.environment = None;
        variants.push(("environment".to_string(), without));
    }
    let effects = variants
        .iter()
        .map(|(effect, without)| {
            let ms = shade_ms(gpu, library, without)?;
            Ok(serde_json::json!({
                "effect": effect,
                "without_ms": ms,
                "saves_ms": full - ms,
            }))
        })
        .collect::<Result<Vec<_>, Error>>()?;
    Ok(serde_json::json!({ "shade_ms": full, "effects": effects }))
}

pub fn run(a: ScenesArgs) -> Result<u8, Error> {
    let scenes = load_scenes(&a.scenes, Some(&a.size))?;
    let gpu = open_gpu(&a.gpu)?;
    let library = Source::shipped();
    let mut rows = Vec::new();
    for scene in &scenes {
        let name = scene.path.display().to_string();
        let r = with_spinner(&format!("{name}: "), |progress| {
            render(&gpu, &library, scene, a.samples, progress)
        })?;
        let t = r.timings;
        let pixels = r.counts().pixels;
        let total = t.gbuffer_s + t.shade_s + t.reference_s;
        let converging = if a.convergence {
            Some(with_spinner(
                &format!("{name}: the truth's convergence "),
                |_| convergence(&gpu, &library, scene, a.samples),
            )?)
        } else {
            None
        };
        let effects = if a.per_effect {
            Some(with_spinner(
                &format!("{name}: each effect's GPU time "),
                |_| per_effect(&gpu, &library, scene),
            )?)
        } else {
            None
        };
        rows.push(serde_json::json!({
            "per_effect": effects,
            "convergence": converging,
            "scene": name,
            "size": [r.width, r.height],
            "pixels": pixels,
            "effects": r.effects,
            "gbuffer_ms": 1e3 * t.gbuffer_s,
            "gpu_shade_ms": 1e3 * t.shade_s,
            "reference_ms": 1e3 * t.reference_s,
            "truth_ms": 1e3 * t.truth_s,
            "checked_pixels_per_s": pixels as f64 / total.max(1e-9),
            "truth_samples": a.samples,
            "peak_mib": peak_mib(),
        }));
    }
    if a.json {
        outln!(
            "{}",
            serde_json::to_string_pretty(&serde_json::json!({
                "adapter": gpu.report(),
                "scenes": rows,
            }))
            .expect("rows are JSON")
        );
        return Ok(0);
    }
    outln!(
        "{:<28} {:>9} {:>10} {:>10} {:>11} {:>10} {:>13} {:>9}",
        "scene",
        "pixels",
        "G-buffer",
        "GPU shade",
        "reference",
        "truth",
        "checked px/s",
        "peak MiB"
    );
    for r in &rows {
        let ms = |k: &str| format!("{:.1} ms", r[k].as_f64().unwrap_or(0.0));
        outln!(
            "{:<28} {:>9} {:>10} {:>10} {:>11} {:>10} {:>13.0} {:>9.0}",
            r["scene"].as_str().unwrap_or(""),
            r["pixels"],
            ms("gbuffer_ms"),
            ms("gpu_shade_ms"),
            ms("reference_ms"),
            ms("truth_ms"),
            r["checked_pixels_per_s"].as_f64().unwrap_or(0.0),
            r["peak_mib"].as_f64().unwrap_or(f64::NAN)
        );
    }
    for r in rows.iter().filter(|r| !r["per_effect"].is_null()) {
        let e = &r["per_effect"];
        let parts: Vec<String> = e["effects"]
            .as_array()
            .into_iter()
            .flatten()
            .map(|x| {
                format!(
                    "{} {:.1} ms",
                    x["effect"].as_str().unwrap_or(""),
                    x["saves_ms"].as_f64().unwrap_or(f64::NAN)
                )
            })
            .collect();
        outln!(
            "{}: GPU shading {:.1} ms; without each effect it saves: {}",
            r["scene"].as_str().unwrap_or(""),
            e["shade_ms"].as_f64().unwrap_or(f64::NAN),
            parts.join(", ")
        );
    }
    for r in rows.iter().filter(|r| !r["convergence"].is_null()) {
        let c = &r["convergence"];
        let points: Vec<String> = c["points"]
            .as_array()
            .into_iter()
            .flatten()
            .map(|p| {
                format!(
                    "{} samples {:.2e} ({:.0} ms)",
                    p["samples"],
                    p["relative_rmse"].as_f64().unwrap_or(f64::NAN),
                    p["truth_ms"].as_f64().unwrap_or(f64::NAN)
                )
            })
            .collect();
        outln!(
            "{}: the truth's RMSE against {} samples: {}",
            r["scene"].as_str().unwrap_or(""),
            c["reference_samples"],
            points.join(", ")
        );
    }
    outln!(
        "checked px/s: pixels over the G-buffer, the GPU's shading and the CPU reference's \
         verdicts (the truth apart, at {} samples per area light and pixel)",
        a.samples
    );
    Ok(0)
}
