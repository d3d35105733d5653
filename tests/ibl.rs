//! Image based lighting end to end: the GPU bakes (prefiltered radiance, the DFG table) against
//! their CPU twins within derived f32 bounds, the baked tables against ground truth within the
//! truth's own error plus the bake's quadrature error, spherical-harmonic irradiance against
//! closed forms, environment loading, and the bake cache. Every tolerance is derived next to
//! its assertion.
#![allow(non_snake_case)]

mod common;

use cpu_ref::ibl::irradiance_sh9;
use cpu_ref::ibl_bake::{prefiltered_radiance, prefiltered_radiance_error_bound, project_sh9};
use cpu_ref::truth::albedo::{burley_albedo, specular_albedo};
use cpu_ref::truth::environment::{specular_radiance, EnvironmentSampler};
use cpu_ref::truth::sampling::{sample_sphere, Rng};
use harness::bake::{cached, level_roughness, prefilter_gpu, DfgAxis, DfgTable, Hash};
use harness::environment::load;
use harness::shader::{Program, Source, SHIPPED};
use images::Image;
use std::cmp::Ordering;
use std::f64::consts::PI;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;
use wgsl_cpu::texture::cubemap::{
    equirect_direction, face_coordinates, face_direction, normalize, Cubemap, Level,
};
use wgsl_cpu::{Envelope, Real, Vec3};

/// f32's unit roundoff.
const U: f64 = f32::EPSILON as f64 / 2.0;

// ---------------------------------------------------------------------------------------------
// Helpers

/// The shipped program with `from` replaced by `to` in `file` (as `check::mutated_library`
/// builds mutants, here with several replacements).
fn mutated(file: &str, edits: &[(&str, &str)]) -> Program {
    let mut source = Source::new();
    for (path, text) in SHIPPED {
        let mut text = text.to_string();
        if path.ends_with(file) {
            for (from, to) in edits {
                assert!(text.contains(from), "{file} no longer contains {from:?}");
                text = text.replace(from, to);
            }
        }
        source.push(*path, &text);
    }
    Program::compile(source).unwrap_or_else(|e| panic!("the mutant compiles: {e}"))
}

/// A direction uniform on the sphere.
fn random_direction(rng: &mut Rng) -> [f64; 3] {
    sample_sphere(rng.uniform(), rng.uniform()).0.to_array()
}

/// Texel-centre directions of a level, in `prefilter`'s order (face, row, column), rounded to
/// f32 as the GPU receives them.
fn level_directions_f32(width: usize) -> Vec<[f64; 3]> {
    let c = |x: usize| (x as f64 + 0.5) / width as f64;
    (0..6 * width * width)
        .map(|k| {
            let (face, t) = (k / (width * width), k % (width * width));
            normalize(face_direction(face, c(t % width), c(t / width))).map(|x| x as f32 as f64)
        })
        .collect()
}

fn filter_precision() -> (u32, u32) {
    common::gpu().filter_precision.unwrap_or_else(|| {
        panic!(
            "adapter {} reports no filtering precision (subTexelPrecisionBits, \
             mipmapPrecisionBits): the prefiltered-radiance bound needs them",
            common::gpu().info.name
        )
    })
}

const PREFILTER_WIDTH: usize = 32;
const PREFILTER_LEVELS: usize = 5;
const PREFILTER_SAMPLES: u32 = 64;

/// The worst ratio |gpu − cpu| / bound over levels ≥ 1 and channels, and how many
/// texel-channels exceed their bound; the CPU twin evaluated on the GPU's f32 direction and
/// roughness, the bound `prefiltered_radiance_error_bound` at the device's filter precision.
fn prefilter_against_twin(env: &Cubemap, baked: &Cubemap) -> (f64, usize, String) {
    let (sub, mip) = filter_precision();
    let (mut worst, mut outside, mut where_) = (0.0f64, 0usize, String::new());
    for m in 1..PREFILTER_LEVELS {
        let level = &baked.levels[m];
        let r = level_roughness(m, PREFILTER_LEVELS) as f32 as f64;
        let dirs = level_directions_f32(level.width);
        let n = PREFILTER_SAMPLES as f64;
        for (k, d) in dirs.iter().enumerate() {
            let gpu = level.faces[k / (level.width * level.width)][k % (level.width * level.width)];
            let cpu = prefiltered_radiance(env, *d, r, n);
            let bound = prefiltered_radiance_error_bound(env, *d, r, n, sub, mip);
            for c in 0..3 {
                let e = (gpu[c] as f64 - cpu[c]).abs();
                let ratio = e / bound[c];
                if !matches!(
                    e.partial_cmp(&bound[c]),
                    Some(Ordering::Less | Ordering::Equal)
                ) {
                    outside += 1;
                }
                if !matches!(
                    ratio.partial_cmp(&worst),
                    Some(Ordering::Less | Ordering::Equal)
                ) {
                    worst = ratio;
                    where_ = format!(
                        "level {m} (r = {r}) direction {d:?} channel {c}: gpu {} cpu {} bound {}",
                        gpu[c], cpu[c], bound[c]
                    );
                }
            }
        }
    }
    (worst, outside, where_)
}

// ---------------------------------------------------------------------------------------------
// 1–3. Prefiltered radiance

/// Every texel of every level ≥ 1 of the GPU bake lies within `prefiltered_radiance_error_bound`
/// of the f64 twin on the same f32 inputs. That bound is the sum of what f32 and the device's
/// filter may do: each fetch's filtering error at the adapter's sub-texel and mip precision
/// bits (and log2's 2⁻²¹ on the lod), each fetch moved by its direction's f32 error, and the f32
/// sums' N u. A sun of 1e5 on a sky of 0.1 makes every one of those terms matter; the courtyard
/// is a real map; white is the constant case (test 3).
#[test]
fn prefiltered_radiance_on_the_gpu_is_within_the_f32_bound_of_its_twin() {
    let gpu = common::gpu();
    for name in ["sun", "courtyard", "white"] {
        let env = load(name, PREFILTER_WIDTH).unwrap().cube;
        let baked = prefilter_gpu(
            gpu,
            common::shipped(),
            &env,
            PREFILTER_LEVELS,
            PREFILTER_SAMPLES,
        )
        .unwrap();
        assert_eq!(baked.levels.len(), PREFILTER_LEVELS);
        let (worst, outside, at) = prefilter_against_twin(&env, &baked);
        eprintln!("prefilter {name}: worst |gpu − cpu| / bound = {worst:.3e} ({at})");
        assert_eq!(
            outside, 0,
            "{name}: {outside} texel channels outside the bound; worst {worst:.3} at {at}"
        );
    }
}

