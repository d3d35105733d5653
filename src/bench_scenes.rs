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
        rows.push(serde_json::json!({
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
    outln!(
        "checked px/s: pixels over the G-buffer, the GPU's shading and the CPU reference's \
         verdicts (the truth apart, at {} samples per area light and pixel)",
        a.samples
    );
    Ok(0)
}
