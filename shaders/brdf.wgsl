// The standard model of Frostbite ("Moving Frostbite to PBR", Lagarde & de Rousiers 2014, section 3):
// f(v, l) = f_d + f_r, f_r = F * V * D. Perceptual roughness r is what artists set; a = r^2 is what
// the microfacet terms take. Needs common.wgsl.

// GGX / Trowbridge-Reitz normal distribution (Walter et al. 2007, eq. 33; Frostbite eq. 9), 1/pi
// included. Loses precision near NoH = 1 at small a: 1 - NoH^2 cancels. See D_GGX_Lagrange.
fn D_GGX(NoH: f32, a: f32) -> f32 {
    let a2 = a * a;
    let f = (NoH * a2 - NoH) * NoH + 1.0;
    return a2 / (PI * f * f);
}

// The same distribution in Filament's form: 1 - NoH^2 = |n x h|^2 (Lagrange's identity), which
// keeps full precision at the peak of a sharp lobe.
fn D_GGX_Lagrange(NoH: f32, NxH: vec3<f32>, a: f32) -> f32 {
    let one_minus_NoH2 = dot(NxH, NxH);
    let aNoH = a * NoH;
    let k = a / (one_minus_NoH2 + aNoH * aNoH);
    return k * k * INV_PI;
}

// Height-correlated Smith visibility V = G2 / (4 NoV NoL) for GGX (Heitz 2014; Frostbite eq. 3).
fn V_SmithGGXCorrelated(NoV: f32, NoL: f32, a: f32) -> f32 {
    let a2 = a * a;
    let GGXL = NoV * sqrt((-NoL * a2 + NoL) * NoL + a2);
    let GGXV = NoL * sqrt((-NoV * a2 + NoV) * NoV + a2);
    return 0.5 / (GGXV + GGXL);
}

// Hammon's approximation of the above (GDC 2017), as Filament uses it: no square roots.
fn V_SmithGGXCorrelatedFast(NoV: f32, NoL: f32, a: f32) -> f32 {
    let GGXV = NoL * (NoV * (1.0 - a) + a);
    let GGXL = NoV * (NoL * (1.0 - a) + a);
    return 0.5 / (GGXV + GGXL);
}

// Schlick's Fresnel with f0 and f90 (Schlick 1994; Frostbite eq. 5), (1 - u)^5 by multiplication.
fn F_Schlick(f0: vec3<f32>, f90: f32, u: f32) -> vec3<f32> {
    return f0 + (vec3<f32>(f90) - f0) * pow5(1.0 - u);
}

// The same with pow(1 - u, 5.0): WGSL bounds pow only for a base > 0, so u = 1 has no bound.
fn F_Schlick_pow(f0: vec3<f32>, f90: f32, u: f32) -> vec3<f32> {
    return f0 + (vec3<f32>(f90) - f0) * pow(1.0 - u, 5.0);
}

// Hoffman's F82-tint Fresnel for conductors (Hoffman 2019, "Fresnel Equations Considered
// Harmful"; the Adobe Standard Material and OpenPBR use it): Schlick's with f90 = 1, less a term
// a u (1 - u)^6 that makes F at cos = 1/7 (about 82 degrees) the tint times Schlick's value there,
// where real metals dip below Schlick's curve. a = S(1/7) (1 - tint) / ((1/7)(6/7)^6), with
// S(1/7) = f0 + (1 - f0)(6/7)^5; the powers of 6/7 as quotients of integers, rounded once.
fn F_Schlick_F82(f0: vec3<f32>, f82_tint: vec3<f32>, u: f32) -> vec3<f32> {
    let schlick_82 = f0 + (1.0 - f0) * (7776.0 / 16807.0);
    let a = schlick_82 * (1.0 - f82_tint) * (823543.0 / 46656.0);
    let v = 1.0 - u;
    let v2 = v * v;
    return F_Schlick(f0, 1.0, u) - a * (u * v2 * v2 * v2);
}

// Lambertian diffuse for albedo 1.
fn Fd_Lambert() -> f32 {
    return INV_PI;
}

