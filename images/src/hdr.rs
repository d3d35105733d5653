//! Radiance RGBE (.hdr) files, from Greg Ward's format description (Graphics Gems II,
//! "Real Pixels", and the Radiance file format notes): a text header ending in a blank line,
//! a resolution line, then scanlines of shared-exponent RGBE texels, flat or run-length coded.

use crate::{check_writable, checked_size, write_atomically, Fault, Image, ImageError};
use std::path::Path;

pub(crate) fn decode(bytes: &[u8]) -> Result<Image, Fault> {
    let mut pos = 0;
    let mut next_line = |what: &str| -> Result<String, Fault> {
        let rest = &bytes[pos..];
        let len = rest
            .iter()
            .position(|&b| b == b'\n')
            .ok_or_else(|| Fault::Truncated(format!("the header ends before {what}")))?;
        pos += len + 1;
        Ok(String::from_utf8_lossy(&rest[..len]).trim_end().to_owned())
    };
    next_line("the end of the first line")?;
    loop {
        let line = next_line("its blank line")?;
        if line.is_empty() {
            break;
        }
        if let Some(format) = line.strip_prefix("FORMAT=") {
            match format.trim() {
                "32-bit_rle_rgbe" => {}
                "32-bit_rle_xyze" => {
                    return Err(Fault::Unsupported(
                        "FORMAT=32-bit_rle_xyze (only RGBE)".into(),
                    ))
                }
                other => return Err(Fault::Unsupported(format!("FORMAT={other}"))),
            }
        }
        // EXPOSURE= and COLORCORR= lines are ignored: environment maps are taken as stored,
        // which is what renderers that load .hdr files do.
    }
    let resolution = next_line("the resolution line")?;
    let (width, height) = parse_resolution(&resolution)?;
    let texels = checked_size(width, height)?;
    let mut rgb = Vec::with_capacity(texels);
    let mut scanline = vec![[0u8; 4]; width];
    for y in 0..height {
        pos = read_scanline(bytes, pos, &mut scanline)
            .map_err(|e| Fault::Truncated(format!("scanline {y} of {height}: {e}")))?;
        rgb.extend(scanline.iter().map(|&t| rgbe_to_rgb(t)));
    }
    Ok(Image { width, height, rgb })
}

/// "-Y H +X W": rows top to bottom, each left to right. Other orientations are valid
/// Radiance but rare, and rejected rather than silently mirrored.
fn parse_resolution(line: &str) -> Result<(usize, usize), Fault> {
    let tokens: Vec<&str> = line.split_whitespace().collect();
    let bad = || Fault::Invalid(format!("bad resolution line '{line}'"));
    let [axis_a, a, axis_b, b] = tokens[..] else {
        return Err(bad());
    };
    let (a, b): (usize, usize) = (a.parse().map_err(|_| bad())?, b.parse().map_err(|_| bad())?);
    let axis = |s: &str| matches!(s, "-Y" | "+Y" | "-X" | "+X");
    if !axis(axis_a) || !axis(axis_b) || axis_a[1..] == axis_b[1..] {
        return Err(bad());
    }
    if (axis_a, axis_b) != ("-Y", "+X") {
        return Err(Fault::Unsupported(format!(
            "orientation '{axis_a} {axis_b}' in '{line}' (only -Y H +X W)"
        )));
    }
    Ok((b, a))
}

/// Reads one scanline starting at `pos`, returns the position after it.
fn read_scanline(bytes: &[u8], mut pos: usize, out: &mut [[u8; 4]]) -> Result<usize, String> {
    let width = out.len();
    let head = bytes.get(pos..pos + 4).ok_or("the file ends")?;
    if (8..0x8000).contains(&width) && head[0] == 2 && head[1] == 2 && head[2] & 0x80 == 0 {
        // New-style RLE: 2 2 hi lo, then each component's bytes run-length coded in turn.
        let coded = usize::from(head[2]) << 8 | usize::from(head[3]);
        if coded != width {
            return Err(format!(
                "run-length scanline of width {coded}, image width {width}"
            ));
        }
        pos += 4;
        for c in 0..4 {
            let mut x = 0;
            while x < width {
                let count = *bytes.get(pos).ok_or("the file ends")?;
                pos += 1;
                if count > 128 {
                    let run = usize::from(count - 128);
                    let value = *bytes.get(pos).ok_or("the file ends")?;
                    pos += 1;
                    if x + run > width {
                        return Err("a run overruns the scanline".into());
                    }
                    out[x..x + run].iter_mut().for_each(|t| t[c] = value);
                    x += run;
                } else {
                    let n = usize::from(count);
                    if n == 0 || x + n > width {
                        return Err("a literal overruns the scanline".into());
                    }
                    let literal = bytes.get(pos..pos + n).ok_or("the file ends")?;
                    out[x..x + n]
                        .iter_mut()
                        .zip(literal)
                        .for_each(|(t, &v)| t[c] = v);
                    pos += n;
                    x += n;
                }
            }
        }
        return Ok(pos);
    }
    // Flat texels, possibly with old-style runs: (1, 1, 1, n) repeats the previous texel
    // n times, shifted 8 bits further for each consecutive run marker.
    let mut x = 0;
    let mut shift = 0;
    while x < width {
        let t: [u8; 4] = bytes
            .get(pos..pos + 4)
            .ok_or("the file ends")?
            .try_into()
            .expect("4 bytes");
        pos += 4;
        if t[..3] == [1, 1, 1] && x > 0 && shift < 24 {
            let run = usize::from(t[3]) << shift;
            if x + run > width {
                return Err("an old-style run overruns the scanline".into());
            }
            let previous = out[x - 1];
            out[x..x + run].fill(previous);
            x += run;
            shift += 8;
        } else {
            out[x] = t;
            x += 1;
            shift = 0;
        }
    }
    Ok(pos)
}

