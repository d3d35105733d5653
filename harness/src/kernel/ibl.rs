//! The kernels of shaders/ibl.wgsl, and what the IBL kernels share: the environment and table
//! they are checked on.

#![allow(non_snake_case)]

use super::domains::U;
use super::entry::{cat, twin, v3, Domain, Kernel, Sampled, SampledTwin, F, V};
use crate::cases::Surface;
use cpu_ref::ibl::*;
use cpu_ref::ibl_bake::*;
use std::sync::OnceLock;
use wgsl_cpu::texture::cubemap::Cubemap;
use wgsl_cpu::texture::texture2d::Texture2d;
use wgsl_cpu::Vec3;

const IBL: &[&str] = &["common.wgsl", "ibl.wgsl"];
pub(super) const IBL_BAKE: &[&str] =
    &["common.wgsl", "brdf.wgsl", "sampling.wgsl", "ibl_bake.wgsl"];

/// Hammersley points per texel in the checks (the same loop runs at the bake's 1024 or more).
pub const DFG_CHECK_SAMPLES: f32 = 8.0;

/// The mirror direction r = 2 ⟨n·v⟩ n − v, rounded once to f32 from f64.
fn mirror(s: &Surface) -> [f32; 3] {
    let NoV = (0..3)
        .map(|i| s.n()[i] as f64 * s.v()[i] as f64)
        .sum::<f64>();
    [0, 1, 2].map(|i| (2.0 * NoV * s.n()[i] as f64 - s.v()[i] as f64) as f32)
}

/// An albedo split as the DFG table splits it, (DFG1, DFG2) = ((1 − Fc) E, Fc E) with Fc = (1 −
/// ⟨n·v⟩)⁵ at the case's view: any such split of an albedo in [0, 1] is a table entry.
fn dfg_split(s: &Surface, albedo: f32) -> [f32; 2] {
    let Fc = (1.0 - s.NoV().max(0.0)).powi(5);
    [(1.0 - Fc) * albedo, Fc * albedo]
}

pub(super) const VIEW_ABOVE: Domain = Domain {
    contains: |s, _| s.NoV() > 0.0,
    describe: "⟨n·v⟩ > 0",
};

/// The nine spherical-harmonic coefficients of the shipped courtyard map (a real sky, bright
/// above and dark below), as f32: the irradiance kernel's environment.
pub(super) fn courtyard_sh9() -> &'static [f32; 27] {
    static SH: OnceLock<[f32; 27]> = OnceLock::new();
    SH.get_or_init(|| {
        let env = crate::environment::load("courtyard", 32).expect("the shipped map decodes");
        let c = project_sh9(&env.cube);
        std::array::from_fn(|k| c[k / 3][k % 3] as f32)
    })
}

pub(super) const SH9_PARAMS: [(&str, crate::shader::Ty); 10] = [
    ("n", V),
    ("c0", V),
    ("c1", V),
    ("c2", V),
    ("c3", V),
    ("c4", V),
    ("c5", V),
    ("c6", V),
    ("c7", V),
    ("c8", V),
];

/// Where the DFG quadrature's envelope stays within budget. ⟨v·h⟩ carries about 20u absolute (v
/// 3u; h, from two inverseSqrt normalizations and the disk's lift, 15u per component; the dot
/// 2u), so ⟨n·l⟩ = 2⟨v·h⟩⟨n·h⟩ − ⟨n·v⟩ about 70u; V ⟨n·l⟩ doubles that relative to ⟨n·l⟩
/// (interval arithmetic cannot cancel the ⟨n·l⟩ in V against the factor), and the envelope's
/// width doubles it again: 280u / ⟨n·l⟩ ≤ 2⁻¹¹ needs ⟨n·l⟩ ≥ 280u · 2¹¹ ≈ 0.034. The lobe's
/// normals spread by about α, so ⟨n·l⟩ ≳ max(⟨n·v⟩, α): the domain is max(⟨n·v⟩, α) ≥ 0.034.
/// Outside it (grazing views of mirror-like surfaces) the envelope reaches 6e-4.
pub(super) const DFG_STABLE: Domain = Domain {
    contains: |s, _| (s.NoV() as f64).max(s.a() as f64) >= 280.0 * U * 2048.0,
    describe: "max(⟨n·v⟩, α) ≥ 280u·2¹¹ ≈ 0.034: not for grazing views of mirror-like surfaces, where ⟨n·l⟩ ≈ ⟨n·v⟩ is a difference of nearly equal terms",
};

