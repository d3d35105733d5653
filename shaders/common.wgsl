// pbrcheck shading library: constants and helpers shared by every other file.
// Concatenate this file first; the others use its names.

const PI: f32 = 3.14159265358979;
const INV_PI: f32 = 0.318309886183791;

// The perceptual-roughness floor of brdf_standard. Filament's desktop value (r >= 0.045 keeps
// a^2 = r^4 a normal f32); `pbrcheck check` measures why this value is stable and lower ones are not.
const MIN_PERCEPTUAL_ROUGHNESS: f32 = 0.045;

// x^5 by multiplication. pow(x, 5.0) is exp2(5 * log2(x)) in WGSL's accuracy rules, which has no
// bound at x = 0 (the black spot the original report saw at <l.h> = 1); this has none of that.
fn pow5(x: f32) -> f32 {
    let x2 = x * x;
    return x2 * x2 * x;
}

// 1 - (1 - u)^5, expanded by the binomial theorem and evaluated by Horner's rule:
// u (5 - 10u + 10u^2 - 5u^3 + u^4). Computing 1 - pow5(1 - u) instead cancels for small u and
// keeps only about -log2(5u) of f32's 24 bits.
fn one_minus_pow5_complement(u: f32) -> f32 {
    return u * (5.0 + u * (-10.0 + u * (10.0 + u * (-5.0 + u))));
}