/// (m + 0.5) 2^(e - 136): the mantissa byte's midpoint, so decoding is unbiased.
fn rgbe_to_rgb([r, g, b, e]: [u8; 4]) -> [f32; 3] {
    if e == 0 {
        return [0.0; 3];
    }
    let scale = f32::powi(2.0, i32::from(e) - 136);
    [r, g, b].map(|m| (f32::from(m) + 0.5) * scale)
}

/// Shared exponent of the largest component; mantissas truncated, so that decoding's +0.5
/// bounds the error by 2^-8 of the largest component. Negative components become 0.
fn rgb_to_rgbe(rgb: [f32; 3]) -> [u8; 4] {
    let rgb = rgb.map(|c| c.max(0.0));
    let max = rgb[0].max(rgb[1]).max(rgb[2]);
    if max < 1e-32 {
        return [0; 4];
    }
    // max = f 2^exponent with f in [0.5, 1).
    let exponent = max.log2().floor() as i32 + 1;
    let exponent = exponent + i32::from(max * f32::powi(2.0, -exponent) >= 1.0);
    if exponent > 127 {
        return [255, 255, 255, 255];
    }
    let scale = f32::powi(2.0, 8 - exponent);
    let [r, g, b] = rgb.map(|c| ((c * scale) as u32).min(255) as u8);
    [r, g, b, (exponent + 128) as u8]
}

/// Writes RGBE with new-style run-length scanlines (flat where the width is outside
/// 8..32767, which that scheme cannot code). Values must be finite.
pub fn write_hdr(path: &Path, image: &Image) -> Result<(), ImageError> {
    check_writable(path, image)?;
    if let Some(i) = image
        .rgb
        .iter()
        .position(|t| t.iter().any(|c| !c.is_finite()))
    {
        return Err(ImageError::Invalid {
            path: path.to_path_buf(),
            detail: format!(
                "texel ({}, {}) is not finite; RGBE cannot store it",
                i % image.width,
                i / image.width
            ),
        });
    }
    let mut out = format!(
        "#?RADIANCE\nFORMAT=32-bit_rle_rgbe\nSOFTWARE=pbrcheck\n\n-Y {} +X {}\n",
        image.height, image.width
    )
    .into_bytes();
    let width = image.width;
    for row in image.rgb.chunks_exact(width) {
        let texels: Vec<[u8; 4]> = row.iter().map(|&t| rgb_to_rgbe(t)).collect();
        if !(8..0x8000).contains(&width) {
            out.extend(texels.iter().flatten());
            continue;
        }
        out.extend_from_slice(&[2, 2, (width >> 8) as u8, width as u8]);
        for c in 0..4 {
            let component: Vec<u8> = texels.iter().map(|t| t[c]).collect();
            encode_runs(&component, &mut out);
        }
    }
    write_atomically(path, &out)
}

/// Runs of 3 or more equal bytes (up to 127) as 128 + n, value; the rest as literals of up
/// to 128 bytes, n, bytes.
fn encode_runs(data: &[u8], out: &mut Vec<u8>) {
    let mut i = 0;
    let mut literal_start = 0;
    let flush = |out: &mut Vec<u8>, from: usize, to: usize| {
        for chunk in data[from..to].chunks(128) {
            out.push(chunk.len() as u8);
            out.extend_from_slice(chunk);
        }
    };
    while i < data.len() {
        let run = data[i..]
            .iter()
            .take(127)
            .take_while(|&&b| b == data[i])
            .count();
        if run >= 3 {
            flush(out, literal_start, i);
            out.extend_from_slice(&[128 + run as u8, data[i]]);
            i += run;
            literal_start = i;
        } else {
            i += 1;
        }
    }
    flush(out, literal_start, data.len());
}
