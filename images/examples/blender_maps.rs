//! Reads the eight Blender studio-light maps (Debian's blender-data) with `images::read` and
//! prints per-channel min / max / mean and the decode time, beside OpenEXR's statistics
//! (tools/openexr_stats.json, written by tools/make_fixtures.py). For reports, not a test.
//!
//! `cargo run --release --example blender_maps [environments-output-dir]`: with a folder,
//! also writes courtyard, sunset and interior, sanitized (negative DWA undershoot clamped to
//! 0) and box-downsampled by 4, as Radiance files. If /tmp/maps/NAME.f32 holds OpenEXR's
//! decode as raw little-endian f32 RGB, it also counts the texels that differ from ours.

use std::path::Path;
use std::time::Instant;

const WORLD: &str = "/usr/share/blender/datafiles/studiolights/world";

fn main() {
    let reference = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tools/openexr_stats.json"
    ))
    .unwrap_or_default();
    for name in [
        "city",
        "courtyard",
        "forest",
        "interior",
        "night",
        "studio",
        "sunrise",
        "sunset",
    ] {
        let path = Path::new(WORLD).join(format!("{name}.exr"));
        let start = Instant::now();
        let image = match images::read(&path) {
            Ok(image) => image,
            Err(e) => {
                println!("{e}");
                continue;
            }
        };
        let seconds = start.elapsed().as_secs_f64();
        println!(
            "{name}: {} x {}, decoded in {:.1} ms",
            image.width,
            image.height,
            seconds * 1e3
        );
        if let Ok(raw) = std::fs::read(format!("/tmp/maps/{name}.f32")) {
            let theirs = raw
                .chunks_exact(4)
                .map(|b| f32::from_le_bytes([b[0], b[1], b[2], b[3]]));
            let ours = image.rgb.iter().flatten();
            let differing = ours
                .zip(theirs)
                .filter(|(a, b)| a.to_bits() != b.to_bits())
                .count();
            println!(
                "  {differing} of {} components differ from OpenEXR's decode",
                image.rgb.len() * 3
            );
        }
        for (k, channel) in ["R", "G", "B"].iter().enumerate() {
            let values = image.rgb.iter().map(|t| f64::from(t[k]));
            let (min, max) = values
                .clone()
                .fold((f64::MAX, f64::MIN), |(lo, hi), v| (lo.min(v), hi.max(v)));
            let mean = values.sum::<f64>() / image.rgb.len() as f64;
            println!("  {channel} ours     min {min:.6e} max {max:.6e} mean {mean:.6e}");
            println!(
                "  {channel} OpenEXR  {}",
                openexr_line(&reference, name, channel)
            );
        }
        if let (Some(dir), true) = (
            std::env::args().nth(1),
            ["courtyard", "sunset", "interior"].contains(&name),
        ) {
            let out = Path::new(&dir).join(format!("{name}.hdr"));
            let (clean, warnings) =
                images::sanitize(image, &path).unwrap_or_else(|e| panic!("{e}"));
            warnings.iter().for_each(|w| println!("  {w}"));
            images::write_hdr(&out, &clean.downsample_box(4)).unwrap_or_else(|e| panic!("{e}"));
            println!("  wrote {}", out.display());
        }
    }
}

/// The [min, max, mean] triple of one map's channel from the JSON, as printed text.
fn openexr_line(json: &str, map: &str, channel: &str) -> String {
    let Some(at) = json.find(&format!("\"{map}\"")) else {
        return "(no reference)".into();
    };
    let rest = &json[at..];
    let Some(c) = rest.find(&format!("\"{channel}\"")) else {
        return "(no reference)".into();
    };
    let values = &rest[c..];
    let (open, close) = (values.find('[').unwrap_or(0), values.find(']').unwrap_or(0));
    let numbers: Vec<f64> = values[open + 1..close]
        .split(',')
        .filter_map(|v| v.trim().parse().ok())
        .collect();
    match numbers[..] {
        [min, max, mean] => format!("min {min:.6e} max {max:.6e} mean {mean:.6e}"),
        _ => "(no reference)".into(),
    }
}
