//! OpenEXR scanline files: header, offset table, chunks, and the lossless codecs NONE, RLE,
//! ZIPS and ZIP; PIZ is in `piz.rs`, DWAA and DWAB in `dwa.rs`. Written from the OpenEXR file layout
//! specification (openexr.com, "OpenEXR File Layout") and checked against OpenEXRCore's
//! decoding.c, internal_zip.c and internal_rle.c.

use crate::{
    check_writable, checked_size, dwa, half, piz, write_atomically, Fault, Image, ImageError,
};
use std::path::Path;

pub(crate) const MAGIC: [u8; 4] = [0x76, 0x2f, 0x31, 0x01];

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum PixelType {
    Uint,
    Half,
    Float,
}

impl PixelType {
    pub(crate) fn bytes(self) -> usize {
        match self {
            PixelType::Half => 2,
            PixelType::Uint | PixelType::Float => 4,
        }
    }
}

/// One entry of the `channels` attribute. `linear` is the pLinear flag, which DWA consults
/// for channels it codes outside an RGB triple.
#[derive(Clone, Debug)]
pub(crate) struct Channel {
    pub(crate) name: String,
    pub(crate) kind: PixelType,
    pub(crate) linear: bool,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Compression {
    None,
    Rle,
    Zips,
    Zip,
    Piz,
    Dwaa,
    Dwab,
}

impl Compression {
    fn from_code(code: u8) -> Result<Compression, Fault> {
        const NAMES: [&str; 13] = [
            "NONE", "RLE", "ZIPS", "ZIP", "PIZ", "PXR24", "B44", "B44A", "DWAA", "DWAB",
            "HTJ2K256", "HTJ2K32", "ZSTD",
        ];
        Ok(match code {
            0 => Compression::None,
            1 => Compression::Rle,
            2 => Compression::Zips,
            3 => Compression::Zip,
            4 => Compression::Piz,
            8 => Compression::Dwaa,
            9 => Compression::Dwab,
            _ => {
                return Err(match NAMES.get(usize::from(code)) {
                    Some(name) => Fault::Unsupported(format!("{name} compression")),
                    None => Fault::Invalid(format!("unknown compression code {code}")),
                })
            }
        })
    }

    /// Scanlines per chunk (the layout specification's table).
    fn lines_per_chunk(self) -> usize {
        match self {
            Compression::None | Compression::Rle | Compression::Zips => 1,
            Compression::Zip => 16,
            Compression::Piz | Compression::Dwaa => 32,
            Compression::Dwab => 256,
        }
    }
}

struct Header {
    channels: Vec<Channel>,
    compression: Compression,
    y_min: i64,
    width: usize,
    height: usize,
    /// Where the offset table starts.
    end: usize,
}

/// Reads fields from a byte slice; every read names what it wanted when the slice runs out.
struct Reader<'a> {
    bytes: &'a [u8],
    pos: usize,
}

impl<'a> Reader<'a> {
    fn take(&mut self, n: usize, what: &str) -> Result<&'a [u8], Fault> {
        match self.pos.checked_add(n) {
            Some(end) if end <= self.bytes.len() => {
                let slice = &self.bytes[self.pos..end];
                self.pos = end;
                Ok(slice)
            }
            _ => Err(Fault::Truncated(format!(
                "{what} needs {n} bytes at byte {}, only {} remain",
                self.pos,
                self.bytes.len().saturating_sub(self.pos)
            ))),
        }
    }

    fn i32(&mut self, what: &str) -> Result<i32, Fault> {
        let b = self.take(4, what)?;
        Ok(i32::from_le_bytes([b[0], b[1], b[2], b[3]]))
    }

    /// A NUL-terminated name of at most 255 bytes (the long-names limit).
    fn name(&mut self, what: &str) -> Result<String, Fault> {
        let rest = &self.bytes[self.pos.min(self.bytes.len())..];
        let len = rest.iter().take(256).position(|&b| b == 0).ok_or_else(|| {
            if rest.len() < 256 {
                Fault::Truncated(format!(
                    "{what} at byte {} has no terminating NUL",
                    self.pos
                ))
            } else {
                Fault::Invalid(format!(
                    "{what} at byte {} is longer than 255 bytes",
                    self.pos
                ))
            }
        })?;
        let name = String::from_utf8_lossy(&rest[..len]).into_owned();
        self.pos += len + 1;
        Ok(name)
    }
}

