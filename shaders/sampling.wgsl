// Deterministic sample points and the maps that turn them into directions, shared by the Monte
// Carlo estimators (area_sampling.wgsl) and the bakes (ibl_bake.wgsl). No trigonometry: WGSL
// bounds sin and cos only to 2^-11 absolute, so angles come from a rational map of the circle.

// A unit vector t1 perpendicular to the unit vector w, as Duff et al. build it (2017, "Building
// an Orthonormal Basis, Revisited", listing 3): with t2 = cross(w, t1), (t1, t2, w) is a
// right-handed orthonormal basis.
fn orthonormal_tangent(w: vec3<f32>) -> vec3<f32> {
    let s = select(-1.0, 1.0, w.z >= 0.0);
    let a = -1.0 / (s + w.z);
    return vec3<f32>(1.0 + s * w.x * w.x * a, s * w.x * w.y * a, -s * w.x);
}

// The point (cos theta, sin theta) of the unit circle for y in [0, 1), and d theta / dy, by the
// rational parametrization ((1 - s^2), 2 s) / (1 + s^2), s = tan(theta / 2): s = 4y - 1 sweeps the
// right half (theta from -pi/2 to pi/2), and s = 3 - 4y mirrored in x the left half back, so that
// the map is continuous at y = 1/2 and around y = 1 -> 0. d theta / dy = 8 / (1 + s^2).
fn circle_point(y: f32) -> vec3<f32> {
    let left = y >= 0.5;
    let s = select(4.0 * y - 1.0, 3.0 - 4.0 * y, left);
    let k = 1.0 / (1.0 + s * s);
    let c = (1.0 - s * s) * k;
    return vec3<f32>(select(c, -c, left), 2.0 * s * k, 8.0 * k);
}

// The i-th of n points of the Hammersley set ((i + 1/2)/n, radical inverse of i in base 2), a
// low-discrepancy point set of the unit square (Hammersley 1960; as Karis 2013 uses it for the
// split sum's integrals). The radical inverse reverses the bits of i; its top 24 bits are exact
// in f32, so the point set is the same on every device.
fn hammersley(i: u32, n: u32) -> vec2<f32> {
    let radical_inverse = f32(reverseBits(i) >> 8u) * (1.0 / 16777216.0);
    return vec2<f32>((f32(i) + 0.5) / f32(n), radical_inverse);
}
