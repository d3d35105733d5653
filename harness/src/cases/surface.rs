//! The surface's part of a case, as Filament's PixelParams: the shading frame in tangent space
//! (n = +z, v in the xz plane) and the material, in f32, each computed from the parameters only
//! when a kernel reads it.

use super::directions::sin_cos;
use super::phys::Phys;
use std::cell::OnceCell;

/// What a kernel reads of a case's surface. v and l cost a sine and cosine each, h a square
/// root: each is computed once, and only when read.
pub struct Surface<'a> {
    p: &'a Phys,
    v: OnceCell<[f32; 3]>,
    l: OnceCell<[f32; 3]>,
    h: OnceCell<[f32; 3]>,
}

fn dot(a: [f32; 3], b: [f32; 3]) -> f32 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn f(x: f64) -> f32 {
    x as f32
}

impl Phys {
    /// The surface's part of the case, as a kernel reads it.
    pub fn surface(&self) -> Surface<'_> {
        Surface::new(self)
    }
}

impl<'a> Surface<'a> {
    pub fn new(p: &'a Phys) -> Self {
        Surface {
            p,
            v: OnceCell::new(),
            l: OnceCell::new(),
            h: OnceCell::new(),
        }
    }
    /// The parameters the surface comes from.
    pub fn phys(&self) -> &'a Phys {
        self.p
    }
    pub fn n(&self) -> [f32; 3] {
        [0.0, 0.0, 1.0]
    }
    pub fn v(&self) -> [f32; 3] {
        *self.v.get_or_init(|| {
            let (sv, cv) = sin_cos(self.p.theta_v);
            [f(sv), 0.0, f(cv)]
        })
    }
    pub fn l(&self) -> [f32; 3] {
        *self.l.get_or_init(|| {
            let ((sl, cl), (sp, cp)) = (sin_cos(self.p.theta_l), sin_cos(self.p.phi));
            [f(sl * cp), f(sl * sp), f(cl)]
        })
    }
    /// The half vector normalize(v + l), and n where v + l is too short to have a direction.
    pub fn h(&self) -> [f32; 3] {
        *self.h.get_or_init(|| {
            let (v, l) = (self.v(), self.l());
            let s = [v[0] + l[0], v[1] + l[1], v[2] + l[2]];
            let s2 = dot(s, s);
            if s2 > 1e-12 {
                let k = 1.0 / s2.sqrt();
                [s[0] * k, s[1] * k, s[2] * k]
            } else {
                self.n()
            }
        })
    }
    /// n × h, whose squared length is 1 − ⟨n·h⟩² without the cancellation (Lagrange's identity).
    pub fn NxH(&self) -> [f32; 3] {
        let (n, h) = (self.n(), self.h());
        [
            n[1] * h[2] - n[2] * h[1],
            n[2] * h[0] - n[0] * h[2],
            n[0] * h[1] - n[1] * h[0],
        ]
    }
    pub fn NoV(&self) -> f32 {
        self.v()[2]
    }
    /// Frostbite's guarded view cosine |n·v| + 1e-5, as brdf_standard passes it on.
    pub fn NoV_guarded(&self) -> f32 {
        self.v()[2].abs() + 1e-5
    }
    pub fn NoL(&self) -> f32 {
        self.l()[2].clamp(0.0, 1.0)
    }
    pub fn NoH(&self) -> f32 {
        self.h()[2].clamp(0.0, 1.0)
    }
    pub fn LoH(&self) -> f32 {
        dot(self.l(), self.h()).clamp(0.0, 1.0)
    }
    /// Perceptual roughness.
    pub fn r(&self) -> f32 {
        f(self.p.perceptual_roughness)
    }
    /// α = r².
    pub fn a(&self) -> f32 {
        let r = self.r();
        r * r
    }
    /// The tangent: azimuth `tangent_angle` about n = +z from v's plane.
    pub fn t(&self) -> [f32; 3] {
        let (s, c) = sin_cos(self.p.tangent_angle);
        [f(c), f(s), 0.0]
    }
    /// The bitangent n × t.
    pub fn b(&self) -> [f32; 3] {
        let (s, c) = sin_cos(self.p.tangent_angle);
        [f(-s), f(c), 0.0]
    }
    /// α along t and along b: α(1 ± k) (Kulla & Conty 2017, "Revisiting Physically Based
    /// Shading at Imageworks", as Filament maps KHR_materials_anisotropy's strength), each at
    /// least the floor's α, MIN_PERCEPTUAL_ROUGHNESS².
    pub fn at_ab(&self) -> (f32, f32) {
        let floor = cpu_ref::brdf::MIN_PERCEPTUAL_ROUGHNESS.powi(2);
        let a = self.p.perceptual_roughness.powi(2);
        let k = self.p.anisotropy;
        (f((a * (1.0 + k)).max(floor)), f((a * (1.0 - k)).max(floor)))
    }
    pub fn ToH(&self) -> f32 {
        dot(self.t(), self.h())
    }
    pub fn BoH(&self) -> f32 {
        dot(self.b(), self.h())
    }
    pub fn ToV(&self) -> f32 {
        dot(self.t(), self.v())
    }
    pub fn BoV(&self) -> f32 {
        dot(self.b(), self.v())
    }
    pub fn ToL(&self) -> f32 {
        dot(self.t(), self.l())
    }
    pub fn BoL(&self) -> f32 {
        dot(self.b(), self.l())
    }
    pub fn ior(&self) -> f32 {
        f(self.p.ior)
    }
    /// A metal's colour, or a dielectric's ((n − 1)/(n + 1))² from its IoR.
    pub fn f0(&self) -> [f32; 3] {
        let p = self.p;
        if p.metal {
            [f(p.f0_metal[0]), f(p.f0_metal[1]), f(p.f0_metal[2])]
        } else {
            let ior = self.ior();
            let q = (ior - 1.0) / (ior + 1.0);
            [q * q; 3]
        }
    }
    /// Micro-occlusion: saturate(50 · dot(f0, 0.33)).
    pub fn f90(&self) -> f32 {
        (50.0 * dot(self.f0(), [0.33; 3])).clamp(0.0, 1.0)
    }
    pub fn base_color(&self) -> [f32; 3] {
        self.p.base_color.map(f)
    }
    pub fn metallic(&self) -> f32 {
        f(self.p.metallic)
    }
    pub fn reflectance(&self) -> f32 {
        f(self.p.reflectance)
    }
}
