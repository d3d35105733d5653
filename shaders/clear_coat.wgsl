// Clear coat: a second, dielectric specular lobe over the base (KHR_materials_clearcoat;
// Filament's clear coat model). Needs common.wgsl.

// Kelemen & Szirmay-Kalos's visibility (2001, "A Microfacet Based Coupled Specular-Matte BRDF
// Model with Importance Sampling"): V = 1 / (4 LoH^2), the Cook-Torrance geometry term over
// 4 NoL NoV approximated so that a coat's thin lobe costs one division.
fn V_Kelemen(LoH: f32) -> f32 {
    return 0.25 / (LoH * LoH);
}
