//! OpenEXR in and out through the `exr` crate: NONE, RLE, ZIPS, ZIP, PIZ, PXR24, B44, B44A, DWAA
//! and DWAB, scanline and tiled images (DWA scanline only), the first layer at full resolution. What stays here is what
//! pbrcheck asks of a map (R, G and B, or a lone luminance Y as grey; never UINT; at most
//! `MAX_TEXELS` texels, told by the header before any pixel is allocated), the placing of the
//! crate's decoded blocks, and one guard: the crate trusts a DWA chunk's own counts of what its
//! streams unpack to, so a corrupt count asks for terabytes (and aborts the process) before
//! the stream is found short; `dwa_counts_fit` refuses such a chunk first.

use crate::{check_writable, checked_size, write_atomically, Fault, Image, ImageError};
use exr::block::chunk::{Chunk, CompressedBlock};
use exr::block::UncompressedBlock;
use exr::meta::attribute::SampleType;
use exr::meta::BlockDescription;
use exr::prelude::traits::*;
use exr::prelude::{Blocks, Compression, Encoding, LineOrder, SpecificChannels, Vec2};
use std::io::Cursor;
use std::path::Path;

pub(crate) const MAGIC: [u8; 4] = [0x76, 0x2f, 0x31, 0x01];

/// The crate's complaint as pbrcheck's: missing bytes are a truncation.
fn fault(e: exr::error::Error) -> Fault {
    use exr::error::Error as E;
    match e {
        E::NotSupported(m) => Fault::Unsupported(m.into_owned()),
        E::Invalid(m) if m.contains("missing bytes") => Fault::Truncated(format!(
            "the file ends before the data its header announces (exr: {m})"
        )),
        E::Invalid(m) => Fault::Invalid(format!("not a valid OpenEXR file (exr: {m})")),
        E::Io(e) => Fault::Invalid(e.to_string()),
        E::Aborted => Fault::Invalid("aborted".into()),
    }
}

pub(crate) fn decode(bytes: &[u8]) -> Result<Image, Fault> {
    let reader =
        exr::block::reader::Reader::read_from_buffered(Cursor::new(bytes), true).map_err(fault)?;
    let meta = reader.meta_data().clone();
    for header in &meta.headers {
        checked_size(header.layer_size.0, header.layer_size.1)?;
    }
    let header = meta
        .headers
        .first()
        .ok_or_else(|| Fault::Invalid("no header".into()))?;
    if header.deep {
        return Err(Fault::Unsupported("deep data".into()));
    }
    let dwa = matches!(
        header.compression,
        Compression::DWAA(_) | Compression::DWAB(_)
    );
    if dwa && matches!(header.blocks, BlockDescription::Tiles(_)) {
        return Err(Fault::Unsupported("tiled DWA".into()));
    }
    let (width, height) = (header.layer_size.0, header.layer_size.1);
    // every header's size was checked above
    let n = width * height;
    let channels = &header.channels.list;
    let find = |name: &str| channels.iter().position(|c| c.name.eq(name));
    // Where each image component comes from: R, G, B, or a lone luminance Y for all three.
    let sources = match (find("R"), find("G"), find("B"), find("Y")) {
        (Some(r), Some(g), Some(b), _) => [r, g, b],
        (None, None, None, Some(y)) => [y, y, y],
        _ => {
            let names: Vec<String> = channels.iter().map(|c| c.name.to_string()).collect();
            return Err(Fault::Unsupported(format!(
                "channels [{}]: need R, G and B, or Y",
                names.join(", ")
            )));
        }
    };
    for c in channels {
        if c.sampling != Vec2(1, 1) {
            return Err(Fault::Unsupported(format!(
                "channel {} is subsampled ({} x {})",
                c.name, c.sampling.0, c.sampling.1
            )));
        }
    }
    for &s in &sources {
        if channels[s].sample_type == SampleType::U32 {
            return Err(Fault::Unsupported(format!(
                "channel {} has pixel type UINT",
                channels[s].name
            )));
        }
    }
    let mut rgb = vec![[0.0f32; 3]; n];
    for chunk in reader.all_chunks(true).map_err(fault)? {
        let chunk = chunk.map_err(fault)?;
        if chunk.layer_index != 0 {
            continue;
        }
        if dwa {
            dwa_counts_fit(&chunk, header)?;
        }
        let block = UncompressedBlock::decompress_chunk(chunk, &meta, true).map_err(fault)?;
        if block.index.level == Vec2(0, 0) {
            place(&block, header, &sources, &mut rgb)?;
        }
    }
    Ok(Image { width, height, rgb })
}

