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

// acos(x) for x in [-1, 1], through atan: WGSL bounds atan(x) for every x (4096 ULP), while acos
// inherits its bound from atan2(sqrt(1 - x^2), x), which has none where x = 0 or x = +-1 (atan2
// is bounded only for |x| >= 2^-126 and a normal first argument). acos(x) = 2 atan(sqrt((1 - x) /
// (1 + x))) for x >= 0, and pi minus that of -x below. The max keeps a quotient of 0 that WGSL's
// 2.5 ULP let round below it from sqrt's unbounded negative side.
fn acos_from_atan(x: f32) -> f32 {
    let s = abs(x);
    let half = atan(sqrt(max((1.0 - s) / (1.0 + s), 0.0)));
    return select(2.0 * half, PI - 2.0 * half, x < 0.0);
}
