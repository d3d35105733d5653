//! `pbrcheck render`: a scene on the GPU and by the CPU reference, every pixel judged.

use crate::{open_gpu, with_spinner, GpuArgs, ShaderArgs, EXIT_FAIL};
use harness::scene::{output, render, Scene};
use harness::shader::Source;
use harness::Error;
use std::path::PathBuf;

#[derive(clap::Args)]
pub struct RenderArgs {
    /// The scene: a TOML file with a [camera], [[material]]s, [[sphere]]s, [[plane]]s,
    /// [[sweep]]s (a row of spheres over roughness, metallic or reflectance) and [[light]]s
    /// (point, spot, directional, in lumens and lux). scenes/ has examples.
    #[arg(value_name = "SCENE.toml")]
    pub scene: PathBuf,
    /// Output folder: gpu.exr and reference.exr (linear radiance), their PNG previews at the
    /// camera's EV100, distance.png (|GPU − reference| in envelope widths), verdicts.png (every
    /// pixel's verdict), scene.wgsl (what the GPU ran), summary.json and index.html.
    #[arg(long, value_name = "DIR", required_unless_present = "pixel")]
    pub out: Option<PathBuf>,
    /// Print one pixel (x from the left, y from the top) as JSON instead: its inputs to
    /// shade_scene, the GPU's value, the envelope, the reference and its verdicts. summary.json
    /// gives this command for each failing pixel.
    #[arg(long, value_name = "X,Y", value_parser = parse_pixel)]
    pub pixel: Option<(usize, usize)>,
    #[command(flatten)]
    pub shader: ShaderArgs,
    #[command(flatten)]
    pub gpu: GpuArgs,
}

fn parse_pixel(s: &str) -> Result<(usize, usize), String> {
    let (x, y) = s
        .split_once(',')
        .ok_or_else(|| format!("{s:?}: a pixel is X,Y"))?;
    let n = |t: &str| {
        t.trim()
            .parse::<usize>()
            .map_err(|_| format!("{s:?}: X and Y are whole numbers"))
    };
    Ok((n(x)?, n(y)?))
}

pub fn run(a: RenderArgs) -> Result<u8, Error> {
    if let Some(out) = &a.out {
        harness::report::check_writable(out).map_err(|e| Error::output(out, e))?;
    }
    let scene = Scene::load(&a.scene)?;
    let library = if a.shader.shaders.is_empty() {
        Source::shipped()
    } else {
        Source::from_files(&a.shader.shaders)?
    };
    let gpu = open_gpu(&a.gpu)?;
    let r = with_spinner("rendering: ", |progress| {
        render(&gpu, &library, &scene, progress)
    })?;
    if let Some((x, y)) = a.pixel {
        if x >= r.width || y >= r.height {
            return Err(Error::input(format!(
                "--pixel {x},{y}: the image is {} × {}",
                r.width, r.height
            )));
        }
        match &r.pixels[y * r.width + x] {
            Some(p) => outln!(
                "{}",
                serde_json::to_string_pretty(p).expect("a pixel is JSON")
            ),
            None => outln!("{{\"x\": {x}, \"y\": {y}, \"sees\": null}}"),
        }
    }
    let command = std::env::args().collect::<Vec<_>>().join(" ");
    if let Some(out) = &a.out {
        output::write(out, &scene, &r, &command, &library.shader_flags())
            .map_err(|e| Error::output(out, e))?;
    }
    let c = r.counts();
    eprintln!(
        "{}: {} × {}, {} pixels judged ({}); conformance {} failing, correctness {}, \
         stability {}; worst {:.1} ULP: {}",
        a.scene.display(),
        r.width,
        r.height,
        c.judged,
        r.effects.join(", "),
        c.conformance_failures,
        c.correctness_failures,
        c.stability_failures,
        c.worst_ulp,
        if r.passed() { "PASS" } else { "FAIL" }
    );
    if let Some(out) = &a.out {
        eprintln!("report: {}", out.join("index.html").display());
    }
    Ok(if r.passed() { 0 } else { EXIT_FAIL })
}
