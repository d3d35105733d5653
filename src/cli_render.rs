//! `pbrcheck render`: a scene on the GPU and by the CPU reference, every pixel judged.

use crate::{count, open_gpu, with_spinner, GpuArgs, ShaderArgs, EXIT_FAIL};
use harness::scene::{compose, output, render};
use harness::shader::Source;
use harness::Error;
use std::path::PathBuf;

#[derive(clap::Args)]
pub struct RenderArgs {
    /// The scene: a TOML file with a [camera], [[material]]s, [[sphere]]s, [[plane]]s,
    /// [[disk]]s, [[rectangle]]s, [[box]]es, [[sweep]]s (a row of spheres over roughness,
    /// metallic or reflectance) and [[light]]s
    /// (point, spot and directional in lumens and lux; sphere, disk, rectangle and tube in
    /// lumens, each with a method, "frostbite" or "monte_carlo"). scenes/ has examples.
    #[arg(value_name = "SCENE.toml")]
    pub scene: PathBuf,
    /// Output folder: gpu.exr, reference.exr, truth.exr and truth_stderr.exr (linear
    /// radiance), PNG previews at the camera's EV100, distance.png (|GPU − reference| in
    /// envelope widths), truth_error.png (|GPU − truth| / truth), verdicts.png (every pixel's
    /// verdict), scene.wgsl (the composed module), compute.wgsl (what the GPU ran),
    /// summary.json and index.html.
    #[arg(long, value_name = "DIR", required_unless_present_any = ["pixel", "emit_wgsl"])]
    pub out: Option<PathBuf>,
    /// Render at W × H pixels instead of the camera's size (at most 4 Mpx).
    #[arg(long, num_args = 2, value_names = ["W", "H"], value_parser = count(1, 1 << 16))]
    pub size: Option<Vec<usize>>,
    /// The ground truth's Monte Carlo iterations per area light and pixel (1 to 65536; each
    /// draws one light and one BRDF sample): its standard error falls as 1/√N.
    #[arg(long, default_value_t = 256, value_parser = count(1, 1 << 16))]
    pub samples: usize,
    /// Write the composed module to FILE: the library functions the scene's lights need and
    /// shade_scene, which sums them (with --shader, the user's functions in their place).
    #[arg(long, value_name = "FILE.wgsl")]
    pub emit_wgsl: Option<PathBuf>,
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
    let scene =
        crate::cli_check::load_scenes(std::slice::from_ref(&a.scene), a.size.as_deref())?.remove(0);
    let library = if a.shader.shaders.is_empty() {
        Source::shipped()
    } else {
        Source::from_files(&a.shader.shaders)?
    };
    if let Some(file) = &a.emit_wgsl {
        let module = compose(&library, &scene)?.module;
        harness::report::write_file(file, module.as_bytes()).map_err(|e| Error::output(file, e))?;
        eprintln!("wrote {}", file.display());
        if a.out.is_none() && a.pixel.is_none() {
            return Ok(0);
        }
    }
    let gpu = open_gpu(&a.gpu)?;
    let r = with_spinner("rendering: ", |progress| {
        render(&gpu, &library, &scene, a.samples, progress)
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
    eprintln!(
        "{}: {}: {}",
        a.scene.display(),
        output::line(&r),
        output::verdict(&r)
    );
    if let Some(out) = &a.out {
        eprintln!("report: {}", out.join("index.html").display());
    }
    Ok(if r.passed() { 0 } else { EXIT_FAIL })
}
