//! Physics of the reference (CPU only): reciprocity, the white furnace, Burley's albedo.
#![allow(non_snake_case)]

use cpu_ref::brdf::*;
use cpu_ref::truth::albedo::{burley_albedo, specular_albedo};
use wgsl_cpu::{Interval, Real, Vec3};

fn iv(x: f64) -> Interval {
    Interval::c(x)
}

fn overlap(a: Interval, b: Interval) -> bool {
    a.lo <= b.hi && b.lo <= a.hi
}

/// Helmholtz reciprocity f(v, l) = f(l, v), term by term: swapping v and l swaps ⟨n·v⟩ and ⟨n·l⟩
/// and leaves h, ⟨n·h⟩ and ⟨l·h⟩ = ⟨v·h⟩ unchanged. Exact mathematics, checked with intervals:
/// the swapped intervals must overlap (no tolerance to pick).
#[test]
fn every_term_is_reciprocal() {
    let grid = [0.0, 1e-3, 0.1, 0.37, 0.5, 0.8, 0.999, 1.0];
    for &r in &[0.045, 0.2, 0.5, 0.9, 1.0] {
        let a = iv(r * r);
        for &x in &grid {
            for &y in &grid {
                let (mv, ml) = (iv(x.max(1e-5)), iv(y.max(1e-5)));
                let v1 = V_SmithGGXCorrelated(mv, ml, a);
                let v2 = V_SmithGGXCorrelated(ml, mv, a);
                assert!(overlap(v1, v2), "V not symmetric at {x} {y} {r}");
                let v1 = V_SmithGGXCorrelatedFast(mv, ml, a);
                let v2 = V_SmithGGXCorrelatedFast(ml, mv, a);
                assert!(overlap(v1, v2), "V fast not symmetric at {x} {y} {r}");
                let LoH = iv(0.6);
                let d1 = Fd_Burley(mv, ml, LoH, iv(r));
                let d2 = Fd_Burley(ml, mv, LoH, iv(r));
                assert!(overlap(d1, d2), "Fd_Burley not symmetric at {x} {y} {r}");
            }
        }
    }
}

/// brdf_standard itself with v and l swapped. Frostbite's guard |n·v| + 1e-5 is given to the view
/// side only, so reciprocity is exact only where ⟨n·v⟩ = ⟨n·l⟩; there it must hold exactly.
#[test]
fn brdf_standard_is_reciprocal_where_its_guard_is_symmetric() {
    for &r in &[0.045, 0.3, 0.7, 1.0] {
        for &theta in &[0.1f64, 0.6, 1.2] {
            for &phi in &[0.3f64, 1.7, 3.0] {
                let n = Vec3::new(iv(0.0), iv(0.0), iv(1.0));
                let v = Vec3::new(iv(theta.sin()), iv(0.0), iv(theta.cos()));
                // l at the same polar angle: ⟨n·v⟩ = ⟨n·l⟩, so both orders guard equally
                let l = Vec3::new(
                    iv(theta.sin() * phi.cos()),
                    iv(theta.sin() * phi.sin()),
                    iv(theta.cos()),
                );
                let base = Vec3::new(iv(0.8), iv(0.5), iv(0.2));
                let f1 = brdf_standard(n, v, l, base, iv(0.3), iv(r), iv(0.5));
                let f2 = brdf_standard(n, l, v, base, iv(0.3), iv(r), iv(0.5));
                for (a, b) in f1.to_array().iter().zip(f2.to_array()) {
                    assert!(
                        overlap(*a, b),
                        "not reciprocal at r {r} θ {theta} φ {phi}: {a:?} {b:?}"
                    );
                }
            }
        }
    }
}

