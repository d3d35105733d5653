// Image based lighting at run time: the split sum (Karis 2013, "Real Shading in Unreal Engine 4";
// Frostbite section 4.9), integral of L f <n.l> ~ LD(r) (f0 DFG1 + f90 DFG2), with LD the
// environment prefiltered by the GGX lobe (ibl_bake.wgsl) and DFG1, DFG2 the table of the
// lobe's pre-integrated terms. Needs common.wgsl.

// The direction in which to fetch prefiltered radiance: between n and the mirror direction r,
// closer to n as the lobe widens, which follows the off-specular peak of rough GGX lobes
// (Frostbite listing 22, fitted to GGX with height-correlated Smith). Not normalized: a cube
// fetch needs only the direction.
fn specular_dominant_direction(n: vec3<f32>, r: vec3<f32>, a: f32) -> vec3<f32> {
    let s = 1.0 - a;
    return mix(n, r, s * (sqrt(s) + a));
}

// The split sum's specular radiance from its two factors: prefiltered radiance ld and the DFG
// table's (DFG1, DFG2), with Schlick's f0 and f90 (Karis 2013, eq. 8; Frostbite eq. 56).
fn ibl_specular(ld: vec3<f32>, dfg1: f32, dfg2: f32, f0: vec3<f32>, f90: f32) -> vec3<f32> {
    return ld * (f0 * dfg1 + f90 * dfg2);
}
