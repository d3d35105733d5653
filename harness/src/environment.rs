//! Environments as cubemaps with their mips: an image file (an equirectangular map in .hdr, .exr
//! or .pfm, or a vertical-cross .pfm light probe as Debevec's are), one of the real maps shipped
//! in environments/, or a synthetic sky (the white furnace, black, a sun of 1e5 on a dim sky).

use crate::{Error, Location};
use images::Image;
use std::path::Path;
use wgsl_cpu::texture::cubemap::{equirect_coordinates, normalize, Cubemap, Rgb};

/// The real maps pbrcheck ships (environments/README.md: CC0, Greg Zaal / Poly Haven), embedded.
pub const SHIPPED: &[(&str, &[u8])] = &[
    (
        "courtyard",
        include_bytes!("../../environments/courtyard.hdr"),
    ),
    (
        "interior",
        include_bytes!("../../environments/interior.hdr"),
    ),
    ("sunset", include_bytes!("../../environments/sunset.hdr")),
];

/// The synthetic environments, by name.
pub const SYNTHETIC: &[&str] = &["white", "black", "sun"];

/// The synthetic sun: radiance 1e5 over a cap of 2° angular radius, 37° above the horizon, on a
/// sky of 0.1 (so the sun carries ~99% of the light: the hard case for importance sampling).
pub const SUN_RADIANCE: f64 = 1e5;
pub const SUN_ANGULAR_RADIUS_DEGREES: f64 = 2.0;
pub const SKY_RADIANCE: f64 = 0.1;

pub fn sun_direction() -> [f64; 3] {
    normalize([0.3, 0.6, -0.74])
}

pub struct Environment {
    pub name: String,
    pub cube: Cubemap,
    /// What loading clamped or changed (negative texels, ...).
    pub warnings: Vec<String>,
}

/// Every name `load` takes besides a path.
pub fn names() -> Vec<&'static str> {
    SYNTHETIC
        .iter()
        .copied()
        .chain(SHIPPED.iter().map(|s| s.0))
        .collect()
}

/// An environment by name (synthetic or shipped) or by path, as a cubemap of the given face
/// width (for a file, 0 picks a quarter of an equirectangular map's width, or the cross's face).
pub fn load(spec: &str, face_width: usize) -> Result<Environment, Error> {
    let width = |w: usize| if face_width == 0 { w } else { face_width };
    if SYNTHETIC.contains(&spec) {
        let sun_cos = SUN_ANGULAR_RADIUS_DEGREES.to_radians().cos();
        let sun = sun_direction();
        let f: Box<dyn Fn([f64; 3]) -> Rgb + Sync> = match spec {
            "white" => Box::new(|_| [1.0; 3]),
            "black" => Box::new(|_| [0.0; 3]),
            _ => Box::new(move |d| {
                let c = d[0] * sun[0] + d[1] * sun[1] + d[2] * sun[2];
                [if c >= sun_cos {
                    SUN_RADIANCE
                } else {
                    SKY_RADIANCE
                }; 3]
            }),
        };
        return Ok(Environment {
            name: spec.to_string(),
            cube: Cubemap::from_function(width(64), 4, f),
            warnings: vec![],
        });
    }
    let (image, path) = match SHIPPED.iter().find(|s| s.0 == spec) {
        Some((name, bytes)) => {
            let path = Path::new("environments").join(format!("{name}.hdr"));
            (images::decode_named(bytes, &path), path)
        }
        None => (images::read(Path::new(spec)), Path::new(spec).to_path_buf()),
    };
    let (image, warnings) = image.and_then(|i| images::sanitize(i, &path))?;
    let name = path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| spec.to_string());
    let cube = if image.width == 2 * image.height {
        let w = width((image.width / 4).max(1));
        Cubemap::from_function(w, 4, |d| equirect_lookup(&image, d))
    } else if 4 * image.width == 3 * image.height {
        let w = width(image.width / 3);
        Cubemap::from_function(w, 4, |d| cross_lookup(&image, d))
    } else {
        return Err(Error::at(
            Location::file(&path),
            format!(
                "a {} x {} image is neither an equirectangular map (2:1) nor a vertical cross (3:4)",
                image.width, image.height
            ),
        ));
    };
    Ok(Environment {
        name,
        cube,
        warnings,
    })
}

