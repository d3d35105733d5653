//! KTX 2.0 (Khronos Texture Container, version 2) for what IBL bakers write: uncompressed float
//! (and 8-bit UNORM) RGB(A) textures, one layer, one or six faces (a cubemap's in KTX's order
//! +x, −x, +y, −y, +z, −z, which is Vulkan's), any number of mip levels; no supercompression or
//! zlib's (scheme 3). Everything else (block compression, BasisLZ, Zstandard, arrays, 3D) is an
//! [`ImageError::Unsupported`] and malformed bytes an `Invalid` or `Truncated`, never a panic.
//!
//! Layout (KTX 2.0 specification, section 3): the 12-byte identifier; nine u32 (vkFormat,
//! typeSize, pixelWidth, pixelHeight, pixelDepth, layerCount, faceCount, levelCount,
//! supercompressionScheme); the index (dfd offset and length, kvd offset and length as u32, sgd
//! offset and length as u64); then per level (offset, length, uncompressed length) as u64. A
//! level's data is its faces one after the other, each row-major with the first row first
//! (KTX's default orientation "rd": right, down) and no row padding.

use crate::{Fault, ImageError, MAX_TEXELS};
use std::path::Path;

/// The file's first 12 bytes.
pub const IDENTIFIER: [u8; 12] = [
    0xab, 0x4b, 0x54, 0x58, 0x20, 0x32, 0x30, 0xbb, 0x0d, 0x0a, 0x1a, 0x0a,
];

/// The Vulkan formats read (VkFormat values).
pub const VK_FORMAT_R8G8B8A8_UNORM: u32 = 37;
pub const VK_FORMAT_R16G16B16_SFLOAT: u32 = 90;
pub const VK_FORMAT_R16G16B16A16_SFLOAT: u32 = 97;
pub const VK_FORMAT_R32G32B32_SFLOAT: u32 = 106;
pub const VK_FORMAT_R32G32B32A32_SFLOAT: u32 = 109;
pub const VK_FORMAT_B10G11R11_UFLOAT_PACK32: u32 = 122;

/// Supercompression schemes.
const SUPERCOMPRESSION_NONE: u32 = 0;
const SUPERCOMPRESSION_ZLIB: u32 = 3;

/// One mip level: `faces` images of width × height RGB texels, row-major, first row first.
#[derive(Clone, Debug, PartialEq)]
pub struct Ktx2Level {
    pub width: usize,
    pub height: usize,
    pub faces: Vec<Vec<[f32; 3]>>,
}

/// A decoded texture: its format, and its levels, level 0 (the largest) first. Alpha is dropped.
#[derive(Clone, Debug, PartialEq)]
pub struct Ktx2Texture {
    pub vk_format: u32,
    pub levels: Vec<Ktx2Level>,
}

impl Ktx2Texture {
    pub fn face_count(&self) -> usize {
        self.levels.first().map_or(0, |l| l.faces.len())
    }
}

/// Bytes per texel and channels stored, for a format read.
fn format_layout(vk_format: u32) -> Option<(usize, usize, usize)> {
    // (bytes per texel, channels, bytes per channel); 0 channel bytes = packed.
    match vk_format {
        VK_FORMAT_R8G8B8A8_UNORM => Some((4, 4, 1)),
        VK_FORMAT_R16G16B16_SFLOAT => Some((6, 3, 2)),
        VK_FORMAT_R16G16B16A16_SFLOAT => Some((8, 4, 2)),
        VK_FORMAT_R32G32B32_SFLOAT => Some((12, 3, 4)),
        VK_FORMAT_R32G32B32A32_SFLOAT => Some((16, 4, 4)),
        VK_FORMAT_B10G11R11_UFLOAT_PACK32 => Some((4, 3, 0)),
        _ => None,
    }
}