fn parse_header(bytes: &[u8]) -> Result<Header, Fault> {
    let mut r = Reader { bytes, pos: 4 };
    let version = r.i32("the version field")? as u32;
    if version & 0xff != 2 {
        return Err(Fault::Unsupported(format!(
            "EXR version {}",
            version & 0xff
        )));
    }
    // Version flags (layout specification, "Version Field").
    for (bit, what) in [(0x200, "tiled"), (0x800, "deep"), (0x1000, "multi-part")] {
        if version & bit != 0 {
            return Err(Fault::Unsupported(format!(
                "{what} EXR (only single-part scanline images)"
            )));
        }
    }
    let (mut channels, mut compression, mut window) = (None, None, None);
    loop {
        let name = r.name("an attribute name")?;
        if name.is_empty() {
            break;
        }
        let kind = r.name(&format!("the type of attribute '{name}'"))?;
        let size = r.i32(&format!("the size of attribute '{name}'"))?;
        let size = usize::try_from(size)
            .map_err(|_| Fault::Invalid(format!("attribute '{name}' has negative size {size}")))?;
        let value = r.take(size, &format!("attribute '{name}'"))?;
        match (name.as_str(), kind.as_str()) {
            ("channels", "chlist") => channels = Some(parse_channels(value)?),
            ("compression", "compression") if size == 1 => {
                compression = Some(Compression::from_code(value[0])?)
            }
            ("dataWindow", "box2i") if size == 16 => {
                let mut v = Reader {
                    bytes: value,
                    pos: 0,
                };
                let mut field = || v.i32("dataWindow").map(i64::from);
                window = Some([field()?, field()?, field()?, field()?]);
            }
            ("type", "string") if value != b"scanlineimage" => {
                return Err(Fault::Unsupported(format!(
                    "part type '{}' (only scanlineimage)",
                    String::from_utf8_lossy(value)
                )))
            }
            // lineOrder only says in which order chunks were written; the offset table is
            // indexed by y either way, so reading does not depend on it.
            _ => {}
        }
    }
    let missing = |what: &str| Fault::Invalid(format!("header has no valid '{what}' attribute"));
    let channels = channels.ok_or_else(|| missing("channels"))?;
    let compression = compression.ok_or_else(|| missing("compression"))?;
    let [x_min, y_min, x_max, y_max] = window.ok_or_else(|| missing("dataWindow"))?;
    let (width, height) = (x_max - x_min + 1, y_max - y_min + 1);
    if width <= 0 || height <= 0 {
        return Err(Fault::Invalid(format!(
            "empty dataWindow ({x_min}, {y_min}) - ({x_max}, {y_max})"
        )));
    }
    checked_size(width as usize, height as usize)?;
    Ok(Header {
        channels,
        compression,
        y_min,
        width: width as usize,
        height: height as usize,
        end: r.pos,
    })
}

fn parse_channels(value: &[u8]) -> Result<Vec<Channel>, Fault> {
    let mut r = Reader {
        bytes: value,
        pos: 0,
    };
    let mut channels = Vec::new();
    loop {
        let name = r.name("a channel name")?;
        if name.is_empty() {
            return Ok(channels);
        }
        let kind = match r.i32("a channel's pixel type")? {
            0 => PixelType::Uint,
            1 => PixelType::Half,
            2 => PixelType::Float,
            other => {
                return Err(Fault::Invalid(format!(
                    "channel {name} has unknown pixel type {other}"
                )))
            }
        };
        let flags = r.take(4, "a channel's pLinear flag")?;
        let (x_sampling, y_sampling) = (r.i32("xSampling")?, r.i32("ySampling")?);
        if (x_sampling, y_sampling) != (1, 1) {
            return Err(Fault::Unsupported(format!(
                "channel {name} is subsampled ({x_sampling} x {y_sampling})"
            )));
        }
        channels.push(Channel {
            name,
            kind,
            linear: flags[0] != 0,
        });
    }
}

