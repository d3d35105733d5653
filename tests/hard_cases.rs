//! The hard-case catalog, crossed per kernel, and the formulations that are unstable there.

mod common;

use harness::cases::{catalog, Phys};
use harness::check::check_cases;
use harness::kernel::{find, registry, Domain, Kernel, D_GGX_PLAIN_FLOOR};
use harness::report::failed_verdicts;
use harness::shader::mutated_library;
use std::f64::consts::{FRAC_PI_2, PI};

fn everywhere(mut k: Kernel) -> Kernel {
    k.domain = Domain {
        contains: |_, _| true,
        describe: "everywhere (test)",
    };
    k
}

#[test]
fn every_kernel_passes_every_verdict_on_the_catalog() {
    let (gpu, program) = (common::gpu(), common::shipped());
    let cases = catalog();
    for k in registry() {
        let name = k.name;
        let nowhere = k.domain.describe.starts_with("nowhere");
        let s = check_cases(k, program, gpu, &cases).unwrap();
        assert!(s.cases > 0, "{name}: no catalog case where it is defined");
        assert!(
            s.in_domain > 0 || nowhere,
            "{name}: no catalog case inside its documented domain"
        );
        // In the domain an indeterminate envelope or a NaN fails stability or conformance.
        let w = s.worst.as_ref().unwrap();
        assert!(
            s.pass(),
            "{name}: {} at args {:?}",
            failed_verdicts(&w.verdict),
            w.args
        );
    }
}

/// Non-negative unless the kernel's result is signed (a direction, an SH coefficient).
#[test]
fn results_are_finite_and_non_negative_on_the_catalog() {
    let (gpu, program) = (common::gpu(), common::shipped());
    for k in registry() {
        let name = k.name;
        let p = harness::check::prepare(k, program, gpu).unwrap();
        let a = harness::check::arguments(&p.kernel, &catalog());
        let (si, so) = (p.kernel.in_stride(), p.kernel.out_stride());
        let n = a.args.len().checked_div(si).unwrap_or(1);
        let out = p.run_gpu(gpu, &a.args, n);
        let mut checked = 0;
        for i in 0..n {
            if si != 0 && !a.in_domain[i] {
                continue;
            }
            checked += 1;
            let r = &out[i * so..(i + 1) * so];
            assert!(
                r.iter()
                    .all(|x| x.is_finite() && (p.kernel.signed || *x >= 0.0)),
                "{name}: {r:?} at args {:?}",
                &a.args[i * si..(i + 1) * si]
            );
        }
        assert!(checked > 0 || p.kernel.domain.describe.starts_with("nowhere"));
    }
}

/// Cases at and around the peak of the lobe for one roughness: the mirror direction (n·h = 1) and
/// half vectors tilted by ¼, ½, 1 and 2 lobe widths (α) from it.
fn at_peak(r: f64) -> Vec<Phys> {
    let a = r * r;
    let mut out = Vec::new();
    for t in [0.0, 0.3, 0.9, 1.3] {
        for k in [0.0, 0.25, 0.5, 1.0, 2.0] {
            out.push(Phys {
                perceptual_roughness: r,
                theta_v: t,
                theta_l: (t + 2.0 * k * a).min(FRAC_PI_2),
                phi: PI,
                ..Phys::default()
            });
        }
    }
    out
}

/// The smallest roughness of `rs` (ascending) from which every larger one passes stability.
fn stable_from(kernel: &str, program: &harness::shader::Program, rs: &[f64]) -> Option<f64> {
    let gpu = common::gpu();
    let mut floor = None;
    for &r in rs.iter().rev() {
        let s = check_cases(everywhere(find(kernel).unwrap()), program, gpu, &at_peak(r)).unwrap();
        if s.stability != s.in_domain {
            break;
        }
        floor = Some(r);
    }
    floor
}

fn roughness_grid() -> Vec<f64> {
    // log-spaced from 1e-3 to 1, 8 per decade
    (0..=24)
        .map(|i| 10f64.powf(-3.0 + i as f64 / 8.0))
        .collect()
}

