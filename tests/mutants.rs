//! The checks bite: deliberately wrong shader variants, made by editing the shipped source (so
//! they can never drift from it), run through the same pipeline, and each one fails.

mod common;

use harness::cases::{batch, catalog, sample};
use harness::check::KernelStats;
use harness::check::{check_cases, prepare, run_batch};
use harness::kernel::find;
use harness::shader::mutated_library;
use proptest::test_runner::{Config, TestError, TestRunner};

/// Run `kernel` of the mutated library on the catalog and random cases; return its statistics.
fn run_mutant(file: &str, from: &str, to: &str, kernel: &str) -> KernelStats {
    let program = mutated_library(file, from, to).unwrap();
    let mut cases = catalog();
    cases.extend(sample(20_000, 3));
    check_cases(find(kernel).unwrap(), &program, common::gpu(), &cases).unwrap()
}

fn assert_incorrect(s: &KernelStats, what: &str) {
    assert!(
        s.correctness < s.judged(),
        "{what}: every case still passes correctness"
    );
    assert!(!s.pass());
}

#[test]
fn a_missing_one_over_pi_fails() {
    let s = run_mutant(
        "brdf.wgsl",
        "return a2 / (PI * f * f);",
        "return a2 / (f * f);",
        "D_GGX",
    );
    assert_incorrect(&s, "D_GGX without 1/π");
    // Conformance still holds: the GPU runs the wrong shader faithfully. Only correctness sees it.
    assert_eq!(s.conformance, s.judged());
}

#[test]
fn alpha_where_perceptual_roughness_belongs_fails() {
    // The original report's trap: the diffuse term given α instead of r.
    let s = run_mutant(
        "brdf.wgsl",
        "let Fd = diffuse_color * Fd_Burley(NoV, NoL, LoH, r);",
        "let Fd = diffuse_color * Fd_Burley(NoV, NoL, LoH, a);",
        "brdf_standard",
    );
    assert_incorrect(&s, "Fd_Burley given α");
}

#[test]
fn a_separable_smith_g_instead_of_the_height_correlated_one_fails() {
    let s = run_mutant(
        "brdf.wgsl",
        "    return 0.5 / (GGXV + GGXL);\n}\n\n// Hammon",
        "    return 1.0 / ((NoV + sqrt((-NoV * a2 + NoV) * NoV + a2)) * (NoL + sqrt((-NoL * a2 + NoL) * NoL + a2)));\n}\n\n// Hammon",
        "V_SmithGGXCorrelated",
    );
    assert_incorrect(&s, "separable G");
}

#[test]
fn a_wrong_constant_fails() {
    let s = run_mutant(
        "brdf.wgsl",
        "return 0.16 * reflectance * reflectance;",
        "return 0.18 * reflectance * reflectance;",
        "f0_from_reflectance",
    );
    assert_incorrect(&s, "0.18 for 0.16");
}

#[test]
fn a_wrong_angle_fails() {
    let s = run_mutant(
        "brdf.wgsl",
        "let F = F_Schlick(f0, f90, LoH);",
        "let F = F_Schlick(f0, f90, NoH);",
        "brdf_standard",
    );
    assert_incorrect(&s, "Fresnel of ⟨n·h⟩");
}

#[test]
fn a_literal_is_judged_by_the_real_it_stands_for() {
    // 1/π spelled with fewer digits but rounding to the same f32 is still correct ...
    let s = run_mutant(
        "common.wgsl",
        "const INV_PI: f32 = 0.318309886183791;",
        "const INV_PI: f32 = 0.31830988;",
        "Fd_Lambert",
    );
    assert!(s.pass());
    // ... while one that rounds to the next f32 (one ULP off) is a wrong constant.
    let s = run_mutant(
        "common.wgsl",
        "const INV_PI: f32 = 0.318309886183791;",
        "const INV_PI: f32 = 0.31830989;",
        "Fd_Lambert",
    );
    assert_incorrect(&s, "1/π one f32 ULP off");
}