/// Where a filtered fetch is held to f16 precision: nowhere. A conforming device may blend mip
/// levels with mipmapPrecisionBits and bilinear weights with subTexelPrecisionBits (lavapipe
/// reports 4 and 8; Vulkan requires 4 and 4), so the envelope of one fetch is a fraction 2⁻⁴ of
/// the difference between levels (or, in a table, between neighbouring texels), and a bake's is
/// a few per cent (median 3.5% on the courtyard). Conformance and correctness are judged everywhere; `bake::check_prefilter` and
/// `check_sh9` check the bakes against the tighter bound of the precision a device reports.
pub(super) const FILTERED: Domain = Domain {
    contains: |_, _| false,
    describe: "nowhere: Vulkan lets a device blend mip levels and bilinear weights with 4 bits, so a filtered fetch is not held to f16 precision (conformance and correctness are judged everywhere)",
};

/// The environment the sampling kernels are checked on: the courtyard at 16 px, its whole mip
/// chain (small, so that the interpreter's loops stay short; every face, seam and level is
/// reached).
pub(super) const COURTYARD_16: (&str, usize) = ("courtyard", 16);

/// A value in 0..k hashed from the case's geometry (fixed per case, varied across cases).
pub(super) fn pick(v: [f32; 3], l: [f32; 3], k: u32) -> f32 {
    ((v[0].to_bits() ^ l[1].to_bits().rotate_left(11)) >> 7).wrapping_mul(0x9E37_79B9) as f32
        % k as f32
}

pub(super) const SAMPLED_PARAMS: [(&str, crate::shader::Ty); 2] = [
    ("environment", crate::shader::Ty::TextureCube),
    ("environment_sampler", crate::shader::Ty::Sampler),
];

/// The DFG table the run-time kernels are checked on: 16² texels of 64 Hammersley points, baked
/// on the CPU (small, as the courtyard at 16 px is; the lookup's code is the same at any size).
fn dfg_check_table() -> Texture2d {
    static TABLE: OnceLock<Texture2d> = OnceLock::new();
    TABLE
        .get_or_init(|| {
            crate::bake::DfgTable::bake_cpu(16, crate::bake::DfgAxis::Roughness, 64).texture()
        })
        .clone()
}

/// The parameters of the specular split sum, and its arguments: the case's n, v, f0, f90, r.
const SPLIT_SUM_PARAMS: [(&str, crate::shader::Ty); 8] = [
    ("n", V),
    ("v", V),
    ("f0", V),
    ("f90", F),
    ("perceptual_roughness", F),
    ("prefiltered", crate::shader::Ty::TextureCube),
    ("dfg", crate::shader::Ty::Texture2d),
    ("ibl_sampler", crate::shader::Ty::Sampler),
];

/// The case's (n, v) turned into a frame whose normal sweeps the whole sphere, so that fetches
/// reach every face and seam: n is the case's light direction, mirrored below the horizon for
/// half the cases (`pick`), and v keeps its angle to n (θv) in a plane turned about n by the
/// light's azimuth. In f64, rounded once to f32.
fn swept_frame(s: &Surface) -> ([f32; 3], [f32; 3]) {
    let sign = if pick(s.v(), s.l(), 2) == 0.0 {
        1.0
    } else {
        -1.0
    };
    let n = s.l().map(|x| sign * x as f64);
    let (t, b) = crate::cases::frame(n);
    let (sin_v, cos_v) = (s.v()[0] as f64, s.v()[2] as f64);
    let phi = (s.l()[1] as f64).atan2(s.l()[0] as f64);
    let v =
        [0, 1, 2].map(|i| (sin_v * (phi.cos() * t[i] + phi.sin() * b[i]) + cos_v * n[i]) as f32);
    (n.map(|x| x as f32), v)
}

fn split_sum_args(s: &Surface) -> super::entry::Args {
    let (n, v) = swept_frame(s);
    cat(&[&n, &v, &s.f0(), &[s.f90(), s.r()]])
}