/// An unsigned float with `mantissa` bits and a 5-bit exponent (bias 15), as in B10G11R11.
fn small_float(bits: u32, mantissa: u32) -> f32 {
    let e = (bits >> mantissa) & 0x1f;
    let m = bits & ((1 << mantissa) - 1);
    let scale = (1u32 << mantissa) as f32;
    match e {
        0 => m as f32 / scale * f32::powi(2.0, -14),
        0x1f => {
            if m == 0 {
                f32::INFINITY
            } else {
                f32::NAN
            }
        }
        _ => (1.0 + m as f32 / scale) * f32::powi(2.0, e as i32 - 15),
    }
}

fn texel(vk_format: u32, b: &[u8]) -> [f32; 3] {
    let f32_at =
        |k: usize| f32::from_le_bytes([b[4 * k], b[4 * k + 1], b[4 * k + 2], b[4 * k + 3]]);
    let f16_at =
        |k: usize| half::f16::from_bits(u16::from_le_bytes([b[2 * k], b[2 * k + 1]])).to_f32();
    match vk_format {
        VK_FORMAT_R8G8B8A8_UNORM => [0, 1, 2].map(|k| b[k] as f32 / 255.0),
        VK_FORMAT_R16G16B16_SFLOAT | VK_FORMAT_R16G16B16A16_SFLOAT => [0, 1, 2].map(f16_at),
        VK_FORMAT_B10G11R11_UFLOAT_PACK32 => {
            let p = u32::from_le_bytes([b[0], b[1], b[2], b[3]]);
            [
                small_float(p & 0x7ff, 6),
                small_float((p >> 11) & 0x7ff, 6),
                small_float(p >> 22, 5),
            ]
        }
        _ => [0, 1, 2].map(f32_at),
    }
}

struct Reader<'a> {
    bytes: &'a [u8],
}

impl Reader<'_> {
    fn u32(&self, at: usize) -> Result<u32, Fault> {
        self.bytes
            .get(at..at + 4)
            .map(|b| u32::from_le_bytes([b[0], b[1], b[2], b[3]]))
            .ok_or_else(|| Fault::Truncated(format!("header ends before byte {}", at + 4)))
    }

    fn u64(&self, at: usize) -> Result<u64, Fault> {
        self.bytes
            .get(at..at + 8)
            .map(|b| u64::from_le_bytes(b.try_into().unwrap_or([0; 8])))
            .ok_or_else(|| Fault::Truncated(format!("level index ends before byte {}", at + 8)))
    }
}