#[test]
fn shrinking_ends_at_one_failing_parameter_set() {
    let program = mutated_library(
        "brdf.wgsl",
        "return a2 / (PI * f * f);",
        "return a2 / (f * f);",
    )
    .unwrap();
    let gpu = common::gpu();
    let p = prepare(find("D_GGX").unwrap(), &program, gpu).unwrap();
    let mut runner = TestRunner::new(Config {
        cases: 4,
        max_shrink_iters: 1_000_000,
        failure_persistence: None,
        ..Config::default()
    });
    let r = runner.run(&batch(256), |cases| {
        let mut stats = KernelStats::default();
        run_batch(&p, &program, gpu, &cases, &mut stats).unwrap();
        proptest::prop_assert!(stats.worst.map(|w| w.verdict.pass()).unwrap_or(true));
        Ok(())
    });
    match r {
        Err(TestError::Fail(_, minimal)) => {
            let inside = harness::check::arguments(&p.kernel, &minimal).kept;
            assert_eq!(inside.len(), 1, "shrunk to {} sets", inside.len());
        }
        other => panic!("the mutant should fail: {other:?}"),
    }
}

#[test]
fn the_dfg_table_read_with_its_axes_swapped_fails() {
    let s = run_mutant(
        "ibl.wgsl",
        "clamp(c - half_texel, half_texel, 1.0 - half_texel)",
        "clamp(c.yx - half_texel, half_texel, 1.0 - half_texel)",
        "dfg_lookup",
    );
    assert_incorrect(&s, "DFG read at (r, ⟨n·v⟩)");
}

#[test]
fn the_dfg_table_read_without_its_clamp_fails() {
    // The clamp keeps the lookup independent of the sampler's addressing. The mutant wraps the
    // coordinates as a repeating sampler would: ⟨n·v⟩ = −0.1 then reads near the far edge.
    let s = run_mutant(
        "ibl.wgsl",
        "clamp(c - half_texel, half_texel, 1.0 - half_texel)",
        "fract(c - half_texel)",
        "dfg_lookup",
    );
    assert_incorrect(&s, "DFG read without the clamp");
}

#[test]
fn the_dfg_table_read_as_if_its_texels_were_at_their_centres_fails() {
    // The table's texel k holds (k + 1)/size: a lookup without the half-texel shift reads
    // (k + ½)/size there, as the old layout did, half a texel off everywhere.
    let s = run_mutant(
        "ibl.wgsl",
        "clamp(c - half_texel, half_texel, 1.0 - half_texel)",
        "clamp(c, half_texel, 1.0 - half_texel)",
        "dfg_lookup",
    );
    assert_incorrect(&s, "DFG read at texel centres");
}

#[test]
fn the_dfg_table_read_linear_in_n_dot_v_fails() {
    // Its ⟨n·v⟩ axis is spaced in √⟨n·v⟩: read linearly, every column but the last is misread.
    let s = run_mutant(
        "ibl.wgsl",
        "let c = vec2<f32>(sqrt(max(NoV, 0.0)), perceptual_roughness);",
        "let c = vec2<f32>(max(NoV, 0.0), perceptual_roughness);",
        "dfg_lookup",
    );
    assert_incorrect(&s, "DFG read linear in ⟨n·v⟩");
}

#[test]
fn prefiltered_radiance_fetched_in_the_mirror_direction_fails() {
    let s = run_mutant(
        "ibl.wgsl",
        "let ld = textureSampleLevel(prefiltered, ibl_sampler, d, lod).rgb;",
        "let ld = textureSampleLevel(prefiltered, ibl_sampler, mirror, lod).rgb;",
        "ibl_specular_radiance",
    );
    assert_incorrect(&s, "LD without the dominant direction");
}

#[test]
fn prefiltered_radiance_fetched_at_the_lod_of_alpha_fails() {
    let s = run_mutant(
        "ibl.wgsl",
        "prefiltered_lod(perceptual_roughness, f32(textureNumLevels(prefiltered)))",
        "prefiltered_lod(perceptual_roughness * perceptual_roughness, f32(textureNumLevels(prefiltered)))",
        "ibl_specular_radiance_mirror",
    );
    assert_incorrect(&s, "LD at lod α (levels − 1)");
}

#[test]
fn disneys_retro_reflection_at_half_strength_fails() {
    // F_D90 = 0.5 + r ⟨l·h⟩² instead of 0.5 + 2 r ⟨l·h⟩²
    let s = run_mutant(
        "brdf.wgsl",
        "let fd90 = 0.5 + 2.0 * LoH * LoH * perceptual_roughness;",
        "let fd90 = 0.5 + LoH * LoH * perceptual_roughness;",
        "Fd_Disney",
    );
    assert_incorrect(&s, "Fd_Disney with half its retro-reflection");
    assert_eq!(s.conformance, s.judged());
}