/// The bound bites: two wrong prefilters, each a plausible slip in `prefiltered_radiance`'s
/// text, put texels of the sun's bake outside it. (a) the lod at twice its value (the ½ of
/// ½ log₂(Ωs/Ωp) lost): the samples read blurrier levels; (b) the ⟨n·l⟩ weight dropped from
/// both sums, a consistent but different mean.
#[test]
fn wrong_prefilters_fall_outside_the_bound() {
    let env = load("sun", PREFILTER_WIDTH).unwrap().cube;
    let mutants: [(&str, &[(&str, &str)]); 2] = [
        (
            "lod without its ½",
            &[(
                "let lod = max(log2(lod_scale * q), 0.0);",
                "let lod = max(2.0 * log2(lod_scale * q), 0.0);",
            )],
        ),
        (
            "no ⟨n·l⟩ weight",
            &[
                (".rgb * NoL * h.w;", ".rgb * h.w;"),
                ("weight += NoL * h.w;", "weight += h.w;"),
            ],
        ),
    ];
    for (what, edits) in mutants {
        let program = mutated("ibl_bake.wgsl", edits);
        let baked = prefilter_gpu(
            common::gpu(),
            &program,
            &env,
            PREFILTER_LEVELS,
            PREFILTER_SAMPLES,
        )
        .unwrap();
        let (worst, outside, at) = prefilter_against_twin(&env, &baked);
        eprintln!("mutant {what}: {outside} outside, worst ratio {worst:.3e} ({at})");
        assert!(outside > 0, "{what}: every texel still within the bound");
    }
}

/// r = 0 is a plain copy: level 0 of the prefiltered cubemap is the environment's, bit for bit.
#[test]
fn level_0_of_the_prefiltered_cubemap_is_the_environment() {
    let env = load("courtyard", PREFILTER_WIDTH).unwrap().cube;
    let baked =
        prefilter_gpu(common::gpu(), common::shipped(), &env, PREFILTER_LEVELS, 16).unwrap();
    assert_eq!(baked.levels[0].width, env.levels[0].width);
    for f in 0..6 {
        let same = baked.levels[0].faces[f]
            .iter()
            .zip(&env.levels[0].faces[f])
            .all(|(a, b)| a.map(f32::to_bits) == b.map(f32::to_bits));
        assert!(same, "face {f} of level 0 differs from the environment's");
    }
}

/// LD of a constant environment is that constant. On "white" every texel of every level is 1
/// and every fetch returns 1 whatever its weights and lod (a convex blend of equal values), so
/// the bound's filtering and direction terms are 0 and what remains is the f32 sums': the
/// weighted mean Σ L k / Σ k with L = 1 is 1 up to (N + 8) u relative to the largest weight
/// share times N, a few hundred u. The twin, in f64, is 1 to 1e-15.
#[test]
fn prefiltered_radiance_of_a_constant_environment_is_the_constant() {
    let (sub, mip) = filter_precision();
    let env = load("white", PREFILTER_WIDTH).unwrap().cube;
    assert!(env
        .levels
        .iter()
        .all(|l| l.faces.iter().flatten().all(|t| *t == [1.0; 3])));
    let baked = prefilter_gpu(
        common::gpu(),
        common::shipped(),
        &env,
        PREFILTER_LEVELS,
        PREFILTER_SAMPLES,
    )
    .unwrap();
    let mut worst = 0.0f64;
    let mut largest_bound = 0.0f64;
    for m in 1..PREFILTER_LEVELS {
        let level = &baked.levels[m];
        let r = level_roughness(m, PREFILTER_LEVELS) as f32 as f64;
        let per_face = level.width * level.width;
        for (k, d) in level_directions_f32(level.width).iter().enumerate() {
            let bound =
                prefiltered_radiance_error_bound(&env, *d, r, PREFILTER_SAMPLES as f64, sub, mip);
            let gpu = level.faces[k / per_face][k % per_face];
            for c in 0..3 {
                let e = (gpu[c] as f64 - 1.0).abs();
                largest_bound = largest_bound.max(bound[c]);
                worst = worst.max(e / bound[c]);
                assert!(
                    e <= bound[c],
                    "level {m} direction {d:?}: LD {} of a white environment, bound {}",
                    gpu[c],
                    bound[c]
                );
            }
        }
    }
    // The bound is tiny here: only the sums' rounding.
    assert!(largest_bound < 1e-4, "bound {largest_bound} on white");
    eprintln!("white LD: worst |gpu − 1| / bound = {worst:.3e}, bound ≤ {largest_bound:.2e}");
}

// ---------------------------------------------------------------------------------------------
// 4–5. The DFG table

const DFG_SIZE: usize = 32;

/// The shipped 1024-sample table, baked on the GPU once for the DFG tests.
fn table() -> &'static DfgTable {
    static T: OnceLock<DfgTable> = OnceLock::new();
    T.get_or_init(|| {
        DfgTable::bake_gpu(
            common::gpu(),
            common::shipped(),
            DFG_SIZE,
            DfgAxis::Roughness,
            1024,
        )
        .unwrap()
    })
}

/// The f32 bound of a bake of N samples against its f64 twin, per channel. Each specular term
/// (a visible-normal sample's G2/G1 = 2 V ⟨n·l⟩ (⟨n·v⟩ + √(α² + (1 − α²)⟨n·v⟩²))) carries
/// ~20 u: a dozen roundings, V's 2.5-ULP division and square roots, the sample's normalize
/// (this bound is not the stronger check; the envelope below is). Its split into 1 − Fc and
/// Fc (both in [0, 1], each a few u absolute) moves each share by at most that much of the
/// whole term; then the running sum N u, the
/// azimuth weights' sum N u and the final division 2.5 ULP. All terms are ≥ 0, so the sum of
/// their magnitudes is the value: DFG1 and DFG2 are bounded relative to DFG1 + DFG2 (not to
/// themselves: DFG2 → 10⁻⁷ at ⟨n·v⟩ → 1, where Fc = (|v − h|²/2)⁵ is ill-conditioned in h), and
/// the Burley channel relative to itself.
fn dfg_f32_bound(texel: [f32; 3], channel: usize, samples: u32) -> f64 {
    let scale = if channel < 2 {
        texel[0] as f64 + texel[1] as f64
    } else {
        texel[2] as f64
    };
    (20.0 + 2.0 * samples as f64 + 3.0) * U * scale.abs()
}

