//! The light's part of a case, as Filament's Light: where the light is and how it is turned,
//! relative to the shading point, placed in f64 and rounded once to f32 as an engine's uniform
//! buffer would hold it; each part computed only when a kernel reads it.

use super::directions::{frame, polar_dir, rotate, sin_cos};
use super::phys::{LightPhys, Phys};
use std::cell::OnceCell;

/// A disk's or rectangle's emitting normal (it faces back to the point, tilted by `tilt` and spun
/// by `spin`), and the right and up vectors that span a rectangle (right is a tube's axis).
#[derive(Clone, Copy, Debug)]
pub struct Orientation {
    pub normal: [f32; 3],
    pub right: [f32; 3],
    pub up: [f32; 3],
}

/// A spot's axis (from the light outwards) and Frostbite's cone scale and offset.
#[derive(Clone, Copy, Debug)]
pub struct Spot {
    pub dir: [f32; 3],
    pub scale: f32,
    pub offset: f32,
}

/// What a kernel reads of a case's light.
pub struct Light<'a> {
    q: &'a LightPhys,
    /// The direction to the light's centre, in f64.
    centre: OnceCell<[f64; 3]>,
    /// (normal, right, up) in f64.
    orientation: OnceCell<[[f64; 3]; 3]>,
}

fn f32s(v: [f64; 3]) -> [f32; 3] {
    v.map(|x| x as f32)
}

impl Phys {
    /// The light's part of the case, as a kernel reads it.
    pub fn light(&self) -> Light<'_> {
        Light::new(&self.light)
    }
}

impl<'a> Light<'a> {
    pub fn new(q: &'a LightPhys) -> Self {
        Light {
            q,
            centre: OnceCell::new(),
            orientation: OnceCell::new(),
        }
    }
    /// The parameters the light comes from.
    pub fn phys(&self) -> &'a LightPhys {
        self.q
    }
    fn centre(&self) -> [f64; 3] {
        *self
            .centre
            .get_or_init(|| polar_dir(self.q.theta, self.q.phi))
    }
    fn to_light64(&self) -> [f64; 3] {
        let (c, d) = (self.centre(), self.q.distance);
        [c[0] * d, c[1] * d, c[2] * d]
    }
    fn back(&self) -> [f64; 3] {
        let c = self.centre();
        [-c[0], -c[1], -c[2]]
    }
    fn orientation64(&self) -> [[f64; 3]; 3] {
        *self.orientation.get_or_init(|| {
            let back = self.back();
            let (u, w) = frame(back);
            let side = rotate(u, w, self.q.spin);
            let normal = rotate(back, side, self.q.tilt);
            let (r0, r1) = frame(normal);
            let right = rotate(r0, r1, self.q.spin);
            let up = [
                normal[1] * right[2] - normal[2] * right[1],
                normal[2] * right[0] - normal[0] * right[2],
                normal[0] * right[1] - normal[1] * right[0],
            ];
            [normal, right, up]
        })
    }
    /// From the shading point to the light's centre (not normalized).
    pub fn to_light(&self) -> [f32; 3] {
        f32s(self.to_light64())
    }
    pub fn orientation(&self) -> Orientation {
        let [normal, right, up] = self.orientation64();
        Orientation {
            normal: f32s(normal),
            right: f32s(right),
            up: f32s(up),
        }
    }
    /// A tube's ends, from the shading point: its centre ∓ its half length along `right`.
    pub fn tube_ends(&self) -> ([f32; 3], [f32; 3]) {
        let (c, right) = (self.to_light64(), self.orientation64()[1]);
        let half_length = self.q.size * self.q.aspect;
        let end = |s: f64| {
            [
                c[0] + s * half_length * right[0],
                c[1] + s * half_length * right[1],
                c[2] + s * half_length * right[2],
            ]
        };
        (f32s(end(-1.0)), f32s(end(1.0)))
    }
    /// The spot's axis makes `spot_off_axis` with the direction from the light to the point;
    /// Frostbite 4.1 (listing of getAngleAtt): scale = 1 / max(0.001, cos inner − cos outer),
    /// offset = −cos outer · scale.
    pub fn spot(&self) -> Spot {
        let q = self.q;
        let back = self.back();
        let (a0, a1) = frame(back);
        let dir = rotate(back, rotate(a0, a1, q.spin), q.spot_off_axis);
        let cos_outer = sin_cos(q.spot_outer).1 as f32;
        let cos_inner = sin_cos(q.spot_outer * q.spot_inner_fraction).1 as f32;
        let scale = 1.0 / (cos_inner - cos_outer).max(0.001);
        Spot {
            dir: f32s(dir),
            scale,
            offset: -cos_outer * scale,
        }
    }
    /// A sphere's, disk's or tube's radius.
    pub fn radius(&self) -> f32 {
        self.q.size as f32
    }
    /// Half a rectangle's width.
    pub fn half_width(&self) -> f32 {
        self.q.size as f32
    }
    /// Half a rectangle's height (a tube's half length).
    pub fn half_height(&self) -> f32 {
        (self.q.size * self.q.aspect) as f32
    }
    /// Luminous intensity [cd] of a punctual light; luminance [cd/m²] of an area light.
    pub fn intensity(&self) -> f32 {
        self.q.intensity as f32
    }
    /// 1 / R² of the distance window's influence radius R.
    pub fn inv_sqr_att_radius(&self) -> f32 {
        let att_radius = self.q.reach * self.q.distance;
        (1.0 / (att_radius * att_radius)) as f32
    }
}
