//! DWAA and DWAB decompression (DreamWorks Animation's lossy DCT codec for OpenEXR).
//!
//! Learned from OpenEXRCore (src/lib/OpenEXRCore/): internal_dwa_helpers.h (the chunk's 11
//! counters), internal_dwa_classifier.h (channel rules, version 2, and the legacy rules),
//! internal_dwa_compressor.h (stream order: unknown, AC, DC, RLE; DC and RLE post-processing;
//! RGB triples decoded before other channels), internal_dwa_decoder.h (AC run-length symbols,
//! per-block pipeline, edge blocks), internal_dwa_simd.h (IDCT and inverse 709 CSC) and
//! internal_dwa_table_init.c (the nonlinear-to-linear half table).

use crate::exr::{inflate, reorder, rle_decode, unpredict, Channel, PixelType};
use crate::{half, huffman, Fault};
use std::sync::OnceLock;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Scheme {
    /// Stored planar and zlib-compressed ("UNKNOWN" in OpenEXR).
    Zip,
    LossyDct,
    Rle,
}

/// Which channels a scheme applies to: by name suffix (after the last '.') and pixel type.
/// `csc` places the channel in an R, G, B triple (0, 1, 2) that is coded as Y'CbCr.
struct Rule {
    suffix: String,
    case_insensitive: bool,
    kind: PixelType,
    scheme: Scheme,
    csc: Option<usize>,
}

impl Rule {
    fn matches(&self, suffix: &str, kind: PixelType) -> bool {
        kind == self.kind
            && if self.case_insensitive {
                suffix.eq_ignore_ascii_case(&self.suffix)
            } else {
                suffix == self.suffix
            }
    }
}

/// The rules of chunk versions 0 and 1, which do not store their own (sLegacyChannelRules).
fn legacy_rules() -> Vec<Rule> {
    let lossy: [(&str, Option<usize>); 12] = [
        ("r", Some(0)),
        ("red", Some(0)),
        ("g", Some(1)),
        ("grn", Some(1)),
        ("green", Some(1)),
        ("b", Some(2)),
        ("blu", Some(2)),
        ("blue", Some(2)),
        ("y", None),
        ("by", None),
        ("ry", None),
        ("a", None),
    ];
    let mut rules = Vec::new();
    for (suffix, csc) in lossy {
        let (scheme, kinds): (Scheme, &[PixelType]) = if suffix == "a" {
            let all = &[PixelType::Uint, PixelType::Half, PixelType::Float];
            (Scheme::Rle, all)
        } else {
            (Scheme::LossyDct, &[PixelType::Half, PixelType::Float])
        };
        for &kind in kinds {
            rules.push(Rule {
                suffix: suffix.into(),
                case_insensitive: true,
                kind,
                scheme,
                csc,
            });
        }
    }
    rules
}

/// Version 2 rules: a u16 total size (itself included), then per rule a NUL-terminated suffix,
/// a byte (csc index + 1 << 4 | scheme << 2 | case-insensitive) and a pixel-type byte.
fn read_rules(data: &[u8]) -> Result<(Vec<Rule>, usize), Fault> {
    let bad = || Fault::Invalid("corrupt DWA channel rules".into());
    let size = usize::from(u16::from_le_bytes([
        *data.first().ok_or_else(bad)?,
        *data.get(1).ok_or_else(bad)?,
    ]));
    if size < 2 || size > data.len() {
        return Err(bad());
    }
    let mut rest = &data[2..size];
    let mut rules = Vec::new();
    while !rest.is_empty() {
        let nul = rest.iter().position(|&b| b == 0).ok_or_else(bad)?;
        let (&value, &kind) = (
            rest.get(nul + 1).ok_or_else(bad)?,
            rest.get(nul + 2).ok_or_else(bad)?,
        );
        let csc = match value >> 4 {
            0 => None,
            i @ 1..=3 => Some(usize::from(i) - 1),
            _ => return Err(bad()),
        };
        let scheme = match (value >> 2) & 3 {
            0 => Scheme::Zip,
            1 => Scheme::LossyDct,
            2 => Scheme::Rle,
            _ => return Err(bad()),
        };
        let kind = match kind {
            0 => PixelType::Uint,
            1 => PixelType::Half,
            2 => PixelType::Float,
            _ => return Err(bad()),
        };
        rules.push(Rule {
            suffix: String::from_utf8_lossy(&rest[..nul]).into_owned(),
            case_insensitive: value & 1 != 0,
            kind,
            scheme,
            csc,
        });
        rest = &rest[nul + 3..];
    }
    Ok((rules, size))
}