/// Reads a KTX2 file.
pub fn read_ktx2(path: &Path) -> Result<Ktx2Texture, ImageError> {
    let bytes = std::fs::read(path).map_err(|source| ImageError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    decode_ktx2(&bytes, path)
}

/// `read_ktx2` for bytes in memory, named `path` in errors.
pub fn decode_ktx2(bytes: &[u8], path: &Path) -> Result<Ktx2Texture, ImageError> {
    decode(bytes).map_err(|f| f.at(path))
}

fn orientation(bytes: &[u8]) -> Option<String> {
    // Key/value data: repeated (u32 length, key NUL value, padding to 4).
    let mut at = 0;
    while at + 4 <= bytes.len() {
        let n = u32::from_le_bytes(bytes[at..at + 4].try_into().ok()?) as usize;
        let pair = bytes.get(at + 4..at + 4 + n)?;
        if let Some(nul) = pair.iter().position(|&b| b == 0) {
            if &pair[..nul] == b"KTXorientation" {
                let value = &pair[nul + 1..];
                let end = value.iter().position(|&b| b == 0).unwrap_or(value.len());
                return Some(String::from_utf8_lossy(&value[..end]).into_owned());
            }
        }
        at += 4 + n.div_ceil(4) * 4;
    }
    None
}

fn decode(bytes: &[u8]) -> Result<Ktx2Texture, Fault> {
    if bytes.len() < 12 || bytes[..12] != IDENTIFIER {
        if bytes.starts_with(&[0xab, 0x4b, 0x54, 0x58, 0x20, 0x31, 0x31]) {
            return Err(Fault::Unsupported(
                "KTX 1.1 file (only KTX 2.0 is read)".into(),
            ));
        }
        return Err(Fault::Invalid(
            "not a KTX 2.0 file (wrong identifier)".into(),
        ));
    }
    let r = Reader { bytes };
    let h: Vec<u32> = (0..9)
        .map(|k| r.u32(12 + 4 * k))
        .collect::<Result<_, _>>()?;
    let [vk_format, type_size, width, height, depth, layers, faces, levels, scheme] =
        [h[0], h[1], h[2], h[3], h[4], h[5], h[6], h[7], h[8]];
    let (texel_bytes, _, channel_bytes) = format_layout(vk_format).ok_or_else(|| {
        Fault::Unsupported(format!(
            "vkFormat {vk_format} (read: R8G8B8A8_UNORM, R16G16B16(A16)_SFLOAT, R32G32B32(A32)_SFLOAT, B10G11R11_UFLOAT)"
        ))
    })?;
    let expected_type_size = if channel_bytes == 0 { 4 } else { channel_bytes };
    if type_size as usize != expected_type_size {
        return Err(Fault::Invalid(format!(
            "typeSize {type_size} for vkFormat {vk_format} (expected {expected_type_size})"
        )));
    }
    if depth > 1 {
        return Err(Fault::Unsupported(format!("3D texture (depth {depth})")));
    }
    if layers > 1 {
        return Err(Fault::Unsupported(format!(
            "texture array ({layers} layers)"
        )));
    }
    if faces != 1 && faces != 6 {
        return Err(Fault::Invalid(format!("faceCount {faces} (1 or 6)")));
    }
    if faces == 6 && width != height {
        return Err(Fault::Invalid(format!(
            "cubemap faces of {width} x {height} (must be square)"
        )));
    }
    let (width, height) = (width as usize, height.max(1) as usize);
    crate::checked_size(width, height)?;
    if width.saturating_mul(height).saturating_mul(faces as usize) > MAX_TEXELS {
        return Err(Fault::Invalid(format!(
            "absurd size {width} x {height} x {faces} faces"
        )));
    }
    let levels = levels.max(1) as usize;
    let max_levels = usize::BITS as usize - width.max(height).leading_zeros() as usize;
    if levels > max_levels {
        return Err(Fault::Invalid(format!(
            "{levels} levels for a {width} x {height} texture (at most {max_levels})"
        )));
    }
    match scheme {
        SUPERCOMPRESSION_NONE | SUPERCOMPRESSION_ZLIB => {}
        1 => return Err(Fault::Unsupported("BasisLZ supercompression".into())),
        2 => return Err(Fault::Unsupported("Zstandard supercompression".into())),
        s => return Err(Fault::Unsupported(format!("supercompression scheme {s}"))),
    }
    let (kvd_offset, kvd_length) = (r.u32(56)? as usize, r.u32(60)? as usize);
    if kvd_length > 0 {
        let kvd = bytes
            .get(kvd_offset..kvd_offset.saturating_add(kvd_length))
            .ok_or_else(|| Fault::Truncated("key/value data runs past the end".into()))?;
        if let Some(o) = orientation(kvd) {
            if !o.starts_with("rd") {
                return Err(Fault::Unsupported(format!(
                    "KTXorientation \"{o}\" (only \"rd\", the default, is read)"
                )));
            }
        }
    }
    let mut out = Vec::with_capacity(levels);
    for m in 0..levels {
        let at = 80 + 24 * m;
        let (offset, length, uncompressed) = (r.u64(at)?, r.u64(at + 8)?, r.u64(at + 16)?);
        let (w, hh) = ((width >> m).max(1), (height >> m).max(1));
        let face_bytes = w * hh * texel_bytes;
        let need = face_bytes * faces as usize;
        let data = usize::try_from(offset)
            .ok()
            .zip(usize::try_from(length).ok())
            .and_then(|(o, l)| bytes.get(o..o.checked_add(l)?))
            .ok_or_else(|| {
                Fault::Truncated(format!(
                    "level {m}'s {length} bytes at {offset} run past the end ({} bytes)",
                    bytes.len()
                ))
            })?;
        let inflated;
        let data = if scheme == SUPERCOMPRESSION_ZLIB {
            inflated = miniz_oxide::inflate::decompress_to_vec_zlib_with_limit(data, need)
                .map_err(|e| Fault::Invalid(format!("level {m}: zlib stream: {e:?}")))?;
            &inflated[..]
        } else {
            data
        };
        if data.len() != need || uncompressed as usize != need {
            return Err(Fault::Invalid(format!(
                "level {m} holds {} bytes (uncompressed length {uncompressed}), expected {need} for {faces} face(s) of {w} x {hh}",
                data.len()
            )));
        }
        let faces = data
            .chunks(face_bytes)
            .map(|f| f.chunks(texel_bytes).map(|t| texel(vk_format, t)).collect())
            .collect();
        out.push(Ktx2Level {
            width: w,
            height: hh,
            faces,
        });
    }
    Ok(Ktx2Texture {
        vk_format,
        levels: out,
    })
}

/// Encodes a texture as KTX2, uncompressed, in R32G32B32A32_SFLOAT or R16G16B16A16_SFLOAT
/// (alpha 1), with no data format descriptor contents beyond its size word (enough for this
/// reader and for tests; not a full-featured writer). Each level's sizes must halve from level 0.
pub fn encode_ktx2(texture: &Ktx2Texture, vk_format: u32) -> Vec<u8> {
    let half = vk_format == VK_FORMAT_R16G16B16A16_SFLOAT;
    let (type_size, texel_bytes) = if half { (2u32, 8usize) } else { (4, 16) };
    let first = &texture.levels[0];
    let faces = first.faces.len() as u32;
    let levels = texture.levels.len();
    let mut out = IDENTIFIER.to_vec();
    let format = if half {
        VK_FORMAT_R16G16B16A16_SFLOAT
    } else {
        VK_FORMAT_R32G32B32A32_SFLOAT
    };
    for v in [
        format,
        type_size,
        first.width as u32,
        first.height as u32,
        0,
        0,
        faces,
        levels as u32,
        0,
    ] {
        out.extend_from_slice(&v.to_le_bytes());
    }
    let dfd_offset = 80 + 24 * levels;
    // Index: a 4-byte DFD (its own total size only), no kvd, no sgd.
    for v in [dfd_offset as u32, 4, 0, 0] {
        out.extend_from_slice(&v.to_le_bytes());
    }
    out.extend_from_slice(&[0u8; 16]);
    let mut at = dfd_offset + 4;
    let mut data = Vec::new();
    for l in &texture.levels {
        // Levels aligned to lcm(texel size, 4) = the texel size.
        while !at.is_multiple_of(texel_bytes) {
            at += 1;
            data.push(0u8);
        }
        let mut level = Vec::new();
        for f in &l.faces {
            for t in f {
                for c in [t[0], t[1], t[2], 1.0] {
                    if half {
                        level.extend_from_slice(&half::f16::from_f32(c).to_bits().to_le_bytes());
                    } else {
                        level.extend_from_slice(&c.to_le_bytes());
                    }
                }
            }
        }
        let n = level.len() as u64;
        out.extend_from_slice(&(at as u64).to_le_bytes());
        out.extend_from_slice(&n.to_le_bytes());
        out.extend_from_slice(&n.to_le_bytes());
        at += level.len();
        data.extend_from_slice(&level);
    }
    out.extend_from_slice(&4u32.to_le_bytes());
    out.extend_from_slice(&data);
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cube(width: usize, levels: usize) -> Ktx2Texture {
        Ktx2Texture {
            vk_format: VK_FORMAT_R32G32B32A32_SFLOAT,
            levels: (0..levels)
                .map(|m| {
                    let w = (width >> m).max(1);
                    Ktx2Level {
                        width: w,
                        height: w,
                        faces: (0..6)
                            .map(|f| {
                                (0..w * w)
                                    .map(|k| [f as f32, m as f32, k as f32 + 0.25])
                                    .collect()
                            })
                            .collect(),
                    }
                })
                .collect(),
        }
    }

    #[test]
    fn round_trip_f32_and_f16() {
        let t = cube(8, 4);
        let p = Path::new("t.ktx2");
        assert_eq!(
            decode_ktx2(&encode_ktx2(&t, VK_FORMAT_R32G32B32A32_SFLOAT), p).unwrap(),
            t
        );
        // Every value here is a small integer plus 0.25: exact in binary16.
        let h = decode_ktx2(&encode_ktx2(&t, VK_FORMAT_R16G16B16A16_SFLOAT), p).unwrap();
        assert_eq!(h.vk_format, VK_FORMAT_R16G16B16A16_SFLOAT);
        assert_eq!(h.levels, t.levels);
    }

    #[test]
    fn zlib_levels_are_inflated() {
        let t = cube(4, 3);
        let mut b = encode_ktx2(&t, VK_FORMAT_R32G32B32A32_SFLOAT);
        // Re-pack with zlib: scheme 3, each level deflated, appended, index rewritten.
        b[44..48].copy_from_slice(&3u32.to_le_bytes());
        let mut tail = Vec::new();
        let base = b.len();
        for m in 0..3 {
            let at = 80 + 24 * m;
            let o = u64::from_le_bytes(b[at..at + 8].try_into().unwrap()) as usize;
            let n = u64::from_le_bytes(b[at + 8..at + 16].try_into().unwrap()) as usize;
            let z = miniz_oxide::deflate::compress_to_vec_zlib(&b[o..o + n], 6);
            b[at..at + 8].copy_from_slice(&((base + tail.len()) as u64).to_le_bytes());
            b[at + 8..at + 16].copy_from_slice(&(z.len() as u64).to_le_bytes());
            tail.extend_from_slice(&z);
        }
        b.extend_from_slice(&tail);
        assert_eq!(
            decode_ktx2(&b, Path::new("z.ktx2")).unwrap().levels,
            t.levels
        );
    }

    #[test]
    fn b10g11r11_decodes() {
        // 1.0 in an 11-bit float: exponent 15, mantissa 0 -> 15 << 6; 0.5 in 10 bits: 14 << 5.
        let one = 15u32 << 6;
        let p = one | (one << 11) | ((14u32 << 5) << 22);
        assert_eq!(
            texel(VK_FORMAT_B10G11R11_UFLOAT_PACK32, &p.to_le_bytes()),
            [1.0, 1.0, 0.5]
        );
    }

    #[test]
    fn bad_input_is_an_error_not_a_panic() {
        let p = Path::new("bad.ktx2");
        let good = encode_ktx2(&cube(4, 3), VK_FORMAT_R32G32B32A32_SFLOAT);
        // Every truncation fails cleanly.
        for n in 0..good.len() {
            assert!(decode_ktx2(&good[..n], p).is_err(), "truncated at {n}");
        }
        let unsupported = |at: usize, v: u32| {
            let mut b = good.clone();
            b[at..at + 4].copy_from_slice(&v.to_le_bytes());
            match decode_ktx2(&b, p) {
                Err(ImageError::Unsupported { .. }) => {}
                other => panic!("{at}={v}: {other:?}"),
            }
        };
        unsupported(12, 131); // BC6H
        unsupported(44, 2); // Zstandard
        unsupported(44, 1); // BasisLZ
        unsupported(32, 4); // an array
        let mut b = good.clone();
        b[0] = 0;
        assert!(matches!(
            decode_ktx2(&b, p),
            Err(ImageError::Invalid { .. })
        ));
        // Absurd sizes and offsets.
        for (at, v) in [(20, u32::MAX), (36, 5), (40, 40), (80, u32::MAX), (88, 7)] {
            let mut b = good.clone();
            b[at..at + 4].copy_from_slice(&v.to_le_bytes());
            assert!(decode_ktx2(&b, p).is_err(), "{at}={v}");
        }
    }
}