#[test]
fn plain_d_ggx_loses_precision_where_lagrange_does_not() {
    let program = common::shipped();
    let rs = roughness_grid();
    let plain = stable_from("D_GGX", program, &rs).expect("plain D_GGX is stable somewhere");
    let lagrange = stable_from("D_GGX_Lagrange", program, &rs).expect("Lagrange form stable");
    println!("stable from r = {plain:.4} (plain), r = {lagrange:.4} (Lagrange)");
    // The plain form cancels in 1 − n·h² at the peak: it needs a far larger roughness.
    assert!(
        plain > 4.0 * lagrange,
        "plain {plain} vs Lagrange {lagrange}"
    );
    // The documented domain of plain D_GGX starts where it is stable ...
    assert!(
        D_GGX_PLAIN_FLOOR >= plain,
        "D_GGX_PLAIN_FLOOR {D_GGX_PLAIN_FLOOR} < measured {plain}"
    );
    // ... and brdf_standard's floor is one the stable form supports.
    assert!(cpu_ref::brdf::MIN_PERCEPTUAL_ROUGHNESS >= lagrange);
    // At a tiny roughness, plain D_GGX at n·h = 1 divides by a possible 0 (a² − 1 rounds to −1).
    let s = check_cases(
        everywhere(find("D_GGX").unwrap()),
        program,
        common::gpu(),
        &at_peak(1e-3),
    )
    .unwrap();
    assert!(
        s.indeterminate > 0,
        "plain D_GGX at r = 1e-3 should have no bound at the peak"
    );
}

/// Cases where l and v are nearly opposite, both at grazing (φ = π), so that ⟨l·h⟩ = sin(δ/2)
/// for θv + θl = π − δ: ⟨l·h⟩ log-spaced over [lo, hi], `n` of them.
fn opposite_grazing(lo: f64, hi: f64, n: usize) -> Vec<Phys> {
    (0..n)
        .map(|i| {
            let loh = lo * (hi / lo).powf(i as f64 / (n - 1) as f64);
            let half = FRAC_PI_2 - loh.asin();
            Phys {
                theta_v: half,
                theta_l: half,
                phi: PI,
                ..Phys::default()
            }
        })
        .collect()
}

/// The coat's attenuation 1 − c F cancels where a full coat (the default case's f90 = 1)
/// reflects nearly everything; its documented domain stops where the envelope's width, derived
/// in kernel/clear_coat.rs, outgrows the budget. Swept densely across that edge (1 − F from
/// about 2⁻¹¹ to 2⁻⁶): every case inside is stable, and some outside are not.
#[test]
fn the_coat_attenuation_is_stable_exactly_where_its_domain_says() {
    let (gpu, program) = (common::gpu(), common::shipped());
    let cases = opposite_grazing(1e-4, 3e-3, 4000);
    let k = find("clear_coat_attenuation").unwrap();
    let s = check_cases(k, program, gpu, &cases).unwrap();
    assert!(
        s.in_domain > 1000 && s.in_domain < s.cases,
        "the sweep straddles the domain's edge: {} of {} inside",
        s.in_domain,
        s.cases
    );
    assert_eq!(
        s.stability,
        s.in_domain,
        "unstable inside the domain, at args {:?}",
        s.worst.as_ref().map(|w| &w.args)
    );
    let all = check_cases(everywhere(k), program, gpu, &cases).unwrap();
    assert!(
        all.stability < all.in_domain,
        "outside the domain the difference should cancel"
    );
}