/// Each channel's scheme, and the Y'CbCr triples [R, G, B] (channel indices) found by
/// grouping channels on their name prefix. As in OpenEXR, the last matching rule wins.
fn classify(channels: &[Channel], rules: &[Rule]) -> (Vec<Scheme>, Vec<[usize; 3]>) {
    let mut schemes = vec![Scheme::Zip; channels.len()];
    let mut layers: Vec<(&str, [Option<usize>; 3])> = Vec::new();
    for (c, channel) in channels.iter().enumerate() {
        let (prefix, suffix) = match channel.name.rfind('.') {
            Some(dot) => (&channel.name[..dot], &channel.name[dot + 1..]),
            None => ("", channel.name.as_str()),
        };
        let layer = match layers.iter().position(|(p, _)| *p == prefix) {
            Some(i) => i,
            None => {
                layers.push((prefix, [None; 3]));
                layers.len() - 1
            }
        };
        for rule in rules.iter().filter(|r| r.matches(suffix, channel.kind)) {
            schemes[c] = rule.scheme;
            if let Some(i) = rule.csc {
                layers[layer].1[i] = Some(c);
            }
        }
    }
    let triples = layers
        .iter()
        .filter_map(|(_, idx)| Some([idx[0]?, idx[1]?, idx[2]?]))
        .collect();
    (schemes, triples)
}