/// The white furnace: the specular lobe's directional albedo with F = 1 never exceeds 1, and
/// matches docs/REFERENCE.md's quadrature values to their 4 published decimals. Tolerance: the
/// quadrature's own refinement error plus half a unit of the last published digit.
#[test]
fn white_furnace_of_the_specular_lobe() {
    // At α = 1, D = 1/π and V = 1/(2(⟨n·l⟩ + ⟨n·v⟩)); at ⟨n·v⟩ = 1 the integral is
    // 2π ∫₀¹ (1/π) μ / (2(1 + μ)) dμ = 1 − ln 2 = 0.306853 exactly. (docs/REFERENCE.md prints 0.3068:
    // truncated, not rounded; the closed form settles it.)
    let e = specular_albedo(1.0, 1.0, 256);
    assert!(
        (e.value - (1.0 - std::f64::consts::LN_2)).abs() <= e.error + 1e-12,
        "{e:?}"
    );
    let known = [(1.0, 0.5, 0.4507), (0.75, 0.5, 0.6632), (0.5, 0.5, 0.8573)];
    for (r, mu, want) in known {
        let e = specular_albedo(r, mu, 256);
        let tol = e.error + 0.5e-4;
        assert!(
            (e.value - want).abs() <= tol,
            "E(r={r}, μ={mu}) = {} ± {}, want {want}",
            e.value,
            e.error
        );
    }
    for &r in &[0.2, 0.4, 0.6, 0.8, 1.0] {
        for &mu in &[0.05, 0.3, 0.6, 1.0] {
            let e = specular_albedo(r, mu, 192);
            assert!(
                e.value - e.error <= 1.0,
                "albedo above 1 at r {r} μ {mu}: {e:?}"
            );
            assert!(e.value > 0.0);
        }
    }
}

/// Frostbite's renormalized Burley keeps the diffuse albedo at or below 1 except at grazing view
/// at high roughness, where the retro-reflection term S(⟨n·v⟩) → F_D90 > 1 wins: measured
/// 1.0058 at r = 1, ⟨n·v⟩ = 0.02 and 1.030 at ⟨n·v⟩ = 0.001. This test holds both facts.
#[test]
fn renormalized_burley_albedo_stays_at_or_below_one_away_from_grazing() {
    for &r in &[0.0, 0.25, 0.5, 0.75, 1.0] {
        for &mu in &[0.05, 0.2, 0.5, 0.8, 1.0] {
            let e = burley_albedo(r, mu, 128);
            assert!(
                e.value - e.error <= 1.0,
                "Burley albedo {e:?} above 1 at r {r} μ {mu}"
            );
        }
    }
    let grazing = burley_albedo(1.0, 0.001, 128);
    assert!(grazing.value - grazing.error > 1.0, "{grazing:?}");
    // Without the renormalization (energy factor 1 instead of 1/1.51) it exceeds 1 broadly: the
    // renormalization is what the first check measures, so it is not vacuous.
    let raw = burley_albedo(1.0, 0.5, 128).value * 1.51;
    assert!(raw > 1.0, "raw {raw}");
}

#[test]
fn known_values_of_the_small_functions() {
    // Frostbite 3.2.1: reflectance 0.5 ↔ f0 = 0.04; IoR 1.5 ↔ f0 = 0.04.
    assert!((f0_from_reflectance(0.5f64) - 0.04).abs() < 1e-15);
    assert!((f0_from_ior(1.5f64) - 0.04).abs() < 1e-15);
    assert_eq!(f0_from_ior(1.0f64), 0.0);
    assert!((Fd_Lambert::<f64>() - std::f64::consts::FRAC_1_PI).abs() < 1e-16);
    // At normal incidence Schlick gives f0; at grazing, f90.
    let f0 = Vec3::new(0.04, 0.5, 0.9);
    assert_eq!(F_Schlick(f0, 1.0, 1.0), f0);
    assert_eq!(F_Schlick(f0, 0.7f64, 0.0).x, 0.7);
    // GGX is normalized: ∫ D ⟨n·h⟩ dω = 1, checked by the furnace's quadrature at ⟨n·v⟩ = 1 for
    // α = 1, where D = 1/π is constant: ∫ (1/π) cos dω = 1.
    assert!((D_GGX(0.3f64, 1.0) - std::f64::consts::FRAC_1_PI).abs() < 1e-15);
    let _ = Real::sqrt(4.0f64);
}