/// The GPU table against the f64 twin, all 32² texels at 256 samples, within `dfg_f32_bound`;
/// and, on a few texels, the GPU value inside the interpreter's f32 envelope of the very WGSL
/// it ran (the stronger check: every conforming f32 evaluation lies inside it).
#[test]
fn the_dfg_table_on_the_gpu_matches_its_twin_and_its_envelope() {
    const N: u32 = 256;
    let gpu = DfgTable::bake_gpu(
        common::gpu(),
        common::shipped(),
        DFG_SIZE,
        DfgAxis::Roughness,
        N,
    )
    .unwrap();
    let cpu = DfgTable::bake_cpu(DFG_SIZE, DfgAxis::Roughness, N);
    let mut worst = 0.0f64;
    for (k, (g, c)) in gpu.texels.iter().zip(&cpu.texels).enumerate() {
        let (NoV, r) =
            DfgTable::texel_point(DFG_SIZE, DfgAxis::Roughness, k % DFG_SIZE, k / DFG_SIZE);
        for ch in 0..3 {
            // An absolute floor for texels whose value is ~0: the smallest normal's worth.
            let bound = dfg_f32_bound(*c, ch, N) + f32::MIN_POSITIVE as f64;
            let e = (g[ch] as f64 - c[ch] as f64).abs();
            worst = worst.max(e / bound);
            assert!(
                e <= bound,
                "DFG texel (NoV {NoV}, r {r}) channel {ch}: gpu {} cpu {} bound {bound}",
                g[ch],
                c[ch]
            );
        }
    }
    eprintln!("DFG 256 samples: worst |gpu − cpu| / bound = {worst:.3e}");

    // The envelope: texels spread over the table (grazing, middle, head-on; sharp to rough).
    let program = common::shipped();
    let reflected = program.reflect("dfg_integrals").unwrap();
    let picks = [
        (1, 3),
        (5, 30),
        (12, 8),
        (16, 16),
        (20, 2),
        (27, 24),
        (31, 31),
        (31, 0),
    ];
    let args: Vec<f32> = picks
        .iter()
        .flat_map(|&(i, j)| {
            let (NoV, r) = DfgTable::texel_point(DFG_SIZE, DfgAxis::Roughness, i, j);
            [NoV as f32, r as f32, N as f32]
        })
        .collect();
    let env =
        harness::check::interpret::<Envelope>(program, &reflected, &args, picks.len()).unwrap();
    let mut widest = 0.0f64;
    for (p, &(i, j)) in picks.iter().enumerate() {
        let g = gpu.texels[j * DFG_SIZE + i];
        for ch in 0..3 {
            let e = env[p * 3 + ch];
            let (lo, hi) = (e.lo(), e.hi());
            widest = widest.max((hi - lo) / (g[ch] as f64).abs().max(1e-30));
            assert!(
                lo <= g[ch] as f64 && g[ch] as f64 <= hi,
                "texel ({i}, {j}) channel {ch}: gpu {} outside the envelope [{lo}, {hi}]",
                g[ch]
            );
        }
    }
    eprintln!("DFG envelope at {N} samples: widest relative width {widest:.3e}");
}

/// How far texel (i, j) of the 1024-sample table may lie from the exact integrals, summed over
/// `channels`: the Hammersley quadrature's error at 1024 samples plus the GPU's f32 bound. The
/// quadrature's error is estimated empirically, from the f64 twin at 1024, 4096 and 16384
/// samples on the same f32 inputs: |I₁₀₂₄ − I₁₆₃₈₄| + |I₄₀₉₆ − I₁₆₃₈₄|, the first the 1024 bake's
/// error up to I₁₆₃₈₄'s, the second standing for I₁₆₃₈₄'s (a low-discrepancy rule's error falls
/// roughly as 1/N, so I₁₆₃₈₄'s is about a quarter of I₄₀₉₆'s). Not |I₁₀₂₄ − I₄₀₉₆| alone: two
/// Hammersley sums can coincide by chance at one texel while both are off.
fn table_error(i: usize, j: usize, channels: &[usize]) -> f64 {
    let (NoV, r) = DfgTable::texel_point(DFG_SIZE, DfgAxis::Roughness, i, j);
    let (NoV, r) = (NoV as f32 as f64, r as f32 as f64);
    let at = |n: f64| {
        let v = cpu_ref::ibl_bake::dfg_integrals(NoV, r, n).to_array();
        channels.iter().map(|&c| v[c]).sum::<f64>()
    };
    let (i1, i4, i16) = (at(1024.0), at(4096.0), at(16384.0));
    let texel = table().texels[j * DFG_SIZE + i];
    let f32_bound: f64 = channels
        .iter()
        .map(|&c| dfg_f32_bound(texel, c, 1024))
        .sum();
    (i1 - i16).abs() + (i4 - i16).abs() + f32_bound
}

/// Gauss–Legendre points per axis for the truth (at n and 2n, refinement error).
const TRUTH_POINTS: usize = 256;

/// DFG1 + DFG2 is the specular albedo with F = 1, and the third channel the Burley albedo: the
/// table's texels against the quadratures of `truth::albedo`, within the truth's own refinement
/// error plus `table_error`, over the whole table (every third column of every fourth row, the
/// last row and column included): the lobe's albedo is one quantity computed in two places, the
/// split sum's bake (the shader's twin, Hammersley points) and the truth (a tensor rule over the
/// visible-normal map), and each states its error. Each truth used must have converged to 1e-3
/// (below the bake's own quadrature error), so that the tolerance is never vacuous.
#[test]
fn the_dfg_table_agrees_with_the_albedo_quadratures() {
    let t = table();
    let (mut worst_s, mut worst_d, mut count) = (0.0f64, 0.0f64, 0);
    let every = |step: usize| (0..DFG_SIZE).step_by(step).chain([DFG_SIZE - 1]);
    for j in every(4) {
        for i in every(3) {
            let (NoV, r) = DfgTable::texel_point(DFG_SIZE, DfgAxis::Roughness, i, j);
            count += 1;
            // The GPU got NoV and r as f32; the truth takes the same values.
            let (NoV, r) = (NoV as f32 as f64, r as f32 as f64);
            let g = t.texels[j * DFG_SIZE + i];

            let s = specular_albedo(r, NoV, TRUTH_POINTS);
            assert!(
                s.error <= 1e-3,
                "(NoV {NoV}, r {r}): the truth has not converged: {s:?}"
            );
            let tol = s.error + table_error(i, j, &[0, 1]);
            let e = (g[0] as f64 + g[1] as f64 - s.value).abs();
            worst_s = worst_s.max(e / tol);
            assert!(
                e <= tol,
                "(NoV {NoV}, r {r}): DFG1 + DFG2 = {} against the specular albedo {} ± {}; \
                 tolerance {tol}",
                g[0] + g[1],
                s.value,
                s.error
            );

            let d = burley_albedo(r, NoV, TRUTH_POINTS);
            assert!(
                d.error <= 1e-3,
                "(NoV {NoV}, r {r}): the truth has not converged: {d:?}"
            );
            let tol = d.error + table_error(i, j, &[2]);
            let e = (g[2] as f64 - d.value).abs();
            worst_d = worst_d.max(e / tol);
            assert!(
                e <= tol,
                "(NoV {NoV}, r {r}): the table's Burley albedo {} against {} ± {}; tolerance {tol}",
                g[2],
                d.value,
                d.error
            );
        }
    }
    assert!(count >= 100, "only {count} texels checked");
    eprintln!(
        "DFG vs truth ({count} texels): worst error / tolerance: specular {worst_s:.3}, Burley {worst_d:.3}"
    );
}

