//! The enclosure of a filtered texture fetch: every value a device may return for a box of
//! coordinates (Vulkan's filtering rules at the adapter's reported precision).

// lane loops index several parallel columns
#![allow(clippy::needless_range_loop)]

use crate::fetch::FetchModel;
use crate::texture::cubemap::{Cubemap, Level};
use crate::texture::texture2d::Texture2d;
use crate::Real;

// ------------------------------------------------------------ cube textures

/// Cells a texel-coordinate rectangle is followed through one by one; beyond, the range of every
/// texel it reaches bounds it (the lookup is a convex combination of texels).
const MAX_CELLS: i64 = 64;

/// `textureSampleLevel(t, s, d, lod)` on a cube with the trilinear sampler, per lane: four
/// columns (rgb, and alpha 1 as uploaded).
///
/// f64 and f32 take each lane's point: exactly `Cubemap::sample_level(d, lod)`; a zero (or
/// non-finite) direction, which selects no face, is NaN.
///
/// Envelope and Interval take each lane's box of directions D = X × Y × Z and interval of lods
/// Λ, and return an interval containing `sample_level(d', λ')` for every d' ∈ D and λ' ∈ Λ, where
/// (for Envelope) d' and λ' also range over the device's own errors. The derivation:
///
/// 1. Faces. A device picks a face by comparing the magnitudes of the f32 direction it was
///    given: face +x only where x ≥ |y| and x ≥ |z| (ties may go to either face, so both are
///    kept), and so on. Face F is possible for D where its signed major component M can reach
///    max(min|other₁|, min|other₂|); there ma ∈ [max(M.lo, min|o₁|, min|o₂|), M.hi]. If that lower
///    end is ≤ 0, D holds the origin, where no face is defined: the lane is indeterminate.
///    On F, sc / ma ∈ (interval quotient of sc's range by ma's) ∩ [−1, 1] (the face's rule makes
///    |sc| ≤ ma), likewise tc, so s = ½(sc/ma + 1) and t lie in a rectangle, widened by the
///    device's projection error `st`. The rectangle holds every (s, t) the box can reach on F
///    (it is a superset, as the product of the two ranges). For Envelope, subnormal components
///    may be flushed to zero first (WGSL lets f32 devices flush), so the box is widened to 0.
/// 2. One level. In texel coordinates x = s w − ½, y = t w − ½ the seamless bilinear lookup is
///    piecewise bilinear: on each cell [i, i+1] × [j, j+1] (i, j ∈ −1..w−1, texels beyond a face's
///    edge taken across it, corners the mean of three, as `Level::texel`) it is
///    a(1−fx)(1−fy) + b fx(1−fy) + c(1−fx)fy + e fx fy, and continuous across cells. A bilinear
///    function is linear along every axis-parallel line, so its extremes over a rectangle lie at
///    the rectangle's corners: over rectangle ∩ cell, the min and max of the four corner values
///    are exact, and the range over the rectangle is the hull over the cells it meets. Vulkan:
///    "sub-texel values calculated during image sampling will snap to" 2^b divisions per texel,
///    b = subTexelPrecisionBits: a device filters at a point of the 2⁻ᵇ grid, by whichever rule
///    it rounds, so the rectangle [x₀, x₁] first grows to [⌊2ᵇ x₀⌋, ⌈2ᵇ x₁⌉] / 2ᵇ (which holds the
///    exact point and every snapped one; integers are on the grid, so no cell is crossed).
///    When it meets more than `MAX_CELLS` cells (a wide box), the range of all texels it reaches
///    bounds it instead: every value is a convex combination of those texels.
/// 3. Levels. With Λ clamped to the chain [0, levels − 1], a lod in [k, k+1] reads
///    g = (1 − f) A + f B, f = λ − k, A level k's and B level k+1's bilinear value at the same
///    direction. Over the box, A ∈ [A.lo, A.hi] and B ∈ [B.lo, B.hi] (step 2), and f ∈ [f₀, f₁]
///    grown to [⌊2ᵐ f₀⌋, ⌈2ᵐ f₁⌉] / 2ᵐ, m = mipmapPrecisionBits (Vulkan: the lod "gets snapped
///    to" 2ᵐ divisions when weighting the levels; an integral lod reads its level alone, an
///    explicit lod being the f32 the shader passed). g is linear in each of A, B and f separately, so over that product box its
///    extremes lie among the eight corners; the product box contains the true (A(d), B(d), f),
///    so the corners' hull contains every value. Λ spanning several levels: the hull over each
///    [k, k+1] it meets.
/// 4. The device's arithmetic of the blend (a few f32 roundings, `arithmetic` times the largest
///    texel read), and outward rounding to the scalar (f32 for Envelope).
///
/// For Interval the device terms are zero: it is the exact filter of the WGSL's mathematics.
pub(crate) fn sample_cube<R: Real>(
    cube: &Cubemap,
    d: &[Vec<R>],
    lod: &[R],
    precision: (u32, u32),
) -> Vec<Vec<R>> {
    let n = lod.len();
    let model = R::fetch_model(precision);
    let mut out: Vec<Vec<R>> = (0..4).map(|_| Vec::with_capacity(n)).collect();
    for i in 0..n {
        let rgb: Option<[R; 3]> = match model {
            FetchModel::Point => {
                let p = [d[0][i].lo(), d[1][i].lo(), d[2][i].lo()];
                let nonzero = p.iter().any(|&x| x != 0.0) && p.iter().all(|x| x.is_finite());
                nonzero.then(|| cube.sample_level(p, lod[i].lo()).map(R::c))
            }
            FetchModel::Boxed { .. } => {
                let b = [0, 1, 2].map(|c| (d[c][i].lo(), d[c][i].hi()));
                sample_box(cube, b, (lod[i].lo(), lod[i].hi()), model)
                    .map(|r| r.map(|(lo, hi)| R::c(lo).hull(R::c(hi))))
            }
        };
        let rgb = rgb.unwrap_or([R::nan(); 3]);
        for c in 0..3 {
            out[c].push(rgb[c]);
        }
        out[3].push(R::one());
    }
    out
}

