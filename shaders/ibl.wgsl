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

// The level of detail at which to fetch prefiltered radiance for roughness r: ibl_bake's level m
// of level_count holds r = m / (level_count - 1), linear in r (pbrcheck bench ibl measures
// what the interpolation between levels costs), so the lod is r (level_count - 1).
fn prefiltered_lod(perceptual_roughness: f32, level_count: f32) -> f32 {
    return perceptual_roughness * (level_count - 1.0);
}

// The split sum's specular radiance from its two factors: prefiltered radiance ld and the DFG
// table's (DFG1, DFG2), with Schlick's f0 and f90 (Karis 2013, eq. 8; Frostbite eq. 56).
fn ibl_specular(ld: vec3<f32>, dfg1: f32, dfg2: f32, f0: vec3<f32>, f90: f32) -> vec3<f32> {
    return ld * (f0 * dfg1 + f90 * dfg2);
}

// Irradiance E(n) = integral of L <n.l>+ from the environment's first nine spherical-harmonic
// coefficients c0..c8 (bands 0-2 in the order Y00, Y1-1, Y10, Y11, Y2-2, Y2-1, Y20, Y21, Y22,
// projected by ibl_bake): Ramamoorthi & Hanrahan 2001, eq. 7, the cosine lobe's band factors pi,
// 2 pi / 3 and pi / 4 times the real basis of their eq. 3, each product one constant:
// pi sqrt(1 / 4pi), (2pi / 3) sqrt(3 / 4pi), (pi / 4) sqrt(15 / 4pi), (pi / 4) sqrt(5 / 16pi),
// (pi / 4) sqrt(15 / 16pi). (Written as products of rounded factors, they would fold to f32 with
// the factors' errors compounded.) A shader passes the entries of its uniform array; Lambert's
// diffuse radiance is then albedo E / pi.
fn irradiance_sh9(n: vec3<f32>, c0: vec3<f32>, c1: vec3<f32>, c2: vec3<f32>, c3: vec3<f32>, c4: vec3<f32>, c5: vec3<f32>, c6: vec3<f32>, c7: vec3<f32>, c8: vec3<f32>) -> vec3<f32> {
    let band0 = 0.8862269255 * c0;
    let band1 = 1.0233267079 * (n.y * c1 + n.z * c2 + n.x * c3);
    let band2 = 0.8580855308 * (n.x * n.y * c4 + n.y * n.z * c5 + n.x * n.z * c7)
        + 0.2477079561 * (3.0 * n.z * n.z - 1.0) * c6 + 0.4290427654 * (n.x * n.x - n.y * n.y) * c8;
    return band0 + band1 + band2;
}
