//! The tables docs/FINDINGS.md publishes from `pbrcheck bench lights --markdown` and `pbrcheck
//! bench ibl --markdown` are what the code computes now. Each table sits between markers naming
//! it; the test recomputes it at the bench's default settings and holds every figure the code
//! computes deterministically (the errors, from seeded cases and fixed sample counts) to the
//! published one, to the published precision: one unit of its last printed digit (the GPU's bakes
//! run on whatever lavapipe the machine has, whose f32 rounding may differ in the last bits). The
//! times, which are measured, are left out. A change of the code that moves a published figure
//! fails here, with the table as it now is.

mod common;

use harness::study::ibl::{ibl_cost, IblSettings};
use harness::study::lights_cost::{error_cells, lights_errors};

/// The text between `<!-- name -->` and `<!-- end name -->` in docs/FINDINGS.md.
fn published(name: &str) -> String {
    let findings = std::fs::read_to_string("docs/FINDINGS.md").unwrap();
    let (begin, end) = (format!("<!-- {name} -->\n"), format!("<!-- end {name} -->"));
    findings
        .split_once(&begin)
        .and_then(|(_, rest)| rest.split_once(&end))
        .map(|(t, _)| t.to_string())
        .unwrap_or_else(|| panic!("docs/FINDINGS.md has no table between {begin:?} and {end:?}"))
}

/// A table's data rows as cells (the header and the separator row dropped).
fn rows(table: &str) -> Vec<Vec<String>> {
    table
        .lines()
        .filter(|l| l.starts_with('|') && !l.starts_with("| ---"))
        .skip(1)
        .map(|l| {
            l.trim_matches('|')
                .split('|')
                .map(|c| c.trim().to_string())
                .collect()
        })
        .collect()
}

/// Whether a computed cell says what the published one says: the same text, or numbers that
/// differ by at most one unit of the published number's last digit.
fn same(published: &str, computed: &str) -> bool {
    if published == computed {
        return true;
    }
    let numbers = |s: &str| -> Vec<String> {
        s.split(|c: char| !(c.is_ascii_digit() || "+-.e".contains(c)))
            .filter(|t| t.parse::<f64>().is_ok())
            .map(String::from)
            .collect()
    };
    let (p, c) = (numbers(published), numbers(computed));
    !p.is_empty()
        && p.len() == c.len()
        && p.iter().zip(&c).all(|(p, c)| {
            let (x, y): (f64, f64) = (p.parse().unwrap(), c.parse().unwrap());
            let mantissa = p.split('e').next().unwrap();
            let decimals = mantissa.split('.').nth(1).map_or(0, str::len) as i32;
            let exponent: i32 = p.split('e').nth(1).map_or(0, |e| e.parse().unwrap());
            (x - y).abs() <= 10f64.powi(exponent - decimals) * 1.000001
        })
}

/// Holds the published table to the computed one, the last `timed` cells of each row left out.
fn compare(name: &str, computed: &str, timed: usize) {
    let (p, c) = (rows(&published(name)), rows(computed));
    let fail = || panic!("docs/FINDINGS.md's {name} is not what the code gives now:\n{computed}");
    if p.len() != c.len() {
        fail();
    }
    for (p, c) in p.iter().zip(&c) {
        if p.len() != c.len() {
            fail();
        }
        let n = p.len() - timed;
        if !p[..n].iter().zip(&c[..n]).all(|(p, c)| same(p, c)) {
            fail();
        }
    }
}

#[test]
fn the_published_area_light_errors_are_the_codes() {
    let errors = lights_errors(400, 16384, &|_| {});
    let mut table = String::from(
        "| shape | integral | method | mean | median | p95 |\n| --- | --- | --- | ---: | ---: | ---: |\n",
    );
    for e in &errors {
        table.push_str(&error_cells(e));
        table.push('\n');
    }
    // the published table has the two timing columns after these
    let with_times: String = table.lines().map(|l| format!("{l} – | – |\n")).collect();
    compare("bench-lights", &with_times, 2);
}

/// The published tables of `bench ibl`: split sum, LD against its samples, DFG against its size,
/// the DFG table's edges, and a fit without the table, in that order (each with its own header
/// row).
#[test]
fn the_published_image_based_lighting_errors_are_the_codes() {
    let settings = IblSettings::default();
    let cost = ibl_cost(common::gpu(), common::shipped(), &settings, &|_| {}).unwrap();
    let md = cost.markdown();
    let tables: Vec<&str> = md.split("\n\n").collect();
    // the split sum, the edges: no times; LD and the fit without the table: two times; DFG: one
    for (k, timed) in [(0, 0), (1, 2), (2, 1), (3, 0), (4, 2)] {
        compare(&format!("bench-ibl-{k}"), tables[k], timed);
    }
}

