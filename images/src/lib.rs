//! Image input and output for HDR environment maps: OpenEXR through the `exr` crate, Radiance
//! RGBE and PFM by hand (the `image` crate reads Radiance but not PFM, and would bring its
//! decoding framework for one 240-line reader), and an 8-bit PNG writer through the `png` crate,
//! for previews.
//!
//! Readers take the whole file into memory and never panic: every malformed input becomes an
//! [`ImageError`] naming the file and the problem.

mod hdr;
pub mod ktx2;
mod openexr;
mod pfm;
mod png;

use std::fmt;
use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};

pub use hdr::write_hdr;
pub use openexr::write_exr;
pub use pfm::write_pfm;
pub use png::write_png;

/// The most texels a reader accepts (2^28, 3 GiB as f32 RGB): larger sizes are corrupt headers
/// far more often than real environment maps.
pub const MAX_TEXELS: usize = 1 << 28;

/// A linear RGB image, row-major, top row first.
#[derive(Clone, Debug, PartialEq)]
pub struct Image {
    pub width: usize,
    pub height: usize,
    pub rgb: Vec<[f32; 3]>,
}

/// Why a file could not be read or written. Every message starts with the file's path.
#[derive(Debug)]
pub enum ImageError {
    Io {
        path: PathBuf,
        source: std::io::Error,
    },
    /// The file ends before the data it announces.
    Truncated { path: PathBuf, detail: String },
    /// The bytes break the format's rules (wrong magic, bad sizes, corrupt streams).
    Invalid { path: PathBuf, detail: String },
    /// A valid file using a feature these readers do not implement.
    Unsupported { path: PathBuf, detail: String },
    /// Texels that are NaN or infinite: `count` of them, the first at `first` = (x, y).
    NonFinite {
        path: PathBuf,
        count: usize,
        first: (usize, usize),
    },
}

impl fmt::Display for ImageError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ImageError::Io { path, source } => write!(f, "{}: {source}", path.display()),
            ImageError::Truncated { path, detail } => {
                write!(f, "{}: truncated: {detail}", path.display())
            }
            ImageError::Invalid { path, detail } => write!(f, "{}: {detail}", path.display()),
            ImageError::Unsupported { path, detail } => {
                write!(f, "{}: unsupported: {detail}", path.display())
            }
            ImageError::NonFinite { path, count, first } => write!(
                f,
                "{}: {count} texel(s) are NaN or infinite, the first at (x {}, y {})",
                path.display(),
                first.0,
                first.1
            ),
        }
    }
}

impl std::error::Error for ImageError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            ImageError::Io { source, .. } => Some(source),
            _ => None,
        }
    }
}

/// A decoder's complaint before it knows the file's name; [`read`] attaches the path.
#[derive(Debug)]
pub(crate) enum Fault {
    Truncated(String),
    Invalid(String),
    Unsupported(String),
}

impl Fault {
    fn at(self, path: &Path) -> ImageError {
        let path = path.to_path_buf();
        match self {
            Fault::Truncated(detail) => ImageError::Truncated { path, detail },
            Fault::Invalid(detail) => ImageError::Invalid { path, detail },
            Fault::Unsupported(detail) => ImageError::Unsupported { path, detail },
        }
    }
}

/// Checks a width and height from a header: both nonzero and at most [`MAX_TEXELS`] texels.
pub(crate) fn checked_size(width: usize, height: usize) -> Result<usize, Fault> {
    match width.checked_mul(height) {
        Some(n) if n > 0 && n <= MAX_TEXELS => Ok(n),
        _ => Err(Fault::Invalid(format!(
            "absurd image size {width} x {height} (limit {MAX_TEXELS} texels)"
        ))),
    }
}