/// Decompresses one chunk of `lines` scanlines into OpenEXR's unpacked layout: for each
/// line, each channel's row of little-endian values; `size` bytes in all.
pub(crate) fn decompress(
    src: &[u8],
    channels: &[Channel],
    width: usize,
    lines: usize,
    size: usize,
) -> Result<Vec<u8>, Fault> {
    let bad = |what: String| Fault::Invalid(format!("corrupt DWA chunk: {what}"));
    if src.len() < 88 {
        return Err(bad(format!(
            "{} bytes, shorter than its 88-byte header",
            src.len()
        )));
    }
    let counter = |i: usize| u64::from_le_bytes(src[8 * i..8 * i + 8].try_into().expect("8 bytes"));
    let [version, unknown_raw, unknown_packed, ac_packed, dc_packed, rle_packed, rle_unpacked, rle_raw, ac_count, dc_count, ac_coding] =
        std::array::from_fn(counter);
    if version > 2 {
        return Err(Fault::Unsupported(format!("DWA chunk version {version}")));
    }
    let (rules, rules_size) = if version == 2 {
        read_rules(&src[88..])?
    } else {
        (legacy_rules(), 0)
    };
    // The four streams follow the header back to back; each size must fit in the chunk.
    let mut pos = 88 + rules_size;
    let mut stream = |n: u64, what: &str| -> Result<&[u8], Fault> {
        let n = usize::try_from(n).unwrap_or(usize::MAX);
        let end = pos
            .checked_add(n)
            .filter(|&e| e <= src.len())
            .ok_or_else(|| {
                bad(format!(
                    "{what} stream of {n} bytes at byte {pos} overruns the chunk"
                ))
            })?;
        let slice = &src[pos..end];
        pos = end;
        Ok(slice)
    };
    let (unknown_src, ac_src, dc_src, rle_src) = (
        stream(unknown_packed, "unknown")?,
        stream(ac_packed, "AC")?,
        stream(dc_packed, "DC")?,
        stream(rle_packed, "RLE")?,
    );
    // Counts beyond about twice the chunk's unpacked size are corrupt (guards allocations).
    let limit = |n: u64, what: &str| {
        usize::try_from(n)
            .ok()
            .filter(|&n| n <= 2 * size + 65536)
            .ok_or_else(|| bad(format!("{what} size {n} exceeds the chunk")))
    };
    let unknown = if unknown_packed > 0 {
        inflate(unknown_src, limit(unknown_raw, "unknown")?)?
    } else {
        Vec::new()
    };
    let ac_count = limit(ac_count, "AC count")?;
    let ac: Vec<u16> = match (ac_packed, ac_coding) {
        (0, _) => Vec::new(),
        (_, 0) => huffman::decode(ac_src, ac_count)?,
        (_, 1) => le_u16s(&inflate(ac_src, 2 * ac_count)?),
        (_, other) => return Err(bad(format!("AC compression {other}"))),
    };
    let dc_count = limit(dc_count, "DC count")?;
    // DC values go through ZIP's byte split and predictor before zlib.
    let dc: Vec<u16> = if dc_packed > 0 {
        le_u16s(&reorder(unpredict(inflate(dc_src, 2 * dc_count)?)))
    } else {
        Vec::new()
    };
    let rle = if rle_raw > 0 {
        let packed = inflate(rle_src, limit(rle_unpacked, "RLE")?)?;
        rle_decode(&packed, limit(rle_raw, "RLE raw")?)?
    } else {
        Vec::new()
    };

    let (schemes, triples) = classify(channels, &rules);
    let row_bytes: usize = channels.iter().map(|c| c.kind.bytes() * width).sum();
    let mut out = vec![0u8; size];
    // Where channel c's row of line y starts in `out`.
    let row_start = |c: usize, y: usize| {
        y * row_bytes
            + channels[..c]
                .iter()
                .map(|ch| ch.kind.bytes() * width)
                .sum::<usize>()
    };
    let texels = width * lines;
    let (mut unknown_pos, mut rle_pos) = (0, 0);
    for (c, channel) in channels.iter().enumerate() {
        let n = channel.kind.bytes();
        match schemes[c] {
            Scheme::Zip => {
                let plane = unknown
                    .get(unknown_pos..unknown_pos + texels * n)
                    .ok_or_else(|| bad("unknown stream too short".into()))?;
                for y in 0..lines {
                    let at = row_start(c, y);
                    out[at..at + width * n]
                        .copy_from_slice(&plane[y * width * n..(y + 1) * width * n]);
                }
                unknown_pos += texels * n;
            }
            Scheme::Rle => {
                // Byte planes: all texels' first bytes, then all second bytes, and so on.
                let planes = rle
                    .get(rle_pos..rle_pos + texels * n)
                    .ok_or_else(|| bad("RLE stream too short".into()))?;
                for t in 0..texels {
                    let at = row_start(c, t / width) + (t % width) * n;
                    for b in 0..n {
                        out[at + b] = planes[b * texels + t];
                    }
                }
                rle_pos += texels * n;
            }
            Scheme::LossyDct => {}
        }
    }

    // Lossy groups: the Y'CbCr triples first, then the other lossy channels in order.
    let in_triple = |c: usize| triples.iter().any(|t| t.contains(&c));
    let mut groups: Vec<Vec<usize>> = triples.iter().map(|t| t.to_vec()).collect();
    groups.extend(
        (0..channels.len())
            .filter(|&c| schemes[c] == Scheme::LossyDct && !in_triple(c))
            .map(|c| vec![c]),
    );
    let mut coefficients = Coefficients {
        ac: &ac,
        ac_pos: 0,
        dc: &dc,
        dc_pos: 0,
    };
    for group in &groups {
        if group.iter().any(|&c| schemes[c] != Scheme::LossyDct) {
            return Err(bad("an R, G, B triple is not all lossy".into()));
        }
        // A triple is always nonlinear; a lone channel is unless its pLinear flag is set.
        let nonlinear = group.len() == 3 || !channels[group[0]].linear;
        let planes = coefficients.decode_group(group.len(), width, lines, nonlinear)?;
        for (&c, plane) in group.iter().zip(&planes) {
            for (t, &h) in plane.iter().enumerate() {
                let at = row_start(c, t / width) + (t % width) * channels[c].kind.bytes();
                match channels[c].kind {
                    PixelType::Half => out[at..at + 2].copy_from_slice(&h.to_le_bytes()),
                    _ => out[at..at + 4].copy_from_slice(&half::to_f32(h).to_le_bytes()),
                }
            }
        }
    }
    Ok(out)
}