pub(crate) fn decode(bytes: &[u8]) -> Result<Image, Fault> {
    let header = parse_header(bytes)?;
    let (width, height) = (header.width, header.height);
    let find = |name: &str| header.channels.iter().position(|c| c.name == name);
    // Where each image component comes from: R, G, B, or a lone luminance Y for all three.
    let sources = match (find("R"), find("G"), find("B"), find("Y")) {
        (Some(r), Some(g), Some(b), _) => [r, g, b],
        (None, None, None, Some(y)) => [y, y, y],
        _ => {
            let names: Vec<&str> = header.channels.iter().map(|c| c.name.as_str()).collect();
            return Err(Fault::Unsupported(format!(
                "channels [{}]: need R, G and B, or Y",
                names.join(", ")
            )));
        }
    };
    for &s in &sources {
        if header.channels[s].kind == PixelType::Uint {
            return Err(Fault::Unsupported(format!(
                "channel {} has pixel type UINT",
                header.channels[s].name
            )));
        }
    }
    let lines_per_chunk = header.compression.lines_per_chunk();
    let chunks = height.div_ceil(lines_per_chunk);
    let table = Reader {
        bytes,
        pos: header.end,
    }
    .take(chunks * 8, &format!("the offset table of {chunks} chunks"))?;
    let row_bytes: usize = header.channels.iter().map(|c| c.kind.bytes() * width).sum();
    // Many channels times a wide window could overflow the chunk size arithmetic.
    if row_bytes
        .checked_mul(lines_per_chunk)
        .is_none_or(|n| n > isize::MAX as usize / 4)
    {
        return Err(Fault::Invalid(format!(
            "{} channels of {width} texels make absurdly large scanlines",
            header.channels.len()
        )));
    }
    let mut rgb = vec![[0.0f32; 3]; width * height];
    for (i, entry) in table.chunks_exact(8).enumerate() {
        let offset = u64::from_le_bytes(entry.try_into().expect("8-byte slice"));
        let ordinal = format!("chunk {} of {chunks}", i + 1);
        let offset = usize::try_from(offset).unwrap_or(usize::MAX);
        if offset < header.end + chunks * 8 {
            return Err(Fault::Invalid(format!(
                "{ordinal} has offset {offset}, inside the header or offset table"
            )));
        }
        if offset.saturating_add(8) > bytes.len() {
            return Err(Fault::Truncated(format!(
                "{ordinal} starts at byte {offset}, file has {} bytes",
                bytes.len()
            )));
        }
        let mut r = Reader { bytes, pos: offset };
        let y = i64::from(r.i32("a chunk's y")?);
        let size = r.i32("a chunk's size")?;
        let first = i * lines_per_chunk;
        if y != header.y_min + first as i64 {
            return Err(Fault::Invalid(format!(
                "{ordinal} is for line {y}, its offset table slot is for line {}",
                header.y_min + first as i64
            )));
        }
        let size = usize::try_from(size)
            .map_err(|_| Fault::Invalid(format!("{ordinal} has negative size {size}")))?;
        let end = offset + 8 + size;
        if end > bytes.len() {
            return Err(Fault::Truncated(format!(
                "{ordinal} ends at byte {end}, file has {} bytes",
                bytes.len()
            )));
        }
        let lines = lines_per_chunk.min(height - first);
        let unpacked = unpack_chunk(&bytes[offset + 8..end], &header, lines, lines * row_bytes)
            .map_err(|fault| match fault {
                Fault::Invalid(m) => Fault::Invalid(format!("{ordinal}: {m}")),
                other => other,
            })?;
        store_lines(&unpacked, &header, &sources, first, lines, &mut rgb);
    }
    Ok(Image { width, height, rgb })
}