/// A DWA chunk starts with eleven little-endian u64 counts (OpenEXRCore's
/// internal_dwa_helpers.h): version, the unknown stream's unpacked and packed sizes, AC, DC and
/// RLE packed sizes, RLE unpacked and raw sizes, the AC and DC value counts, the AC coding. What
/// a stream unpacks to is at most about twice the block's own unpacked size (the DCT's values
/// are u16 per texel and channel); a chunk stored raw (its size the block's) has no counts.
fn dwa_counts_fit(chunk: &Chunk, header: &exr::meta::header::Header) -> Result<(), Fault> {
    let CompressedBlock::ScanLine(block) = &chunk.compressed_block else {
        return Ok(());
    };
    let data = &block.compressed_pixels_le;
    let most = header.max_block_byte_size();
    if data.len() < 88 || data.len() == most {
        return Ok(());
    }
    let count = |i: usize| u64::from_le_bytes(data[8 * i..8 * i + 8].try_into().expect("8 bytes"));
    let limit = 2 * most as u64 + 65536;
    for (i, what) in [
        (1, "unknown stream"),
        (6, "RLE stream"),
        (7, "RLE raw data"),
        (8, "AC values"),
        (9, "DC values"),
    ] {
        if count(i) > limit {
            return Err(Fault::Invalid(format!(
                "DWA chunk at line {}: its {what} would unpack to {} bytes, more than the block holds",
                block.y_coordinate,
                count(i)
            )));
        }
    }
    Ok(())
}

/// A decoded block's texels into `rgb`: its data holds, for each of its lines, each channel's
/// row in the header's order, in native byte order.
fn place(
    block: &UncompressedBlock,
    header: &exr::meta::header::Header,
    sources: &[usize; 3],
    rgb: &mut [[f32; 3]],
) -> Result<(), Fault> {
    let width = header.layer_size.0;
    let (Vec2(x0, y0), Vec2(w, h)) = (block.index.pixel_position, block.index.pixel_size);
    let channels = &header.channels.list;
    let row_bytes: usize = channels
        .iter()
        .map(|c| c.sample_type.bytes_per_sample() * w)
        .sum();
    if x0 + w > width || y0 + h > header.layer_size.1 || block.data.len() != row_bytes * h {
        return Err(Fault::Invalid(format!(
            "a block of {w} x {h} texels at ({x0}, {y0}) does not fit the image"
        )));
    }
    let mut at = 0;
    for y in y0..y0 + h {
        for (c, channel) in channels.iter().enumerate() {
            let size = channel.sample_type.bytes_per_sample();
            let row = &block.data[at..at + size * w];
            at += size * w;
            for (k, _) in sources.iter().enumerate().filter(|(_, &s)| s == c) {
                for (x, b) in row.chunks_exact(size).enumerate() {
                    rgb[y * width + x0 + x][k] = match channel.sample_type {
                        SampleType::F16 => half::f16::from_ne_bytes([b[0], b[1]]).to_f32(),
                        _ => f32::from_ne_bytes([b[0], b[1], b[2], b[3]]),
                    };
                }
            }
        }
    }
    Ok(())
}

/// Writes FLOAT channels R, G, B, scanlines with ZIP compression (16 lines a chunk), which is
/// lossless.
pub fn write_exr(path: &Path, image: &Image) -> Result<(), ImageError> {
    check_writable(path, image)?;
    let (width, height) = (image.width, image.height);
    if width > i32::MAX as usize || height > i32::MAX as usize {
        return Err(ImageError::Invalid {
            path: path.to_path_buf(),
            detail: format!("cannot write a {width} x {height} EXR"),
        });
    }
    let encoding = Encoding {
        compression: Compression::ZIP16,
        blocks: Blocks::ScanLines,
        line_order: LineOrder::Increasing,
    };
    let channels = SpecificChannels::rgb(|p: Vec2<usize>| {
        let t = image.rgb[p.1 * width + p.0];
        (t[0], t[1], t[2])
    });
    let mut out = Cursor::new(Vec::new());
    exr::prelude::Image::from_encoded_channels((width, height), encoding, channels)
        .write()
        .non_parallel()
        .to_buffered(&mut out)
        .map_err(|e| ImageError::Invalid {
            path: path.to_path_buf(),
            detail: e.to_string(),
        })?;
    write_atomically(path, &out.into_inner())
}
