//! Image based lighting at run time, the split sum (Karis 2013; Frostbite section 4.9): the twin
//! of shaders/ibl.wgsl.

use crate::real::Real;
use crate::vec3::Vec3;

/// Frostbite's dominant direction of the GGX lobe (listing 22): lerp(n, r, s (√s + α)), s = 1 − α.
pub fn specular_dominant_direction<R: Real>(n: Vec3<R>, r: Vec3<R>, a: R) -> Vec3<R> {
    let s = R::one() - a;
    let t = s * (s.sqrt() + a);
    n.scale(R::one() - t) + r.scale(t)
}

/// LD (f0 DFG1 + f90 DFG2) per channel.
pub fn ibl_specular<R: Real>(ld: Vec3<R>, dfg1: R, dfg2: R, f0: Vec3<R>, f90: R) -> Vec3<R> {
    let albedo = |f0: R| f0 * dfg1 + f90 * dfg2;
    Vec3::new(
        ld.x * albedo(f0.x),
        ld.y * albedo(f0.y),
        ld.z * albedo(f0.z),
    )
}