/// A direction's component and its sign.
type Signed = (usize, f64);

/// (signed major component, sc, tc) of each face: Vulkan's table (`cubemap::face_coordinates`).
const FACES: [(Signed, Signed, Signed); 6] = [
    ((0, 1.0), (2, -1.0), (1, -1.0)),
    ((0, -1.0), (2, 1.0), (1, -1.0)),
    ((1, 1.0), (0, 1.0), (2, 1.0)),
    ((1, -1.0), (0, 1.0), (2, -1.0)),
    ((2, 1.0), (0, 1.0), (1, -1.0)),
    ((2, -1.0), (0, -1.0), (1, -1.0)),
];

type Range = (f64, f64);

fn signed(r: Range, sign: f64) -> Range {
    if sign > 0.0 {
        r
    } else {
        (-r.1, -r.0)
    }
}

fn min_abs(r: Range) -> f64 {
    if r.0 <= 0.0 && r.1 >= 0.0 {
        0.0
    } else {
        r.0.abs().min(r.1.abs())
    }
}

/// The (s, t) rectangle of each face the direction box can select (step 1 of `sample_cube`);
/// `None` when the box holds the origin.
fn face_rectangles(b: [Range; 3], st: f64) -> Option<Vec<(usize, Range, Range)>> {
    let mut out = Vec::new();
    for (face, &((m, ms), (sc, ss), (tc, ts))) in FACES.iter().enumerate() {
        let major = signed(b[m], ms);
        let others = [b[(m + 1) % 3], b[(m + 2) % 3]].map(min_abs);
        let floor = others[0].max(others[1]);
        if major.1 <= 0.0 || major.1 < floor {
            continue;
        }
        let ma = (major.0.max(floor), major.1);
        if ma.0 <= 0.0 {
            return None;
        }
        let quotient = |r: Range| -> Range {
            let q = [r.0 / ma.0, r.0 / ma.1, r.1 / ma.0, r.1 / ma.1];
            let lo = q.iter().cloned().fold(f64::INFINITY, f64::min).max(-1.0);
            let hi = q.iter().cloned().fold(f64::NEG_INFINITY, f64::max).min(1.0);
            (0.5 * (lo + 1.0) - st, 0.5 * (hi + 1.0) + st)
        };
        out.push((
            face,
            quotient(signed(b[sc], ss)),
            quotient(signed(b[tc], ts)),
        ));
    }
    (!out.is_empty()).then_some(out)
}

/// The range of one level's bilinear lookup over a rectangle of texel coordinates on one face
/// (step 2 of `sample_cube`), and the largest magnitude of the texels read.
fn level_range(level: &Level, face: usize, x: Range, y: Range) -> ([Range; 3], f64) {
    let w = level.width as i64;
    bilinear_range(x, y, (w, w), |i, j| level.texel(face, i, j))
}