#[test]
fn the_roughness_floor_is_what_keeps_brdf_standard_stable() {
    let gpu = common::gpu();
    // The shader's floor is the reference's.
    let shader_floor = common::shipped()
        .constant_f32("MIN_PERCEPTUAL_ROUGHNESS")
        .unwrap();
    assert_eq!(
        shader_floor as f64,
        cpu_ref::brdf::MIN_PERCEPTUAL_ROUGHNESS as f32 as f64
    );
    let zero_roughness = at_peak(0.0);
    let shipped = check_cases(
        find("brdf_standard").unwrap(),
        common::shipped(),
        gpu,
        &zero_roughness,
    )
    .unwrap();
    assert!(shipped.pass(), "brdf_standard at r = 0 with the floor");
    // Without the floor, r = 0 at the peak has no bound (0/0 in D).
    let unfloored = mutated_library(
        "common.wgsl",
        "const MIN_PERCEPTUAL_ROUGHNESS: f32 = 0.045;",
        "const MIN_PERCEPTUAL_ROUGHNESS: f32 = 0.0;",
    )
    .unwrap();
    let s = check_cases(
        find("brdf_standard").unwrap(),
        &unfloored,
        gpu,
        &zero_roughness,
    )
    .unwrap();
    assert!(
        s.stability < s.in_domain,
        "brdf_standard without a floor should be unstable at r = 0"
    );
}

#[test]
fn brdf_standard_uses_the_stable_distribution() {
    let gpu = common::gpu();
    let sharp = at_peak(cpu_ref::brdf::MIN_PERCEPTUAL_ROUGHNESS);
    let plain = mutated_library(
        "brdf.wgsl",
        "let D = D_GGX_Lagrange(NoH, cross(n, h), a);",
        "let D = D_GGX(NoH, a);",
    )
    .unwrap();
    let s = check_cases(find("brdf_standard").unwrap(), &plain, gpu, &sharp).unwrap();
    assert!(
        s.stability < s.in_domain,
        "with plain D_GGX brdf_standard should lose precision at the floor"
    );
    let s = check_cases(
        find("brdf_standard").unwrap(),
        common::shipped(),
        gpu,
        &sharp,
    )
    .unwrap();
    assert!(s.pass());
}

#[test]
fn pow_of_zero_has_no_bound_and_multiplication_does() {
    let gpu = common::gpu();
    // u = ⟨l·h⟩ = 1: l = v = n.
    let normal = vec![Phys {
        theta_v: 0.0,
        theta_l: 0.0,
        phi: 0.0,
        ..Phys::default()
    }];
    let with_pow = check_cases(
        everywhere(find("F_Schlick_pow").unwrap()),
        common::shipped(),
        gpu,
        &normal,
    )
    .unwrap();
    assert_eq!(
        with_pow.indeterminate, with_pow.cases,
        "pow(0, 5) should have no bound"
    );
    let with_mul =
        check_cases(find("F_Schlick").unwrap(), common::shipped(), gpu, &normal).unwrap();
    assert!(with_mul.pass() && with_mul.indeterminate == 0);
}

#[test]
fn frostbite_listing_arithmetic_for_burley_cancels_at_grazing() {
    let gpu = common::gpu();
    // Seen head-on, lit at grazing: S(⟨n·l⟩) ≈ 5⟨n·l⟩ for r = 0, a difference of two numbers near 1.
    let grazing: Vec<Phys> = [1e-4, 2e-4, 5e-4]
        .iter()
        .map(|&e| Phys {
            perceptual_roughness: 0.0,
            theta_v: 0.0,
            theta_l: FRAC_PI_2 - e,
            phi: 0.5,
            ..Phys::default()
        })
        .collect();
    let listing = mutated_library(
        "brdf.wgsl",
        "let light_scatter = one_minus_pow5_complement(NoL) + fd90 * pow5(1.0 - NoL);",
        "let light_scatter = 1.0 + (fd90 - 1.0) * pow5(1.0 - NoL);",
    )
    .unwrap();
    let s = check_cases(find("Fd_Burley").unwrap(), &listing, gpu, &grazing).unwrap();
    assert!(
        s.stability < s.in_domain,
        "the listing's 1 + (fd90 − 1)(1 − u)⁵ should cancel"
    );
    let s = check_cases(find("Fd_Burley").unwrap(), common::shipped(), gpu, &grazing).unwrap();
    assert!(s.pass(), "the binomial form should not");
}

