//! A 2D texture of one level, and the bilinear fetch of a Vulkan sampler with clamp-to-edge
//! addressing (Vulkan 1.3, "Texel Coordinate Systems" and "Linear Filtering"): the DFG table as
//! shaders/ibl.wgsl reads it.

pub type Rgb = [f64; 3];

#[derive(Clone, Debug, PartialEq)]
pub struct Texture2d {
    pub width: usize,
    pub height: usize,
    /// Row-major, row 0 at v = 0.
    pub texels: Vec<[f32; 3]>,
}

impl Texture2d {
    pub fn new(width: usize, height: usize, texels: Vec<[f32; 3]>) -> Self {
        assert_eq!(texels.len(), width * height, "a texel per (x, y)");
        Texture2d {
            width,
            height,
            texels,
        }
    }

    /// The bilinear fetch at normalized (u, v) (`bilinear`).
    pub fn sample(&self, u: f64, v: f64) -> Rgb {
        bilinear(self.width, self.height, &self.texels, u, v)
    }
}

/// Texel (i, j) of a row-major w × h image, its indices clamped to the edge.
pub fn texel(w: usize, h: usize, texels: &[[f32; 3]], i: i64, j: i64) -> Rgb {
    let i = i.clamp(0, w as i64 - 1) as usize;
    let j = j.clamp(0, h as i64 - 1) as usize;
    texels[j * w + i].map(|x| x as f64)
}

/// The bilinear fetch at normalized (u, v): texel coordinates x = u w − ½, y = v h − ½, the four
/// texels around (x, y) weighted by its fractions, indices clamped to the edge.
pub fn bilinear(w: usize, h: usize, texels: &[[f32; 3]], u: f64, v: f64) -> Rgb {
    let (x, y) = (u * w as f64 - 0.5, v * h as f64 - 0.5);
    let (i, j) = (x.floor(), y.floor());
    let (fx, fy) = (x - i, y - j);
    let (i, j) = (i as i64, j as i64);
    let at = |i, j| texel(w, h, texels, i, j);
    let (a, b, c, d) = (at(i, j), at(i + 1, j), at(i, j + 1), at(i + 1, j + 1));
    [0, 1, 2].map(|k| {
        (a[k] * (1.0 - fx) + b[k] * fx) * (1.0 - fy) + (c[k] * (1.0 - fx) + d[k] * fx) * fy
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_fetch_at_a_texel_centre_is_that_texel_and_halfway_is_the_mean() {
        let t = Texture2d::new(2, 1, vec![[1.0, 2.0, 3.0], [3.0, 6.0, 9.0]]);
        assert_eq!(t.sample(0.25, 0.5), [1.0, 2.0, 3.0]);
        assert_eq!(t.sample(0.5, 0.5), [2.0, 4.0, 6.0]);
        // clamp to edge: beyond the outer centres the edge texel
        assert_eq!(t.sample(-3.0, 7.0), [1.0, 2.0, 3.0]);
        assert_eq!(t.sample(1.0, 0.0), [3.0, 6.0, 9.0]);
    }
}
