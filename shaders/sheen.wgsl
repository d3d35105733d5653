// Sheen: the retro-reflective lobe of cloth and dust, as KHR_materials_sheen and Filament layer
// it over the base: f_sheen = sheen_color D V, with Estevez & Kulla's "Charlie" distribution and
// Neubelt & Pettineo's visibility. a is the sheen's alpha, the square of its perceptual
// roughness. Needs common.wgsl.

// The "Charlie" distribution (Estevez & Kulla 2017, "Production Friendly Microfacet Sheen BRDF",
// eq. 2): D(h) = (2 + 1/a) sin(theta_h)^(1/a) / (2 pi), a power of sin^2 = 1 - NoH^2. WGSL's pow is
// exp2(y log2(x)), with no bound at x = 0, where the distribution is 0: selected, not computed.
fn D_Charlie(NoH: f32, a: f32) -> f32 {
    let inv_a = 1.0 / a;
    let sin2 = 1.0 - NoH * NoH;
    let power = select(pow(sin2, 0.5 * inv_a), 0.0, sin2 <= 0.0);
    return (2.0 + inv_a) * power * (0.5 * INV_PI);
}

// The sheen's visibility (Neubelt & Pettineo 2013, "Crafting a Next-Gen Material Pipeline for The
// Order: 1886"): V = 1 / (4 (NoL + NoV - NoL NoV)), a smooth stand-in for the Smith term of a
// distribution whose own has no closed form. NoV > 0, as brdf_standard guards it.
fn V_Neubelt(NoV: f32, NoL: f32) -> f32 {
    return 1.0 / (4.0 * (NoL + NoV - NoL * NoV));
}