/// The lobe's albedo E(r, ⟨n·v⟩) (F = 1) is one quantity the project computes in two places: the
/// truth's tensor rule over the visible-normal map (`specular_albedo`, which the LTC fit
/// normalizes by) and the split sum's bake, DFG1 + DFG2 (`dfg_integrals`, the shader's twin, on
/// Hammersley points). Each states its error: the rule its refinement difference, the bake
/// |I₁₀₂₄ − I₆₅₅₃₆| + |I₁₆₃₈₄ − I₆₅₅₃₆| (a low-discrepancy rule's error falls about as 1/N, so
/// the second term stands for I₆₅₅₃₆'s own; with I₄₀₉₆ and I₁₆₃₈₄ instead, two sums that agree
/// by chance understate the first). They agree within the sum, on sharp lobes at
/// grazing view too, where a grid in (⟨n·l⟩, φ) had missed the lobe (0.36 for 0.9 at r = 0.2,
/// ⟨n·v⟩ = 0.03); the truth must have converged to 1e-3 so that the tolerance is not vacuous.
#[test]
fn the_lobe_albedo_agrees_between_the_truth_and_the_dfg_bake() {
    use cpu_ref::ibl_bake::dfg_integrals;
    let dfg = |r: f64, mu: f64, n: f64| {
        let v = dfg_integrals(mu, r, n);
        v.x + v.y
    };
    let mut worst = 0.0f64;
    for &r in &[0.05, 0.1, 0.2, 0.3, 0.45, 0.6, 0.8, 1.0] {
        for &mu in &[0.01, 0.03, 0.1, 0.3, 0.6, 1.0] {
            let s = specular_albedo(r, mu, 128);
            assert!(
                s.error <= 1e-3,
                "r {r} μ {mu}: the truth has not converged: {s:?}"
            );
            let (d1, d16, d64) = (dfg(r, mu, 1024.0), dfg(r, mu, 16384.0), dfg(r, mu, 65536.0));
            let tol = s.error + (d1 - d64).abs() + (d16 - d64).abs();
            let e = (d1 - s.value).abs();
            worst = worst.max(e / tol);
            assert!(
                e <= tol,
                "r {r} μ {mu}: DFG1 + DFG2 {d1} against the albedo {} ± {}; tolerance {tol}",
                s.value,
                s.error
            );
        }
    }
    // the case the old grid got wrong
    let s = specular_albedo(0.2, 0.03, 128);
    assert!(s.value > 0.85, "{s:?}");
    eprintln!("lobe albedo, truth against the DFG bake: worst error / tolerance {worst:.3}");
}

/// The LTC table's albedo column, the norm its fits and the LTC specular are scaled by, is the
/// lobe's albedo of the test above: it agrees with the DFG bake's DFG1 + DFG2 within the same
/// tolerance at every entry, the sharp lobes at grazing view included.
#[test]
fn the_ltc_tables_albedo_is_the_lobes() {
    use cpu_ref::ibl_bake::dfg_integrals;
    use cpu_ref::ltc::LtcTable;
    let t = LtcTable::fit(8, 0.2, 64, 5);
    for i in 0..t.size {
        for j in 0..t.size {
            let (r, mu) = (t.roughness(i), t.cos_view(j));
            let dfg = |n: f64| {
                let v = dfg_integrals(mu, r, n);
                v.x + v.y
            };
            let s = specular_albedo(r, mu, 128);
            let (d1, d16, d64) = (dfg(1024.0), dfg(16384.0), dfg(65536.0));
            let tol = s.error + (d1 - d64).abs() + (d16 - d64).abs();
            let albedo = t.albedo[i * t.size + j];
            assert!(
                (albedo - d1).abs() <= tol,
                "entry (r {r}, μ {mu}): albedo {albedo}, DFG1 + DFG2 {d1}; tolerance {tol}"
            );
        }
    }
}