// Burley's diffuse (Disney 2012) with Frostbite's energy renormalization (Frostbite listing 1), for
// albedo 1. It takes the perceptual roughness, not a: the trap the original report fell into.
// Each scatter term S(u) = 1 + (fd90 - 1)(1 - u)^5 is evaluated as (1 - w) + fd90 w, w = (1 - u)^5,
// with 1 - w from its binomial expansion: the listing's own arithmetic cancels at grazing angles
// when fd90 < 1 (small r), which `pbrcheck check` measures.
fn Fd_Burley(NoV: f32, NoL: f32, LoH: f32, perceptual_roughness: f32) -> f32 {
    let energy_bias = mix(0.0, 0.5, perceptual_roughness);
    let energy_factor = mix(1.0, 1.0 / 1.51, perceptual_roughness);
    let fd90 = energy_bias + 2.0 * LoH * LoH * perceptual_roughness;
    let light_scatter = one_minus_pow5_complement(NoL) + fd90 * pow5(1.0 - NoL);
    let view_scatter = one_minus_pow5_complement(NoV) + fd90 * pow5(1.0 - NoV);
    return light_scatter * view_scatter * energy_factor * INV_PI;
}

// Burley's diffuse as Disney published it (Burley 2012, section 5.3), for albedo 1: the
// retro-reflection F_D90 = 0.5 + 2 r <l.h>^2 and no renormalization, so that rough surfaces reflect
// more than they receive (what Frostbite's listing 1 corrects). Scatter terms as in Fd_Burley.
fn Fd_Disney(NoV: f32, NoL: f32, LoH: f32, perceptual_roughness: f32) -> f32 {
    let fd90 = 0.5 + 2.0 * LoH * LoH * perceptual_roughness;
    let light_scatter = one_minus_pow5_complement(NoL) + fd90 * pow5(1.0 - NoL);
    let view_scatter = one_minus_pow5_complement(NoV) + fd90 * pow5(1.0 - NoV);
    return light_scatter * view_scatter * INV_PI;
}

// Dielectric f0 from Frostbite's reflectance parameter: 0.5 gives f0 = 0.04 (Frostbite 3.2.1).
fn f0_from_reflectance(reflectance: f32) -> f32 {
    return 0.16 * reflectance * reflectance;
}

// Dielectric f0 at normal incidence from the index of refraction, against air.
fn f0_from_ior(ior: f32) -> f32 {
    let r = (ior - 1.0) / (ior + 1.0);
    return r * r;
}

// Micro-occlusion: no real material has f0 below 0.02, so less than that is taken as cavities
// that also darken grazing reflection (Schuler 2009; Frostbite 3.2.1).
fn f90_micro_occlusion(f0: vec3<f32>) -> f32 {
    return saturate(50.0 * dot(f0, vec3<f32>(0.33)));
}

// The half vector of v and l. Where they are within 1e-3 rad of opposite (|v + l|^2 <= 1e-6) it is
// taken as n: there it has no direction an f32 evaluation could be sure of (v + l is at the level
// of the rounding of v and l), and the lobe's value cannot matter (<n.l> or <n.v> is then near 0,
// or l is below the horizon). max() keeps the unused side bounded: select evaluates both.
fn half_vector(n: vec3<f32>, v: vec3<f32>, l: vec3<f32>) -> vec3<f32> {
    let vl = v + l;
    let vl2 = dot(vl, vl);
    return select(n, vl * inverseSqrt(max(vl2, 1e-6)), vl2 > 1e-6);
}

// The whole BRDF f(v, l), diffuse plus specular, not multiplied by <n.l>. Frostbite's guards:
// <n.v> = |n.v| + 1e-5, the other cosines saturated; the roughness floor MIN_PERCEPTUAL_ROUGHNESS;
// h from half_vector.
fn brdf_standard(n: vec3<f32>, v: vec3<f32>, l: vec3<f32>, base_color: vec3<f32>, metallic: f32, perceptual_roughness: f32, reflectance: f32) -> vec3<f32> {
    let h = half_vector(n, v, l);
    let NoV = abs(dot(n, v)) + 1e-5;
    let NoL = saturate(dot(n, l));
    let NoH = saturate(dot(n, h));
    let LoH = saturate(dot(l, h));

    let r = clamp(perceptual_roughness, MIN_PERCEPTUAL_ROUGHNESS, 1.0);
    let a = r * r;
    let f0 = mix(vec3<f32>(f0_from_reflectance(reflectance)), base_color, metallic);
    let f90 = f90_micro_occlusion(f0);

    let D = D_GGX_Lagrange(NoH, cross(n, h), a);
    let V = V_SmithGGXCorrelated(NoV, NoL, a);
    let F = F_Schlick(f0, f90, LoH);
    let Fr = D * V * F;

    let diffuse_color = base_color * (1.0 - metallic);
    let Fd = diffuse_color * Fd_Burley(NoV, NoL, LoH, r);
    return Fd + Fr;
}
