//! PIZ decompression: a range-compacting lookup table, OpenEXR's Huffman coder, and a Haar
//! wavelet over each channel's 16-bit words. Learned from OpenEXRCore internal_piz.c (chunk
//! layout, bitmap and reverse table, wav_2D_decode and its 14- and 16-bit lifting steps).

use crate::exr::Channel;
use crate::{huffman, Fault};

/// One bit per possible 16-bit value: 8192 bytes.
const BITMAP_SIZE: usize = 8192;

/// Decompresses one chunk of `lines` scanlines into OpenEXR's unpacked layout.
pub(crate) fn decompress(
    src: &[u8],
    channels: &[Channel],
    width: usize,
    lines: usize,
    size: usize,
) -> Result<Vec<u8>, Fault> {
    let bad = |what: &str| Fault::Invalid(format!("corrupt PIZ chunk: {what}"));
    let word = |at: usize| -> Result<usize, Fault> {
        src.get(at..at + 2)
            .map(|b| usize::from(u16::from_le_bytes([b[0], b[1]])))
            .ok_or_else(|| bad("cut short"))
    };
    let (min, max) = (word(0)?, word(2)?);
    if max >= BITMAP_SIZE {
        return Err(bad("bitmap range"));
    }
    let mut bitmap = [0u8; BITMAP_SIZE];
    let mut pos = 4;
    if min <= max {
        let stored = src
            .get(pos..pos + max - min + 1)
            .ok_or_else(|| bad("cut short"))?;
        bitmap[min..=max].copy_from_slice(stored);
        pos += max - min + 1;
    }
    // The values that occur, in order (0 always): the stored words index this table.
    let table: Vec<u16> = (0..=u16::MAX)
        .filter(|&v| v == 0 || bitmap[usize::from(v >> 3)] & (1 << (v & 7)) != 0)
        .collect();
    let largest = (table.len() - 1) as u16;
    let length = src
        .get(pos..pos + 4)
        .map(|b| u32::from_le_bytes([b[0], b[1], b[2], b[3]]) as usize)
        .ok_or_else(|| bad("cut short"))?;
    pos += 4;
    let coded = src
        .get(pos..pos.saturating_add(length))
        .ok_or_else(|| bad("Huffman data overruns the chunk"))?;
    let mut words = huffman::decode(coded, size / 2)?;

    // Each channel is a plane of width x lines texels of `n` interleaved words.
    let mut start = 0;
    for channel in channels {
        let n = channel.kind.bytes() / 2;
        for j in 0..n {
            wavelet_decode(&mut words[start + j..], width, n, lines, n * width, largest);
        }
        start += width * lines * n;
    }
    for w in &mut words {
        *w = *table
            .get(usize::from(*w))
            .ok_or_else(|| bad("value outside the table"))?;
    }
    // From channel planes back to scanlines of every channel's row.
    let mut out = Vec::with_capacity(size);
    for y in 0..lines {
        let mut plane = 0;
        for channel in channels {
            let row_words = width * channel.kind.bytes() / 2;
            let row = &words[plane + y * row_words..plane + (y + 1) * row_words];
            out.extend(row.iter().flat_map(|w| w.to_le_bytes()));
            plane += lines * row_words;
        }
    }
    Ok(out)
}

/// Inverse 2D Haar wavelet in place over an `nx` x `ny` grid of words `ox` apart in x and
/// `oy` apart in y, from the coarsest level to the finest. Values below 2^14 used the
/// exact 14-bit lifting; otherwise the modular 16-bit one.
fn wavelet_decode(buf: &mut [u16], nx: usize, ox: usize, ny: usize, oy: usize, largest: u16) {
    let step: fn(u16, u16) -> (u16, u16) = if largest < 1 << 14 {
        decode14
    } else {
        decode16
    };
    let pair = |buf: &mut [u16], a: usize, b: usize| {
        let (x, y) = step(buf[a], buf[b]);
        buf[a] = x;
        buf[b] = y;
    };
    // The coarsest level: the largest power of two below or at the smaller dimension.
    let n = nx.min(ny);
    let mut p2 = 1;
    while p2 * 2 <= n {
        p2 *= 2;
    }
    let mut p = p2 / 2;
    while p >= 1 {
        let (ox1, ox2, oy1, oy2) = (ox * p, ox * p2, oy * p, oy * p2);
        let mut py = 0;
        while py <= oy * (ny - p2) {
            let mut px = py;
            while px <= py + ox * (nx - p2) {
                let (p01, p10) = (px + ox1, px + oy1);
                let p11 = p10 + ox1;
                // Vertical pairs, then horizontal: the inverse of the encoder's order.
                pair(buf, px, p10);
                pair(buf, p01, p11);
                pair(buf, px, p01);
                pair(buf, p10, p11);
                px += ox2;
            }
            if nx & p != 0 {
                pair(buf, px, px + oy1);
            }
            py += oy2;
        }
        if ny & p != 0 {
            let mut px = py;
            while px <= py + ox * (nx - p2) {
                pair(buf, px, px + ox1);
                px += ox2;
            }
        }
        p2 = p;
        p /= 2;
    }
}

/// 14-bit lifting: l is the rounded-down mean, h the difference (as signed 16-bit values).
fn decode14(l: u16, h: u16) -> (u16, u16) {
    let (l, h) = (i32::from(l as i16), i32::from(h as i16));
    let a = l + (h & 1) + (h >> 1);
    (a as i16 as u16, (a - h) as i16 as u16)
}

/// 16-bit lifting modulo 2^16, with the encoder's 2^15 offset.
fn decode16(l: u16, h: u16) -> (u16, u16) {
    let (m, d) = (i32::from(l), i32::from(h));
    let b = (m - (d >> 1)) & 0xffff;
    let a = (d + b - 0x8000) & 0xffff;
    (a as u16, b as u16)
}
