//! The kernel registry: a WGSL function, its CPU twin in cpu_ref, and its parameter domains.
//! Adding a kernel is one entry in kernel/brdf.rs, kernel/lights.rs, kernel/sampling.rs
//! or kernel/ibl.rs; the wrapper comes from
//! naga's reflection of the function.

use crate::cases::{Geometry, Phys};
use crate::interp::Resources;
use crate::shader::Ty;
use cpu_ref::brdf::Fd_Lambert;
use cpu_ref::cubemap::Cubemap;
use cpu_ref::texture2d::Texture2d;
use cpu_ref::{Envelope, Interval, Real, Vec3};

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
        fn t<R: cpu_ref::Real>($a: &[R]) -> $crate::kernel::Components<R> {
            $crate::kernel::Flat::<R>::flat($e)
        }
        $crate::kernel::Twin {
            f64: t::<f64>,
            interval: t::<cpu_ref::Interval>,
            envelope: t::<cpu_ref::Envelope>,
        }
    }};
}

/// A region of the parameter space. A kernel has two: where it is defined (cases outside are not
/// run) and its documented domain inside that, where it promises a determinate envelope within
/// budget (stability is judged there; conformance and correctness everywhere they can be).
#[derive(Clone, Copy)]
pub struct Domain {
    pub contains: fn(&Phys, &Geometry) -> bool,
    pub describe: &'static str,
}

pub const EVERYWHERE: Domain = Domain {
    contains: |_, _| true,
    describe: "all of the parameter space",
};

/// Scene white 1.0: the exposure of a BRDF evaluated on its own, and of a light's helpers whose
/// results are not luminances.
pub const UNIT_WHITE: fn(&Geometry) -> f64 = |_| 1.0;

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
    pub args: fn(&Geometry) -> Args,
    pub twin: Twin,
    /// Scene white for this case: the luminance an exposure maps to 1.0. Envelopes narrower than
    /// f16's subnormal spacing at that exposure count as exact (verdict::relative_width).
    pub white: fn(&Geometry) -> f64,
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
    /// Whether its arguments, domains or white read the light's part of the geometry. A kernel
    /// that does not is given the surface's part alone (`cases::surface_geometry`: a dozen libm
    /// calls fewer per case); tests/kernels.rs holds each such kernel to the same values with the
    /// light's part as without it.
    pub lit: bool,
}

impl Kernel {
    /// What a registry entry leaves unsaid: defined and stable everywhere, scene white 1, the f16
    /// budget, not an approximation, widths per component.
    pub const DEFAULTS: Kernel = Kernel {
        name: "",
        files: &[],
        params: &[],
        result: Ty::F32,
        args: |_| cat(&[]),
        twin: twin!(|a| Fd_Lambert::<R>()),
        white: UNIT_WHITE,
        defined: EVERYWHERE,
        domain: EVERYWHERE,
        budget: HALF_FLOAT_BUDGET,
        approximates: None,
        sampled: None,
        signed: false,
        relative_to_length: false,
        lit: true,
    };

    /// The defaults, for a kernel that takes no light (a BRDF term, image based lighting).
    pub const UNLIT: Kernel = Kernel {
        lit: false,
        ..Kernel::DEFAULTS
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
    pub fn textures(&self) -> Result<Option<Textures>, String> {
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

const F: Ty = Ty::F32;
const V: Ty = Ty::Vec3;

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
fn cat(parts: &[&[f32]]) -> Args {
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

mod brdf;
mod ibl;
mod light_domains;
mod lights;
mod sampling;

pub use brdf::{brdf_kernels, D_GGX_PLAIN_FLOOR};
pub use ibl::{ibl_kernels, DFG_CHECK_SAMPLES};
pub use lights::{light_kernels, ltc_table, rectangle_corners};
pub use sampling::{sampling_kernels, CHECK_STRATA};

/// Every kernel pbrcheck checks.
pub fn registry() -> Vec<Kernel> {
    let mut all = brdf_kernels();
    all.extend(light_kernels());
    all.extend(sampling_kernels());
    all.extend(ibl_kernels());
    all
}

pub fn find(name: &str) -> Option<Kernel> {
    registry().into_iter().find(|k| k.name == name)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cases::{catalog, geometry, light_catalog, sample, surface_geometry};

    /// A kernel that takes no light is given the surface's geometry alone (`Kernel::lit`): its
    /// arguments, domains and white must then be exactly what the whole geometry gives, on both
    /// catalogs and 20,000 random cases. A kernel that read the light while marked unlit would
    /// see zeros there and differ.
    #[test]
    fn an_unlit_kernel_reads_nothing_of_the_light() {
        let mut cases = catalog();
        cases.extend(light_catalog());
        cases.extend(sample(20_000, 17));
        let unlit: Vec<Kernel> = registry().into_iter().filter(|k| !k.lit).collect();
        assert!(unlit.len() >= 20, "only {} unlit kernels", unlit.len());
        for k in &unlit {
            for p in &cases {
                let (whole, surface) = (geometry(p), surface_geometry(p));
                let name = k.name;
                assert_eq!((k.args)(&whole), (k.args)(&surface), "{name}: arguments");
                assert_eq!(
                    (k.defined.contains)(p, &whole),
                    (k.defined.contains)(p, &surface),
                    "{name}: defined"
                );
                assert_eq!(
                    (k.domain.contains)(p, &whole),
                    (k.domain.contains)(p, &surface),
                    "{name}: domain"
                );
                assert_eq!(
                    (k.white)(&whole).to_bits(),
                    (k.white)(&surface).to_bits(),
                    "{name}: white"
                );
            }
        }
    }
}