fn unpack_chunk(data: &[u8], header: &Header, lines: usize, size: usize) -> Result<Vec<u8>, Fault> {
    // Any codec may store a chunk raw when compressing would not shrink it
    // (OpenEXRCore decoding.c: packed size == unpacked size means uncompressed).
    if data.len() == size {
        return Ok(data.to_vec());
    }
    match header.compression {
        Compression::None => Err(Fault::Invalid(format!(
            "uncompressed chunk has {} bytes, expected {size}",
            data.len()
        ))),
        Compression::Rle => Ok(reorder(unpredict(rle_decode(data, size)?))),
        Compression::Zips | Compression::Zip => Ok(reorder(unpredict(inflate(data, size)?))),
        Compression::Piz => piz::decompress(data, &header.channels, header.width, lines, size),
        Compression::Dwaa | Compression::Dwab => {
            dwa::decompress(data, &header.channels, header.width, lines, size)
        }
    }
}

/// Converts one chunk's scanlines (each: every channel's row in turn) into texels.
fn store_lines(
    unpacked: &[u8],
    header: &Header,
    sources: &[usize; 3],
    first: usize,
    lines: usize,
    rgb: &mut [[f32; 3]],
) {
    let width = header.width;
    let mut pos = 0;
    for line in first..first + lines {
        for (c, channel) in header.channels.iter().enumerate() {
            let n = channel.kind.bytes();
            let row = &unpacked[pos..pos + width * n];
            pos += width * n;
            for (k, _) in sources.iter().enumerate().filter(|(_, &s)| s == c) {
                for (x, b) in row.chunks_exact(n).enumerate() {
                    rgb[line * width + x][k] = match channel.kind {
                        PixelType::Half => half::to_f32(u16::from_le_bytes([b[0], b[1]])),
                        _ => f32::from_le_bytes([b[0], b[1], b[2], b[3]]),
                    };
                }
            }
        }
    }
}

/// zlib-inflates exactly `size` bytes.
pub(crate) fn inflate(data: &[u8], size: usize) -> Result<Vec<u8>, Fault> {
    let out = miniz_oxide::inflate::decompress_to_vec_zlib_with_limit(data, size)
        .map_err(|e| Fault::Invalid(format!("corrupt zlib stream ({:?})", e.status)))?;
    if out.len() != size {
        return Err(Fault::Invalid(format!(
            "zlib stream holds {} bytes, expected {size}",
            out.len()
        )));
    }
    Ok(out)
}

/// OpenEXR's byte RLE (internal_rle.c): a negative count -n is followed by n literal bytes,
/// a count n >= 0 by one byte repeated n + 1 times.
pub(crate) fn rle_decode(data: &[u8], size: usize) -> Result<Vec<u8>, Fault> {
    let mut out = Vec::with_capacity(size);
    let mut i = 0;
    while i < data.len() {
        let count = data[i] as i8;
        i += 1;
        let (run, literal) = if count < 0 {
            (usize::from(count.unsigned_abs()), true)
        } else {
            (count as usize + 1, false)
        };
        let source_len = if literal { run } else { 1 };
        if i + source_len > data.len() || out.len() + run > size {
            return Err(Fault::Invalid("corrupt RLE stream".into()));
        }
        if literal {
            out.extend_from_slice(&data[i..i + run]);
        } else {
            out.resize(out.len() + run, data[i]);
        }
        i += source_len;
    }
    if out.len() != size {
        return Err(Fault::Invalid(format!(
            "RLE stream holds {} bytes, expected {size}",
            out.len()
        )));
    }
    Ok(out)
}

/// Undoes the ZIP/RLE predictor: each byte was stored as its difference from the previous
/// one, plus 128 (internal_zip.c, "reconstruct").
pub(crate) fn unpredict(mut bytes: Vec<u8>) -> Vec<u8> {
    for i in 1..bytes.len() {
        bytes[i] = bytes[i - 1].wrapping_add(bytes[i]).wrapping_sub(128);
    }
    bytes
}

/// Undoes the ZIP/RLE split: even-indexed bytes were stored first, odd-indexed after them,
/// so the high and low bytes of each value sit together for the entropy coder.
pub(crate) fn reorder(bytes: Vec<u8>) -> Vec<u8> {
    let half = bytes.len().div_ceil(2);
    let (evens, odds) = bytes.split_at(half);
    let mut out = Vec::with_capacity(bytes.len());
    for (i, &e) in evens.iter().enumerate() {
        out.push(e);
        if let Some(&o) = odds.get(i) {
            out.push(o);
        }
    }
    out
}

