//! The eight CC0 studio-light maps Debian's blender-data ships (1024 × 512, DWAB OpenEXR),
//! decoded through the `exr` crate and held to OpenEXR's own decode of them: each channel's least
//! and greatest value exactly, and its mean within the two summations' error and the DWA
//! decoders' spread (tests/exr_fixtures.rs: under 1 % of texels, by at most 2 half steps)
//! (tools/openexr_stats.json, written by tools/make_fixtures.py with OpenEXR's Python binding).

use std::collections::HashMap;
use std::path::Path;

const WORLD: &str = "/usr/share/blender/datafiles/studiolights/world";

type Stats = HashMap<String, HashMap<String, [f64; 3]>>;

/// Neumaier's compensated sum: its error is at most 2u Σ|x| to first order (Higham, "Accuracy
/// and Stability of Numerical Algorithms", 2nd ed., §4.3), with u = 2⁻⁵³.
fn compensated_sum(values: impl Iterator<Item = f64>) -> f64 {
    let (mut sum, mut carry) = (0.0f64, 0.0f64);
    for v in values {
        let t = sum + v;
        carry += if sum.abs() >= v.abs() {
            (sum - t) + v
        } else {
            (v - t) + sum
        };
        sum = t;
    }
    sum + carry
}

#[test]
fn the_eight_blender_maps_decode_as_openexr_decodes_them() {
    assert!(
        Path::new(WORLD).is_dir(),
        "{WORLD} is missing: install Debian's blender-data (scripts/test does)"
    );
    let stats: Stats = serde_json::from_str(include_str!("../tools/openexr_stats.json")).unwrap();
    assert_eq!(stats.len(), 8);
    for (name, theirs) in &stats {
        let image = images::read(&Path::new(WORLD).join(format!("{name}.exr")))
            .unwrap_or_else(|e| panic!("{e}"));
        assert_eq!((image.width, image.height), (1024, 512), "{name}");
        let n = image.rgb.len() as f64;
        for (k, channel) in ["R", "G", "B"].iter().enumerate() {
            let [min, max, mean] = theirs[*channel];
            let values = || image.rgb.iter().map(|t| f64::from(t[k]));
            let ours_min = values().fold(f64::INFINITY, f64::min);
            let ours_max = values().fold(f64::NEG_INFINITY, f64::max);
            // texel values are f32: compared as f32, which also forgives serde_json's parse
            // its last bit of f64
            assert_eq!(
                (ours_min as f32, ours_max as f32),
                (min as f32, max as f32),
                "{name} {channel}: min, max"
            );
            // numpy's mean sums pairwise in f64, within ⌈log₂ n⌉ u Σ|x| (Higham §4.2); ours
            // within 2u Σ|x|; the two divisions by n one u each of the mean. The decoders'
            // spread moves under 1 % of the texels by 2 half steps, 2⁻⁹ of each at most.
            let u = 2f64.powi(-53);
            let abs_mean = compensated_sum(values().map(f64::abs)) / n;
            let largest = values().map(f64::abs).fold(0.0, f64::max);
            let bound = (n.log2().ceil() + 4.0) * u * abs_mean + 0.01 * 2f64.powi(-9) * largest;
            let ours_mean = compensated_sum(values()) / n;
            assert!(
                (ours_mean - mean).abs() <= bound,
                "{name} {channel}: mean {ours_mean:e}, OpenEXR's {mean:e} (bound {bound:e})"
            );
        }
    }
}
