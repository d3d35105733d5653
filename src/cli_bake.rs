//! `pbrcheck bake`: an environment's image based lighting, baked on the GPU, as files.

use crate::{open_gpu, GpuArgs};
use harness::bake::skybox::{draw_skybox, Camera};
use harness::bake::{bake_dfg, bake_environment, DfgAxis, DFG_BAKE_SAMPLES};
use harness::shader::{Program, Source};
use harness::Error;
use images::{auto_exposure as exposure, Image};
use std::path::{Path, PathBuf};

#[derive(clap::Args)]
pub struct BakeArgs {
    /// The environment: an equirectangular .hdr, .exr (DWAA/DWAB included) or .pfm, a
    /// vertical-cross .pfm probe, a shipped map (courtyard, interior, sunset) or a synthetic one
    /// (white, black, sun).
    #[arg(value_name = "ENV")]
    pub environment: String,
    /// Face width of the cubemap, a power of two from 2 to 2048 (its mip chain in RGBA f32 is
    /// 6 · 16 · 4/3 · size² bytes: 537 MB at 2048, and the CPU keeps a copy).
    #[arg(long, default_value_t = 128, value_parser = crate::count(2, 2048))]
    pub size: usize,
    /// Prefiltered levels (level 0 is the environment; the last is r = 1) [default: 6, or the
    /// whole mip chain of a smaller cube].
    #[arg(long)]
    pub levels: Option<usize>,
    /// Hammersley samples per prefiltered texel, 1 to 65536.
    #[arg(long, default_value_t = 1024, value_parser = clap::value_parser!(u32).range(1..=65536))]
    pub samples: u32,
    /// DFG table size (texels per side), 1 to 1024 (the bake's check interprets every texel).
    #[arg(long, default_value_t = 128, value_parser = crate::count(1, 1024))]
    pub dfg_size: usize,
    /// Output folder: dfg.exr (DFG1, DFG2, Burley albedo in R, G, B; ⟨n·v⟩ across, r up),
    /// prefiltered-N.exr per level (the six faces side by side in Vulkan's order +x, −x, +y,
    /// −y, +z, −z), sh9.json (irradiance coefficients), skybox.exr (the environment as a
    /// pinhole camera sees it, looking toward −z with a 60° vertical field, drawn on the GPU by
    /// skybox_radiance), and a PNG preview of each.
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
    #[command(flatten)]
    pub gpu: GpuArgs,
}

/// The skybox view `bake` draws, in pixels (2:1: at 60° vertical, 98° across).
const SKYBOX_SIZE: (usize, usize) = (512, 256);

pub fn run(a: BakeArgs) -> Result<u8, Error> {
    if a.size < 2 || !a.size.is_power_of_two() {
        return Err(Error::input(format!(
            "--size {}: must be a power of two of at least 2",
            a.size
        )));
    }
    let chain = a.size.trailing_zeros() as usize + 1;
    let levels = a.levels.unwrap_or(chain.min(6));
    if levels == 0 || levels > chain {
        return Err(Error::input(format!(
            "--levels {levels}: must be between 1 and {chain} for faces of {} px",
            a.size
        )));
    }
    harness::report::check_writable(&a.out).map_err(|e| Error::output(&a.out, e))?;
    let gpu = open_gpu(&a.gpu)?;
    let program = Program::compile(Source::shipped())?;
    let bar = indicatif::ProgressBar::new_spinner();
    bar.enable_steady_tick(std::time::Duration::from_millis(200));
    bar.set_message(format!("prefiltering {}", a.environment));
    let (baked, hit) = bake_environment(&gpu, &program, &a.environment, a.size, levels, a.samples)?;
    bar.set_message("DFG table");
    let (dfg, dfg_hit) = bake_dfg(
        &gpu,
        &program,
        a.dfg_size,
        DfgAxis::Roughness,
        DFG_BAKE_SAMPLES,
    )?;
    bar.set_message("skybox");
    let (sky_w, sky_h) = SKYBOX_SIZE;
    let sky = draw_skybox(&gpu, &program, &baked.cube, &Camera::DEFAULT, SKYBOX_SIZE)?;
    bar.finish_and_clear();
    for w in &baked.warnings {
        eprintln!("warning: {w}");
    }
    // the images, each as NAME.exr and a NAME.png preview at its exposure, written as one
    // folder with sh9.json at the end
    let mut pairs: Vec<(String, Image, f32)> = Vec::new();
    let dfg_image = Image {
        width: dfg.size,
        height: dfg.size,
        // row 0 of the image is the top: r = 1 there
        rgb: (0..dfg.size)
            .rev()
            .flat_map(|j| dfg.texels[j * dfg.size..(j + 1) * dfg.size].to_vec())
            .collect(),
    };
    pairs.push(("dfg".into(), dfg_image, 1.0));
    for (m, level) in baked.ld.levels.iter().enumerate() {
        let w = level.width;
        let mut rgb = vec![[0f32; 3]; 6 * w * w];
        for (f, face) in level.faces.iter().enumerate() {
            for j in 0..w {
                rgb[j * 6 * w + f * w..j * 6 * w + (f + 1) * w]
                    .copy_from_slice(&face[j * w..(j + 1) * w]);
            }
        }
        let image = Image {
            width: 6 * w,
            height: w,
            rgb,
        };
        let e = exposure(&image);
        pairs.push((format!("prefiltered-{m}"), image, e));
    }
    let sky = Image {
        width: sky_w,
        height: sky_h,
        rgb: sky,
    };
    let e = exposure(&sky);
    pairs.push(("skybox".into(), sky, e));
    let sh = serde_json::json!({
        "environment": baked.name,
        "order": ["Y00", "Y1-1", "Y10", "Y11", "Y2-2", "Y2-1", "Y20", "Y21", "Y22"],
        "coefficients": baked.sh,
        "use": "irradiance_sh9(n, c0, ..., c8) in shaders/ibl.wgsl; Lambert radiance = albedo E / pi",
    });
    let sh = serde_json::to_string_pretty(&sh).expect("coefficients are JSON");
    harness::report::write_folder_with(&a.out, |d| {
        for (name, image, exposure) in &pairs {
            write_pair(d, name, image, *exposure)
                .map_err(|e| std::io::Error::other(e.to_string()))?;
        }
        std::fs::write(d.join("sh9.json"), &sh)
    })
    .map_err(|e| Error::output(&a.out, e))?;
    let cached = |h: bool| if h { " (from the cache)" } else { "" };
    eprintln!(
        "baked {}: {} prefiltered levels of {} px{}, DFG {}²{} into {}",
        baked.name,
        baked.ld.levels.len(),
        a.size,
        cached(hit),
        dfg.size,
        cached(dfg_hit),
        a.out.display()
    );
    Ok(0)
}

/// An exposure that maps the image's mean luminance to 0.18 (for previews only).
/// NAME.exr (exact values) and NAME.png (a preview at the given exposure).
fn write_pair(dir: &Path, name: &str, image: &Image, exposure: f32) -> Result<(), Error> {
    let exr = dir.join(format!("{name}.exr"));
    images::write_exr(&exr, image)?;
    let png = dir.join(format!("{name}.png"));
    images::write_png(
        &png,
        image.width,
        image.height,
        &images::to_srgb8(image, exposure),
    )?;
    Ok(())
}
