//! Malformed inputs: each gives an error naming the file and the problem, never a panic.

use images::{read, sanitize, write_pfm, Image, ImageError};
use std::path::{Path, PathBuf};

fn fixture_bytes(name: &str) -> Vec<u8> {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("fixtures")
        .join(name);
    std::fs::read(path).unwrap()
}

/// A scratch file unique to this test process and `name`.
fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("images-bad-files-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

fn read_bytes(name: &str, bytes: &[u8]) -> Result<Image, ImageError> {
    let path = scratch(name);
    std::fs::write(&path, bytes).unwrap();
    read(&path)
}

fn error_of(name: &str, bytes: &[u8]) -> String {
    match read_bytes(name, bytes) {
        Ok(_) => panic!("{name}: read succeeded"),
        Err(e) => {
            let message = e.to_string();
            assert!(
                message.contains(name),
                "message does not name the file: {message}"
            );
            message
        }
    }
}

/// Where a scanline file's offset table of `entries` chunks starts: it sits right before the
/// first chunk, which its first entry names, so the position whose u64 points 8 · `entries`
/// bytes past itself.
fn offset_table(bytes: &[u8], entries: u64) -> usize {
    (0..bytes.len() - 8)
        .find(|&at| {
            u64::from_le_bytes(bytes[at..at + 8].try_into().unwrap()) == at as u64 + 8 * entries
        })
        .expect("offset table")
}

#[test]
fn zero_size_file() {
    let message = error_of("empty.exr", &[]);
    assert!(message.contains("empty file (0 bytes)"), "{message}");
}

#[test]
fn wrong_magic() {
    let message = error_of("image.exr", b"GIF89a not an environment map");
    assert!(
        message.contains("unknown format: first bytes 47 49 46 38"),
        "{message}"
    );
}

#[test]
fn exr_header_cut_in_the_middle() {
    let bytes = fixture_bytes("courtyard_zip.exr");
    let message = error_of("cut_header.exr", &bytes[..60]);
    assert!(message.contains(": truncated: "), "{message}");
}

#[test]
fn exr_cut_inside_a_chunk() {
    let bytes = fixture_bytes("courtyard_zip.exr");
    let message = error_of("cut_chunk.exr", &bytes[..bytes.len() - 1000]);
    assert!(
        message.contains(": truncated: the file ends before the data its header announces"),
        "{message}"
    );
}

#[test]
fn exr_offset_into_the_header() {
    let mut bytes = fixture_bytes("courtyard_zip.exr");
    // 40 lines in 16-line ZIP chunks: a 3-entry offset table
    let table = offset_table(&bytes, 3);
    bytes[table + 8..table + 16].copy_from_slice(&8u64.to_le_bytes());
    let message = error_of("bad_offset.exr", &bytes);
    assert!(
        message.contains("not a valid OpenEXR file (exr: offset table)"),
        "{message}"
    );
}

#[test]
fn exr_absurd_data_window() {
    let mut bytes = fixture_bytes("courtyard_zip.exr");
    let at = bytes
        .windows(11)
        .position(|w| w == b"dataWindow\0")
        .unwrap()
        + 11
        + 6
        + 4;
    // xMax, yMax = 2^30: 2^60 texels.
    bytes[at + 8..at + 16].copy_from_slice(&[0, 0, 0, 64, 0, 0, 0, 64]);
    let message = error_of("absurd.exr", &bytes);
    assert!(message.contains("data window"), "{message}");
}

/// A DWA chunk whose count of DC values is 2⁴⁰ (a corrupt byte): the crate would allocate
/// what that count asks for before reading the stream; pbrcheck refuses the chunk first.
#[test]
fn a_dwa_chunk_asking_for_terabytes_is_refused() {
    let mut bytes = fixture_bytes("sunset_dwab.exr");
    // the first chunk's data follows the one-entry offset table and its 8-byte (y, size)
    let table = offset_table(&bytes, 1);
    let counts = table + 8 + 8;
    bytes[counts + 9 * 8..counts + 10 * 8].copy_from_slice(&(1u64 << 40).to_le_bytes());
    let message = error_of("dc_bomb.exr", &bytes);
    assert!(
        message.contains("its DC values would unpack to 1099511627776 bytes"),
        "{message}"
    );
}

#[test]
fn every_prefix_and_every_byte_flip_of_a_dwab_file_is_an_error_or_an_image() {
    let bytes = fixture_bytes("sunset_dwab.exr");
    for len in 0..bytes.len() {
        assert!(
            read_bytes("prefix.exr", &bytes[..len]).is_err(),
            "prefix {len} read"
        );
    }
    for at in 0..bytes.len() {
        let mut flipped = bytes.clone();
        flipped[at] ^= 0xa5;
        // Either outcome is fine; a panic fails the test.
        let _ = read_bytes("flipped.exr", &flipped);
    }
}

#[test]
fn byte_flips_in_a_piz_file_are_an_error_or_an_image() {
    let bytes = fixture_bytes("courtyard_piz.exr");
    for at in (0..bytes.len()).step_by(61) {
        let mut flipped = bytes.clone();
        flipped[at] ^= 0x5a;
        let _ = read_bytes("flipped.exr", &flipped);
    }
}

#[test]
fn pfm_with_nan_and_infinity_is_rejected_by_sanitize() {
    let mut image = Image {
        width: 4,
        height: 3,
        rgb: vec![[0.25; 3]; 12],
    };
    image.rgb[6][1] = f32::NAN; // (2, 1)
    image.rgb[11][0] = f32::NEG_INFINITY; // (3, 2)
    let path = scratch("nan.pfm");
    write_pfm(&path, &image).unwrap();
    let read_back = read(&path).unwrap();
    let message = sanitize(read_back, &path).unwrap_err().to_string();
    assert!(message.contains("nan.pfm"), "{message}");
    assert!(
        message.contains("2 texel(s) are NaN or infinite, the first at (x 2, y 1)"),
        "{message}"
    );
}

#[test]
fn pfm_negative_texel_is_clamped_with_one_warning() {
    let mut image = Image {
        width: 2,
        height: 2,
        rgb: vec![[0.5; 3]; 4],
    };
    image.rgb[1][2] = -0.75;
    image.rgb[2][0] = -0.125;
    let path = scratch("negative.pfm");
    write_pfm(&path, &image).unwrap();
    let (clean, warnings) = sanitize(read(&path).unwrap(), &path).unwrap();
    assert_eq!(clean.rgb[1], [0.5, 0.5, 0.0]);
    assert_eq!(clean.rgb[2], [0.0, 0.5, 0.5]);
    assert_eq!(warnings.len(), 1);
    assert!(warnings[0].contains("negative.pfm"), "{}", warnings[0]);
    assert!(warnings[0].contains("2 negative"), "{}", warnings[0]);
    assert!(warnings[0].contains("-7.5e-1"), "{}", warnings[0]);
}

#[test]
fn pfm_with_too_little_data() {
    let message = error_of("short.pfm", b"PF\n4 4\n-1.0\n\0\0\0\0");
    assert!(
        message.contains("truncated: 4 x 4 PFM needs 192 data bytes"),
        "{message}"
    );
}

#[test]
fn pfm_with_more_data_than_its_header_says() {
    let mut bytes = b"PF\n1 1\n-1.0\n".to_vec();
    bytes.extend([0u8; 12 + 5]);
    let message = error_of("long.pfm", &bytes);
    assert!(
        message.contains("1 x 1 PFM needs 12 data bytes after byte 12, file has 5 more"),
        "{message}"
    );
    // exactly its data reads
    bytes.truncate(12 + 12);
    assert!(read_bytes("exact.pfm", &bytes).is_ok());
}

#[test]
fn hdr_with_a_bad_resolution_line() {
    let message = error_of(
        "bad.hdr",
        b"#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y two +X 4\n",
    );
    assert!(
        message.contains("bad resolution line '-Y two +X 4'"),
        "{message}"
    );
}

#[test]
fn hdr_with_another_orientation() {
    let message = error_of("flipped.hdr", b"#?RADIANCE\n\n+Y 2 +X 2\n\0\0\0\0");
    assert!(
        message.contains("unsupported: orientation '+Y +X'"),
        "{message}"
    );
}

#[test]
fn hdr_in_xyz() {
    let message = error_of(
        "xyz.hdr",
        b"#?RADIANCE\nFORMAT=32-bit_rle_xyze\n\n-Y 1 +X 1\n\0\0\0\0",
    );
    assert!(
        message.contains("unsupported: FORMAT=32-bit_rle_xyze"),
        "{message}"
    );
}

#[test]
fn hdr_cut_inside_the_scanlines() {
    let message = error_of(
        "cut.hdr",
        b"#?RGBE\n\n-Y 2 +X 2\n\x80\x80\x80\x81\x80\x80\x80\x81\x80\x80\x80\x81",
    );
    assert!(
        message.contains("truncated: scanline 1 of 2: the file ends"),
        "{message}"
    );
}

#[test]
fn absurd_pfm_size() {
    let message = error_of("huge.pfm", b"PF\n4294967296 4294967296\n-1.0\n");
    assert!(message.contains("absurd image size"), "{message}");
}
