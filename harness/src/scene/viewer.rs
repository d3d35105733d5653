//! The scene page's comparison viewer: its script (viewer.js) and the data it reads, pixels.js,
//! every pixel's values as a script (a page opened from disk may load scripts, not fetch files).

use super::render::SceneRender;
use super::Scene;

/// The viewer's script, written beside index.html.
pub const VIEWER_JS: &str = include_str!("viewer.js");

/// The f32 values per pixel in pixels.js, in viewer.js's order: GPU, reference, truth, the
/// truth's standard error, the envelope's low ends and its high ends, three channels each.
pub const VALUES_PER_PIXEL: usize = 18;

/// Bits of a pixel's verdict byte: conformance held (or was not judged), correctness held (or
/// was not judged), stability was judged, stability held.
pub fn verdict_bits(v: &crate::check::Verdict) -> u8 {
    (!v.judged || v.conformance) as u8
        | ((!v.judged || v.correctness) as u8) << 1
        | (v.in_domain as u8) << 2
        | ((v.in_domain && v.stability) as u8) << 3
}

/// pixels.js: `window.PBRCHECK`, the image's size, the scene, the previews' files and every
/// pixel's values (f32, NaN where no object is seen) and verdict bits, each packed by `pack`.
pub fn pixels_js(scene: &Scene, r: &SceneRender) -> String {
    let n = r.width * r.height;
    let mut values = Vec::with_capacity(n * VALUES_PER_PIXEL * 4);
    let mut verdicts = Vec::with_capacity(n);
    for p in &r.pixels {
        let v: [f32; VALUES_PER_PIXEL] = match p {
            None => [f32::NAN; VALUES_PER_PIXEL],
            Some(p) => {
                let mut v = [0f32; VALUES_PER_PIXEL];
                for c in 0..3 {
                    v[c] = p.gpu[c];
                    v[3 + c] = p.reference[c] as f32;
                    v[6 + c] = p.truth.radiance[c] as f32;
                    v[9 + c] = p.truth.std_error[c] as f32;
                    v[12 + c] = p.envelope[c].0 as f32;
                    v[15 + c] = p.envelope[c].1 as f32;
                }
                v
            }
        };
        for x in v {
            values.extend(x.to_le_bytes());
        }
        verdicts.push(p.as_ref().map_or(0, |p| verdict_bits(&p.verdict)));
    }
    let data = serde_json::json!({
        "width": r.width,
        "height": r.height,
        "scene": scene.path.display().to_string(),
        "images": {"gpu": "gpu.png", "reference": "reference.png", "truth": "truth.png"},
        "pixels": base64(&pack(&values, 4)),
        "verdicts": base64(&pack(&verdicts, 1)),
    });
    format!("window.PBRCHECK = {data};\n")
}

/// Values of `width` little-endian bytes each, their bytes regrouped into planes (every value's
/// first byte, then every second byte, ...) and zlib-compressed (RFC 1950, which a browser's
/// `DecompressionStream("deflate")` reads): neighbouring pixels' exponent and high mantissa
/// bytes repeat, which the planes put side by side. The scenes' pixels.js are a half to a
/// sixth of their size as plain base64 f32 (furnace 6.4 MB to 1.0, skybox 7.2 to 3.7).
pub fn pack(bytes: &[u8], width: usize) -> Vec<u8> {
    let planes: Vec<u8> = (0..width)
        .flat_map(|k| bytes.chunks_exact(width).map(move |v| v[k]))
        .collect();
    miniz_oxide::deflate::compress_to_vec_zlib(&planes, 6)
}

/// Standard base64 (RFC 4648, §4) with padding.
pub fn base64(bytes: &[u8]) -> String {
    const ALPHABET: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut out = String::with_capacity(bytes.len().div_ceil(3) * 4);
    for chunk in bytes.chunks(3) {
        let b = [
            chunk[0],
            *chunk.get(1).unwrap_or(&0),
            *chunk.get(2).unwrap_or(&0),
        ];
        let n = (b[0] as u32) << 16 | (b[1] as u32) << 8 | b[2] as u32;
        for k in 0..4 {
            if k <= chunk.len() {
                out.push(ALPHABET[(n >> (18 - 6 * k) & 63) as usize] as char);
            } else {
                out.push('=');
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::base64;

    #[test]
    fn base64_is_rfc_4648s() {
        // RFC 4648, §10's test vectors
        for (plain, coded) in [
            ("", ""),
            ("f", "Zg=="),
            ("fo", "Zm8="),
            ("foo", "Zm9v"),
            ("foob", "Zm9vYg=="),
            ("fooba", "Zm9vYmE="),
            ("foobar", "Zm9vYmFy"),
        ] {
            assert_eq!(base64(plain.as_bytes()), coded);
        }
    }

    /// What viewer.js does with a packed array, in Rust: inflate, then each value's bytes from
    /// their planes. It gives back the bytes packed, for values of 4 bytes and of 1.
    #[test]
    fn packed_values_unpack_to_themselves() {
        let values: Vec<f32> = (0..1000).map(|i| (i as f32 * 0.37).sin() * 1e3).collect();
        let bytes: Vec<u8> = values.iter().flat_map(|v| v.to_le_bytes()).collect();
        for width in [4, 1] {
            let packed = super::pack(&bytes, width);
            let planes = miniz_oxide::inflate::decompress_to_vec_zlib(&packed).unwrap();
            let n = planes.len() / width;
            let back: Vec<u8> = (0..n * width)
                .map(|j| planes[(j % width) * n + j / width])
                .collect();
            assert_eq!(back, bytes);
        }
    }
}