#[test]
fn disneys_diffuse_reflects_more_than_it_receives() {
    // At normal view (⟨n·v⟩ = 1, S(⟨n·v⟩) = 1) and r = 1, ⟨l·h⟩² = (1 + μ)/2 for μ = ⟨n·l⟩, so
    // F_D90 = 1.5 + μ and the albedo 2π ∫ f_d μ dμ = 2 ∫ (1 + (0.5 + μ)(1 − μ)⁵) μ dμ
    // = 1 + 2 (B(2, 6)/2 + B(3, 6)) = 1 + 1/42 + 1/84 = 29/28: more than 1, which Frostbite's
    // renormalization (Fd_Burley) corrects. The integrand is a polynomial of degree 7 in μ,
    // which 8-point Gauss–Legendre integrates exactly.
    let albedo = |fd: fn(f64, f64, f64, f64) -> f64| -> f64 {
        cpu_ref::truth::quadrature::gauss_legendre_01(8)
            .into_iter()
            .map(|(mu, w)| {
                let loh = ((1.0 + mu) / 2.0).sqrt();
                w * 2.0 * std::f64::consts::PI * fd(1.0, mu, loh, 1.0) * mu
            })
            .sum()
    };
    let disney = albedo(Fd_Disney);
    assert!((disney - 29.0 / 28.0).abs() < 1e-12, "{disney}");
    let renormalized = albedo(Fd_Burley);
    assert!(renormalized < 1.0, "{renormalized}");
}

#[test]
fn the_charlie_sheen_distribution_is_normalized() {
    // A microfacet distribution's projected area is the surface's: ∫ D(h) ⟨n·h⟩ dω = 1. For
    // Estevez & Kulla's D = (2 + 1/α) sin^{1/α}θ / (2π) that is (2 + 1/α) ∫₀¹ (1 − μ²)^{1/(2α)} μ dμ
    // = (2 + 1/α) / (2 + 1/α) = 1. At α = 1/2, 1/4, 1/8 the integrand is a polynomial in μ of
    // degree 3, 5 and 9, which 8-point Gauss–Legendre integrates exactly.
    for a in [0.5, 0.25, 0.125] {
        let total: f64 = cpu_ref::truth::quadrature::gauss_legendre_01(8)
            .into_iter()
            .map(|(mu, w)| w * 2.0 * std::f64::consts::PI * cpu_ref::sheen::D_Charlie(mu, a) * mu)
            .sum();
        assert!((total - 1.0).abs() < 1e-12, "α = {a}: {total}");
    }
}

/// Burley's anisotropic D and Heitz's anisotropic Smith V are the isotropic ones (Walter's D,
/// Heitz's isotropic V) where the two axes' α agree: exact mathematics, checked with intervals
/// on unit vectors whose components are exact rationals (Pythagorean quadruples, so that
/// (t·ω)² + (b·ω)² + (n·ω)² = 1 holds exactly), in every arrangement of their components.
#[test]
fn anisotropic_ggx_is_isotropic_ggx_where_its_axes_agree() {
    use cpu_ref::anisotropy::*;
    let quadruples = [
        (1.0, 2.0, 2.0, 3.0),
        (2.0, 3.0, 6.0, 7.0),
        (4.0, 4.0, 7.0, 9.0),
        (6.0, 6.0, 7.0, 11.0),
        (3.0, 4.0, 12.0, 13.0),
        (0.0, 0.0, 1.0, 1.0),
    ];
    let mut directions = Vec::new();
    for &(x, y, z, w) in &quadruples {
        for (p, q, r) in [(x, y, z), (y, z, x), (z, x, y), (x, z, y)] {
            let c = |v: f64| iv(v) / iv(w);
            directions.push((c(p), c(q), c(r)));
        }
    }
    for &r in &[0.045, 0.2, 0.5, 1.0] {
        let a = iv(r * r);
        for &(t, b, n) in &directions {
            let d = D_GGX_Anisotropic(n, t, b, a, a);
            assert!(
                overlap(d, D_GGX(n, a)),
                "D at r = {r}, h = ({t:?}, {b:?}, {n:?})"
            );
            for &(tl, bl, nl) in &directions {
                let v = V_SmithGGXCorrelated_Anisotropic(a, a, t, b, tl, bl, n, nl);
                assert!(
                    overlap(v, V_SmithGGXCorrelated(n, nl, a)),
                    "V at r = {r}, v = ({t:?}, {b:?}, {n:?}), l = ({tl:?}, {bl:?}, {nl:?})"
                );
            }
        }
    }
}

