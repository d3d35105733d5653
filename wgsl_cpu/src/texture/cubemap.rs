//! A cubemap of radiance with its mip chain, looked up as a Vulkan device filters it: faces in
//! Vulkan's order and orientation (+x, −x, +y, −y, +z, −z; Vulkan spec 16.5.4, "Cube Map Face
//! Selection"), bilinear within a level, seamless across faces (a texel beyond an edge is the
//! neighbouring face's, a corner the mean of the three texels that meet there), and linear
//! between levels. Also the texel solid angles and the conversion from an equirectangular map.

use std::f64::consts::PI;

/// RGB radiance.
pub type Rgb = [f64; 3];

/// One level: six faces of width × width texels, row-major, row 0 at t = 0.
#[derive(Clone, Debug)]
pub struct Level {
    pub width: usize,
    pub faces: [Vec<[f32; 3]>; 6],
}

#[derive(Clone, Debug)]
pub struct Cubemap {
    /// Level 0 first; each next level halves the width, down to 1.
    pub levels: Vec<Level>,
}

/// (face, s, t) of a direction, s and t in [0, 1] (Vulkan's table: the major axis picks the face,
/// sc and tc are the other two components, signed per face).
pub fn face_coordinates(d: [f64; 3]) -> (usize, f64, f64) {
    let [x, y, z] = d;
    let (ax, ay, az) = (x.abs(), y.abs(), z.abs());
    let (face, sc, tc, ma) = if ax >= ay && ax >= az {
        if x >= 0.0 {
            (0, -z, -y, ax)
        } else {
            (1, z, -y, ax)
        }
    } else if ay >= az {
        if y >= 0.0 {
            (2, x, z, ay)
        } else {
            (3, x, -z, ay)
        }
    } else if z >= 0.0 {
        (4, x, -y, az)
    } else {
        (5, -x, -y, az)
    };
    (face, 0.5 * (sc / ma + 1.0), 0.5 * (tc / ma + 1.0))
}

/// The (unnormalized) direction of (s, t) on a face's plane, s and t in [0, 1] on the face and
/// beyond it on the plane's extension: the inverse of `face_coordinates`.
pub fn face_direction(face: usize, s: f64, t: f64) -> [f64; 3] {
    let (sc, tc) = (2.0 * s - 1.0, 2.0 * t - 1.0);
    match face {
        0 => [1.0, -tc, -sc],
        1 => [-1.0, -tc, sc],
        2 => [sc, 1.0, tc],
        3 => [sc, -1.0, -tc],
        4 => [sc, -tc, 1.0],
        _ => [-sc, -tc, -1.0],
    }
}

pub fn normalize(d: [f64; 3]) -> [f64; 3] {
    let l = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
    [d[0] / l, d[1] / l, d[2] / l]
}

/// The solid angle of the face region [0, x] × [0, y] in the plane's own coordinates (x, y in
/// units of the half face, measured from the face's centre): atan(xy / √(x² + y² + 1)), the
/// integral of dA / (1 + x² + y²)^{3/2}.
fn area_element(x: f64, y: f64) -> f64 {
    (x * y).atan2((x * x + y * y + 1.0).sqrt())
}

/// The exact solid angle of texel (i, j) of a face of the given width: the signed sum of
/// `area_element` at its four corners. The six faces' texels sum to 4π.
pub fn texel_solid_angle(width: usize, i: usize, j: usize) -> f64 {
    let c = |k: usize| 2.0 * k as f64 / width as f64 - 1.0;
    let (x0, x1, y0, y1) = (c(i), c(i + 1), c(j), c(j + 1));
    area_element(x1, y1) - area_element(x0, y1) - area_element(x1, y0) + area_element(x0, y0)
}

impl Level {
    fn at(&self, face: usize, i: usize, j: usize) -> Rgb {
        let t = self.faces[face][j * self.width + i];
        [t[0] as f64, t[1] as f64, t[2] as f64]
    }