/// Writes FLOAT channels R, G, B with ZIP compression (16 lines a chunk), which is lossless.
pub fn write_exr(path: &Path, image: &Image) -> Result<(), ImageError> {
    check_writable(path, image)?;
    let (width, height) = (image.width, image.height);
    if width > i32::MAX as usize || height > i32::MAX as usize {
        return Err(ImageError::Invalid {
            path: path.to_path_buf(),
            detail: format!("cannot write a {width} x {height} EXR"),
        });
    }
    let mut out = MAGIC.to_vec();
    out.extend_from_slice(&2u32.to_le_bytes());
    let mut attribute = |name: &str, kind: &str, value: &[u8]| {
        for s in [name, kind] {
            out.extend_from_slice(s.as_bytes());
            out.push(0);
        }
        out.extend_from_slice(&(value.len() as i32).to_le_bytes());
        out.extend_from_slice(value);
    };
    // Channels must be listed in alphabetical order: B, G, R.
    let mut chlist = Vec::new();
    for name in ["B", "G", "R"] {
        chlist.extend_from_slice(name.as_bytes());
        chlist.push(0);
        chlist.extend_from_slice(&2i32.to_le_bytes()); // FLOAT
        chlist.extend_from_slice(&[0, 0, 0, 0]); // pLinear, reserved
        chlist.extend_from_slice(&1i32.to_le_bytes());
        chlist.extend_from_slice(&1i32.to_le_bytes());
    }
    chlist.push(0);
    let mut window = Vec::new();
    for v in [0, 0, width as i32 - 1, height as i32 - 1] {
        window.extend_from_slice(&v.to_le_bytes());
    }
    attribute("channels", "chlist", &chlist);
    attribute("compression", "compression", &[3]);
    attribute("dataWindow", "box2i", &window);
    attribute("displayWindow", "box2i", &window);
    attribute("lineOrder", "lineOrder", &[0]);
    attribute("pixelAspectRatio", "float", &1f32.to_le_bytes());
    attribute("screenWindowCenter", "v2f", &[0; 8]);
    attribute("screenWindowWidth", "float", &1f32.to_le_bytes());
    out.push(0);
    let lines_per_chunk = Compression::Zip.lines_per_chunk();
    let chunks = height.div_ceil(lines_per_chunk);
    let table_at = out.len();
    out.resize(table_at + chunks * 8, 0);
    for chunk in 0..chunks {
        let first = chunk * lines_per_chunk;
        let mut raw = Vec::new();
        for y in first..(first + lines_per_chunk).min(height) {
            for k in [2, 1, 0] {
                for texel in &image.rgb[y * width..(y + 1) * width] {
                    raw.extend_from_slice(&texel[k].to_le_bytes());
                }
            }
        }
        let packed = deflate_chunk(&raw);
        let data = if packed.len() < raw.len() {
            &packed
        } else {
            &raw
        };
        let offset = out.len() as u64;
        out[table_at + chunk * 8..table_at + chunk * 8 + 8].copy_from_slice(&offset.to_le_bytes());
        out.extend_from_slice(&(first as i32).to_le_bytes());
        out.extend_from_slice(&(data.len() as i32).to_le_bytes());
        out.extend_from_slice(data);
    }
    write_atomically(path, &out)
}

/// The inverse of `reorder` then `unpredict`, then zlib.
fn deflate_chunk(raw: &[u8]) -> Vec<u8> {
    let mut split: Vec<u8> = raw.iter().step_by(2).copied().collect();
    split.extend(raw.iter().skip(1).step_by(2));
    let mut previous = 0u8;
    for (i, b) in split.iter_mut().enumerate() {
        let value = *b;
        if i > 0 {
            *b = value.wrapping_sub(previous).wrapping_add(128);
        }
        previous = value;
    }
    miniz_oxide::deflate::compress_to_vec_zlib(&split, 6)
}