fn texel(image: &Image, x: usize, y: usize) -> Rgb {
    image.rgb[y * image.width + x].map(|c| c as f64)
}

/// Bilinear lookup of an equirectangular map (`cubemap::equirect_direction`'s convention),
/// wrapping around in longitude and clamped at the poles.
fn equirect_lookup(image: &Image, d: [f64; 3]) -> Rgb {
    let (u, v) = equirect_coordinates(d);
    let (w, h) = (image.width as f64, image.height as f64);
    let (x, y) = (u * w - 0.5, v * h - 0.5);
    let (x0, y0) = (x.floor(), y.floor());
    let (fx, fy) = (x - x0, y - y0);
    let wrap = |x: f64| x.rem_euclid(w) as usize;
    let clamp = |y: f64| y.clamp(0.0, h - 1.0) as usize;
    let (a, b) = (
        texel(image, wrap(x0), clamp(y0)),
        texel(image, wrap(x0 + 1.0), clamp(y0)),
    );
    let (c, e) = (
        texel(image, wrap(x0), clamp(y0 + 1.0)),
        texel(image, wrap(x0 + 1.0), clamp(y0 + 1.0)),
    );
    [0, 1, 2].map(|k| {
        (a[k] * (1.0 - fx) + b[k] * fx) * (1.0 - fy) + (c[k] * (1.0 - fx) + e[k] * fx) * fy
    })
}

/// A face of a vertical cross: its (column, row) in the 3 × 4 grid, the direction of its centre,
/// and the directions of its image's +x (right) and +y (down).
struct CrossFace {
    cell: (usize, usize),
    centre: [f64; 3],
    right: [f64; 3],
    down: [f64; 3],
}

/// The middle row looks along −z with +y up (left −x, right +x); above it +y, below it −y, then
/// +z, which continues the column downwards and so appears upside down.
const CROSS: [CrossFace; 6] = [
    CrossFace {
        cell: (1, 1),
        centre: [0.0, 0.0, -1.0],
        right: [1.0, 0.0, 0.0],
        down: [0.0, -1.0, 0.0],
    },
    CrossFace {
        cell: (0, 1),
        centre: [-1.0, 0.0, 0.0],
        right: [0.0, 0.0, -1.0],
        down: [0.0, -1.0, 0.0],
    },
    CrossFace {
        cell: (2, 1),
        centre: [1.0, 0.0, 0.0],
        right: [0.0, 0.0, 1.0],
        down: [0.0, -1.0, 0.0],
    },
    CrossFace {
        cell: (1, 0),
        centre: [0.0, 1.0, 0.0],
        right: [1.0, 0.0, 0.0],
        down: [0.0, 0.0, -1.0],
    },
    CrossFace {
        cell: (1, 2),
        centre: [0.0, -1.0, 0.0],
        right: [1.0, 0.0, 0.0],
        down: [0.0, 0.0, 1.0],
    },
    CrossFace {
        cell: (1, 3),
        centre: [0.0, 0.0, 1.0],
        right: [1.0, 0.0, 0.0],
        down: [0.0, 1.0, 0.0],
    },
];

/// Nearest-texel lookup of a vertical cross (its faces are already at the cube's resolution).
fn cross_lookup(image: &Image, d: [f64; 3]) -> Rgb {
    let dot = |a: [f64; 3], b: [f64; 3]| a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    let face = CROSS
        .iter()
        .max_by(|a, b| dot(d, a.centre).total_cmp(&dot(d, b.centre)))
        .expect("six faces");
    let f = image.width / 3;
    let m = dot(d, face.centre);
    let at = |x: f64| ((0.5 * (1.0 + x / m) * f as f64).floor() as usize).min(f - 1);
    let (x, y) = (at(dot(d, face.right)), at(dot(d, face.down)));
    texel(image, face.cell.0 * f + x, face.cell.1 * f + y)
}
