//! A three-component vector over any `Real`, with WGSL's built-ins of the same name.

use crate::real::Real;
use std::ops::{Add, Mul, Sub};

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Vec3<R> {
    pub x: R,
    pub y: R,
    pub z: R,
}

impl<R: Real> Vec3<R> {
    pub fn new(x: R, y: R, z: R) -> Self {
        Vec3 { x, y, z }
    }
    pub fn splat(v: R) -> Self {
        Vec3 { x: v, y: v, z: v }
    }
    pub fn from_f32(v: [f32; 3]) -> Self {
        Vec3::new(R::from_f32(v[0]), R::from_f32(v[1]), R::from_f32(v[2]))
    }
    pub fn to_array(self) -> [R; 3] {
        [self.x, self.y, self.z]
    }
    pub fn map(self, f: impl Fn(R) -> R) -> Self {
        Vec3::new(f(self.x), f(self.y), f(self.z))
    }
    pub fn scale(self, s: R) -> Self {
        self.map(|c| c * s)
    }
}

pub fn dot<R: Real>(a: Vec3<R>, b: Vec3<R>) -> R {
    R::dot(&a.to_array(), &b.to_array())
}

pub fn cross<R: Real>(a: Vec3<R>, b: Vec3<R>) -> Vec3<R> {
    Vec3::new(
        a.y * b.z - a.z * b.y,
        a.z * b.x - a.x * b.z,
        a.x * b.y - a.y * b.x,
    )
}

/// |a|, as the root of a sum of squares (an interval's square is never negative; the product of
/// a component with itself, taken as two independent intervals, may be).
pub fn length<R: Real>(a: Vec3<R>) -> R {
    (a.x.sqr() + a.y.sqr() + a.z.sqr()).sqrt()
}

pub fn normalize<R: Real>(a: Vec3<R>) -> Vec3<R> {
    let len = length(a);
    a.map(|c| c / len)
}

impl<R: Real> Add for Vec3<R> {
    type Output = Self;
    fn add(self, o: Self) -> Self {
        Vec3::new(self.x + o.x, self.y + o.y, self.z + o.z)
    }
}
impl<R: Real> Sub for Vec3<R> {
    type Output = Self;
    fn sub(self, o: Self) -> Self {
        Vec3::new(self.x - o.x, self.y - o.y, self.z - o.z)
    }
}
impl<R: Real> Mul for Vec3<R> {
    type Output = Self;
    fn mul(self, o: Self) -> Self {
        Vec3::new(self.x * o.x, self.y * o.y, self.z * o.z)
    }
}

impl<R: Real> Vec3<R> {
    /// `a` where the condition holds, `b` where not, componentwise hull where it may go either way.
    pub fn select(c: crate::Tri, a: Self, b: Self) -> Self {
        Vec3::new(
            R::select(c, a.x, b.x),
            R::select(c, a.y, b.y),
            R::select(c, a.z, b.z),
        )
    }
}

impl<R: Real> std::ops::Neg for Vec3<R> {
    type Output = Self;
    fn neg(self) -> Self {
        self.map(|c| -c)
    }
}

/// The mirror direction of d about n (WGSL's reflect: d − 2 (n·d) n).
pub fn reflect<R: Real>(d: Vec3<R>, n: Vec3<R>) -> Vec3<R> {
    d - n.scale(R::c(2.0) * dot(n, d))
}