/// Schlick's and Hoffman's F82-tint Fresnel against Fresnel's equations for three metals
/// (cpu_ref::truth::fresnel::METALS), each approximation given the metal's own f0 = F(1) and
/// tint = F(1/7) / S(1/7): the largest absolute error over 1001 evenly spaced cos θ in [0, 1],
/// per channel (red, green, blue).
#[test]
fn the_published_conductor_fresnel_errors_are_the_codes() {
    use cpu_ref::brdf::{F_Schlick, F_Schlick_F82};
    use cpu_ref::truth::fresnel::{conductor_reflectance, METALS};
    use wgsl_cpu::Vec3;
    let mut table = String::from(
        "| metal | f0 | F82 tint | max. error, Schlick | max. error, F82-tint |\n| --- | --- | --- | --- | --- |\n",
    );
    let rgb = |v: [f64; 3], p: usize| format!("{:.*} / {:.*} / {:.*}", p, v[0], p, v[1], p, v[2]);
    let sci = |v: [f64; 3]| format!("{:.1e} / {:.1e} / {:.1e}", v[0], v[1], v[2]);
    for (name, n, k) in METALS {
        let exact = |mu: f64| [0, 1, 2].map(|c| conductor_reflectance(mu, n[c], k[c]));
        let f0 = exact(1.0);
        let schlick_bar = f0.map(|f| f + (1.0 - f) * (6.0f64 / 7.0).powi(5));
        let tint = [0, 1, 2].map(|c| exact(1.0 / 7.0)[c] / schlick_bar[c]);
        let (mut schlick_max, mut f82_max) = ([0f64; 3], [0f64; 3]);
        for i in 0..=1000 {
            let mu = i as f64 / 1000.0;
            let v = |a: [f64; 3]| Vec3::new(a[0], a[1], a[2]);
            let s = F_Schlick(v(f0), 1.0, mu);
            let h = F_Schlick_F82(v(f0), v(tint), mu);
            let e = exact(mu);
            for (c, (s, h)) in [(s.x, h.x), (s.y, h.y), (s.z, h.z)].into_iter().enumerate() {
                schlick_max[c] = schlick_max[c].max((s - e[c]).abs());
                f82_max[c] = f82_max[c].max((h - e[c]).abs());
            }
        }
        table.push_str(&format!(
            "| {name} | {} | {} | {} | {} |\n",
            rgb(f0, 3),
            rgb(tint, 3),
            sci(schlick_max),
            sci(f82_max)
        ));
    }
    compare("conductor-fresnel", &table, 0);
}

/// Lagarde & de Rousiers' specular occlusion fit against the share of the GGX lobe that a cone
/// of visibility keeps (cpu_ref::truth::occlusion): for each lobe width α and visible fraction ao,
/// the largest |fit − truth| over ⟨n·v⟩ = 0.05, 0.10, ..., 1, with the largest error estimate of
/// the truth's quadratures beside it.
#[test]
#[allow(non_snake_case)]
fn the_published_specular_occlusion_errors_are_the_codes() {
    use cpu_ref::occlusion::specular_occlusion;
    use cpu_ref::truth::occlusion::specular_occlusion_cone;
    let aos = [0.2, 0.5, 0.8];
    let mut table = String::from(
        "| α | max. error, ao = 0.2 | ao = 0.5 | ao = 0.8 | truth's error |\n| --- | --- | --- | --- | --- |\n",
    );
    for a in [0.01, 0.1, 0.3, 0.6, 1.0] {
        let (mut worst, mut truth_error) = ([0f64; 3], 0f64);
        for (k, &ao) in aos.iter().enumerate() {
            for i in 1..=20 {
                let NoV = i as f64 / 20.0;
                let truth = specular_occlusion_cone(NoV, ao, a, 64);
                worst[k] = worst[k].max((specular_occlusion(NoV, ao, a) - truth.value).abs());
                truth_error = truth_error.max(truth.error);
            }
        }
        table.push_str(&format!(
            "| {a} | {:.3} | {:.3} | {:.3} | {truth_error:.1e} |\n",
            worst[0], worst[1], worst[2]
        ));
    }
    compare("specular-occlusion", &table, 0);
}
