//! The hard-case catalog: boundary values of every parameter, crossed (docs/REFERENCE.md, "Hard
//! cases seen in real engines").

use super::phys::{LightPhys, Phys};
use std::f64::consts::{FRAC_PI_2, PI};

/// Boundary values of every parameter (docs/REFERENCE.md, "Hard cases seen in real engines"):
/// roughness 0, tiny, the floor and 1; cosines 1, tiny and 0 (angles 0, near and at the horizon);
/// l = v (φ = 0, θl = θv), l = −v (both at the horizon, φ = π), the mirror direction (φ = π,
/// θl = θv); IoR 1 and 3; f0 0 and 1.
pub fn catalog() -> Vec<Phys> {
    let roughness = [0.0, 1e-4, 0.01, 0.045, 0.5, 1.0];
    let angles = [0.0, 1e-4, 0.25 * PI, FRAC_PI_2 - 1e-4, FRAC_PI_2];
    let phis = [0.0, FRAC_PI_2, PI];
    let fresnel: [(bool, f64, [f64; 3]); 4] = [
        (false, 1.0, [0.0; 3]),
        (false, 3.0, [0.0; 3]),
        (true, 1.5, [0.0; 3]),
        (true, 1.5, [1.0; 3]),
    ];
    let materials: [([f64; 3], f64, f64); 3] = [
        ([0.0; 3], 0.0, 0.0),
        ([1.0; 3], 1.0, 1.0),
        ([0.5, 0.2, 0.9], 0.5, 0.5),
    ];
    let mut out = Vec::new();
    for &r in &roughness {
        for &tv in &angles {
            for &tl in &angles {
                for &phi in &phis {
                    for &(metal, ior, f0_metal) in &fresnel {
                        for &(base_color, metallic, reflectance) in &materials {
                            out.push(Phys {
                                perceptual_roughness: r,
                                ior,
                                metal,
                                f0_metal,
                                base_color,
                                metallic,
                                reflectance,
                                theta_v: tv,
                                theta_l: tl,
                                phi,
                                ..Phys::default()
                            });
                        }
                    }
                }
            }
        }
    }
    out.extend(light_catalog());
    out.extend(anisotropy_catalog());
    out
}

/// Anisotropy's hard cases: α at the floor along one axis and up to 1 along the other (k = ±1),
/// nearly so (k = ±0.9), with the tangent along v's plane, across it and between, at the
/// roughness floor, a moderate and the greatest roughness, seen and lit from the zenith, at 45°
/// and near the horizon, in the plane of incidence and across it.
pub fn anisotropy_catalog() -> Vec<Phys> {
    let mut out = Vec::new();
    for &r in &[0.045, 0.3, 1.0] {
        for &anisotropy in &[-1.0, -0.9, 0.5, 0.9, 1.0] {
            for &tangent_angle in &[0.0, 0.25 * PI, FRAC_PI_2] {
                for &(theta_v, theta_l) in
                    &[(0.0, 0.0), (0.25 * PI, 0.25 * PI), (FRAC_PI_2 - 1e-3, 1.0)]
                {
                    for &phi in &[0.0, FRAC_PI_2, PI] {
                        out.push(Phys {
                            perceptual_roughness: r,
                            theta_v,
                            theta_l,
                            phi,
                            anisotropy,
                            tangent_angle,
                            ..Phys::default()
                        });
                    }
                }
            }
        }
    }
    out
}

/// The lights' hard cases (docs/REFERENCE.md, "Hard cases seen in real engines"), each crossed with a smooth and a rough
/// surface seen at two angles: the point inside, on and just outside a sphere; centres at the
/// zenith, at and just past the horizon, and below it; a light edge-on and from behind; zero size
/// (the punctual limit) and a zero-length tube; tiny and huge distances; a spot on its axis, at its
/// inner and outer cone and beyond; the window's edge.
pub fn light_catalog() -> Vec<Phys> {
    let base = LightPhys::default();
    let mut lights = Vec::new();
    for &distance in &[1e-3, 0.01, 0.2, 0.25, 0.26, 1.0, 1e3] {
        for &size in &[0.0, 0.25, 1.0] {
            for &theta in &[
                0.0,
                0.5,
                FRAC_PI_2 - 0.1,
                FRAC_PI_2,
                FRAC_PI_2 + 0.1,
                2.5,
                PI,
            ] {
                for &tilt in &[0.0, 1.0, FRAC_PI_2, 2.5] {
                    for &aspect in &[0.0, 1.0] {
                        lights.push(LightPhys {
                            distance,
                            size,
                            theta,
                            tilt,
                            aspect,
                            ..base
                        });
                    }
                }
            }
        }
    }
    for &spot_off_axis in &[0.0, 0.3, 0.6, 0.61, 1.0, PI] {
        for &spot_inner_fraction in &[0.0, 0.5, 1.0] {
            for &spot_outer in &[0.0, 0.6, FRAC_PI_2] {
                lights.push(LightPhys {
                    spot_off_axis,
                    spot_inner_fraction,
                    spot_outer,
                    ..base
                });
            }
        }
    }
    for &reach in &[0.1, 0.999, 1.0, 1.001, 10.0] {
        lights.push(LightPhys { reach, ..base });
    }
    let mut out = Vec::new();
    for light in lights {
        for &r in &[0.045, 0.7] {
            for &tv in &[0.0, 1.3] {
                out.push(Phys {
                    perceptual_roughness: r,
                    theta_v: tv,
                    light,
                    ..Phys::default()
                });
            }
        }
    }
    out
}
