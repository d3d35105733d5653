//! A registry entry: a WGSL function, its twin in cpu_ref instantiated for each scalar, its
//! parameters, the domains where it is defined and stable, and what it is checked on.

use crate::cases::{Light, Surface};
use crate::shader::Ty;
use crate::Error;
use cpu_ref::brdf::Fd_Lambert;
use wgsl_cpu::interp::Resources;
use wgsl_cpu::texture::cubemap::Cubemap;
use wgsl_cpu::texture::texture2d::Texture2d;
use wgsl_cpu::{Envelope, Interval, Real, Vec3};

/// The twin in cpu_ref, instantiated for each scalar the verdicts need. Arguments and results
/// are flattened in signature order (a vec3 as three components).
#[derive(Clone, Copy)]
pub struct Twin {
    pub f64: fn(&[f64]) -> Components<f64>,
    pub interval: fn(&[Interval]) -> Components<Interval>,
    pub envelope: fn(&[Envelope]) -> Components<Envelope>,
}

/// A result's components: one for a scalar, three for a vector. Held in place, not on the heap:
/// the checks evaluate a twin once for every case.
#[derive(Clone, Copy, Debug)]
pub struct Components<R> {
    c: [R; 3],
    n: usize,
}

impl<R> std::ops::Deref for Components<R> {
    type Target = [R];
    fn deref(&self) -> &[R] {
        &self.c[..self.n]
    }
}

impl<'a, R> IntoIterator for &'a Components<R> {
    type Item = &'a R;
    type IntoIter = std::slice::Iter<'a, R>;
    fn into_iter(self) -> Self::IntoIter {
        self.iter()
    }
}

/// A result flattened to components.
pub trait Flat<R> {
    fn flat(self) -> Components<R>;
}
impl<R: Real> Flat<R> for R {
    fn flat(self) -> Components<R> {
        Components { c: [self; 3], n: 1 }
    }
}
impl<R: Real> Flat<R> for Vec3<R> {
    fn flat(self) -> Components<R> {
        Components {
            c: self.to_array(),
            n: 3,
        }
    }
}

/// Three arguments from position i as a vector.
pub fn v3<R: Real>(a: &[R], i: usize) -> Vec3<R> {
    Vec3::new(a[i], a[i + 1], a[i + 2])
}

macro_rules! twin {
    (|$a:ident| $e:expr) => {{
        #[allow(unused_variables)]
        fn t<R: wgsl_cpu::Real>($a: &[R]) -> $crate::kernel::Components<R> {
            $crate::kernel::Flat::<R>::flat($e)
        }
        $crate::kernel::Twin {
            f64: t::<f64>,
            interval: t::<wgsl_cpu::Interval>,
            envelope: t::<wgsl_cpu::Envelope>,
        }
    }};
}
pub(crate) use twin;

/// A region of the parameter space. A kernel has two: where it is defined (cases outside are not
/// run) and its documented domain inside that, where it promises a determinate envelope within
/// budget (stability is judged there; conformance and correctness everywhere they can be).
#[derive(Clone, Copy)]
pub struct Domain {
    pub contains: fn(&Surface, &Light) -> bool,
    pub describe: &'static str,
}

pub const EVERYWHERE: Domain = Domain {
    contains: |_, _| true,
    describe: "all of the parameter space",
};

/// Scene white 1.0: the exposure of a BRDF evaluated on its own, and of a light's helpers whose
/// results are not luminances.
pub const UNIT_WHITE: fn(&Surface, &Light) -> f64 = |_, _| 1.0;

/// The relative width an envelope may have: an HDR target stores f16, whose significand has
/// 11 bits, so its smallest relative spacing is 2⁻¹¹. An f32 envelope no wider than that cannot
/// change the stored pixel by more than one f16 step; a wider one may.
pub const HALF_FLOAT_BUDGET: f64 = 1.0 / 2048.0;

/// What a kernel that samples textures is checked on: one environment, bound to its
/// `texture_cube<f32>` parameter, and optionally a 2D table, bound to its `texture_2d<f32>`
/// parameter, on the GPU and in the interpreter; and its twin in f64 given those textures (the
/// Twin's scalar instantiations take no texture; `check::cpu_side_with` widens its value into the
/// reference interval).
#[derive(Clone, Copy)]
pub struct Sampled {
    /// `environment::load(environment, face_width)`, with its whole mip chain.
    pub environment: &'static str,
    pub face_width: usize,
    /// The table, when the kernel takes one.
    pub table: Option<fn() -> Texture2d>,
    /// Reads `resources.cubes[0]` and `resources.planes[0]`.
    pub twin: SampledTwin,
}

/// A sampling kernel's twin: f64 arguments, the bound textures, f64 results.
pub type SampledTwin = fn(&Resources, &[f64]) -> Vec<f64>;

/// The textures of a `Sampled` kernel, loaded.
pub struct Textures {
    pub cube: Cubemap,
    pub table: Option<Texture2d>,
}

impl Textures {
    /// What the interpreter and the twin bind, filtered with the given precision.
    pub fn resources(&self, filter_precision: (u32, u32)) -> Resources<'_> {
        Resources {
            cubes: vec![&self.cube],
            planes: self.table.iter().collect(),
            filter_precision,
        }
    }
}