    /// Texel (i, j) of a face, i and j possibly one beyond its edges: beyond one edge, the
    /// neighbouring face's texel under that texel's centre; beyond two (a corner), the mean of
    /// the three texels that meet there.
    pub fn texel(&self, face: usize, i: i64, j: i64) -> Rgb {
        let w = self.width as i64;
        let inside = |k: i64| (0..w).contains(&k);
        match (inside(i), inside(j)) {
            (true, true) => self.at(face, i as usize, j as usize),
            (false, false) => {
                let (ci, cj) = (i.clamp(0, w - 1), j.clamp(0, w - 1));
                let three = [
                    self.texel(face, ci, j),
                    self.texel(face, i, cj),
                    self.texel(face, ci, cj),
                ];
                [0, 1, 2].map(|c| three.iter().map(|t| t[c]).sum::<f64>() / 3.0)
            }
            _ => {
                let centre = |k: i64| (k as f64 + 0.5) / w as f64;
                let (f, s, t) = face_coordinates(face_direction(face, centre(i), centre(j)));
                let index = |x: f64| ((x * w as f64).floor() as i64).clamp(0, w - 1) as usize;
                self.at(f, index(s), index(t))
            }
        }
    }

    /// Bilinear lookup in the direction d, seamless across faces.
    pub fn bilinear(&self, d: [f64; 3]) -> Rgb {
        let (face, s, t) = face_coordinates(d);
        let (x, y) = (s * self.width as f64 - 0.5, t * self.width as f64 - 0.5);
        let (i, j) = (x.floor(), y.floor());
        let (fx, fy) = (x - i, y - j);
        let (i, j) = (i as i64, j as i64);
        let [a, b, c, e] = [
            self.texel(face, i, j),
            self.texel(face, i + 1, j),
            self.texel(face, i, j + 1),
            self.texel(face, i + 1, j + 1),
        ];
        [0, 1, 2].map(|k| {
            (a[k] * (1.0 - fx) + b[k] * fx) * (1.0 - fy) + (c[k] * (1.0 - fx) + e[k] * fx) * fy
        })
    }

    /// How far an error δ in either bilinear weight can move the lookup, per unit δ and channel:
    /// a weight error moves each row by δ |b − a| and the blend of the rows by δ |bottom − top|,
    /// together at most twice the range of the four texels.
    pub fn bilinear_sensitivity(&self, d: [f64; 3]) -> Rgb {
        let (face, s, t) = face_coordinates(d);
        let (x, y) = (s * self.width as f64 - 0.5, t * self.width as f64 - 0.5);
        let (i, j) = (x.floor() as i64, y.floor() as i64);
        let four = [
            self.texel(face, i, j),
            self.texel(face, i + 1, j),
            self.texel(face, i, j + 1),
            self.texel(face, i + 1, j + 1),
        ];
        [0, 1, 2].map(|c| {
            let (lo, hi) = four
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), t| {
                    (l.min(t[c]), h.max(t[c]))
                });
            2.0 * (hi - lo)
        })
    }

    /// The next level: each texel the mean of the 2 × 2 it covers.
    fn halved(&self) -> Level {
        let w = (self.width / 2).max(1);
        let faces = std::array::from_fn(|f| {
            let mut out = vec![[0f32; 3]; w * w];
            for j in 0..w {
                for i in 0..w {
                    let mut sum = [0f64; 3];
                    for (di, dj) in [(0, 0), (1, 0), (0, 1), (1, 1)] {
                        let (x, y) = (
                            (2 * i + di).min(self.width - 1),
                            (2 * j + dj).min(self.width - 1),
                        );
                        let t = self.at(f, x, y);
                        (0..3).for_each(|c| sum[c] += t[c] / 4.0);
                    }
                    out[j * w + i] = sum.map(|x| x as f32);
                }
            }
            out
        });
        Level { width: w, faces }
    }
}

impl Cubemap {
    /// A cubemap whose level 0 is `base`, with the full chain of box-filtered levels below it.
    pub fn with_mips(base: Level) -> Cubemap {
        let mut levels = vec![base];
        while levels.last().unwrap().width > 1 {
            let next = levels.last().unwrap().halved();
            levels.push(next);
        }
        Cubemap { levels }
    }