/// The white furnace of the split sum: with L = 1 and f0 = f90 = 1, LD = 1 and the split sum's
/// specular is DFG1 + DFG2 at (⟨n·v⟩, r). The MIS truth `specular_radiance` of the white
/// environment is the same integral by an independent estimator (GGX visible normals and
/// environment sampling, at random directions): they agree within 4 standard errors plus the
/// table's own error `table_error`. (The truth's ⟨n·v⟩ guard, + 1e-5, moves V by at most
/// 1e-5 / ⟨n·v⟩ relative, ≤ 1e-4 here, below one standard error.)
#[test]
fn the_split_sum_passes_the_white_furnace() {
    let t = table();
    let env = load("white", 16).unwrap().cube;
    let sampler = EnvironmentSampler::new(&env);
    let n = [0.0, 0.0, 1.0];
    let mut worst = 0.0f64;
    for (i, j) in [
        (3, 6),
        (10, 28),
        (16, 12),
        (24, 20),
        (30, 31),
        (6, 3),
        (2, 16),
    ] {
        let (NoV, r) = DfgTable::texel_point(DFG_SIZE, DfgAxis::Roughness, i, j);
        let (NoV, r) = (NoV as f32 as f64, r as f32 as f64);
        let k = j * DFG_SIZE + i;
        let split = t.texels[k][0] as f64 + t.texels[k][1] as f64;
        let v = [(1.0 - NoV * NoV).sqrt(), 0.0, NoV];
        let truth = specular_radiance(
            &env,
            &sampler,
            n,
            v,
            [1.0; 3],
            1.0,
            r,
            1 << 15,
            7 + k as u64,
        );
        let table = table_error(i, j, &[0, 1]);
        for c in 0..3 {
            let tol = 4.0 * truth.std_error[c] + table;
            let e = (split - truth.value[c]).abs();
            worst = worst.max(e / tol);
            assert!(
                e <= tol,
                "(NoV {NoV}, r {r}) channel {c}: split sum {split} against MIS {} ± {} (tolerance {tol})",
                truth.value[c],
                truth.std_error[c]
            );
        }
        eprintln!("furnace NoV {NoV:.3} r {r:.3}: split {split:.5} MIS {:.5} ± {:.1e}, table error {table:.1e}", truth.value[0], truth.std_error[0]);
    }
    eprintln!("white furnace: worst error / tolerance {worst:.3}");
}

/// The run-time split sum on the GPU at its hard cases: r = 0 and 1, ⟨n·v⟩ = 0 (and just
/// below, as a normal map gives), the constant map and the sun of 1e5, each normal at a face
/// centre, a seam or a cube corner. Every GPU value is finite and inside the envelope of the WGSL
/// (interpreted with the adapter's filtering precision), every envelope is determinate, and on
/// the white furnace with f0 = f90 = 1 the envelope holds the table's albedo DFG1 + DFG2 at
/// (max(⟨n·v⟩, 0), r), LD being 1 (Karis 2013: the split sum's first factor of a constant
/// environment is that constant); the diffuse radiance likewise holds the table's Burley albedo
/// times E/π = 1 from the white map's SH (c0 = √(4π), `sh9_of_a_constant_environment_gives_pi_l`).
#[test]
fn the_run_time_split_sum_is_finite_and_inside_its_envelope_at_the_hard_cases() {
    use harness::check::interpret_with;
    use harness::gpu::texture::Bound;
    use harness::gpu::wrapper::compile_wrapper;
    use wgsl_cpu::interp::Resources;
    let gpu = common::gpu();
    let p = common::shipped();
    let table = table().texture();
    let plane = gpu.upload_plane(&table).unwrap();
    let normals: Vec<[f64; 3]> = vec![
        [0.0, 0.0, 1.0],
        [0.0, -1.0, 0.0],
        normalize([1.0, 1.0, 0.0]),
        normalize([-1.0, 1.0, 1.0]),
        normalize([0.3, -0.2, -0.9]),
    ];
    let mut cases: Vec<(Vec<f32>, f64, f64)> = Vec::new(); // arguments, clamped ⟨n·v⟩, r
    for n in &normals {
        let (t, _) = harness::cases::frame(*n);
        for NoV in [0.0, -1e-3, 1e-4, 0.5, 1.0] {
            let s = (1.0f64 - NoV * NoV).sqrt();
            let v: Vec<f32> = (0..3).map(|k| (NoV * n[k] + s * t[k]) as f32).collect();
            for r in [0.0f32, 0.045, 0.5, 1.0] {
                let nf: Vec<f32> = n.iter().map(|&x| x as f32).collect();
                let NoV32 = (0..3).map(|k| nf[k] as f64 * v[k] as f64).sum::<f64>();
                cases.push(([&nf[..], &v[..]].concat(), NoV32.max(0.0), r as f64));
            }
        }
    }
    let count = cases.len();
    for env_name in ["white", "sun"] {
        let env = load(env_name, 16).unwrap().cube;
        let cube = gpu.upload_cube(&env).unwrap();
        let bound = Bound {
            cubes: vec![&cube.view],
            planes: vec![&plane.view],
            sampler: Some(&cube.sampler),
        };
        let res = Resources {
            cubes: vec![&env],
            planes: vec![&table],
            filter_precision: filter_precision(),
        };
        let sh = project_sh9(&env);
        for kernel in [
            "ibl_specular_radiance",
            "ibl_specular_radiance_mirror",
            "ibl_diffuse_radiance",
        ] {
            let diffuse = kernel == "ibl_diffuse_radiance";
            let args: Vec<f32> = cases
                .iter()
                .flat_map(|(a, _, r)| {
                    let r = *r as f32;
                    if diffuse {
                        let c: Vec<f32> = sh.iter().flatten().map(|&x| x as f32).collect();
                        [&a[..], &[r], &c[..]].concat()
                    } else {
                        [&a[..], &[1.0, 1.0, 1.0, 1.0, r]].concat()
                    }
                })
                .collect();
            let r = p.reflect(kernel).unwrap();
            let (k, _) = compile_wrapper(p, &r, kernel, gpu).unwrap();
            let out = gpu.run_with(&k, &args, count, &bound);
            let e = interpret_with::<Envelope>(p, &r, &args, count, Some(&res)).unwrap();
            for (i, (a, NoV, rough)) in cases.iter().enumerate() {
                let albedo = cpu_ref::ibl::dfg_lookup(&table, *NoV, *rough);
                for c in 0..3 {
                    let (g, env_c) = (out[i * 3 + c] as f64, e[i * 3 + c]);
                    let at = format!("{kernel} on {env_name}, n·v {NoV}, r {rough}, args {a:?}");
                    assert!(g.is_finite(), "{at}: GPU {g}");
                    assert!(
                        env_c.lo.is_finite() && env_c.hi.is_finite(),
                        "{at}: indeterminate"
                    );
                    assert!(
                        env_c.lo <= g && g <= env_c.hi,
                        "{at}: GPU {g} outside {env_c:?}"
                    );
                    if env_name == "white" {
                        let want = if diffuse {
                            albedo[2]
                        } else {
                            albedo[0] + albedo[1]
                        };
                        // `want` is the f64 bilinear fetch: four products and three sums of
                        // texels ≤ 1.01 with weights ≤ 1, each rounded by at most 2⁻⁵³ of a value
                        // ≤ 1.01 (and DFG1 + DFG2 one more sum): under 16 · 2⁻⁵³ in all.
                        let slack = 16.0 * 2f64.powi(-53);
                        assert!(
                            env_c.lo - slack <= want && want <= env_c.hi + slack,
                            "{at}: the furnace's table albedo {want} outside {env_c:?}"
                        );
                    }
                }
            }
        }
    }
}

