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

// The DFG table's (DFG1, DFG2, Burley albedo) at (<n.v>, r): texel k of each axis holds the value
// at coordinate (k + 1) / size, the coordinates being sqrt(<n.v>) (which spends texels where the
// integrals change fastest, at grazing view) and r (pbrcheck bench ibl measures why r, not
// alpha), so that the last row and column are r = 1 and <n.v> = 1 exactly. Coordinate c is then
// texture coordinate c - 1/(2 size), clamped to the outer texel centres: the fetch never blends in
// the opposite edge whatever address mode the sampler has, and a normal that faces away from v
// (<n.v> < 0, as a normal map can give) reads the first column.
fn dfg_lookup(dfg: texture_2d<f32>, dfg_sampler: sampler, NoV: f32, perceptual_roughness: f32) -> vec3<f32> {
    let half_texel = 0.5 / vec2<f32>(textureDimensions(dfg));
    let c = vec2<f32>(sqrt(max(NoV, 0.0)), perceptual_roughness);
    let uv = clamp(c - half_texel, half_texel, 1.0 - half_texel);
    return textureSampleLevel(dfg, dfg_sampler, uv, 0.0).rgb;
}

// Karis's analytic stand-in for the DFG table (Karis 2014, "Physically Based Shading on Mobile",
// after Lazarov 2013): f0 A + f90 B, (A, B) standing for (DFG1, DFG2) as a fit in r and <n.v>,
// for an engine without the table. With s = 1 - r, b = min(s^2, 2^(-9.28 <n.v>)) s + 0.0425 -
// 0.0275 r: A = 1.04 (1 - b) - 0.572 r and B = 1.04 b + 0.022 r - 0.04 (the fit's coefficients).
// pbrcheck bench ibl measures what it costs against the integrals.
fn EnvBRDFApprox(f0: vec3<f32>, f90: f32, perceptual_roughness: f32, NoV: f32) -> vec3<f32> {
    let r = perceptual_roughness;
    let s = 1.0 - r;
    let b = min(s * s, exp2(-9.28 * NoV)) * s + (0.0425 - 0.0275 * r);
    let scale = 1.04 * (1.0 - b) - 0.572 * r;
    let bias = 1.04 * b + 0.022 * r - 0.04;
    return f0 * scale + f90 * bias;
}

// The multiple-scattering energy compensation of the specular lobe (Kulla & Conty 2017,
// "Revisiting Physically Based Shading at Imageworks"; Filament, section 4.7.2): a white
// conductor's single-scattering GGX lobe reflects only E = DFG1 + DFG2 of the light, the rest
// being what its microfacets reflect more than once. Scaling the lobe by 1 + f0 (1 / E - 1)
// gives that energy back, in full for f0 = 1 and in proportion to f0 below. (dfg1, dfg2) are the
// table's at the pixel's (<n.v>, r); multiply every specular term by the result.
fn energy_compensation(f0: vec3<f32>, dfg1: f32, dfg2: f32) -> vec3<f32> {
    return 1.0 + f0 * (1.0 / (dfg1 + dfg2) - 1.0);
}

// The split sum's specular radiance toward v (Karis 2013, eq. 8; Frostbite listing 24):
// prefiltered radiance fetched in the dominant direction at the lod of roughness r, times
// f0 DFG1 + f90 DFG2. <n.v> is clamped at 0, as the table is.
fn ibl_specular_radiance(n: vec3<f32>, v: vec3<f32>, f0: vec3<f32>, f90: f32, perceptual_roughness: f32, prefiltered: texture_cube<f32>, dfg: texture_2d<f32>, ibl_sampler: sampler) -> vec3<f32> {
    let NoV = max(dot(n, v), 0.0);
    let mirror = 2.0 * NoV * n - v;
    let a = perceptual_roughness * perceptual_roughness;
    let d = specular_dominant_direction(n, mirror, a);
    let lod = prefiltered_lod(perceptual_roughness, f32(textureNumLevels(prefiltered)));
    let ld = textureSampleLevel(prefiltered, ibl_sampler, d, lod).rgb;
    let e = dfg_lookup(dfg, ibl_sampler, NoV, perceptual_roughness);
    return ibl_specular(ld, e.x, e.y, f0, f90);
}

// The same, fetched in the mirror direction: the variant without the dominant direction, whose
// error at r >= 0.8 pbrcheck bench ibl measures against the Monte Carlo truth.
fn ibl_specular_radiance_mirror(n: vec3<f32>, v: vec3<f32>, f0: vec3<f32>, f90: f32, perceptual_roughness: f32, prefiltered: texture_cube<f32>, dfg: texture_2d<f32>, ibl_sampler: sampler) -> vec3<f32> {
    let NoV = max(dot(n, v), 0.0);
    let mirror = 2.0 * NoV * n - v;
    let lod = prefiltered_lod(perceptual_roughness, f32(textureNumLevels(prefiltered)));
    let ld = textureSampleLevel(prefiltered, ibl_sampler, mirror, lod).rgb;
    let e = dfg_lookup(dfg, ibl_sampler, NoV, perceptual_roughness);
    return ibl_specular(ld, e.x, e.y, f0, f90);
}

// Burley's diffuse radiance toward v for albedo 1 (Frostbite section 4.9.3): the irradiance from
// the environment's nine SH coefficients, over pi, times the table's third channel, the
// renormalized Burley albedo at (<n.v>, r). Multiply by the diffuse colour.
fn ibl_diffuse_radiance(n: vec3<f32>, v: vec3<f32>, perceptual_roughness: f32, dfg: texture_2d<f32>, dfg_sampler: sampler, c0: vec3<f32>, c1: vec3<f32>, c2: vec3<f32>, c3: vec3<f32>, c4: vec3<f32>, c5: vec3<f32>, c6: vec3<f32>, c7: vec3<f32>, c8: vec3<f32>) -> vec3<f32> {
    let e = irradiance_sh9(n, c0, c1, c2, c3, c4, c5, c6, c7, c8);
    let albedo = dfg_lookup(dfg, dfg_sampler, max(dot(n, v), 0.0), perceptual_roughness).z;
    return e * (albedo * INV_PI);
}

// The skybox: the environment's radiance in the direction a camera ray leaves the scene, from
// level 0 (the unfiltered map) with the trilinear sampler, which filters across face seams.
fn skybox_radiance(environment: texture_cube<f32>, environment_sampler: sampler, direction: vec3<f32>) -> vec3<f32> {
    return textureSampleLevel(environment, environment_sampler, direction, 0.0).rgb;
}
