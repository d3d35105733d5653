//! Portable Float Map: "PF" (RGB) or "Pf" (grey), width and height, then a scale whose sign
//! gives the byte order (negative: little endian), then f32 rows from bottom to top. The
//! scale's magnitude is ignored, as most readers do: texels are taken as stored.

use crate::{check_writable, checked_size, write_atomically, Fault, Image, ImageError};
use std::path::Path;

pub(crate) fn decode(bytes: &[u8]) -> Result<Image, Fault> {
    let channels = if bytes.starts_with(b"PF") { 3 } else { 1 };
    // Three whitespace-separated tokens after the magic, then exactly one whitespace byte.
    let mut pos = 2;
    let mut tokens = Vec::new();
    while tokens.len() < 3 {
        let start = pos
            + bytes[pos.min(bytes.len())..]
                .iter()
                .take_while(|b| b.is_ascii_whitespace())
                .count();
        let len = bytes[start.min(bytes.len())..]
            .iter()
            .take(32)
            .take_while(|b| !b.is_ascii_whitespace())
            .count();
        if start + len >= bytes.len() {
            return Err(Fault::Truncated(format!(
                "the PFM header ends after {} of its 3 fields",
                tokens.len()
            )));
        }
        tokens.push(String::from_utf8_lossy(&bytes[start..start + len]).into_owned());
        pos = start + len;
    }
    if !bytes[2].is_ascii_whitespace() {
        return Err(Fault::Invalid(
            "PFM magic is not followed by whitespace".into(),
        ));
    }
    pos += 1;
    let bad = |what: &str, token: &str| Fault::Invalid(format!("bad PFM {what} '{token}'"));
    let width: usize = tokens[0].parse().map_err(|_| bad("width", &tokens[0]))?;
    let height: usize = tokens[1].parse().map_err(|_| bad("height", &tokens[1]))?;
    let scale: f32 = tokens[2].parse().map_err(|_| bad("scale", &tokens[2]))?;
    if scale == 0.0 || !scale.is_finite() {
        return Err(bad("scale", &tokens[2]));
    }
    let texels = checked_size(width, height)?;
    let needed = texels * channels * 4;
    let data = bytes.get(pos..pos + needed).ok_or_else(|| {
        Fault::Truncated(format!(
            "{width} x {height} PFM needs {needed} data bytes after byte {pos}, file has {}",
            bytes.len()
        ))
    })?;
    // more bytes than the header's size needs: most often a header that is not the data's
    if bytes.len() > pos + needed {
        return Err(Fault::Invalid(format!(
            "{width} x {height} PFM needs {needed} data bytes after byte {pos}, file has {} more",
            bytes.len() - pos - needed
        )));
    }
    let value = |b: &[u8]| {
        let b = [b[0], b[1], b[2], b[3]];
        if scale < 0.0 {
            f32::from_le_bytes(b)
        } else {
            f32::from_be_bytes(b)
        }
    };
    let mut rgb = Vec::with_capacity(texels);
    // Stored bottom row first; images here are top row first.
    for row in data.chunks_exact(width * channels * 4).rev() {
        for texel in row.chunks_exact(channels * 4) {
            rgb.push(if channels == 3 {
                [
                    value(&texel[0..4]),
                    value(&texel[4..8]),
                    value(&texel[8..12]),
                ]
            } else {
                [value(texel); 3]
            });
        }
    }
    Ok(Image { width, height, rgb })
}

/// Writes an RGB PFM, little endian (scale -1), exactly.
pub fn write_pfm(path: &Path, image: &Image) -> Result<(), ImageError> {
    check_writable(path, image)?;
    let mut out = format!("PF\n{} {}\n-1.0\n", image.width, image.height).into_bytes();
    for row in image.rgb.chunks_exact(image.width).rev() {
        for c in row.iter().flatten() {
            out.extend_from_slice(&c.to_le_bytes());
        }
    }
    write_atomically(path, &out)
}