/// Reads an EXR, Radiance HDR or PFM file, recognised by its first bytes (not its name).
pub fn read(path: &Path) -> Result<Image, ImageError> {
    let bytes = fs::read(path).map_err(|source| ImageError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    decode(&bytes).map_err(|fault| fault.at(path))
}

/// `read` for bytes already in memory (an embedded file), named `path` in errors.
pub fn decode_named(bytes: &[u8], path: &Path) -> Result<Image, ImageError> {
    decode(bytes).map_err(|fault| fault.at(path))
}

fn decode(bytes: &[u8]) -> Result<Image, Fault> {
    if bytes.is_empty() {
        return Err(Fault::Invalid("empty file (0 bytes)".into()));
    }
    if bytes.starts_with(&openexr::MAGIC) {
        openexr::decode(bytes)
    } else if bytes.starts_with(b"#?RADIANCE") || bytes.starts_with(b"#?RGBE") {
        hdr::decode(bytes)
    } else if bytes.starts_with(b"PF") || bytes.starts_with(b"Pf") {
        pfm::decode(bytes)
    } else {
        let head: Vec<String> = bytes.iter().take(4).map(|b| format!("{b:02x}")).collect();
        Err(Fault::Invalid(format!(
            "unknown format: first bytes {} are not EXR (76 2f 31 01), Radiance (#?RADIANCE, #?RGBE) or PFM (PF, Pf)",
            head.join(" ")
        )))
    }
}

/// Rejects NaN and infinite texels; clamps negative components to 0 with one warning.
pub fn sanitize(mut image: Image, path: &Path) -> Result<(Image, Vec<String>), ImageError> {
    let mut non_finite = 0;
    let mut first = (0, 0);
    for (i, texel) in image.rgb.iter().enumerate() {
        if texel.iter().any(|c| !c.is_finite()) {
            if non_finite == 0 {
                first = (i % image.width.max(1), i / image.width.max(1));
            }
            non_finite += 1;
        }
    }
    if non_finite > 0 {
        return Err(ImageError::NonFinite {
            path: path.to_path_buf(),
            count: non_finite,
            first,
        });
    }
    let mut negative = 0usize;
    let mut lowest = 0.0f32;
    for c in image.rgb.iter_mut().flatten() {
        if *c < 0.0 {
            negative += 1;
            lowest = lowest.min(*c);
            *c = 0.0;
        }
    }
    let warnings = if negative > 0 {
        vec![format!(
            "{}: {negative} negative texel component(s) clamped to 0 (most negative {lowest:e})",
            path.display()
        )]
    } else {
        Vec::new()
    };
    Ok((image, warnings))
}

/// An 8-bit sRGB preview: each component times `exposure` (a linear factor), clamped to
/// [0, 1], through the sRGB OETF (IEC 61966-2-1), rounded. NaN becomes 0.
/// The exposure that maps an image's mean luminance (Rec. 709) to middle grey, 0.18: a preview's
/// exposure where no camera gives one.
pub fn auto_exposure(image: &Image) -> f32 {
    let mean = image
        .rgb
        .iter()
        .map(|t| 0.2126 * t[0] + 0.7152 * t[1] + 0.0722 * t[2])
        .sum::<f32>()
        / image.rgb.len().max(1) as f32;
    if mean > 0.0 {
        0.18 / mean
    } else {
        1.0
    }
}

pub fn to_srgb8(image: &Image, exposure: f32) -> Vec<u8> {
    image
        .rgb
        .iter()
        .flatten()
        .map(|&c| srgb8(c * exposure))
        .collect()
}

/// Rec. 709 (sRGB) luminance of linear RGB: ITU-R BT.709's Y weights.
pub fn luminance(c: [f64; 3]) -> f64 {
    0.2126 * c[0] + 0.7152 * c[1] + 0.0722 * c[2]
}

/// A linear value in [0, 1] (clamped; NaN as 0) as an 8-bit sRGB code (IEC 61966-2-1's
/// transfer function, rounded to nearest).
pub fn srgb8(linear: f32) -> u8 {
    let v = linear.clamp(0.0, 1.0);
    let v = if v.is_nan() { 0.0 } else { v };
    let s = if v <= 0.003_130_8 {
        12.92 * v
    } else {
        1.055 * v.powf(1.0 / 2.4) - 0.055
    };
    (s * 255.0 + 0.5) as u8
}

impl Image {
    /// Averages `factor` x `factor` boxes; edge boxes that run past the image average the
    /// texels they cover. A factor of 0 is taken as 1.
    pub fn downsample_box(&self, factor: usize) -> Image {
        let factor = factor.max(1);
        let width = self.width.div_ceil(factor);
        let height = self.height.div_ceil(factor);
        let mut rgb = Vec::with_capacity(width * height);
        for by in 0..height {
            let rows = by * factor..((by + 1) * factor).min(self.height);
            for bx in 0..width {
                let cols = bx * factor..((bx + 1) * factor).min(self.width);
                // f64 sums: a box of 16 texels is exact enough in f32, larger factors are not.
                let mut sum = [0.0f64; 3];
                for y in rows.clone() {
                    for texel in &self.rgb[y * self.width + cols.start..y * self.width + cols.end] {
                        for (s, &c) in sum.iter_mut().zip(texel) {
                            *s += f64::from(c);
                        }
                    }
                }
                let n = (rows.len() * cols.len()) as f64;
                rgb.push(sum.map(|s| (s / n) as f32));
            }
        }
        Image { width, height, rgb }
    }
}

/// Writers' common precondition: a nonempty image whose texel count matches its size.
pub(crate) fn check_writable(path: &Path, image: &Image) -> Result<(), ImageError> {
    let (width, height) = (image.width, image.height);
    if width == 0 || height == 0 || width.checked_mul(height) != Some(image.rgb.len()) {
        return Err(ImageError::Invalid {
            path: path.to_path_buf(),
            detail: format!(
                "cannot write a {width} x {height} image holding {} texels",
                image.rgb.len()
            ),
        });
    }
    Ok(())
}

/// Writes `bytes` to a temporary file beside `path`, then renames it over `path`, so that an
/// interrupted run never leaves a half-written file under the real name.
pub(crate) fn write_atomically(path: &Path, bytes: &[u8]) -> Result<(), ImageError> {
    let io = |source| ImageError::Io {
        path: path.to_path_buf(),
        source,
    };
    let name = path.file_name().ok_or_else(|| ImageError::Invalid {
        path: path.to_path_buf(),
        detail: "not a file name".into(),
    })?;
    let mut temporary = name.to_os_string();
    temporary.push(format!(".{}.tmp", std::process::id()));
    let temporary = path.with_file_name(temporary);
    let written = fs::File::create(&temporary)
        .and_then(|mut file| file.write_all(bytes).and_then(|()| file.sync_all()))
        .and_then(|()| fs::rename(&temporary, path));
    if written.is_err() {
        // Best effort: the temporary may not exist, and the first error is the one to report.
        let _ = fs::remove_file(&temporary);
    }
    written.map_err(io)
}