// ---------------------------------------------------------------------------------------------
// 6. Spherical harmonics

fn irradiance(c: &[[f64; 3]; 9], n: [f64; 3]) -> [f64; 3] {
    let v = |k: usize| Vec3::new(c[k][0], c[k][1], c[k][2]);
    irradiance_sh9(
        Vec3::new(n[0], n[1], n[2]),
        v(0),
        v(1),
        v(2),
        v(3),
        v(4),
        v(5),
        v(6),
        v(7),
        v(8),
    )
    .to_array()
}

/// (a) A constant environment L has E(n) = π L for every n. The projection's texel solid angles
/// telescope to exactly 4π (each is a signed sum of four corner terms that cancel between
/// neighbours), and by the cube's symmetry the sums of x, y, z, xy, yz, xz, x² − y² and
/// 3z² − 1 = 2z² − x² − y² (unit centres) vanish term by term in pairs, so only f64 rounding
/// remains: 6w² terms, each with its solid angle's rounding (four atan2 of at most π/2 at
/// 2ε each) and a few products, ≤ 16 · 6w² ε relative.
#[test]
fn sh9_of_a_constant_environment_gives_pi_l() {
    let w = 16;
    let l = 0.75;
    let cube = Cubemap::from_function(w, 2, |_| [l; 3]);
    let c = project_sh9(&cube);
    let bound = 16.0 * (6 * w * w) as f64 * f64::EPSILON * PI * l;
    let mut rng = Rng::new(11);
    let mut worst = 0.0f64;
    for _ in 0..50 {
        let n = random_direction(&mut rng);
        let e = irradiance(&c, n);
        for ec in e {
            worst = worst.max((ec - PI * l).abs() / bound);
            assert!(
                (ec - PI * l).abs() <= bound,
                "n {n:?}: E = {ec} against π L = {} (bound {bound})",
                PI * l
            );
        }
    }
    eprintln!("SH9 constant: worst |E − π L| / bound = {worst:.3e} (bound {bound:.1e})");
}

/// L(d) = 1 + 0.5 y + 0.3 (3y² − 1) + 0.2 x z, non-negative (≥ 0.6 + 0.5 y + y² ≥ 0.54, since
/// x z ≥ −(1 − y²)/2).
fn band_limited(d: [f64; 3]) -> f64 {
    1.0 + 0.5 * d[1] + 0.3 * (3.0 * d[1] * d[1] - 1.0) + 0.2 * d[0] * d[2]
}

/// Its irradiance by Funk–Hecke: each band's part is scaled by the clamped cosine's band
/// factor, π, 2π/3, π/4 (Ramamoorthi & Hanrahan 2001, eq. 8); 1 is band 0, y band 1,
/// 3y² − 1 and x z band 2.
fn band_limited_irradiance(n: [f64; 3]) -> f64 {
    PI + 2.0 * PI / 3.0 * 0.5 * n[1]
        + PI / 4.0 * (0.3 * (3.0 * n[1] * n[1] - 1.0) + 0.2 * n[0] * n[2])
}

