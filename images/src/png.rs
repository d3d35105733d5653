//! An 8-bit RGB PNG writer, through the `png` crate.

use crate::{write_atomically, ImageError};
use std::path::Path;

/// Writes `rgb8` (width x height x 3 bytes, top row first) as a PNG.
pub fn write_png(path: &Path, width: usize, height: usize, rgb8: &[u8]) -> Result<(), ImageError> {
    let invalid = |detail: String| ImageError::Invalid {
        path: path.to_path_buf(),
        detail,
    };
    if width == 0 || height == 0 || width > 1 << 24 || height > 1 << 24 {
        return Err(invalid(format!("cannot write a {width} x {height} PNG")));
    }
    if rgb8.len() != width * height * 3 {
        return Err(invalid(format!(
            "{} bytes for a {width} x {height} RGB image, expected {}",
            rgb8.len(),
            width * height * 3
        )));
    }
    let mut out = Vec::new();
    let mut encoder = png::Encoder::new(&mut out, width as u32, height as u32);
    encoder.set_color(png::ColorType::Rgb);
    encoder.set_depth(png::BitDepth::Eight);
    encoder
        .write_header()
        .and_then(|mut w| w.write_image_data(rgb8))
        .map_err(|e| invalid(e.to_string()))?;
    write_atomically(path, &out)
}