/// The range of a bilinear lookup over a rectangle of texel coordinates of a w × h image whose
/// texel (i, j) is `texel(i, j)` for i, j ∈ −1..=w, h (beyond the edge, whatever the addressing
/// gives), and the largest magnitude of the texels read.
fn bilinear_range(
    x: Range,
    y: Range,
    (w, h): (i64, i64),
    texel: impl Fn(i64, i64) -> [f64; 3],
) -> ([Range; 3], f64) {
    let cell = |v: f64, w: i64| (v.floor() as i64).clamp(-1, w - 1);
    let (i0, i1, j0, j1) = (cell(x.0, w), cell(x.1, w), cell(y.0, h), cell(y.1, h));
    let mut r = [(f64::INFINITY, f64::NEG_INFINITY); 3];
    let mut mag = 0f64;
    let take = |r: &mut [Range; 3], c: usize, v: f64| {
        r[c] = (r[c].0.min(v), r[c].1.max(v));
    };
    if (i1 - i0 + 1) * (j1 - j0 + 1) > MAX_CELLS {
        for j in j0..=j1 + 1 {
            for i in i0..=i1 + 1 {
                let t = texel(i, j);
                for c in 0..3 {
                    mag = mag.max(t[c].abs());
                    take(&mut r, c, t[c]);
                }
            }
        }
        return (r, mag);
    }
    for j in j0..=j1 {
        for i in i0..=i1 {
            let [a, b, c, e] = [
                texel(i, j),
                texel(i + 1, j),
                texel(i, j + 1),
                texel(i + 1, j + 1),
            ];
            let fx = [x.0, x.1].map(|v| (v - i as f64).clamp(0.0, 1.0));
            let fy = [y.0, y.1].map(|v| (v - j as f64).clamp(0.0, 1.0));
            for k in 0..3 {
                mag = mag.max(a[k].abs().max(b[k].abs()).max(c[k].abs()).max(e[k].abs()));
                for &u in &fx {
                    for &v in &fy {
                        let val = (a[k] * (1.0 - u) + b[k] * u) * (1.0 - v)
                            + (c[k] * (1.0 - u) + e[k] * u) * v;
                        take(&mut r, k, val);
                    }
                }
            }
        }
    }
    (r, mag)
}

/// `textureSampleLevel(t, s, uv, lod)` on a 2D table of one level with the trilinear sampler
/// (clamp-to-edge addressing), per lane: four columns (rgb, and alpha 1 as uploaded). Every lod
/// reads level 0, the only one.
///
/// f64 and f32 take each lane's point: exactly `Texture2d::sample(u, v)`.
///
/// Envelope and Interval take each lane's box U × V and return an interval holding the fetch at
/// every point of it, and (for Envelope) at every point the device's own errors reach: steps 2
/// and 4 of `sample_cube` on the one image, with texel coordinates x = u w − ½, y = v h − ½
/// (the device's conversion off by `st` in u and v, snapped to its sub-texel grid), and texels
/// beyond the edge the edge's own (clamp to edge). A NaN or infinite coordinate is
/// indeterminate.
pub(crate) fn sample_plane<R: Real>(
    t: &Texture2d,
    uv: &[Vec<R>],
    precision: (u32, u32),
) -> Vec<Vec<R>> {
    let n = uv[0].len();
    let model = R::fetch_model(precision);
    let (w, h) = (t.width as i64, t.height as i64);
    let texel =
        |i: i64, j: i64| crate::texture::texture2d::texel(t.width, t.height, &t.texels, i, j);
    let mut out: Vec<Vec<R>> = (0..4).map(|_| Vec::with_capacity(n)).collect();
    for i in 0..n {
        let rgb: Option<[R; 3]> = match model {
            FetchModel::Point => {
                let (u, v) = (uv[0][i].lo(), uv[1][i].lo());
                (u.is_finite() && v.is_finite()).then(|| t.sample(u, v).map(R::c))
            }
            FetchModel::Boxed {
                st,
                sub_texel,
                arithmetic,
                ..
            } => {
                let (u, v) = (
                    (uv[0][i].lo(), uv[0][i].hi()),
                    (uv[1][i].lo(), uv[1][i].hi()),
                );
                let finite = [u.0, u.1, v.0, v.1].iter().all(|x| x.is_finite());
                finite.then(|| {
                    let texels = |r: Range, w: i64| {
                        let w = w as f64;
                        snap(((r.0 - st) * w - 0.5, (r.1 + st) * w - 0.5), sub_texel)
                    };
                    let (r, mag) = bilinear_range(texels(u, w), texels(v, h), (w, h), texel);
                    let pad = arithmetic * mag;
                    r.map(|(lo, hi)| R::c(lo - pad).hull(R::c(hi + pad)))
                })
            }
        };
        let rgb = rgb.unwrap_or([R::nan(); 3]);
        for c in 0..3 {
            out[c].push(rgb[c]);
        }
        out[3].push(R::one());
    }
    out
}