/// (b) A band-limited environment's irradiance is exact in nine coefficients: E(n) from
/// `project_sh9` + `irradiance_sh9` equals the closed form within the error of the projection's
/// texel-centre quadrature (and the box filter of `from_function`), both O(1/w²): estimated by
/// halving the face width, |E_w − E_{w/2}| (for an O(h²) error that is three times E_w's own).
/// The closed form itself is checked first against a direct quadrature of ∫ L ⟨n·l⟩⁺ dl.
#[test]
fn sh9_irradiance_of_a_band_limited_environment_is_exact() {
    let mut rng = Rng::new(5);
    let normals: Vec<[f64; 3]> = (0..20).map(|_| random_direction(&mut rng)).collect();
    // The hand-derived closed form against Gauss–Legendre over the hemisphere around n (a
    // polynomial integrand: the rule is exact up to rounding at this order).
    for &n in normals.iter().take(4) {
        let nv = Vec3::new(n[0], n[1], n[2]);
        let t1 = cpu_ref::sampling::orthonormal_tangent(nv);
        let t2 = wgsl_cpu::vec3::cross(nv, t1);
        let q = cpu_ref::truth::quadrature::integrate_unit_square(24, |mu, w| {
            let (s, phi) = ((1.0 - mu * mu).sqrt(), 2.0 * PI * w);
            let l = (t1.scale(s * phi.cos()) + t2.scale(s * phi.sin()) + nv.scale(mu)).to_array();
            2.0 * PI * band_limited(l) * mu
        });
        let exact = band_limited_irradiance(n);
        assert!(
            (q.value - exact).abs() <= 1e-9 + q.error,
            "closed form {exact} against quadrature {} ± {}",
            q.value,
            q.error
        );
    }
    let project = |w: usize| project_sh9(&Cubemap::from_function(w, 4, |d| [band_limited(d); 3]));
    let (fine, coarse) = (project(32), project(16));
    let mut worst = 0.0f64;
    for &n in &normals {
        let exact = band_limited_irradiance(n);
        let (ef, ec) = (irradiance(&fine, n)[0], irradiance(&coarse, n)[0]);
        // the f32 texels' rounding, u relative to L ≤ 2.5 over the sphere, besides
        let tol = (ef - ec).abs() + 4.0 * PI * 2.5 * U;
        worst = worst.max((ef - exact).abs() / tol);
        assert!(
            (ef - exact).abs() <= tol,
            "n {n:?}: E = {ef} against the closed form {exact} (tolerance {tol}, coarse {ec})"
        );
    }
    eprintln!("SH9 band-limited: worst error / tolerance {worst:.3}");
}

