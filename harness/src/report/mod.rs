//! Reports: the terminal table, index.html, summary.json and junit.xml.

mod folder;
mod html;
mod junit;
pub mod plot;
mod text;

use crate::check::KernelStats;
use crate::gpu::AdapterReport;
use std::path::Path;

pub use folder::{check_writable, write_folder, write_folder_with};
pub use html::{bake_file_stem, ibl_page, lights_page, Extras, SceneEntry};
pub use text::{escape, failed_verdicts, table, table_row};

/// Write `contents` to `dir/name` through a temporary file and a rename, so an interrupted run
/// never leaves half a file.
pub fn write_atomic(dir: &Path, name: &str, contents: &[u8]) -> std::io::Result<()> {
    std::fs::create_dir_all(dir)?;
    let tmp = dir.join(format!(".{name}.tmp-{}", std::process::id()));
    std::fs::write(&tmp, contents)?;
    std::fs::rename(&tmp, dir.join(name))
}

/// Write the file `path` whole (`write_atomic` in its folder).
pub fn write_file(path: &Path, contents: &[u8]) -> std::io::Result<()> {
    let dir = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    let name = path
        .file_name()
        .and_then(|n| n.to_str())
        .ok_or_else(|| std::io::Error::other("not a file name"))?;
    write_atomic(dir, name, contents)
}

/// A baked part's two pictures: STEM.png, the GPU's values exposed to a mean of middle grey, and
/// STEM-ratio.png, |GPU − CPU| / bound per texel (grey up to 1 on a square-root scale, red beyond).
fn write_bake_images(
    d: &Path,
    stem: &str,
    image: &crate::bake::check::BakeImage,
) -> std::io::Result<()> {
    let io = |e: images::ImageError| std::io::Error::other(e.to_string());
    let picture = images::Image {
        width: image.width,
        height: image.height,
        rgb: image.gpu.clone(),
    };
    let k = images::auto_exposure(&picture);
    let (w, h) = (image.width, image.height);
    images::write_png(
        &d.join(format!("{stem}.png")),
        w,
        h,
        &images::to_srgb8(&picture, k),
    )
    .map_err(io)?;
    let ratio: Vec<u8> = image
        .ratio
        .iter()
        .flat_map(|&r| {
            if r <= 1.0 {
                let g = (255.0 * r.max(0.0).sqrt()) as u8;
                [g, g, g]
            } else {
                [255, 0, 0]
            }
        })
        .collect();
    images::write_png(&d.join(format!("{stem}-ratio.png")), w, h, &ratio).map_err(io)
}

/// index.html, summary.json, junit.xml and one CSV per kernel with its worst case (the input of
/// the `pbrcheck eval` command that reproduces it), written as one folder (`write_folder`).
pub fn write_check_report(
    dir: &Path,
    all: &[KernelStats],
    adapter: &AdapterReport,
    command: &str,
    seed: u64,
    extras: &Extras,
    scene_folders: &dyn Fn(&Path) -> std::io::Result<()>,
) -> std::io::Result<()> {
    let kernels = crate::kernel::registry();
    let mut files = Vec::new();
    for s in all {
        let kernel = kernels
            .iter()
            .find(|k| k.name == s.kernel && k.in_stride() > 0);
        if let (Some(w), Some(k)) = (&s.worst, kernel) {
            let mut csv = k.param_columns().join(",");
            csv.push('\n');
            let vals: Vec<String> = w.args.iter().map(|x| format!("{x:e}")).collect();
            csv.push_str(&vals.join(","));
            csv.push('\n');
            files.push((format!("worst-{}.csv", s.kernel), csv.into_bytes()));
        }
    }
    let summary = serde_json::json!({
        "tool": "pbrcheck",
        "version": env!("CARGO_PKG_VERSION"),
        "format": 2,
        "command": command,
        "seed": seed,
        "adapter": adapter,
        "pass": all.iter().all(|s| s.pass())
            && extras.bakes.iter().all(|b| b.pass())
            && extras.scenes.iter().all(|s| s.passed),
        "kernels": all,
        "bakes": extras.bakes,
        "lights": extras.lights,
        "ibl": extras.ibl,
        "scenes": extras.scenes.iter().map(|s| &s.summary).collect::<Vec<_>>(),
    });
    let summary = serde_json::to_string_pretty(&summary).map_err(std::io::Error::other)?;
    files.push(("summary.json".into(), summary.into_bytes()));
    files.push((
        "junit.xml".into(),
        junit::junit(all, extras.bakes, extras.scenes).into_bytes(),
    ));
    let page = html::check_page(all, adapter, command, extras);
    files.push(("index.html".into(), page.into_bytes()));
    write_folder_with(dir, |d| {
        for (name, contents) in &files {
            std::fs::write(d.join(name), contents)?;
        }
        for b in extras.bakes {
            if let Some(image) = &b.image {
                write_bake_images(d, &bake_file_stem(b), image)?;
            }
        }
        scene_folders(&d.join("scenes"))
    })
}