#[test]
fn a_charlie_sheen_of_twice_the_power_fails() {
    // sin^{2/a} for sin^{1/a}: the exponent on sin² doubled
    let s = run_mutant(
        "sheen.wgsl",
        "pow(sin2, 0.5 * inv_a)",
        "pow(sin2, inv_a)",
        "D_Charlie",
    );
    assert_incorrect(&s, "D_Charlie with sin^{2/a}");
    assert_eq!(s.conformance, s.judged());
}

#[test]
fn neubelts_visibility_with_the_product_added_fails() {
    let s = run_mutant(
        "sheen.wgsl",
        "(NoL + NoV - NoL * NoV)",
        "(NoL + NoV + NoL * NoV)",
        "V_Neubelt",
    );
    assert_incorrect(&s, "V_Neubelt with + NoL NoV");
}

#[test]
fn kelemens_visibility_of_half_the_denominator_fails() {
    let s = run_mutant(
        "clear_coat.wgsl",
        "0.25 / (LoH * LoH)",
        "0.5 / (LoH * LoH)",
        "V_Kelemen",
    );
    assert_incorrect(&s, "V_Kelemen with 1/(2 LoH²)");
}

#[test]
fn a_coat_of_ten_times_the_reflectance_fails() {
    // f0 = 0.4 for the coat's 0.04 (IoR 1.5), in both the lobe and what it leaves of the base
    for kernel in ["clear_coat_specular", "clear_coat_attenuation"] {
        let s = run_mutant(
            "clear_coat.wgsl",
            "F_Schlick(vec3<f32>(0.04), 1.0, LoH)",
            "F_Schlick(vec3<f32>(0.4), 1.0, LoH)",
            kernel,
        );
        assert_incorrect(&s, kernel);
    }
}

#[test]
fn a_coat_that_attenuates_at_full_strength_fails() {
    let s = run_mutant(
        "clear_coat.wgsl",
        "return 1.0 - F_Schlick(vec3<f32>(0.04), 1.0, LoH).x * clear_coat;",
        "return 1.0 - F_Schlick(vec3<f32>(0.04), 1.0, LoH).x;",
        "clear_coat_attenuation",
    );
    assert_incorrect(&s, "clear_coat_attenuation without its strength");
}

#[test]
fn anisotropic_ggx_with_its_axes_crossed_fails() {
    // each slope divided by the other axis's α: the lobe stretched along b where t is rougher
    let s = run_mutant(
        "anisotropy.wgsl",
        "let x = ab * ToH;\n    let y = at * BoH;",
        "let x = at * ToH;\n    let y = ab * BoH;",
        "D_GGX_Anisotropic",
    );
    assert_incorrect(&s, "D_GGX_Anisotropic with its axes crossed");
    let s = run_mutant(
        "anisotropy.wgsl",
        "vec3<f32>(at * ToV, ab * BoV, NoV)",
        "vec3<f32>(ab * ToV, at * BoV, NoV)",
        "V_SmithGGXCorrelated_Anisotropic",
    );
    assert_incorrect(
        &s,
        "V_SmithGGXCorrelated_Anisotropic with the view's axes crossed",
    );
    assert_eq!(s.conformance, s.judged());
}

#[test]
fn an_f82_correction_that_adds_the_tint_fails() {
    let s = run_mutant(
        "brdf.wgsl",
        "let a = schlick_82 * (1.0 - f82_tint) * (823543.0 / 46656.0);",
        "let a = schlick_82 * (1.0 + f82_tint) * (823543.0 / 46656.0);",
        "F_Schlick_F82",
    );
    assert_incorrect(&s, "F_Schlick_F82 with 1 + tint");
    assert_eq!(s.conformance, s.judged());
}

#[test]
fn an_energy_compensation_without_fresnels_bias_fails() {
    let s = run_mutant(
        "ibl.wgsl",
        "1.0 / (dfg1 + dfg2) - 1.0",
        "1.0 / dfg1 - 1.0",
        "energy_compensation",
    );
    assert_incorrect(&s, "energy_compensation from DFG1 alone");
}

/// Frostbite's listing writes the exponent as exp2(−16α − 1): −15 is a different fit.
#[test]
fn a_specular_occlusion_with_another_exponent_fails() {
    let s = run_mutant(
        "occlusion.wgsl",
        "exp2(-16.0 * a - 1.0)",
        "exp2(-15.0 * a - 1.0)",
        "specular_occlusion",
    );
    assert_incorrect(&s, "specular_occlusion with exp2(−15α − 1)");
}