/// A vector of the twin's f64 arguments.
fn w3(a: &[f64], k: usize) -> Vec3<f64> {
    Vec3::new(a[k], a[k + 1], a[k + 2])
}

/// What the split-sum kernels are checked on: the courtyard's mip chain stands for prefiltered
/// radiance (the kernel's arithmetic and fetches are what is checked, and they do not depend on
/// what the levels hold), and the DFG table.
const fn split_sum_textures(twin: SampledTwin) -> Sampled {
    Sampled {
        environment: COURTYARD_16.0,
        face_width: COURTYARD_16.1,
        table: Some(dfg_check_table),
        twin,
    }
}

/// cpu_ref's `ibl_specular_radiance` and `ibl_specular_radiance_mirror`.
type SplitSumSpecular =
    fn(&Cubemap, &Texture2d, Vec3<f64>, Vec3<f64>, [f64; 3], f64, f64) -> [f64; 3];

/// A specular split sum's twin on the kernel's arguments.
fn split_sum_twin(f: SplitSumSpecular, r: &wgsl_cpu::interp::Resources, a: &[f64]) -> Vec<f64> {
    let (n, v, f0) = (w3(a, 0), w3(a, 3), [a[6], a[7], a[8]]);
    f(r.cubes[0], r.planes[0], n, v, f0, a[9], a[10]).to_vec()
}

/// The specular split sum, with or without the dominant direction: a filtered fetch of LD.
const fn split_sum_kernel(name: &'static str, twin: SampledTwin) -> Kernel {
    Kernel {
        name,
        files: IBL,
        params: &SPLIT_SUM_PARAMS,
        result: V,
        args: |s, _| split_sum_args(s),
        sampled: Some(split_sum_textures(twin)),
        domain: FILTERED,
        ..Kernel::DEFAULTS
    }
}

