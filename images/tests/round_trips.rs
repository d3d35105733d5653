//! Writers against readers, and the preview helpers.

use images::{read, to_srgb8, write_exr, write_hdr, write_pfm, write_png, Image};
use std::path::PathBuf;

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("images-round-trips-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

/// 37 x 21 texels (two ZIP chunks, the second partial) spanning many magnitudes, with
/// negative values, subnormals and exact zeros.
fn test_image() -> Image {
    let (width, height) = (37, 21);
    let rgb = (0..width * height)
        .map(|i| {
            let t = i as f32;
            [
                (t * 0.37).sin() * 2f32.powi((i % 40) as i32 - 20),
                if i % 7 == 0 { 0.0 } else { 1e-40 * t },
                (t * 0.011).exp(),
            ]
        })
        .collect();
    Image { width, height, rgb }
}

fn bits(image: &Image) -> Vec<u32> {
    image.rgb.iter().flatten().map(|c| c.to_bits()).collect()
}

#[test]
fn exr_round_trip_is_exact() {
    let image = test_image();
    let path = scratch("round.exr");
    write_exr(&path, &image).unwrap();
    let back = read(&path).unwrap();
    assert_eq!((back.width, back.height), (image.width, image.height));
    assert_eq!(bits(&back), bits(&image));
}

#[test]
fn pfm_round_trip_is_exact() {
    let image = test_image();
    let path = scratch("round.pfm");
    write_pfm(&path, &image).unwrap();
    assert_eq!(bits(&read(&path).unwrap()), bits(&image));
}

#[test]
fn hdr_round_trip_is_within_rgbe_precision() {
    let mut image = test_image();
    for c in image.rgb.iter_mut().flatten() {
        *c = c.abs();
    }
    let path = scratch("round.hdr");
    write_hdr(&path, &image).unwrap();
    let back = read(&path).unwrap();
    assert_eq!((back.width, back.height), (image.width, image.height));
    for (a, b) in image.rgb.iter().zip(&back.rgb) {
        // RGBE keeps 8 mantissa bits under the largest component's exponent: truncation
        // plus decoding's +0.5 leaves at most half a step, 2^-8 of the largest component.
        let largest = a[0].max(a[1]).max(a[2]);
        for k in 0..3 {
            let bound = largest * 2f32.powi(-8);
            assert!((a[k] - b[k]).abs() <= bound, "{a:?} -> {b:?}");
        }
    }
}

#[test]
fn writers_leave_no_temporary_files() {
    let dir = scratch("atomic");
    std::fs::create_dir_all(&dir).unwrap();
    write_exr(&dir.join("a.exr"), &test_image()).unwrap();
    write_hdr(&dir.join("a.hdr"), &test_image()).unwrap();
    write_pfm(&dir.join("a.pfm"), &test_image()).unwrap();
    let mut names: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    assert_eq!(names, ["a.exr", "a.hdr", "a.pfm"]);
}

/// The PNG holds the rows: its IHDR says 5 x 3, 8-bit RGB, and its IDAT data, inflated and
/// unfiltered by the PNG specification's five filters (ISO/IEC 15948 §9), are the bytes given.
#[test]
fn png_has_valid_chunks_and_the_rows() {
    let (width, height) = (5, 3);
    let rgb8: Vec<u8> = (0..width * height * 3).map(|i| (i * 17) as u8).collect();
    let path = scratch("preview.png");
    write_png(&path, width, height, &rgb8).unwrap();
    let png = std::fs::read(&path).unwrap();
    assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n");
    let mut at = 8;
    let mut idat = Vec::new();
    let mut kinds = Vec::new();
    while at < png.len() {
        let len = u32::from_be_bytes(png[at..at + 4].try_into().unwrap()) as usize;
        let kind = &png[at + 4..at + 8];
        kinds.push(String::from_utf8_lossy(kind).into_owned());
        if kind == b"IHDR" {
            assert_eq!(
                &png[at + 8..at + 21],
                &[0, 0, 0, 5, 0, 0, 0, 3, 8, 2, 0, 0, 0]
            );
        }
        if kind == b"IDAT" {
            idat.extend_from_slice(&png[at + 8..at + 8 + len]);
        }
        at += 12 + len;
    }
    assert_eq!(kinds.first().map(String::as_str), Some("IHDR"));
    assert_eq!(kinds.last().map(String::as_str), Some("IEND"));
    let raw = miniz_oxide::inflate::decompress_to_vec_zlib(&idat).unwrap();
    let stride = width * 3;
    let mut previous = vec![0u8; stride];
    for (y, row) in raw.chunks_exact(1 + stride).enumerate() {
        let mut line = row[1..].to_vec();
        for x in 0..stride {
            let (a, b) = (if x >= 3 { line[x - 3] } else { 0 }, previous[x]);
            let c = if x >= 3 { previous[x - 3] } else { 0 };
            let paeth = {
                let p = a as i16 + b as i16 - c as i16;
                let (pa, pb, pc) = (
                    (p - a as i16).abs(),
                    (p - b as i16).abs(),
                    (p - c as i16).abs(),
                );
                if pa <= pb && pa <= pc {
                    a
                } else if pb <= pc {
                    b
                } else {
                    c
                }
            };
            let predicted = match row[0] {
                0 => 0,
                1 => a,
                2 => b,
                3 => ((a as u16 + b as u16) / 2) as u8,
                4 => paeth,
                other => panic!("row {y}: filter type {other}"),
            };
            line[x] = line[x].wrapping_add(predicted);
        }
        assert_eq!(&line, &rgb8[y * stride..(y + 1) * stride], "row {y}");
        previous = line;
    }
}

#[test]
fn srgb_preview_clamps_scales_and_encodes() {
    let image = Image {
        width: 5,
        height: 1,
        rgb: vec![
            [0.0, 1.0, 4.0],
            [0.5, -1.0, f32::NAN],
            [0.002, 0.214, 0.25],
            [1e-9; 3],
            [0.1; 3],
        ],
    };
    let bytes = to_srgb8(&image, 2.0);
    assert_eq!(&bytes[..3], &[0, 255, 255]);
    assert_eq!(&bytes[3..6], &[255, 0, 0]);
    // 0.004 is on the linear segment (12.92 x 0.004 x 255 = 13.2); 0.428 -> 0.6877 x 255
    // = 175.4; 0.5 -> 0.7354 x 255 = 187.5 (188 after rounding).
    assert_eq!(bytes[6], 13);
    assert_eq!(bytes[7], 175);
    assert_eq!(bytes[8], 188);
    assert_eq!(&bytes[9..12], &[0, 0, 0]);
}

#[test]
fn box_downsampling_averages_and_handles_edges() {
    let image = Image {
        width: 5,
        height: 3,
        rgb: (0..15).map(|i| [i as f32, 1.0, 0.0]).collect(),
    };
    let small = image.downsample_box(2);
    assert_eq!((small.width, small.height), (3, 2));
    // Box (0..2, 0..2): texels 0, 1, 5, 6.
    assert_eq!(small.rgb[0], [3.0, 1.0, 0.0]);
    // Edge column x = 4: texels 4 and 9.
    assert_eq!(small.rgb[2], [6.5, 1.0, 0.0]);
    // Bottom-right corner: texel 14 alone.
    assert_eq!(small.rgb[5], [14.0, 1.0, 0.0]);
}
