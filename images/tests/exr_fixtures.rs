//! EXR decoding against fixtures made by OpenEXR itself (tools/make_fixtures.py): crops of
//! two Blender studio-light maps, 72 x 40 texels (not a multiple of the 8 x 8 DCT block;
//! 40 lines make DWAA's 32-line chunks two, the second partial).

use images::{read, Image};
use std::path::{Path, PathBuf};

fn fixture(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("fixtures")
        .join(name)
}

fn load(name: &str) -> Image {
    read(&fixture(name)).unwrap_or_else(|e| panic!("{e}"))
}

/// A half's position on the number line, so that adjacent halves differ by 1.
fn half_order(f: f32) -> i32 {
    let bits = f.to_bits();
    // Every value here came from a half, so its f32 bits map back exactly.
    let h = ((bits >> 16) & 0x8000) as i32;
    let magnitude = if f == 0.0 { 0 } else { half_magnitude(f.abs()) };
    if h != 0 {
        -magnitude
    } else {
        magnitude
    }
}

fn half_magnitude(f: f32) -> i32 {
    // Count the halves below f: subnormals step by 2^-24, normals by their own ULP.
    let bits = f.to_bits();
    let exponent = ((bits >> 23) & 0xff) as i32 - 127;
    if exponent < -14 {
        (f * 2f32.powi(24)) as i32
    } else {
        ((exponent + 15) << 10) | ((bits >> 13) & 0x3ff) as i32
    }
}

/// (texels whose R, G or B differs from the reference, largest difference in half steps).
fn compare(ours: &Image, reference: &Image) -> (usize, i32) {
    assert_eq!(
        (ours.width, ours.height),
        (reference.width, reference.height)
    );
    let mut differing = 0;
    let mut worst = 0;
    for (a, b) in ours.rgb.iter().zip(&reference.rgb) {
        let steps = (0..3)
            .map(|k| (half_order(a[k]) - half_order(b[k])).abs())
            .max()
            .unwrap();
        if steps > 0 {
            differing += 1;
            worst = worst.max(steps);
        }
    }
    (differing, worst)
}

/// The `exr` crate's DWA decode against OpenEXR's (its AVX path made the references). The two
/// may differ where the inverse DCT's float sums, in another order, round the other way: one
/// last bit of an f32 before the nonlinear-to-linear half table is at most 2 half steps after it.
/// OpenEXR's own SSE2 path differs from its AVX path just so on these fixtures (1 texel in 2880,
/// by 2 half steps, measured with pbrcheck's earlier hand-written decoder, which could follow
/// either order). A wrong colour transform, table or quantization would move most texels; a
/// rounding order only those next to a boundary: at most 2 half steps, on under 1 % of them.
fn assert_dwa_matches(name: &str) {
    let ours = load(&format!("{name}.exr"));
    let reference = load(&format!("{name}_ref.exr"));
    let (differing, worst) = compare(&ours, &reference);
    println!(
        "{name}: {differing} of {} texels differ, worst by {worst} half steps",
        ours.rgb.len()
    );
    assert!(
        worst <= 2 && 100 * differing < ours.rgb.len(),
        "{name}: {differing} texels differ from OpenEXR's decode, by up to {worst} half steps"
    );
}

#[test]
fn dwab_matches_openexr_courtyard() {
    assert_dwa_matches("courtyard_dwab");
}

#[test]
fn dwab_matches_openexr_sunset() {
    assert_dwa_matches("sunset_dwab");
}

#[test]
fn dwab_float_channels_match_openexr() {
    assert_dwa_matches("sunset_dwab_float");
}

#[test]
fn dwaa_two_chunks_match_openexr_courtyard() {
    assert_dwa_matches("courtyard_dwaa");
}

#[test]
fn dwaa_two_chunks_match_openexr_sunset() {
    assert_dwa_matches("sunset_dwaa");
}

#[test]
fn dwab_with_alpha_matches_openexr_and_ignores_alpha() {
    // A goes through DWA's RLE scheme; only R, G, B reach the image.
    assert_dwa_matches("courtyard_rgba_dwab");
}

#[test]
fn dwab_lone_luminance_channel_matches_openexr_as_grey() {
    assert_dwa_matches("sunset_grey_dwab");
    let grey = load("sunset_grey_dwab.exr");
    assert!(grey.rgb.iter().all(|t| t[0] == t[1] && t[1] == t[2]));
}

#[test]
fn data_window_with_a_nonzero_origin_is_honoured() {
    let shifted = load("courtyard_zip_window.exr");
    assert_eq!((shifted.width, shifted.height), (72, 40));
    assert_eq!(shifted, load("courtyard_none.exr"));
}

#[test]
fn lossless_codecs_decode_to_identical_values() {
    let reference = load("courtyard_none.exr");
    assert_eq!((reference.width, reference.height), (72, 40));
    for codec in ["rle", "zips", "zip", "piz", "zip_float", "zip_decreasing"] {
        let image = load(&format!("courtyard_{codec}.exr"));
        let same = image
            .rgb
            .iter()
            .flatten()
            .zip(reference.rgb.iter().flatten())
            .all(|(a, b)| a.to_bits() == b.to_bits());
        assert!(
            same,
            "courtyard_{codec}.exr differs from courtyard_none.exr"
        );
    }
}

#[test]
fn piz_sixteen_bit_wavelet_is_lossless() {
    // 16640 distinct values in its one chunk: beyond 2^14, so PIZ used its 16-bit wavelet.
    let piz = load("ramp_piz.exr");
    assert_eq!((piz.width, piz.height), (520, 32));
    assert_eq!(piz, load("ramp_zip.exr"));
    assert_eq!(piz.rgb[1], [2f32.powi(-24); 3]);
}
