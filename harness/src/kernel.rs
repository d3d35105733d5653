//! The kernel registry: a WGSL function, its CPU twin in cpu_ref, and its parameter domain.
//! Adding a kernel is one entry here; the wrapper comes from naga's reflection of the function.
#![allow(non_snake_case)]

use crate::cases::{Geometry, Phys};
use crate::shader::Ty;
use cpu_ref::brdf::*;
use cpu_ref::{Envelope, Interval, Real, Vec3};

/// The twin in cpu_ref, instantiated for each scalar the verdicts need. Arguments and results
/// are flattened in signature order (a vec3 as three components).
#[derive(Clone, Copy)]
pub struct Twin {
    pub f64: fn(&[f64]) -> Vec<f64>,
    pub interval: fn(&[Interval]) -> Vec<Interval>,
    pub envelope: fn(&[Envelope]) -> Vec<Envelope>,
}

/// A result flattened to components.
pub trait Flat<R> {
    fn flat(self) -> Vec<R>;
}
impl<R: Real> Flat<R> for R {
    fn flat(self) -> Vec<R> {
        vec![self]
    }
}
impl<R: Real> Flat<R> for Vec3<R> {
    fn flat(self) -> Vec<R> {
        self.to_array().to_vec()
    }
}

/// Three arguments from position i as a vector.
pub fn v3<R: Real>(a: &[R], i: usize) -> Vec3<R> {
    Vec3::new(a[i], a[i + 1], a[i + 2])
}

macro_rules! twin {
    (|$a:ident| $e:expr) => {{
        #[allow(unused_variables)]
        fn t<R: Real>($a: &[R]) -> Vec<R> {
            Flat::<R>::flat($e)
        }
        Twin {
            f64: t::<f64>,
            interval: t::<Interval>,
            envelope: t::<Envelope>,
        }
    }};
}

/// A kernel's documented domain: where it promises a determinate envelope within budget.
#[derive(Clone, Copy)]
pub struct Domain {
    pub contains: fn(&Phys, &Geometry) -> bool,
    pub describe: &'static str,
}

const EVERYWHERE: Domain = Domain {
    contains: |_, _| true,
    describe: "all of the parameter space",
};

const ABOVE_FLOOR: Domain = Domain {
    contains: |p, _| p.perceptual_roughness >= MIN_PERCEPTUAL_ROUGHNESS,
    describe: "r ≥ MIN_PERCEPTUAL_ROUGHNESS (0.045), as brdf_standard calls it",
};

/// The relative width an envelope may have: an HDR target stores f16, whose significand has
/// 11 bits, so its smallest relative spacing is 2⁻¹¹. An f32 envelope no wider than that cannot
/// change the stored pixel by more than one f16 step; a wider one may.
pub const HALF_FLOAT_BUDGET: f64 = 1.0 / 2048.0;

pub struct Kernel {
    pub name: &'static str,
    /// The shader files it needs, in order.
    pub files: &'static [&'static str],
    pub params: &'static [(&'static str, Ty)],
    pub result: Ty,
    pub args: fn(&Geometry) -> Vec<f32>,
    pub twin: Twin,
    pub domain: Domain,
    /// Relative envelope width allowed for stability.
    pub budget: f64,
    /// For an approximation: the exact kernel it stands for (what its accuracy costs).
    pub approximates: Option<&'static str>,
}

impl Kernel {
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
                _ => out.push(n.to_string()),
            }
        }
        out
    }
}

const BRDF: &[&str] = &["common.wgsl", "brdf.wgsl"];
const F: Ty = Ty::F32;
const V: Ty = Ty::Vec3;

fn cat(parts: &[&[f32]]) -> Vec<f32> {
    parts.concat()
}