/// Every kernel of ibl.wgsl.
pub fn ibl_kernels() -> Vec<Kernel> {
    vec![
        Kernel {
            name: "specular_dominant_direction",
            files: IBL,
            params: &[("n", V), ("r", V), ("a", F)],
            result: V,
            args: |s, _| cat(&[&s.n(), &mirror(s), &[s.a()]]),
            twin: twin!(|a| specular_dominant_direction(v3(a, 0), v3(a, 3), a[6])),
            relative_to_length: true,
            signed: true,
            ..Kernel::DEFAULTS
        },
        Kernel {
            name: "prefiltered_lod",
            files: IBL,
            params: &[("perceptual_roughness", F), ("level_count", F)],
            result: F,
            // Chains of 1 to 8 levels (a 128-px cube's full chain), varied with the case.
            args: |s, _| cat(&[&[s.r(), 1.0 + ((s.v()[0].to_bits() >> 9) % 8) as f32]]),
            twin: twin!(|a| prefiltered_lod(a[0], a[1])),
            ..Kernel::DEFAULTS
        },
        Kernel {
            name: "ibl_specular",
            files: IBL,
            params: &[("ld", V), ("dfg1", F), ("dfg2", F), ("f0", V), ("f90", F)],
            result: V,
            // LD = the base colour (a radiance in [0, 1]); the table's entry a split of
            // E = ⟨n·l⟩ standing for the albedo.
            args: |s, _| {
                cat(&[
                    &s.base_color(),
                    &dfg_split(s, s.NoL().max(0.0)),
                    &s.f0(),
                    &[s.f90()],
                ])
            },
            twin: twin!(|a| ibl_specular(v3(a, 0), a[3], a[4], v3(a, 5), a[8])),
            ..Kernel::DEFAULTS
        },
        Kernel {
            name: "irradiance_sh9",
            files: IBL,
            params: &SH9_PARAMS,
            result: V,
            // The normal sweeps the case's light directions.
            args: |s, _| cat(&[&s.l(), courtyard_sh9()]),
            twin: twin!(|a| irradiance_sh9(
                v3(a, 0),
                v3(a, 3),
                v3(a, 6),
                v3(a, 9),
                v3(a, 12),
                v3(a, 15),
                v3(a, 18),
                v3(a, 21),
                v3(a, 24),
                v3(a, 27)
            )),
            signed: true,
            ..Kernel::DEFAULTS
        },
        Kernel {
            name: "dfg_lookup",
            files: IBL,
            params: &[
                ("dfg", crate::shader::Ty::Texture2d),
                ("dfg_sampler", crate::shader::Ty::Sampler),
                ("NoV", F),
                ("perceptual_roughness", F),
            ],
            result: V,
            // ⟨n·v⟩ from −0.1 to 1.1 and r to 1.1: the clamps at both edges are reached.
            args: |s, _| cat(&[&[1.2 * s.NoV() - 0.1, 1.1 * s.r()]]),
            sampled: Some(split_sum_textures(|r, a| {
                dfg_lookup(r.planes[0], a[0], a[1]).to_vec()
            })),
            domain: FILTERED,
            relative_to_length: true,
            ..Kernel::DEFAULTS
        },
        Kernel {
            name: "EnvBRDFApprox",
            files: IBL,
            params: &[
                ("f0", V),
                ("f90", F),
                ("perceptual_roughness", F),
                ("NoV", F),
            ],
            result: V,
            args: |s, _| cat(&[&s.f0(), &[s.f90(), s.r(), s.NoV()]]),
            twin: twin!(|a| EnvBRDFApprox(v3(a, 0), a[3], a[4], a[5])),
            ..Kernel::DEFAULTS
        },
        Kernel {
            name: "energy_compensation",
            files: IBL,
            params: &[("f0", V), ("dfg1", F), ("dfg2", F)],
            result: V,
            // The table's entry a split of an albedo E in [1/4, 1]: the single-scattering GGX
            // lobe's albedo is at least about 0.3 for every r ≤ 1 and view (its smallest, at
            // r = 1 and grazing view; Kulla & Conty 2017, fig. 3).
            args: |s, _| cat(&[&s.f0(), &dfg_split(s, 0.25 + 0.75 * s.NoL().max(0.0))]),
            twin: twin!(|a| energy_compensation(v3(a, 0), a[3], a[4])),
            ..Kernel::DEFAULTS
        },
        split_sum_kernel("ibl_specular_radiance", |r, a| {
            split_sum_twin(ibl_specular_radiance, r, a)
        }),
        split_sum_kernel("ibl_specular_radiance_mirror", |r, a| {
            split_sum_twin(ibl_specular_radiance_mirror, r, a)
        }),
        Kernel {
            name: "ibl_diffuse_radiance",
            files: IBL,
            params: &[
                ("n", V),
                ("v", V),
                ("perceptual_roughness", F),
                ("dfg", crate::shader::Ty::Texture2d),
                ("dfg_sampler", crate::shader::Ty::Sampler),
                SH9_PARAMS[1],
                SH9_PARAMS[2],
                SH9_PARAMS[3],
                SH9_PARAMS[4],
                SH9_PARAMS[5],
                SH9_PARAMS[6],
                SH9_PARAMS[7],
                SH9_PARAMS[8],
                SH9_PARAMS[9],
            ],
            result: V,
            args: |s, _| {
                let (n, v) = swept_frame(s);
                cat(&[&n, &v, &[s.r()], courtyard_sh9()])
            },
            sampled: Some(split_sum_textures(|r, a| {
                let sh = std::array::from_fn(|k| w3(a, 7 + 3 * k));
                ibl_diffuse_radiance(r.planes[0], w3(a, 0), w3(a, 3), a[6], sh).to_vec()
            })),
            domain: FILTERED,
            signed: true,
            ..Kernel::DEFAULTS
        },
        Kernel {
            name: "skybox_radiance",
            files: IBL,
            params: &[SAMPLED_PARAMS[0], SAMPLED_PARAMS[1], ("direction", V)],
            result: V,
            // Directions over the whole sphere (the case's light direction, mirrored below the
            // horizon for half the cases), so that every face and seam is drawn.
            args: |s, _| cat(&[&swept_frame(s).0]),
            sampled: Some(Sampled {
                environment: COURTYARD_16.0,
                face_width: COURTYARD_16.1,
                table: None,
                twin: |r, a| skybox_radiance(r.cubes[0], w3(a, 0)).to_vec(),
            }),
            domain: FILTERED,
            ..Kernel::DEFAULTS
        },
    ]
}