/// The range grown to the grid of `divisions` per unit that a device snaps it to (none for 0).
fn snap(r: Range, divisions: f64) -> Range {
    if divisions == 0.0 {
        r
    } else {
        (
            (r.0 * divisions).floor() / divisions,
            (r.1 * divisions).ceil() / divisions,
        )
    }
}

/// The enclosure of `sample_cube` for one lane's box; `None` where it is indeterminate.
fn sample_box(cube: &Cubemap, b: [Range; 3], lod: Range, model: FetchModel) -> Option<[Range; 3]> {
    let FetchModel::Boxed {
        st,
        sub_texel,
        mip,
        arithmetic,
        ftz,
    } = model
    else {
        unreachable!()
    };
    if b.iter().any(|r| !(r.0.is_finite() && r.1.is_finite())) {
        return None;
    }
    let tiny = f32::MIN_POSITIVE as f64;
    let b = if ftz {
        b.map(|(lo, hi)| {
            (
                if lo.abs() < tiny { lo.min(0.0) } else { lo },
                if hi.abs() < tiny { hi.max(0.0) } else { hi },
            )
        })
    } else {
        b
    };
    let faces = face_rectangles(b, st)?;
    // Step 2 per level, cached: the hull over the faces the box can select.
    let mut ranges: Vec<Option<([Range; 3], f64)>> = vec![None; cube.levels.len()];
    let mut level = |k: usize| -> ([Range; 3], f64) {
        if let Some(r) = ranges[k] {
            return r;
        }
        let l = &cube.levels[k];
        let w = l.width as f64;
        let mut acc = ([(f64::INFINITY, f64::NEG_INFINITY); 3], 0f64);
        for &(face, s, t) in &faces {
            let x = snap((s.0 * w - 0.5, s.1 * w - 0.5), sub_texel);
            let y = snap((t.0 * w - 0.5, t.1 * w - 0.5), sub_texel);
            let (r, mag) = level_range(l, face, x, y);
            for c in 0..3 {
                acc.0[c] = (acc.0[c].0.min(r[c].0), acc.0[c].1.max(r[c].1));
            }
            acc.1 = acc.1.max(mag);
        }
        ranges[k] = Some(acc);
        acc
    };
    // Step 3: the lod's segments between levels.
    let top = (cube.levels.len() - 1) as f64;
    let (l0, l1) = if lod.0.is_nan() || lod.1.is_nan() {
        (0.0, top)
    } else {
        (lod.0.clamp(0.0, top), lod.1.clamp(0.0, top))
    };
    let mut out = [(f64::INFINITY, f64::NEG_INFINITY); 3];
    let mut mag = 0f64;
    if top == 0.0 {
        let (r, m) = level(0);
        out = r;
        mag = m;
    } else {
        let last = top as usize - 1;
        let k0 = (l0.floor() as usize).min(last);
        let k1 = ((l1.ceil() as usize).max(1) - 1).clamp(k0, last);
        for k in k0..=k1 {
            let (f0, f1) = snap(
                (
                    (l0 - k as f64).clamp(0.0, 1.0),
                    (l1 - k as f64).clamp(0.0, 1.0),
                ),
                mip,
            );
            let (a, ma) = level(k);
            let (bb, mb) = level(k + 1);
            mag = mag.max(ma).max(mb);
            for c in 0..3 {
                for av in [a[c].0, a[c].1] {
                    for bv in [bb[c].0, bb[c].1] {
                        for f in [f0, f1] {
                            let g = av * (1.0 - f) + bv * f;
                            out[c] = (out[c].0.min(g), out[c].1.max(g));
                        }
                    }
                }
            }
        }
    }
    // Step 4.
    let pad = arithmetic * mag;
    Some(out.map(|(lo, hi)| (lo - pad, hi + pad)))
}
