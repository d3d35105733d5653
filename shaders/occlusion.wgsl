// The occlusion of image based lighting's specular lobe by the ambient occlusion of a surface.

// Specular occlusion from ambient occlusion (Lagarde & de Rousiers 2014, "Moving Frostbite to
// Physically Based Rendering", section 4.10.2, listing 26): a fit in the view cosine NoV, the
// visible fraction ao and the GGX width a (alpha, Frostbite's "roughness") that narrows the
// occlusion as the lobe sharpens. Multiplies the split sum's specular.
fn specular_occlusion(NoV: f32, ao: f32, a: f32) -> f32 {
    return saturate(pow(NoV + ao, exp2(-16.0 * a - 1.0)) - 1.0 + ao);
}
