//! An 8-bit RGB PNG writer (PNG specification, ISO/IEC 15948): signature, IHDR, one zlib
//! IDAT of unfiltered rows, IEND, each chunk with its CRC-32.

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
    let mut out = b"\x89PNG\r\n\x1a\n".to_vec();
    let mut header = Vec::with_capacity(13);
    header.extend_from_slice(&(width as u32).to_be_bytes());
    header.extend_from_slice(&(height as u32).to_be_bytes());
    // 8 bits per sample, colour type 2 (RGB), deflate, adaptive filtering, no interlace.
    header.extend_from_slice(&[8, 2, 0, 0, 0]);
    chunk(&mut out, b"IHDR", &header);
    let mut raw = Vec::with_capacity(height * (width * 3 + 1));
    for row in rgb8.chunks_exact(width * 3) {
        raw.push(0); // filter type None
        raw.extend_from_slice(row);
    }
    chunk(
        &mut out,
        b"IDAT",
        &miniz_oxide::deflate::compress_to_vec_zlib(&raw, 6),
    );
    chunk(&mut out, b"IEND", &[]);
    write_atomically(path, &out)
}

fn chunk(out: &mut Vec<u8>, kind: &[u8; 4], data: &[u8]) {
    out.extend_from_slice(&(data.len() as u32).to_be_bytes());
    let start = out.len();
    out.extend_from_slice(kind);
    out.extend_from_slice(data);
    let crc = crc32(&out[start..]);
    out.extend_from_slice(&crc.to_be_bytes());
}

/// CRC-32 with the reflected polynomial 0xedb88320, over the chunk type and data.
fn crc32(bytes: &[u8]) -> u32 {
    let mut crc = !0u32;
    for &b in bytes {
        crc ^= u32::from(b);
        for _ in 0..8 {
            crc = (crc >> 1) ^ (0xedb8_8320 & (crc & 1).wrapping_neg());
        }
    }
    !crc
}

#[cfg(test)]
mod tests {
    #[test]
    fn crc32_of_iend_is_the_well_known_value() {
        assert_eq!(super::crc32(b"IEND"), 0xae42_6082);
    }
}
