//! HDR-FLIP, the perceived difference between two HDR images (Andersson, Nilsson, Shirley &
//! Akenine-Möller, "Visualizing Errors in Rendered High Dynamic Range Images", Eurographics
//! 2021): both images are exposed and tone mapped over a range of exposures, each pair is
//! compared by LDR-FLIP (Andersson et al., HPG 2020; NVIDIA's implementation through the
//! `nv-flip` crate), and a pixel's error is its largest over the exposures, so that an error
//! counts wherever some exposure shows it. The range is the paper's: from the exposure that
//! brings the reference's brightest pixel to 0.85 after tone mapping, to the one that brings its
//! median there, in whole stops (at least two exposures). The tone mapper is the paper's default,
//! Narkowicz's fit of the ACES curve ("ACES Filmic Tone Mapping Curve", 2016) applied to 0.6 x.

use images::{luminance, srgb8, Image};

/// The tone-mapped value at which the exposure range's ends put the reference's brightest and
/// median luminance (the paper's t_max = t_min = 0.85).
pub const END_VALUE: f64 = 0.85;

/// Observer: a 0.7 m wide 3840-pixel monitor seen from 0.7 m, FLIP's default (67 pixels per
/// degree); the report shows scenes at one image pixel per screen pixel.
pub const PIXELS_PER_DEGREE: f32 = nv_flip::DEFAULT_PIXELS_PER_DEGREE;

/// The most exposures compared: an HDR image spans rarely more than 30 stops between its
/// median and its peak (a 10⁵ sun over a sky of 10⁻³ is 27), and each costs one LDR-FLIP.
pub const MAX_EXPOSURES: usize = 32;

/// Narkowicz's ACES fit at 0.6 x: (a x² + b x) / (c x² + d x + e), clamped to [0, 1].
const ACES: [f64; 5] = [
    0.6 * 0.6 * 2.51,
    0.6 * 0.03,
    0.6 * 0.6 * 2.43,
    0.6 * 0.59,
    0.14,
];

/// The tone curve at linear value x ≥ 0.
pub fn tone_map(x: f64) -> f64 {
    let [a, b, c, d, e] = ACES;
    let x = x.max(0.0);
    if x.is_infinite() {
        return 1.0;
    }
    ((a * x * x + b * x) / (c * x * x + d * x + e)).clamp(0.0, 1.0)
}

/// The linear value the tone curve maps to `t` in (0, a/c): the positive root of
/// (a − t c) x² + (b − t d) x − t e = 0.
pub fn inverse_tone_map(t: f64) -> f64 {
    let [a, b, c, d, e] = ACES;
    let (qa, qb, qc) = (a - t * c, b - t * d, -t * e);
    (-qb + (qb * qb - 4.0 * qa * qc).sqrt()) / (2.0 * qa)
}

/// The exposures compared, in stops: the paper's start and stop from the reference and their
/// count, ⌈stop − start⌉ and at least 2. The median is over the pixels with light: on a black
/// background the whole image's median is 0, which would put the stop at infinity. `None` for
/// an image without light.
pub fn exposure_range(reference: &Image) -> Option<(f64, f64, usize)> {
    let mut y: Vec<f64> = reference
        .rgb
        .iter()
        .map(|&c| luminance(c.map(f64::from)))
        .filter(|y| *y > 0.0 && y.is_finite())
        .collect();
    if y.is_empty() {
        return None;
    }
    y.sort_by(f64::total_cmp);
    let (median, max) = (y[y.len() / 2], y[y.len() - 1]);
    let x = inverse_tone_map(END_VALUE);
    let (start, stop) = ((x / max).log2(), (x / median).log2());
    let count = ((stop - start).ceil() as usize).clamp(2, MAX_EXPOSURES);
    Some((start, stop, count))
}

/// An image exposed by 2^stops, tone mapped and encoded as 8-bit sRGB, as LDR-FLIP takes it.
fn ldr(image: &Image, stops: f64) -> nv_flip::FlipImageRgb8 {
    let k = stops.exp2();
    let rgb: Vec<u8> = image
        .rgb
        .iter()
        .flatten()
        .map(|&c| srgb8(tone_map(k * c as f64) as f32))
        .collect();
    nv_flip::FlipImageRgb8::with_data(image.width as u32, image.height as u32, &rgb)
}

/// What HDR-FLIP found: the map's statistics and the exposures it compared.
#[derive(Clone, Debug, serde::Serialize)]
pub struct FlipSummary {
    /// The mean error, the one number the paper recommends.
    pub mean: f64,
    pub median: f64,
    pub p90: f64,
    pub p99: f64,
    pub max: f64,
    pub start_exposure: f64,
    pub stop_exposure: f64,
    pub exposures: usize,
    pub pixels_per_degree: f32,
}