fn le_u16s(bytes: &[u8]) -> Vec<u16> {
    bytes
        .chunks_exact(2)
        .map(|b| u16::from_le_bytes([b[0], b[1]]))
        .collect()
}

/// The chunk's AC and DC values, consumed group by group.
struct Coefficients<'a> {
    ac: &'a [u16],
    ac_pos: usize,
    dc: &'a [u16],
    dc_pos: usize,
}

impl Coefficients<'_> {
    /// Decodes `n` channels (1, or 3 for Y'CbCr) of `width` x `lines` texels into half
    /// planes, row-major. Blocks are 8 x 8; the last column and row of blocks are cut to
    /// the image.
    fn decode_group(
        &mut self,
        n: usize,
        width: usize,
        lines: usize,
        nonlinear: bool,
    ) -> Result<Vec<Vec<u16>>, Fault> {
        let (blocks_x, blocks_y) = (width.div_ceil(8), lines.div_ceil(8));
        let blocks = blocks_x * blocks_y;
        // DC values are planar per channel: all of channel 0's blocks, then channel 1's...
        let dc = self
            .dc
            .get(self.dc_pos..self.dc_pos + n * blocks)
            .ok_or_else(|| Fault::Invalid("corrupt DWA chunk: too few DC values".into()))?;
        self.dc_pos += n * blocks;
        let lut = nonlinear.then(to_linear_table);
        let mut planes = vec![vec![0u16; width * lines]; n];
        let mut block = [[0f32; 64]; 3];
        for by in 0..blocks_y {
            for bx in 0..blocks_x {
                for (k, values) in block.iter_mut().enumerate().take(n) {
                    *values = self.block(dc[k * blocks + by * blocks_x + bx])?;
                }
                if n == 3 {
                    let [first, second, third] = &mut block;
                    for ((r, g), b) in first.iter_mut().zip(second.iter_mut()).zip(third) {
                        let (y, cb, cr) = (*r, *g, *b);
                        // Inverse Rec. 709 without offsets (internal_dwa_simd.h, csc709Inverse).
                        *r = y + 1.5747 * cr;
                        *g = y - 0.1873 * cb - 0.4682 * cr;
                        *b = y + 1.8556 * cb;
                    }
                }
                for (values, plane) in block.iter().zip(planes.iter_mut()) {
                    for row in 0..8.min(lines - by * 8) {
                        for col in 0..8.min(width - bx * 8) {
                            let h = half::from_f32(values[row * 8 + col]);
                            let h = lut.map_or(h, |t| t[usize::from(h)]);
                            plane[(by * 8 + row) * width + bx * 8 + col] = h;
                        }
                    }
                }
            }
        }
        Ok(planes)
    }

    /// One block: its DC value, AC values up to the end-of-block symbol, inverse DCT.
    fn block(&mut self, dc: u16) -> Result<[f32; 64], Fault> {
        let mut zigzag = [0u16; 64];
        zigzag[0] = dc;
        let mut i = 1;
        let mut last_nonzero = 0;
        while i < 64 {
            let v = *self
                .ac
                .get(self.ac_pos)
                .ok_or_else(|| Fault::Invalid("corrupt DWA chunk: too few AC values".into()))?;
            self.ac_pos += 1;
            // 0xffNN is a run of NN zero coefficients; 0xff00 ends the block.
            if v & 0xff00 == 0xff00 {
                i += if v & 0xff == 0 {
                    64
                } else {
                    usize::from(v & 0xff)
                };
            } else {
                zigzag[i] = v;
                last_nonzero = i;
                i += 1;
            }
        }
        if last_nonzero == 0 {
            // DC only: constant block, scaled by the DCT's 1/8 (written as 0.3535536^2).
            let value = half::to_f32(dc) * 0.353_553_6 * 0.353_553_6;
            return Ok([value; 64]);
        }
        let mut values = [0f32; 64];
        for (k, &h) in zigzag.iter().enumerate() {
            values[ZIGZAG[k]] = half::to_f32(h);
        }
        inverse_dct(&mut values);
        Ok(values)
    }
}