#[derive(Clone, Copy)]
pub struct Kernel {
    pub name: &'static str,
    /// The shader files it needs, in order.
    pub files: &'static [&'static str],
    pub params: &'static [(&'static str, Ty)],
    pub result: Ty,
    pub args: fn(&Surface, &Light) -> Args,
    pub twin: Twin,
    /// Scene white for this case: the luminance an exposure maps to 1.0. Envelopes narrower than
    /// f16's subnormal spacing at that exposure count as exact (verdict::relative_width).
    pub white: fn(&Surface, &Light) -> f64,
    /// Where the kernel's arguments make sense (a light with a size, ...).
    pub defined: Domain,
    /// The documented domain: where stability is promised.
    pub domain: Domain,
    /// Relative envelope width allowed for stability.
    pub budget: f64,
    /// For an approximation: the exact kernel it stands for (what its accuracy costs).
    pub approximates: Option<&'static str>,
    /// For a kernel that samples textures: what it is checked on.
    pub sampled: Option<Sampled>,
    /// The result may be negative: a direction, a spherical-harmonic coefficient, or a
    /// truncated expansion of a positive function (which may ring below 0). Every other result
    /// is a radiometric quantity or a weight, never negative.
    pub signed: bool,
    /// Envelope widths count relative to the result's length, not each component's size: for a
    /// direction, since a fetch or a dot product sees the angle it turns by, not a small
    /// component's own digits; for parts of one albedo, since what is used is their sum.
    pub relative_to_length: bool,
}

impl Kernel {
    /// What a registry entry leaves unsaid: defined and stable everywhere, scene white 1, the f16
    /// budget, not an approximation, widths per component. A kernel reads of a case only what its
    /// `args`, domains and white ask for (`Surface` and `Light` compute nothing else).
    pub const DEFAULTS: Kernel = Kernel {
        name: "",
        files: &[],
        params: &[],
        result: Ty::F32,
        args: |_, _| cat(&[]),
        twin: twin!(|a| Fd_Lambert::<R>()),
        white: UNIT_WHITE,
        defined: EVERYWHERE,
        domain: EVERYWHERE,
        budget: HALF_FLOAT_BUDGET,
        approximates: None,
        sampled: None,
        signed: false,
        relative_to_length: false,
    };

    pub fn signature(&self) -> String {
        let ps: Vec<String> = self
            .params
            .iter()
            .map(|(n, t)| format!("{n}: {}", t.wgsl()))
            .collect();
        format!(
            "fn {}({}) -> {}",
            self.name,
            ps.join(", "),
            self.result.wgsl()
        )
    }
    /// What a sampling kernel's texture parameters are bound to, for people.
    pub fn textures_described(&self) -> Option<String> {
        let s = self.sampled?;
        let takes = |t: Ty| self.params.iter().any(|p| p.1 == t);
        let mut parts = Vec::new();
        if takes(Ty::TextureCube) {
            parts.push(format!(
                "{} at {} px with its mip chain",
                s.environment, s.face_width
            ));
        }
        if let (true, Some(t)) = (takes(Ty::Texture2d), s.table) {
            let t = t();
            parts.push(format!("the DFG table at {}×{}", t.width, t.height));
        }
        Some(parts.join("; "))
    }
    /// The textures a sampling kernel is checked on.
    pub fn textures(&self) -> Result<Option<Textures>, Error> {
        match self.sampled {
            Some(s) => Ok(Some(Textures {
                cube: crate::environment::load(s.environment, s.face_width)?.cube,
                table: s.table.map(|t| t()),
            })),
            None => Ok(None),
        }
    }
    pub fn in_stride(&self) -> usize {
        self.params.iter().map(|p| p.1.width()).sum()
    }
    pub fn out_stride(&self) -> usize {
        self.result.width()
    }
    pub fn param_columns(&self) -> Vec<String> {
        let mut out = Vec::new();
        for (n, t) in self.params {
            match t {
                Ty::Vec3 => {
                    for c in ["x", "y", "z"] {
                        out.push(format!("{n}.{c}"));
                    }
                }
                // textures and samplers are bound, not read from the input
                Ty::TextureCube | Ty::Texture2d | Ty::Sampler => {}
                _ => out.push(n.to_string()),
            }
        }
        out
    }
}

pub(super) const F: Ty = Ty::F32;
pub(super) const V: Ty = Ty::Vec3;

/// Most f32 arguments a kernel takes (ibl_diffuse_radiance: n, v, r and nine SH colours are 34).
pub const MAX_ARGS: usize = 40;

/// One case's f32 arguments in signature order, held in place: the checks build them for every
/// case.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Args {
    v: [f32; MAX_ARGS],
    n: usize,
}

impl std::ops::Deref for Args {
    type Target = [f32];
    fn deref(&self) -> &[f32] {
        &self.v[..self.n]
    }
}

/// The parts one after the other.
pub(super) fn cat(parts: &[&[f32]]) -> Args {
    let mut a = Args {
        v: [0.0; MAX_ARGS],
        n: 0,
    };
    for p in parts {
        let end = a.n + p.len();
        assert!(
            end <= MAX_ARGS,
            "a kernel takes more than MAX_ARGS arguments"
        );
        a.v[a.n..end].copy_from_slice(p);
        a.n = end;
    }
    a
}
