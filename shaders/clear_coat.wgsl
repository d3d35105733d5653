// Clear coat: a second, dielectric specular lobe over the base (KHR_materials_clearcoat;
// Filament's clear coat model). Needs common.wgsl and brdf.wgsl.

// Kelemen & Szirmay-Kalos's visibility (2001, "A Microfacet Based Coupled Specular-Matte BRDF
// Model with Importance Sampling"): V = 1 / (4 LoH^2), the Cook-Torrance geometry term over
// 4 NoL NoV approximated so that a coat's thin lobe costs one division.
fn V_Kelemen(LoH: f32) -> f32 {
    return 0.25 / (LoH * LoH);
}

// The coat's specular lobe (Filament's clear coat lobe; KHR_materials_clearcoat): GGX at the
// coat's alpha a (its perceptual roughness squared, at least brdf_standard's floor), Kelemen's
// visibility, and Schlick's Fresnel of a dielectric of IoR 1.5 (f0 = 0.04, f90 = 1), weighted by
// the coat's strength clear_coat in [0, 1]. D in Lagrange's form, as brdf_standard's.
fn clear_coat_specular(NoH: f32, NxH: vec3<f32>, LoH: f32, a: f32, clear_coat: f32) -> f32 {
    let fc = F_Schlick(vec3<f32>(0.04), 1.0, LoH).x * clear_coat;
    return D_GGX_Lagrange(NoH, NxH, a) * V_Kelemen(LoH) * fc;
}

// What the coat leaves of the layers below it, 1 - clear_coat F_coat(<l.h>) (Filament; the glTF
// extension's layering): the base's diffuse and specular are multiplied by it.
fn clear_coat_attenuation(LoH: f32, clear_coat: f32) -> f32 {
    return 1.0 - F_Schlick(vec3<f32>(0.04), 1.0, LoH).x * clear_coat;
}