// ---------------------------------------------------------------------------------------------
// 7. Environments

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("pbrcheck-ibl-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

fn expect_error(path: &Path, what: &str) {
    let spec = path.to_str().unwrap();
    match load(spec, 8) {
        Ok(_) => panic!("{spec} loaded"),
        Err(e) => {
            let message = e.to_string();
            assert!(message.contains(spec), "{message:?} does not name {spec}");
            assert!(message.contains(what), "{message:?} does not say {what:?}");
        }
    }
}

/// Bad files are errors that name the file and the problem; a negative texel is a warning.
#[test]
fn bad_environment_files_are_errors_naming_file_and_problem() {
    let missing = scratch("no-such-file.hdr");
    let _ = std::fs::remove_file(&missing);
    expect_error(&missing, "No such file");
    let empty = scratch("empty.pfm");
    std::fs::write(&empty, b"").unwrap();
    expect_error(&empty, "empty");
    let magic = scratch("magic.pfm");
    std::fs::write(&magic, b"P6\n2 1\n255\nabcdef").unwrap();
    expect_error(&magic, "unknown format");
    let square = scratch("square.pfm");
    let image = Image {
        width: 3,
        height: 3,
        rgb: vec![[1.0; 3]; 9],
    };
    images::write_pfm(&square, &image).unwrap();
    expect_error(&square, "neither");

    let negative = scratch("negative.pfm");
    let mut rgb = vec![[0.5f32; 3]; 8 * 4];
    rgb[5] = [0.5, -2.0, 0.5];
    images::write_pfm(
        &negative,
        &Image {
            width: 8,
            height: 4,
            rgb,
        },
    )
    .unwrap();
    let env = load(negative.to_str().unwrap(), 4).expect("a negative texel is not an error");
    assert_eq!(env.warnings.len(), 1, "{:?}", env.warnings);
    assert!(env.warnings[0].contains("negative"), "{:?}", env.warnings);
    assert!(
        env.warnings[0].contains(negative.to_str().unwrap()),
        "{:?}",
        env.warnings
    );
    let level = &env.cube.levels[0];
    assert!(level.faces.iter().flatten().flatten().all(|c| *c >= 0.0));
}

/// A smooth test function of direction, different in every channel: each channel 1-Lipschitz
/// in the direction (|Δf| ≤ |Δd| ≤ the arc between them).
fn paint(d: [f64; 3]) -> [f32; 3] {
    [2.0 + d[0], 2.0 + d[1], 2.0 + d[2]].map(|x| x as f32)
}

/// The texel of level 0 that holds direction d.
fn texel_at(level: &Level, d: [f64; 3]) -> [f32; 3] {
    let (face, s, t) = face_coordinates(d);
    let w = level.width;
    let index = |x: f64| ((x * w as f64).floor() as usize).min(w - 1);
    level.faces[face][index(t) * w + index(s)]
}

/// 20 random directions on each face (so that every face, and its orientation, is seen).
fn face_directions(rng: &mut Rng) -> Vec<[f64; 3]> {
    (0..6 * 20)
        .map(|k| normalize(face_direction(k / 20, rng.uniform(), rng.uniform())))
        .collect()
}

/// A point in a cube texel is within half its diagonal of the centre in the face plane, and the
/// gnomonic map to the sphere shrinks distances (its derivative is at most 1, at the face's
/// centre), so within √2/w of arc; any two points of a texel within 2√2/w.
fn texel_diameter(w: usize) -> f64 {
    2.0 * 2f64.sqrt() / w as f64
}

/// A vertical cross (Debevec's probes) painted from its layout as documented: the middle row
/// looks along −z with +y up (−x to its left, +x to its right), +y above it, −y below, and +z
/// below that, continuing the column (so upside down). Loaded at its own face width, each cube
/// texel is the cross texel under it; in 20 random directions on each face (a face's
/// orientation is what can go wrong) the cube matches the painted function within its
/// variation over one texel.
#[test]
fn a_vertical_cross_round_trips() {
    let f = 16;
    // (column, row) → (centre, right, down): derived from the layout above, not copied.
    type Face = ((usize, usize), [f64; 3], [f64; 3], [f64; 3]);
    let faces: [Face; 6] = [
        ((1, 1), [0.0, 0.0, -1.0], [1.0, 0.0, 0.0], [0.0, -1.0, 0.0]),
        ((0, 1), [-1.0, 0.0, 0.0], [0.0, 0.0, -1.0], [0.0, -1.0, 0.0]),
        ((2, 1), [1.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, -1.0, 0.0]),
        ((1, 0), [0.0, 1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, -1.0]),
        ((1, 2), [0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]),
        ((1, 3), [0.0, 0.0, 1.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]),
    ];
    let (width, height) = (3 * f, 4 * f);
    let mut rgb = vec![[0.0f32; 3]; width * height];
    for ((col, row), centre, right, down) in faces {
        for y in 0..f {
            for x in 0..f {
                let a = 2.0 * (x as f64 + 0.5) / f as f64 - 1.0;
                let b = 2.0 * (y as f64 + 0.5) / f as f64 - 1.0;
                let d = [0, 1, 2].map(|k| centre[k] + a * right[k] + b * down[k]);
                rgb[(row * f + y) * width + col * f + x] = paint(normalize(d));
            }
        }
    }
    let path = scratch("cross.pfm");
    images::write_pfm(&path, &Image { width, height, rgb }).unwrap();
    let env = load(path.to_str().unwrap(), 0).unwrap();
    assert_eq!(env.cube.face_width(), f);
    // the texel's value is the painted function at its centre (f32-rounded), d within √2/f
    // of that centre
    let tol = 0.5 * texel_diameter(f) + 4.0 * 3.0 * U;
    assert_painted(&env.cube.levels[0], tol, Rng::new(3));
}

/// An equirectangular map painted through `equirect_direction` round-trips the same way. A
/// cube texel is the mean of bilinear lookups over it: each lookup a convex blend of four map
/// samples, each within one map cell's diagonal (2π/W in longitude at most, π/H in latitude)
/// of the point, and the point within a cube texel's diameter of d.
#[test]
fn an_equirectangular_map_round_trips() {
    let (width, height, w) = (256, 128, 32);
    let rgb = (0..width * height)
        .map(|k| {
            let (x, y) = (k % width, k / width);
            paint(equirect_direction(
                (x as f64 + 0.5) / width as f64,
                (y as f64 + 0.5) / height as f64,
            ))
        })
        .collect();
    let path = scratch("equirect.pfm");
    images::write_pfm(&path, &Image { width, height, rgb }).unwrap();
    let env = load(path.to_str().unwrap(), w).unwrap();
    let cell = ((2.0 * PI / width as f64).powi(2) + (PI / height as f64).powi(2)).sqrt();
    let tol = texel_diameter(w) + cell + 4.0 * 3.0 * U;
    assert_painted(&env.cube.levels[0], tol, Rng::new(4));
}

/// The cube's texels under random directions on every face are the painted function there,
/// within `tol`.
fn assert_painted(level: &Level, tol: f64, mut rng: Rng) {
    for d in face_directions(&mut rng) {
        let got = texel_at(level, d);
        let want = paint(d);
        for c in 0..3 {
            assert!(
                (got[c] - want[c]).abs() as f64 <= tol,
                "direction {d:?}: cube {got:?} against the painted {want:?} (tolerance {tol})"
            );
        }
    }
}

// ---------------------------------------------------------------------------------------------
// 8. The bake cache

/// A second call with the same hash returns the stored values without computing; a different
/// hash computes. The cache directory is this process's own (PBRCHECK_CACHE, set once here; no
/// other test of this file reads it).
#[test]
fn cached_bakes_are_not_recomputed() {
    let dir = scratch("cache");
    std::env::set_var("PBRCHECK_CACHE", &dir);
    let _ = std::fs::remove_dir_all(&dir);
    let key = |s: &str| {
        let mut h = Hash::new("ibl-test");
        h.bytes(s.as_bytes());
        h
    };
    let values = vec![1.5f32, -0.0, f32::MIN_POSITIVE, 3.25e7];
    let mut calls = 0;
    let (first, hit) = cached("test", &key("a"), 4, || {
        calls += 1;
        Ok(values.clone())
    })
    .unwrap();
    assert!(!hit);
    assert_eq!(calls, 1);
    let (second, hit) = cached("test", &key("a"), 4, || {
        calls += 1;
        Ok(vec![9.0; 4])
    })
    .unwrap();
    assert!(hit, "the second call missed the cache");
    assert_eq!(calls, 1, "the second call computed");
    let bits = |v: &[f32]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    assert_eq!(bits(&first), bits(&values));
    assert_eq!(bits(&second), bits(&values));
    let (other, hit) = cached("test", &key("b"), 1, || {
        calls += 1;
        Ok(vec![2.0])
    })
    .unwrap();
    assert!(!hit);
    assert_eq!(calls, 2, "a different hash did not compute");
    assert_eq!(other, vec![2.0]);
}

// ---------------------------------------------------------------------------------------------
// The SH projection on the GPU

/// Each face's share of the GPU's projection lies within `check_sh9`'s derived bound of the
/// twin, on the furnace, the sun and a real map; a projection whose solid angle forgets the
/// foreshortening (dω ∝ 1/|d|² instead of 1/|d|³) falls outside.
#[test]
fn the_sh9_projection_on_the_gpu_is_within_its_bound_of_the_twin() {
    let gpu = common::gpu();
    let program = Program::compile(Source::shipped()).unwrap();
    for name in ["white", "sun", "courtyard"] {
        let env = load(name, 16).unwrap();
        let c = harness::bake::check_sh9(gpu, &program, name, &env.cube).unwrap();
        assert!(c.pass(), "{name}: {c:?}");
        let wrong = mutated(
            "ibl_bake.wgsl",
            &[(
                "texel_area * inverseSqrt(sqr_length) / sqr_length",
                "texel_area / sqr_length",
            )],
        );
        let c = harness::bake::check_sh9(gpu, &wrong, name, &env.cube).unwrap();
        assert!(!c.pass(), "{name}: the mutant passed: {c:?}");
    }
}

/// The midpoint rule of `sh9_projection` converges to `project_sh9`'s exact solid angles as
/// O(w⁻²): doubling the face width quarters the difference (a smooth integrand: the error of
/// the midpoint rule is h²/24 times the second derivative, per texel, Σ over texels), so the
/// ratio of the differences at w = 16 and 32 lies between 3 and 5.
#[test]
fn the_sh9_midpoint_rule_converges_as_the_square_of_the_texel() {
    let sky = |d: [f64; 3]| {
        let l = 1.0 + 0.5 * d[1] + 0.3 * d[0] * d[2] + 0.2 * (3.0 * d[2] * d[2] - 1.0);
        [l, 0.5 * l, 0.25 * l]
    };
    let difference = |w: usize| {
        let cube = Cubemap::from_function(w, 8, sky);
        let exact = project_sh9(&cube);
        (0..9)
            .map(|k| {
                let mid: f64 = (0..6)
                    .map(|f| cpu_ref::ibl_bake::sh9_projection(&cube, f, k)[0])
                    .sum();
                (mid - exact[k][0]).abs()
            })
            .fold(0.0, f64::max)
    };
    let (d16, d32) = (difference(16), difference(32));
    assert!(
        d32 > 0.0 && (3.0..5.0).contains(&(d16 / d32)),
        "{d16:e} {d32:e}"
    );
}

/// The skybox shows each face where the camera looks: on a cube whose six faces are constant,
/// distinct colours, a camera looking along each axis sees that axis's face (Vulkan's order
/// +x, −x, +y, −y, +z, −z) at the image centre, and at a face centre the trilinear fetch of a
/// constant face is that constant exactly (its weights sum to 1 in f32 over equal texels, and the
/// far-away seams are not reached). Looking toward −z, the image's right edge shows +x and its
/// top +y: the picture is not mirrored.
#[test]
fn the_skybox_shows_each_face_where_the_camera_looks() {
    use harness::bake::skybox::{draw_skybox, Camera};
    let w = 8;
    let colour = |f: usize| [f as f32 + 1.0, 10.0 * (f as f32 + 1.0), 0.5];
    let level = Level {
        width: w,
        faces: std::array::from_fn(|f| vec![colour(f); w * w]),
    };
    let cube = Cubemap::with_mips(level);
    let axes: [[f64; 3]; 6] = [
        [1.0, 0.0, 0.0],
        [-1.0, 0.0, 0.0],
        [0.0, 1.0, 0.0],
        [0.0, -1.0, 0.0],
        [0.0, 0.0, 1.0],
        [0.0, 0.0, -1.0],
    ];
    let (iw, ih) = (9, 9);
    for (f, axis) in axes.iter().enumerate() {
        let up = if axis[1] != 0.0 {
            [0.0, 0.0, 1.0]
        } else {
            [0.0, 1.0, 0.0]
        };
        let camera = Camera {
            forward: *axis,
            up,
            fov_y: 0.5,
        };
        let img = draw_skybox(common::gpu(), common::shipped(), &cube, &camera, (iw, ih)).unwrap();
        assert_eq!(img[4 * iw + 4], colour(f), "looking along {axis:?}");
    }
    // The default camera, wide: right edge +x (face 0), left −x (1), top +y (2), bottom −y (3).
    let wide = Camera {
        fov_y: 2.8,
        ..Camera::DEFAULT
    };
    let img = draw_skybox(common::gpu(), common::shipped(), &cube, &wide, (iw, ih)).unwrap();
    assert_eq!(img[4 * iw + 8], colour(0), "right");
    assert_eq!(img[4 * iw], colour(1), "left");
    assert_eq!(img[4], colour(2), "top");
    assert_eq!(img[8 * iw + 4], colour(3), "bottom");
    assert_eq!(img[4 * iw + 4], colour(5), "centre");
}

/// The table's last row is r = 1 and its last column ⟨n·v⟩ = 1: a lookup there reads those texels
/// alone, unblended with the row or column before (with texels at (i + ½)/size, a lookup at r = 1
/// read r = 1 − 1/(2 size), 3–5e-3 off in DFG1 + DFG2). That they hold the integrals there is
/// `the_dfg_table_agrees_with_the_albedo_quadratures`, whose texels include the last row and
/// column; what the edges cost is `pbrcheck bench ibl`'s edge table (docs/FINDINGS.md).
#[test]
fn the_dfg_lookup_reads_the_last_row_at_r_one_and_the_last_column_at_normal_view() {
    let t = table();
    let last = DFG_SIZE - 1;
    let texel = |i: usize, j: usize| t.texels[j * DFG_SIZE + i].map(f64::from);
    for k in 0..DFG_SIZE {
        let (NoV, r) = DfgTable::texel_point(DFG_SIZE, DfgAxis::Roughness, k, k);
        assert_eq!(t.lookup(NoV, 1.0), texel(k, last), "r = 1, ⟨n·v⟩ = {NoV}");
        assert_eq!(t.lookup(1.0, r), texel(last, k), "⟨n·v⟩ = 1, r = {r}");
    }
    assert_eq!(t.lookup(1.0, 1.0), texel(last, last));
}

/// A PNG's width and height, from its IHDR chunk (bytes 16 to 24, big-endian).
fn png_size(path: &Path) -> (u32, u32) {
    let b = std::fs::read(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    assert_eq!(&b[..8], b"\x89PNG\r\n\x1a\n", "{}", path.display());
    let be = |i: usize| u32::from_be_bytes([b[i], b[i + 1], b[i + 2], b[i + 3]]);
    (be(16), be(20))
}

#[test]
fn the_report_pictures_each_prefiltered_level_beside_its_error_over_the_bound() {
    let gpu = common::gpu();
    let env = load("courtyard", 16).unwrap();
    let check = |program: &Program| {
        harness::bake::check_prefilter(gpu, program, "courtyard", &env.cube, 3, 16).unwrap()
    };
    let good = check(&Program::compile(Source::shipped()).unwrap());
    // a prefilter half again too bright: outside the bound where the level has light
    let bright = check(&mutated(
        "ibl_bake.wgsl",
        &[(
            "return radiance / weight;",
            "return 1.5 * radiance / weight;",
        )],
    ));
    for (bakes, name) in [(&good, "good"), (&bright, "bright")] {
        let dir = std::env::temp_dir().join(format!(
            "pbrcheck-bake-report-{name}-{}",
            std::process::id()
        ));
        let extras = harness::report::Extras {
            shader_flags: "",
            bakes,
            lights: None,
            ibl: None,
            scenes: &[],
        };
        harness::report::write_check_report(&dir, &[], &gpu.report(), "test", 0, &extras, &|_| {
            Ok(())
        })
        .unwrap();
        let index = std::fs::read_to_string(dir.join("index.html")).unwrap();
        for b in bakes.iter() {
            let image = b.image.as_ref().expect("a level is pictured");
            let stem = harness::report::bake_file_stem(b);
            assert!(index.contains(&format!("src=\"{stem}.png\"")), "{stem}");
            for file in [format!("{stem}.png"), format!("{stem}-ratio.png")] {
                assert_eq!(
                    png_size(&dir.join(&file)),
                    (image.width as u32, image.height as u32),
                    "{file}"
                );
            }
            // the ratio picture is red exactly where a texel has a channel outside its bound
            let red = image.ratio.iter().filter(|&&r| r > 1.0).count();
            assert_eq!(red > 0, !b.pass(), "{name} {}: {red} red texels", b.part);
        }
        std::fs::remove_dir_all(&dir).unwrap();
    }
    assert!(good.iter().all(|b| b.pass()));
    assert!(bright.iter().all(|b| !b.pass()));
}