/// HDR-FLIP of `test` against `reference` (the same size): the per-pixel error in [0, 1], row
/// by row from the top, and its summary; `None` where the reference has no light.
pub fn hdr_flip(reference: &Image, test: &Image) -> Option<(Vec<f32>, FlipSummary)> {
    assert_eq!(
        (reference.width, reference.height),
        (test.width, test.height),
        "HDR-FLIP compares images of one size"
    );
    let (start, stop, count) = exposure_range(reference)?;
    let step = (stop - start) / (count - 1) as f64;
    let mut map = vec![0f32; reference.width * reference.height];
    for i in 0..count {
        let stops = start + i as f64 * step;
        let e = nv_flip::flip(ldr(reference, stops), ldr(test, stops), PIXELS_PER_DEGREE);
        for (m, v) in map.iter_mut().zip(e.to_vec()) {
            *m = m.max(v);
        }
    }
    let mut sorted = map.clone();
    sorted.sort_by(f32::total_cmp);
    let at = |q: f64| sorted[(q * (sorted.len() - 1) as f64).round() as usize] as f64;
    let summary = FlipSummary {
        mean: map.iter().map(|&v| v as f64).sum::<f64>() / map.len() as f64,
        median: at(0.5),
        p90: at(0.9),
        p99: at(0.99),
        max: at(1.0),
        start_exposure: start,
        stop_exposure: stop,
        exposures: count,
        pixels_per_degree: PIXELS_PER_DEGREE,
    };
    Some((map, summary))
}

/// The map in FLIP's magma colours, 8-bit RGB.
pub fn magma(map: &[f32], width: usize, height: usize) -> Vec<u8> {
    let grey = nv_flip::FlipImageFloat::with_data(width as u32, height as u32, map);
    grey.apply_color_lut(&nv_flip::magma_lut()).to_vec()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn image(width: usize, height: usize, f: impl Fn(usize, usize) -> [f32; 3]) -> Image {
        Image {
            width,
            height,
            rgb: (0..width * height)
                .map(|i| f(i % width, i / width))
                .collect(),
        }
    }

    #[test]
    fn the_range_puts_the_peak_and_the_median_at_the_papers_value() {
        // luminances k/256, k = 1..=256, exact in f32 and f64
        let im = image(16, 16, |x, y| [(1 + x + 16 * y) as f32 / 256.0; 3]);
        let (start, stop, n) = exposure_range(&im).unwrap();
        let y = |x: usize, y: usize| (1 + x + 16 * y) as f64 / 256.0;
        assert!((tone_map(start.exp2() * y(15, 15)) - END_VALUE).abs() < 1e-12);
        assert!((tone_map(stop.exp2() * y(0, 8)) - END_VALUE).abs() < 1e-12);
        assert_eq!(n, ((stop - start).ceil() as usize).max(2));
        assert!(exposure_range(&image(4, 4, |_, _| [0.0; 3])).is_none());
    }

    #[test]
    fn an_image_has_no_error_against_itself_and_a_changed_patch_shows_where_it_is() {
        let base = image(64, 64, |x, y| [0.02 * x as f32, 0.5, 0.01 * y as f32]);
        let (same, s) = hdr_flip(&base, &base).unwrap();
        assert!(same.iter().all(|&v| v == 0.0) && s.max == 0.0, "{s:?}");
        // a patch twice as bright, far from the border
        let patch = |x: usize, y: usize| (24..40).contains(&x) && (24..40).contains(&y);
        let test = image(64, 64, |x, y| {
            let c = base.rgb[x + 64 * y];
            if patch(x, y) {
                c.map(|v| 2.0 * v)
            } else {
                c
            }
        });
        let (map, s) = hdr_flip(&base, &test).unwrap();
        assert!(map[32 + 64 * 32] > 0.02 && map[24 + 64 * 32] > 0.2, "{s:?}");
        // a corner far from the patch (FLIP's filters reach a few pixels at 67 per degree)
        assert_eq!(map[2 + 64 * 2], 0.0);
        assert!(s.mean > 0.0 && s.max > 0.3);
    }

    #[test]
    fn an_error_only_a_long_exposure_shows_is_found() {
        // a dim three quarters (10⁻⁴ of the bright quarter) whose test is 50% brighter: at the
        // exposure that shows the bright quarter both are black, but the range reaches the median
        let reference = image(64, 64, |x, _| if x < 16 { [1.0; 3] } else { [1e-4; 3] });
        let test = image(64, 64, |x, _| if x < 16 { [1.0; 3] } else { [1.5e-4; 3] });
        let short = nv_flip::flip(ldr(&reference, 0.0), ldr(&test, 0.0), PIXELS_PER_DEGREE);
        assert_eq!(short.to_vec()[48 + 64 * 32], 0.0);
        let (map, s) = hdr_flip(&reference, &test).unwrap();
        assert!(map[48 + 64 * 32] > 0.05, "{s:?}");
    }
}
