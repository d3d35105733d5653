// An engine's microfacet BRDF: GGX, height-correlated Smith visibility, Schlick's Fresnel and
// Lambert's diffuse, with the names and parameters pbrcheck checks them by.

const ENGINE_PI: f32 = 3.14159265358979;

// GGX distribution of normals, with a bug pbrcheck must find: alpha where alpha^2 belongs in
// the numerator.
fn D_GGX(NoH: f32, a: f32) -> f32 {
    let a2 = a * a;
    let f = (NoH * a2 - NoH) * NoH + 1.0;
    return a / (ENGINE_PI * f * f);
}

// Height-correlated Smith visibility G2 / (4 NoV NoL) (Heitz 2014).
fn V_SmithGGXCorrelated(NoV: f32, NoL: f32, a: f32) -> f32 {
    let a2 = a * a;
    let lambda_v = NoL * sqrt((-NoV * a2 + NoV) * NoV + a2);
    let lambda_l = NoV * sqrt((-NoL * a2 + NoL) * NoL + a2);
    return 0.5 / (lambda_v + lambda_l);
}

// Schlick's Fresnel between f0 and f90 (Schlick 1994).
fn F_Schlick(f0: vec3<f32>, f90: f32, u: f32) -> vec3<f32> {
    let m = 1.0 - u;
    let m2 = m * m;
    return f0 + (vec3<f32>(f90) - f0) * (m2 * m2 * m);
}

// Lambertian diffuse for albedo 1.
fn Fd_Lambert() -> f32 {
    return 1.0 / ENGINE_PI;
}