/// Which axis is which: with αt > αb the surface is rougher along t, so the distribution is wider
/// along t (more microfacet normals tilted toward t than equally toward b) and a view tilted toward
/// t is more masked than one tilted as far toward b (Λ grows with the α of the view's azimuth,
/// Heitz 2014 section 5.3). Strict inequalities in exact interval arithmetic, with both unit
/// vectors exact rationals (3, 4, 5).
#[test]
fn anisotropic_ggx_is_rougher_along_the_tangent_whose_alpha_is_larger() {
    use cpu_ref::anisotropy::*;
    let (s, c) = (iv(3.0) / iv(5.0), iv(4.0) / iv(5.0));
    let zero = iv(0.0);
    for &(at, ab) in &[(0.5, 0.1), (1.0, 0.002025), (0.3, 0.2)] {
        let (at, ab) = (iv(at), iv(ab));
        let toward_t = D_GGX_Anisotropic(c, s, zero, at, ab);
        let toward_b = D_GGX_Anisotropic(c, zero, s, at, ab);
        assert!(
            toward_t.lo > toward_b.hi,
            "D: {toward_t:?} against {toward_b:?}"
        );
        // the same light, the view tilted toward t or toward b
        let (nl, tl) = (iv(1.0), zero);
        let seen_along_t = V_SmithGGXCorrelated_Anisotropic(at, ab, s, zero, tl, zero, c, nl);
        let seen_along_b = V_SmithGGXCorrelated_Anisotropic(at, ab, zero, s, tl, zero, c, nl);
        assert!(
            seen_along_t.hi < seen_along_b.lo,
            "V: {seen_along_t:?} against {seen_along_b:?}"
        );
    }
}

/// Hoffman's F82-tint is Schlick's at normal and grazing incidence (F(1) = f0, F(0) = 1) and the
/// tint times Schlick's at cos θ = 1/7, as its one parameter promises: exact interval arithmetic.
#[test]
fn f82_tint_pins_normal_incidence_grazing_and_82_degrees() {
    let f0 = Vec3::new(iv(0.95), iv(0.7), iv(0.3));
    let tint = Vec3::new(iv(1.0), iv(0.9), iv(0.6));
    let at = |u: Interval| F_Schlick_F82(f0, tint, u);
    let (one, zero, bar) = (iv(1.0), iv(0.0), iv(1.0) / iv(7.0));
    let schlick_bar = F_Schlick(f0, one, bar);
    for (got, want) in [
        (at(one), f0),
        (at(zero), Vec3::new(one, one, one)),
        (
            at(bar),
            Vec3::new(
                tint.x * schlick_bar.x,
                tint.y * schlick_bar.y,
                tint.z * schlick_bar.z,
            ),
        ),
    ] {
        for (g, w) in [(got.x, want.x), (got.y, want.y), (got.z, want.z)] {
            assert!(overlap(g, w), "{g:?} against {w:?}");
        }
    }
}