/// Every kernel pbrcheck checks.
pub fn registry() -> Vec<Kernel> {
    vec![
        Kernel {
            name: "D_GGX",
            files: BRDF,
            params: &[("NoH", F), ("a", F)],
            result: F,
            args: |g| vec![g.NoH, g.a],
            twin: twin!(|a| D_GGX(a[0], a[1])),
            domain: Domain {
                contains: |p, _| p.perceptual_roughness >= D_GGX_PLAIN_FLOOR,
                describe: "r ≥ 0.17783 (10^-0.75): below it 1 − ⟨n·h⟩² cancels at the peak (see D_GGX_Lagrange)",
            },
            budget: HALF_FLOAT_BUDGET,
            approximates: None,
        },
        Kernel {
            name: "D_GGX_Lagrange",
            files: BRDF,
            params: &[("NoH", F), ("NxH", V), ("a", F)],
            result: F,
            args: |g| cat(&[&[g.NoH], &g.NxH, &[g.a]]),
            twin: twin!(|a| D_GGX_Lagrange(a[0], v3(a, 1), a[4])),
            domain: ABOVE_FLOOR,
            budget: HALF_FLOAT_BUDGET,
            approximates: None,
        },
        Kernel {
            name: "V_SmithGGXCorrelated",
            files: BRDF,
            params: &[("NoV", F), ("NoL", F), ("a", F)],
            result: F,
            args: |g| vec![g.NoV_guarded, g.NoL, g.a],
            twin: twin!(|a| V_SmithGGXCorrelated(a[0], a[1], a[2])),
            domain: ABOVE_FLOOR,
            budget: HALF_FLOAT_BUDGET,
            approximates: None,
        },
        Kernel {
            name: "V_SmithGGXCorrelatedFast",
            files: BRDF,
            params: &[("NoV", F), ("NoL", F), ("a", F)],
            result: F,
            args: |g| vec![g.NoV_guarded, g.NoL, g.a],
            twin: twin!(|a| V_SmithGGXCorrelatedFast(a[0], a[1], a[2])),
            domain: ABOVE_FLOOR,
            budget: HALF_FLOAT_BUDGET,
            approximates: Some("V_SmithGGXCorrelated"),
        },
        Kernel {
            name: "F_Schlick",
            files: BRDF,
            params: &[("f0", V), ("f90", F), ("u", F)],
            result: V,
            args: |g| cat(&[&g.f0, &[g.f90, g.LoH]]),
            twin: twin!(|a| F_Schlick(v3(a, 0), a[3], a[4])),
            domain: EVERYWHERE,
            budget: HALF_FLOAT_BUDGET,
            approximates: None,
        },
        Kernel {
            name: "F_Schlick_pow",
            files: BRDF,
            params: &[("f0", V), ("f90", F), ("u", F)],
            result: V,
            args: |g| cat(&[&g.f0, &[g.f90, g.LoH]]),
            twin: twin!(|a| F_Schlick_pow(v3(a, 0), a[3], a[4])),
            domain: Domain {
                contains: |_, g| g.LoH < 1.0,
                describe: "u < 1: WGSL bounds pow(x, y) only for x > 0",
            },
            budget: HALF_FLOAT_BUDGET,
            approximates: None,
        },
        Kernel {
            name: "Fd_Lambert",
            files: BRDF,
            params: &[],
            result: F,
            args: |_| vec![],
            twin: twin!(|a| Fd_Lambert::<R>()),
            domain: EVERYWHERE,
            budget: HALF_FLOAT_BUDGET,
            approximates: None,
        },
        Kernel {
            name: "Fd_Burley",
            files: BRDF,
            params: &[
                ("NoV", F),
                ("NoL", F),
                ("LoH", F),
                ("perceptual_roughness", F),
            ],
            result: F,
            args: |g| vec![g.NoV_guarded, g.NoL, g.LoH, g.r],
            twin: twin!(|a| Fd_Burley(a[0], a[1], a[2], a[3])),
            domain: EVERYWHERE,
            budget: HALF_FLOAT_BUDGET,
            approximates: None,
        },
        Kernel {
            name: "f0_from_reflectance",
            files: BRDF,
            params: &[("reflectance", F)],
            result: F,
            args: |g| vec![g.reflectance],
            twin: twin!(|a| f0_from_reflectance(a[0])),
            domain: EVERYWHERE,
            budget: HALF_FLOAT_BUDGET,
            approximates: None,
        },
        Kernel {
            name: "f0_from_ior",
            files: BRDF,
            params: &[("ior", F)],
            result: F,
            args: |g| vec![g.ior],
            twin: twin!(|a| f0_from_ior(a[0])),
            domain: Domain {
                contains: |p, _| p.ior > 1.0,
                describe: "ior > 1: at ior = 1 f0 is 0 and (ior − 1) has no relative precision",
            },
            budget: HALF_FLOAT_BUDGET,
            approximates: None,
        },
        Kernel {
            name: "f90_micro_occlusion",
            files: BRDF,
            params: &[("f0", V)],
            result: F,
            args: |g| g.f0.to_vec(),
            twin: twin!(|a| f90_micro_occlusion(v3(a, 0))),
            domain: EVERYWHERE,
            budget: HALF_FLOAT_BUDGET,
            approximates: None,
        },
        Kernel {
            name: "brdf_standard",
            files: BRDF,
            params: &[
                ("n", V),
                ("v", V),
                ("l", V),
                ("base_color", V),
                ("metallic", F),
                ("perceptual_roughness", F),
                ("reflectance", F),
            ],
            result: V,
            args: |g| {
                cat(&[
                    &g.n,
                    &g.v,
                    &g.l,
                    &g.base_color,
                    &[g.metallic, g.r, g.reflectance],
                ])
            },
            twin: twin!(|a| brdf_standard(
                v3(a, 0),
                v3(a, 3),
                v3(a, 6),
                v3(a, 9),
                a[12],
                a[13],
                a[14]
            )),
            domain: EVERYWHERE,
            budget: HALF_FLOAT_BUDGET,
            approximates: None,
        },
    ]
}

/// Where plain D_GGX keeps its envelope within budget at the peak (measured by the stability
/// test `plain_d_ggx_loses_precision_where_lagrange_does_not`).
pub const D_GGX_PLAIN_FLOOR: f64 = 0.17783;

pub fn find(name: &str) -> Option<Kernel> {
    registry().into_iter().find(|k| k.name == name)
}