/// Raster position of each zigzag index, the JPEG order: anti-diagonals, alternating up and
/// down, starting rightwards from the top-left corner.
const ZIGZAG: [usize; 64] = {
    let mut order = [0usize; 64];
    let (mut k, mut s) = (0, 0);
    while s < 15 {
        let mut i = 0;
        while i <= s {
            // Odd diagonals run downwards (row increasing), even ones upwards.
            let row = if s % 2 == 1 { i } else { s - i };
            let col = s - row;
            if row < 8 && col < 8 {
                order[k] = row * 8 + col;
                k += 1;
            }
            i += 1;
        }
        s += 1;
    }
    order
};

/// cos(k pi / 16) / 2 as OpenEXR's decoder writes them (internal_dwa_simd.h, sAvxCoef).
const A: f32 = 3.535536e-01;
const B: f32 = 4.903927e-01;
const C: f32 = 4.619398e-01;
const D: f32 = 4.157349e-01;
const E: f32 = 2.777855e-01;
const F: f32 = 1.913422e-01;
const G: f32 = 9.754573e-02;

/// 8 x 8 inverse DCT in place, rounding as OpenEXR's AVX path (dctInverse8x8_avx_*, which
/// x86-64 builds pick on AVX processors) does: rows as a matrix product summed in pairs,
/// columns through the even/odd butterfly with its exact grouping of terms. Any other
/// grouping gives the same values to within float rounding, which flips a texel's half
/// rounding now and then (the fixture tests show it).
fn inverse_dct(v: &mut [f32; 64]) {
    const EVEN: [[f32; 4]; 4] = [[A, A, A, A], [C, F, -F, -C], [A, -A, -A, A], [F, -C, C, -F]];
    const ODD: [[f32; 4]; 4] = [[B, D, E, G], [D, -G, -B, -E], [E, -B, G, D], [G, -E, D, -B]];
    for row in v.chunks_exact_mut(8) {
        let mut out = [0f32; 8];
        for j in 0..4 {
            let even = (row[0] * EVEN[0][j] + row[2] * EVEN[1][j])
                + (row[4] * EVEN[2][j] + row[6] * EVEN[3][j]);
            let odd = (row[1] * ODD[0][j] + row[3] * ODD[1][j])
                + (row[5] * ODD[2][j] + row[7] * ODD[3][j]);
            out[j] = even + odd;
            out[7 - j] = even - odd;
        }
        row.copy_from_slice(&out);
    }
    for col in 0..8 {
        let x: [f32; 8] = std::array::from_fn(|i| v[8 * i + col]);
        let odd = [
            (B * x[1] + D * x[3]) + (E * x[5] + G * x[7]),
            (D * x[1] - (G * x[3] + B * x[5])) - E * x[7],
            ((E * x[1] - B * x[3]) + G * x[5]) + D * x[7],
            (G * x[1] + D * x[5]) - (E * x[3] + B * x[7]),
        ];
        let (sum, difference) = (A * x[0] + A * x[4], A * x[0] - A * x[4]);
        let (p, q) = (C * x[2] + F * x[6], F * x[2] - C * x[6]);
        let even = [sum + p, difference + q, difference - q, sum - p];
        for j in 0..4 {
            v[8 * j + col] = even[j] + odd[j];
            v[8 * (7 - j) + col] = even[j] - odd[j];
        }
    }
}

/// Half -> half table from DWA's perceptual encoding back to linear light: x^2.2 up to 1,
/// e^(2.2 (x - 1)) above; 0, infinities and NaNs map to 0 (internal_dwa_table_init.c).
fn to_linear_table() -> &'static [u16] {
    static TABLE: OnceLock<Vec<u16>> = OnceLock::new();
    TABLE.get_or_init(|| {
        (0..=u16::MAX)
            .map(|h| {
                if h == 0 || h & 0x7c00 == 0x7c00 {
                    return 0;
                }
                let f = half::to_f32(h);
                let sign = if f < 0.0 { -1.0 } else { 1.0 };
                let f = f.abs();
                let z = if f <= 1.0 {
                    f.powf(2.2)
                } else {
                    // 9.02501329156 = e^2.2, as OpenEXR writes it.
                    9.025_013_f32.powf(f - 1.0)
                };
                half::from_f32(sign * z)
            })
            .collect()
    })
}