    /// A face width × width cubemap of a radiance function of direction, each texel the mean of
    /// `samples` × `samples` points over it (a box filter, so that sources smaller than a texel,
    /// a sun, keep their power).
    pub fn from_function(
        width: usize,
        samples: usize,
        f: impl Fn([f64; 3]) -> Rgb + Sync,
    ) -> Cubemap {
        let faces = std::array::from_fn(|face| {
            let mut out = vec![[0f32; 3]; width * width];
            for j in 0..width {
                for i in 0..width {
                    let mut sum = [0f64; 3];
                    let mut weight = 0.0;
                    for b in 0..samples {
                        for a in 0..samples {
                            let s = (i as f64 + (a as f64 + 0.5) / samples as f64) / width as f64;
                            let t = (j as f64 + (b as f64 + 0.5) / samples as f64) / width as f64;
                            let d = face_direction(face, s, t);
                            // Weighted by the solid angle each point stands for, dω ∝ |d|⁻³.
                            let w = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).powf(-1.5);
                            let l = f(normalize(d));
                            (0..3).for_each(|c| sum[c] += w * l[c]);
                            weight += w;
                        }
                    }
                    out[j * width + i] = sum.map(|x| (x / weight) as f32);
                }
            }
            out
        });
        Cubemap::with_mips(Level { width, faces })
    }

    /// The level below `lod` (clamped to the chain; NaN reads level 0) and the blend towards the
    /// next.
    fn level_and_fraction(&self, lod: f64) -> (usize, f64) {
        let top = (self.levels.len() - 1) as f64;
        let lod = if lod.is_nan() {
            0.0
        } else {
            lod.clamp(0.0, top)
        };
        let k = lod.floor() as usize;
        (k, lod - k as f64)
    }

    /// Trilinear lookup at level of detail `lod` (clamped to the chain).
    pub fn sample_level(&self, d: [f64; 3], lod: f64) -> Rgb {
        let (k, f) = self.level_and_fraction(lod);
        let a = self.levels[k].bilinear(d);
        if f == 0.0 {
            return a;
        }
        let b = self.levels[k + 1].bilinear(d);
        [0, 1, 2].map(|c| a[c] * (1.0 - f) + b[c] * f)
    }

    /// How far the filtering precision of a device can move `sample_level(d, lod)`, per channel:
    /// weights with `sub_texel_bits` bits (an error of 2^-bits each) within each level, and the
    /// blend between levels with `mipmap_bits` (Vulkan's subTexelPrecisionBits and
    /// mipmapPrecisionBits), plus `lod_error`, an absolute error of the lod itself.
    pub fn filtering_error(
        &self,
        d: [f64; 3],
        lod: f64,
        sub_texel_bits: u32,
        mipmap_bits: u32,
        lod_error: f64,
    ) -> Rgb {
        let (k, f) = self.level_and_fraction(lod);
        let (sub, mip) = (
            0.5f64.powi(sub_texel_bits as i32),
            0.5f64.powi(mipmap_bits as i32),
        );
        let sa = self.levels[k].bilinear_sensitivity(d);
        if k + 1 >= self.levels.len() {
            return sa.map(|x| sub * x);
        }
        let sb = self.levels[k + 1].bilinear_sensitivity(d);
        let (a, b) = (self.levels[k].bilinear(d), self.levels[k + 1].bilinear(d));
        [0, 1, 2].map(|c| {
            sub * (sa[c] * (1.0 - f) + sb[c] * f) + (mip + lod_error) * (a[c] - b[c]).abs()
        })
    }

    pub fn face_width(&self) -> usize {
        self.levels[0].width
    }
}

/// The direction of an equirectangular map's point (u, v) ∈ [0, 1]²: y up, v = 0 the zenith,
/// u = ½ looking along −z and u growing towards +x.
pub fn equirect_direction(u: f64, v: f64) -> [f64; 3] {
    let (phi, theta) = (2.0 * PI * (u - 0.5), PI * v);
    [
        theta.sin() * phi.sin(),
        theta.cos(),
        -theta.sin() * phi.cos(),
    ]
}

/// The inverse of `equirect_direction`.
pub fn equirect_coordinates(d: [f64; 3]) -> (f64, f64) {
    let d = normalize(d);
    (
        0.5 + d[0].atan2(-d[2]) / (2.0 * PI),
        d[1].clamp(-1.0, 1.0).acos() / PI,
    )
}