// ---- the checks measured by their mutants (harness::mutate), on the shipped library and a
// user's shader

/// The mutation score of what `kernel` reaches in `program`, on the catalog and 2·10⁴ random
/// cases.
fn mutation_score(
    program: &harness::shader::Program,
    kernel: &str,
) -> harness::mutate::score::Score {
    let mut cases = catalog();
    cases.extend(sample(20_000, 3));
    harness::mutate::score::score(
        program,
        &[find(kernel).unwrap()],
        common::gpu(),
        &cases,
        &mut |_| {},
    )
    .unwrap()
}

#[test]
fn every_mutant_of_the_shipped_d_ggx_is_killed() {
    // the checks that the mutants above hand-pick, generated: every operator, literal and
    // guard of D_GGX changed, and each change fails a verdict (with correctness always true, or
    // the reference's D_GGX evaluated in place of the shader's, most would survive)
    let program = harness::shader::Program::shipped();
    let s = mutation_score(&program, "D_GGX");
    assert!(s.total >= 10, "{s:?}");
    assert_eq!(s.killed, s.total, "{:#?}", s.outcomes);
    assert_eq!(s.score, 1.0);
}

#[test]
fn a_mutant_in_a_branch_no_case_reaches_survives_where_it_is() {
    // α never exceeds 1, so nothing in the branch can be seen: its mutants survive, named by
    // line and column; the rest of the function's are killed
    let text = "const PI: f32 = 3.14159265358979;\n\
                fn D_GGX(NoH: f32, a: f32) -> f32 {\n    \
                    if (a > 2.0) {\n        return 0.25 * a;\n    }\n    \
                    let a2 = a * a;\n    \
                    let f = (NoH * a2 - NoH) * NoH + 1.0;\n    \
                    return a2 / (PI * f * f);\n}\n";
    let source = harness::shader::Source::one("user.wgsl", text);
    let program = harness::shader::Program::compile(source).unwrap();
    let s = mutation_score(&program, "D_GGX");
    let survivors: Vec<_> = s
        .outcomes
        .iter()
        .filter(|o| matches!(o.status, harness::mutate::score::Status::Survived { .. }))
        .map(|o| {
            (
                o.mutant.at.as_str(),
                o.mutant.from.as_str(),
                o.mutant.with.as_str(),
            )
        })
        .collect();
    assert!(
        survivors.contains(&("user.wgsl:4:16", "0.25", "0.5f")),
        "{survivors:?}"
    );
    assert!(
        survivors.contains(&("user.wgsl:4:21", "*", "/")),
        "{survivors:?}"
    );
    assert!(
        survivors.contains(&("user.wgsl:3:11", ">", ">=")),
        "{survivors:?}"
    );
    for (at, _, _) in &survivors {
        assert!(
            at.starts_with("user.wgsl:3:") || at.starts_with("user.wgsl:4:"),
            "{at}"
        );
    }
    // and each is said to be unreached: no case's GPU result changed
    for o in &s.outcomes {
        if let harness::mutate::score::Status::Survived { changed, why, .. } = &o.status {
            assert_eq!(*changed, 0, "{}: {why}", o.mutant.at);
        }
    }
    assert!(s.killed >= 10 && s.score < 1.0, "{s:?}");
}

#[test]
fn a_mutant_that_leaves_cases_unjudged_is_said_to() {
    // The verdicts' hole of docs/FINDINGS.md ("What the mutants found"): the sphere light's
    // horizon branch with sin θ = √(−1 − cos²θ) makes its 3 397 horizon cases unjudged, and
    // survives; the survivor says so. (When an undefined mathematics fails correctness, this
    // mutant is killed and the test is to be turned round.)
    let program = harness::shader::Program::shipped();
    let s = mutation_score(&program, "sphere_light_illuminance");
    let horizon = s
        .outcomes
        .iter()
        .find(|o| {
            o.mutant.from == "1.0" && o.mutant.with == "(-1.0f)" && o.mutant.at.ends_with(":42:26")
        })
        .expect("the horizon branch's sin θ mutant");
    match &horizon.status {
        harness::mutate::score::Status::Survived { why, changed, .. } => {
            assert!(*changed > 0 && why.contains("more cases unjudged"), "{why}")
        }
        other => panic!("{other:?}"),
    }
}