/// One kernel's cases of the catalog whose envelope has no bound while the WGSL's mathematics
/// has one (every component of its tight interval finite): inputs where the function is
/// defined and WGSL's accuracy rules still give out. With the first such case's first
/// operation without a bound (`where_unbounded`).
struct Unbounded {
    kernel: &'static str,
    cases: usize,
    unbounded: usize,
    first: String,
}

fn unbounded_on_the_catalog() -> Vec<Unbounded> {
    use harness::check::{
        arguments, interpret_with, reflect, where_unbounded, VULKAN_MINIMUM_FILTER_PRECISION,
    };
    use wgsl_cpu::{Envelope, Interval, Real};
    let program = common::shipped();
    let cases = catalog();
    let mut rows = Vec::new();
    for k in registry() {
        let r = reflect(&k, program).unwrap();
        let textures = k.textures().unwrap();
        let resources = textures
            .as_ref()
            .map(|t| t.resources(VULKAN_MINIMUM_FILTER_PRECISION));
        let res = resources.as_ref();
        let a = arguments(&k, &cases);
        let (si, so) = (k.in_stride(), k.out_stride());
        let n = a.args.len().checked_div(si).unwrap_or(1);
        let env = interpret_with::<Envelope>(program, &r, &a.args, n, res).unwrap();
        let math = interpret_with::<Interval>(program, &r, &a.args, n, res).unwrap();
        let mut unbounded = 0;
        let mut first = String::new();
        for i in 0..n {
            let c = i * so..(i + 1) * so;
            let ordinary = math[c.clone()].iter().all(|m| !m.indeterminate());
            if ordinary && env[c].iter().any(|e| e.indeterminate()) {
                if unbounded == 0 {
                    let row = &a.args[i * si..(i + 1) * si];
                    eprintln!(
                        "{}: unbounded at args {row:?}: envelope {:?}, interval {:?}",
                        k.name,
                        &env[i * so..(i + 1) * so],
                        &math[i * so..(i + 1) * so]
                    );
                    first = match where_unbounded(program, &r, row, res).unwrap() {
                        Some((at, text)) => format!(
                            "{}:{} `{}`",
                            at.file.file_name().unwrap().to_string_lossy(),
                            at.line,
                            text.split_whitespace().collect::<Vec<_>>().join(" ")
                        ),
                        None => "?".into(),
                    };
                }
                unbounded += 1;
            }
        }
        if unbounded > 0 {
            rows.push(Unbounded {
                kernel: k.name,
                cases: n,
                unbounded,
                first,
            });
        }
    }
    rows
}

/// The catalog's ordinary points where an envelope is unbounded are exactly those
/// docs/FINDINGS.md lists ("Where WGSL gives no bound"): the same kernels, counts and first
/// operations. When the code changes them, this fails and prints the table as it now is.
#[test]
fn the_unbounded_envelopes_at_ordinary_points_are_the_ones_the_findings_list() {
    let rows = unbounded_on_the_catalog();
    let mut table = String::from(
        "| kernel | catalog cases | unbounded, mathematics bounded | first operation without a bound |\n| --- | ---: | ---: | --- |\n",
    );
    for r in &rows {
        table.push_str(&format!(
            "| {} | {} | {} | {} |\n",
            r.kernel, r.cases, r.unbounded, r.first
        ));
    }
    let findings = std::fs::read_to_string("docs/FINDINGS.md").unwrap();
    let (begin, end) = ("<!-- unbounded-table -->\n", "<!-- end unbounded-table -->");
    let published = findings
        .split_once(begin)
        .and_then(|(_, rest)| rest.split_once(end))
        .map(|(t, _)| t)
        .expect("docs/FINDINGS.md holds the unbounded-envelope table between its markers");
    assert_eq!(
        published, table,
        "docs/FINDINGS.md's table of unbounded envelopes is not what the code gives now:\n{table}"
    );
}
