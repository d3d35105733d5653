// Anisotropic GGX: the standard lobe with a roughness of its own along the tangent t and the
// bitangent b (Burley 2012, "Physically-Based Shading at Disney", appendix B; KHR_materials_
// anisotropy). at and ab are the two axes' alpha; with at = ab = a both reduce to brdf.wgsl's
// isotropic terms. ToH is dot(t, h), and so on. Needs common.wgsl.

// The distribution (Burley 2012, eq. 13): D = 1 / (pi at ab (ToH^2/at^2 + BoH^2/ab^2 + NoH^2)^2).
// Multiplying the sum by (at ab)^2 leaves no quotient inside it: D = (at ab)^3 / (pi d^2) with
// d = (ab ToH)^2 + (at BoH)^2 + (at ab NoH)^2, a sum of squares, which does not cancel.
fn D_GGX_Anisotropic(NoH: f32, ToH: f32, BoH: f32, at: f32, ab: f32) -> f32 {
    let a2 = at * ab;
    let x = ab * ToH;
    let y = at * BoH;
    let z = a2 * NoH;
    let d = x * x + y * y + z * z;
    return a2 * a2 * a2 / (PI * d * d);
}

// Height-correlated Smith visibility V = G2 / (4 NoV NoL) for anisotropic GGX (Heitz 2014,
// "Understanding the Masking-Shadowing Function", eq. 99 with the anisotropic Lambda of
// section 5.3): V = 0.5 / (NoL |(at ToV, ab BoV, NoV)| + NoV |(at ToL, ab BoL, NoL)|).
fn V_SmithGGXCorrelated_Anisotropic(at: f32, ab: f32, ToV: f32, BoV: f32, ToL: f32, BoL: f32, NoV: f32, NoL: f32) -> f32 {
    let lambda_v = NoL * length(vec3<f32>(at * ToV, ab * BoV, NoV));
    let lambda_l = NoV * length(vec3<f32>(at * ToL, ab * BoL, NoL));
    return 0.5 / (lambda_v + lambda_l);
}
