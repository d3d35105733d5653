//! One physical parameter set, the surface's and the light's: what every kernel's arguments
//! come from.

use serde::Serialize;
use std::f64::consts::PI;

/// One physical parameter set. Every kernel's arguments are derived from it in f32.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Phys {
    /// r ∈ [0, 1]; α = r².
    pub perceptual_roughness: f64,
    /// Index of refraction of a dielectric, ∈ [1, 3].
    pub ior: f64,
    /// Whether f0 is a metal's colour (`f0_metal`) rather than derived from `ior`.
    pub metal: bool,
    pub f0_metal: [f64; 3],
    pub base_color: [f64; 3],
    pub metallic: f64,
    pub reflectance: f64,
    /// Polar angle of v from n, ∈ [0, π/2].
    pub theta_v: f64,
    /// Polar angle of l from n, ∈ [0, π/2].
    pub theta_l: f64,
    /// Azimuth of l from the plane of n and v, ∈ [0, 2π).
    pub phi: f64,
    /// The light, for the light kernels (punctual.wgsl, area.wgsl).
    pub light: LightPhys,
    /// Anisotropy k ∈ [−1, 1]: α along the tangent α(1 + k), along the bitangent α(1 − k), each
    /// at least the floor's (Kulla & Conty 2017, as Filament maps it); 0 is isotropic.
    pub anisotropy: f64,
    /// Azimuth of the tangent about n from v's plane, ∈ [0, 2π).
    pub tangent_angle: f64,
}

/// A light's geometry and strength relative to the shading point.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct LightPhys {
    /// Distance from the shading point to the light's centre.
    pub distance: f64,
    /// Radius of a sphere, disk or tube; half the width of a rectangle.
    pub size: f64,
    /// A rectangle's height over its width; a tube's half length over its radius.
    pub aspect: f64,
    /// Polar angle of the light's centre from n, ∈ [0, π]: past π/2 it is below the horizon.
    pub theta: f64,
    /// Azimuth of the light's centre, ∈ [0, 2π).
    pub phi: f64,
    /// Angle between the emitting normal (disk, rectangle) or the axis normal (tube) and the
    /// direction back to the shading point, ∈ [0, π]: past π/2 the point is behind the light.
    pub tilt: f64,
    /// Rotation of the light about that direction, ∈ [0, 2π).
    pub spin: f64,
    /// A spot's outer cone half-angle, ∈ [0, π/2], and its inner one as a fraction of that.
    pub spot_outer: f64,
    pub spot_inner_fraction: f64,
    /// Angle between the spot's axis and the direction from the spot to the point, ∈ [0, π].
    pub spot_off_axis: f64,
    /// The influence radius of the distance window over the distance (the point is inside the
    /// window below 1).
    pub reach: f64,
    /// Luminous intensity [cd] of a punctual light; luminance [cd/m²] of an area light.
    pub intensity: f64,
}

impl Default for LightPhys {
    fn default() -> Self {
        LightPhys {
            distance: 2.0,
            size: 0.25,
            aspect: 1.0,
            theta: 0.5,
            phi: 1.0,
            tilt: 0.2,
            spin: 0.3,
            spot_outer: 0.6,
            spot_inner_fraction: 0.5,
            spot_off_axis: 0.3,
            reach: 4.0,
            intensity: 100.0,
        }
    }
}

impl Default for Phys {
    fn default() -> Self {
        Phys {
            perceptual_roughness: 0.5,
            ior: 1.5,
            metal: false,
            f0_metal: [1.0, 0.782, 0.344],
            base_color: [0.8, 0.8, 0.8],
            metallic: 0.0,
            reflectance: 0.5,
            theta_v: 0.5,
            theta_l: 0.5,
            phi: PI,
            light: LightPhys::default(),
            anisotropy: 0.0,
            tangent_angle: 0.0,
        }
    }
}
