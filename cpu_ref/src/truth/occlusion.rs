//! Specular occlusion by a cone of visible directions: the ground truth for
//! `occlusion::specular_occlusion`.
#![allow(non_snake_case)]

use super::albedo::specular_albedo;
use super::quadrature::{integrate_unit_square, Estimate};
use super::sampling::sample_ggx_visible;
use crate::brdf::{V_SmithGGXCorrelated, D_GGX};
use std::f64::consts::PI;
use wgsl_cpu::vec3::{normalize, Vec3};

/// The share of the GGX specular lobe (F = 1, height-correlated V, width α = a > 0) that a cone of
/// visible directions about n keeps: ∫_cone D V ⟨n·l⟩ dl / ∫ D V ⟨n·l⟩ dl. The cone is the one
/// whose cosine-weighted visible fraction is ao, as the visibility cone of Jimenez et al. 2016
/// ("Practical Real-Time Strategies for Accurate Indirect Occlusion"): ∫_cone ⟨n·l⟩ dl / π =
/// sin²θc = ao, so cos θc = √(1 − ao). The whole lobe is `albedo::specular_albedo`. The cone's
/// share is taken twice: over the visible-normal map's unit square with the cone as an indicator
/// (which resolves a sharp lobe but converges slowly across the cone's edge), and over the cone
/// itself in (cos θ, φ) (smooth, the edge a side of the grid, but blind to a sharp lobe); the one
/// whose refinements agree better is kept. The error is the two integrals' through the ratio.
pub fn specular_occlusion_cone(NoV: f64, ao: f64, a: f64, n: usize) -> Estimate {
    let cos_cone = (1.0 - ao).max(0.0).sqrt();
    let v = Vec3::new((1.0 - NoV * NoV).max(0.0).sqrt(), 0.0, NoV);
    let lobe = |l: Vec3<f64>| {
        let h = normalize(v + l);
        D_GGX(h.z, a) * V_SmithGGXCorrelated(NoV, l.z, a) * l.z
    };
    let by_visible_normals =
        integrate_unit_square(n, |u1, u2| match sample_ggx_visible(v, a, u1, u2) {
            Some((l, pdf)) if pdf > 0.0 && l.z >= cos_cone => lobe(l) / pdf,
            _ => 0.0,
        });
    let over_the_cone = integrate_unit_square(n, |u, w| {
        let mu = cos_cone + (1.0 - cos_cone) * u;
        let (s, phi) = ((1.0 - mu * mu).max(0.0).sqrt(), 2.0 * PI * w);
        // dl = dμ dφ = (1 − cos θc) 2π du dw
        lobe(Vec3::new(s * phi.cos(), s * phi.sin(), mu)) * (1.0 - cos_cone) * 2.0 * PI
    });
    let kept = if over_the_cone.error < by_visible_normals.error {
        over_the_cone
    } else {
        by_visible_normals
    };
    let all = specular_albedo(a.sqrt(), NoV, n);
    let share = kept.value / all.value;
    Estimate {
        value: share,
        error: (kept.error + share * all.error) / all.value,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A cone that is the whole hemisphere keeps the lobe, one that has closed keeps nothing,
    /// and a wider cone keeps more.
    #[test]
    fn the_cone_keeps_all_none_and_more_as_it_opens() {
        for (NoV, a) in [(0.9, 0.05), (0.5, 0.3), (0.1, 0.8)] {
            let all = specular_occlusion_cone(NoV, 1.0, a, 32);
            assert!((all.value - 1.0).abs() <= 1e-12, "{NoV} {a}: {}", all.value);
            assert_eq!(specular_occlusion_cone(NoV, 0.0, a, 32).value, 0.0);
            let shares: Vec<f64> = [0.2, 0.4, 0.6, 0.8]
                .iter()
                .map(|&ao| specular_occlusion_cone(NoV, ao, a, 32).value)
                .collect();
            assert!(shares.windows(2).all(|w| w[0] <= w[1]), "{shares:?}");
        }
    }

    /// A sharp lobe about the mirror direction: the cone keeps it whole where the mirror
    /// direction (⟨n·l⟩ = ⟨n·v⟩) is well inside, and none of it where it is well outside.
    #[test]
    fn a_sharp_lobe_is_kept_by_where_its_mirror_direction_lies() {
        let (NoV, a) = (0.6, 0.01);
        // cos θc = √(1 − ao): 0.3 for ao = 0.91 (mirror inside), 0.9 for ao = 0.19 (outside)
        assert!(specular_occlusion_cone(NoV, 0.91, a, 64).value > 0.999);
        assert!(specular_occlusion_cone(NoV, 0.19, a, 64).value < 0.001);
    }
}
