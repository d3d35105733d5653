// The bakes of image based lighting, as functions of one texel each so that the GPU bake and its
// checks run the same code: the split sum's pre-integrated DFG terms (Karis 2013, "Real Shading
// in Unreal Engine 4"; Frostbite section 4.9.2, listing 24) and the prefiltered radiance. Estimates are deterministic
// quadratures over the Hammersley set, in the frame where n = +z and v lies in the xz-plane.
// Needs common.wgsl, brdf.wgsl and sampling.wgsl.

// A GGX half vector for the sample point u, and the weight its azimuth carries: <n.h> by
// inverting GGX's distribution of it (Walter et al. 2007, eq. 35: pdf(h) = D(h) <n.h>), with
// sin^2 = a^2 u.x / (1 + (a^2 - 1) u.x) computed directly, not as 1 - cos^2, which cancels at
// small a. circle_point's azimuth is not uniform: w = (d phi / dy) / (2 pi) re-weights it.
fn ggx_half_vector(u: vec2<f32>, a: f32) -> vec4<f32> {
    let q = 1.0 / (1.0 + (a * a - 1.0) * u.x);
    let cos_theta = sqrt((1.0 - u.x) * q);
    let sin_theta = sqrt(a * a * u.x * q);
    let phi = circle_point(u.y);
    return vec4<f32>(sin_theta * phi.x, sin_theta * phi.y, cos_theta, phi.z * (0.5 * INV_PI));
}

// A cosine-distributed direction (pdf <n.l> / pi) for the sample point u, and its azimuth's
// weight as above: sin^2 theta = u.x (Malley's method).
fn cosine_direction(u: vec2<f32>) -> vec4<f32> {
    let sin_theta = sqrt(u.x);
    let phi = circle_point(u.y);
    return vec4<f32>(sin_theta * phi.x, sin_theta * phi.y, sqrt(1.0 - u.x), phi.z * (0.5 * INV_PI));
}

// A GGX visible normal for the view v = (sin, 0, cos) and the sample point u, and its azimuth's
// weight: Heitz 2018 ("Sampling the GGX Distribution of Visible Normals", listing 1) with the
// disk's angle from circle_point. The view is stretched by a into the hemisphere configuration;
// there the frame's first tangent (0, 1, 0) is perpendicular to every view in the xz-plane, so
// no branch is needed; the disk point is squeezed towards the visible half and lifted, then the
// normal unstretched.
fn ggx_visible_normal(v: vec3<f32>, u: vec2<f32>, a: f32) -> vec4<f32> {
    // x * inverseSqrt(dot(x, x)) rather than normalize(x): WGSL's normalize inherits the errors
    // of x / (1 / inverseSqrt), two more roundings than this.
    let stretched = vec3<f32>(a * v.x, 0.0, v.z);
    let vh = stretched * inverseSqrt(dot(stretched, stretched));
    let t2_axis = vec3<f32>(-vh.z, 0.0, vh.x);
    let disk = circle_point(u.y);
    let radius = sqrt(u.x);
    let t1 = radius * disk.x;
    let s = 0.5 * (1.0 + vh.z);
    let t2 = (1.0 - s) * sqrt(1.0 - t1 * t1) + s * radius * disk.y;
    let lift = sqrt(max(0.0, 1.0 - t1 * t1 - t2 * t2));
    let nh = vec3<f32>(0.0, t1, 0.0) + t2 * t2_axis + lift * vh;
    let unstretched = vec3<f32>(a * nh.x, a * nh.y, max(nh.z, 0.0));
    let h = unstretched * inverseSqrt(dot(unstretched, unstretched));
    return vec4<f32>(h, disk.z * (0.5 * INV_PI));
}

// The three integrals the split sum pre-integrates, for <n.v> = NoV and roughness r:
// x = DFG1 = integral of (1 - Fc) V D <n.l>, y = DFG2 = integral of Fc V D <n.l>, Fc = (1 - <l.h>)^5
// (so that the specular albedo is f0 DFG1 + f90 DFG2), and z = the integral of Fd_Burley <n.l>
// (the renormalized Burley albedo). Specular by sampling GGX's visible normals: l the mirror of
// v about h has pdf G1(v) D / (4 <n.v>), so V D <n.l> / pdf = G2 / G1(v)
// = 2 V <n.l> (<n.v> + sqrt(a^2 + (1 - a^2) <n.v>^2)), at most 1: the estimate stays bounded at
// grazing views, where sampling D alone wastes most points below the horizon. Diffuse by cosine
// sampling, where Fd <n.l> / pdf = pi Fd. sample_count points each, and the sums divided by the
// sum of the azimuths' weights, not by their count: that ratio makes the azimuth's quadrature
// exact for an integrand that does not depend on it (r = 0 gives 1 - Fc exactly).
fn dfg_integrals(NoV: f32, perceptual_roughness: f32, sample_count: f32) -> vec3<f32> {
    let a = perceptual_roughness * perceptual_roughness;
    // sin = sqrt((1 - NoV)(1 + NoV)): 1 - NoV is exact (Sterbenz), 1 - NoV^2 would cancel.
    let v = vec3<f32>(sqrt((1.0 - NoV) * (1.0 + NoV)), 0.0, NoV);
    let two_over_G1 = NoV + sqrt(a * a + (1.0 - a * a) * NoV * NoV);
    let n = u32(sample_count);
    var dfg = vec3<f32>(0.0);
    var weight_sum = 0.0;
    for (var i = 0u; i < n; i++) {
        let u = hammersley(i, n);
        let h = ggx_visible_normal(v, u, a);
        weight_sum += h.w;
        let VoH = dot(v, h.xyz);
        let NoL = 2.0 * VoH * h.z - NoV;
        if (NoL > 0.0 && VoH > 0.0) {
            let specular = 2.0 * V_SmithGGXCorrelated(NoV, NoL, a) * NoL * two_over_G1 * h.w;
            // 1 - <v.h> = |v - h|^2 / 2 for unit vectors: no cancellation as h nears v, and
            // 1 - Fc cancels only where Fc nears 1 and the term is small.
            let d = v - h.xyz;
            let Fc = pow5(0.5 * dot(d, d));
            dfg.x += (1.0 - Fc) * specular;
            dfg.y += Fc * specular;
        }
        let l = cosine_direction(u);
        let LoH = sqrt(0.5 + 0.5 * dot(v, l.xyz));
        dfg.z += PI * Fd_Burley(NoV, l.z, LoH, perceptual_roughness) * l.w;
    }
    return dfg / weight_sum;
}

// Prefiltered radiance LD: the environment seen through the GGX lobe of roughness r around the
// direction n, with the view along n as the split sum assumes (v = n = the mirror direction;
// Karis 2013): the sum of L(l) <n.l> over GGX-sampled l, divided by the sum of <n.l>. Filtered
// importance sampling (Krivanek & Colbert 2008): each sample reads the level whose texels
// subtend its share of the lobe, lod = 0.5 log2(Omega_s / Omega_p) with Omega_s = 1 / (N pdf)
// and Omega_p = 4 pi / (6 w^2) at level 0. With v = n, pdf(l) = D(h) / 4, and D at the sampled h
// is 1 / (pi a^2 q^2), q = 1 / (1 + (a^2 - 1) u.x) as in ggx_half_vector, so that
// lod = log2(a q w sqrt(6 / N)). For r > 0: at r = 0, LD is the environment itself.
fn prefiltered_radiance(environment: texture_cube<f32>, environment_sampler: sampler, n: vec3<f32>, perceptual_roughness: f32, sample_count: f32) -> vec3<f32> {
    let a = perceptual_roughness * perceptual_roughness;
    let lod_scale = a * f32(textureDimensions(environment).x) * sqrt(6.0 / sample_count);
    let t1 = orthonormal_tangent(n);
    let t2 = cross(n, t1);
    let count = u32(sample_count);
    var radiance = vec3<f32>(0.0);
    var weight = 0.0;
    for (var i = 0u; i < count; i++) {
        let u = hammersley(i, count);
        let h = ggx_half_vector(u, a);
        let NoL = 2.0 * h.z * h.z - 1.0;
        if (NoL > 0.0) {
            let l = 2.0 * h.z * (h.x * t1 + h.y * t2 + h.z * n) - n;
            let q = 1.0 / (1.0 + (a * a - 1.0) * u.x);
            let lod = max(log2(lod_scale * q), 0.0);
            radiance += textureSampleLevel(environment, environment_sampler, l, lod).rgb * NoL * h.w;
            weight += NoL * h.w;
        }
    }
    return radiance / weight;
}

// The direction of the point (s, t) in [0, 1]^2 of cube face `face`, in Vulkan's face order and
// orientation (+x, -x, +y, -y, +z, -z; Vulkan spec 16.5.4, "Cube Map Face Selection"), not
// normalized: the inverse of the device's face selection.
fn face_direction(face: u32, s: f32, t: f32) -> vec3<f32> {
    let sc = 2.0 * s - 1.0;
    let tc = 2.0 * t - 1.0;
    if (face == 0u) {
        return vec3<f32>(1.0, -tc, -sc);
    } else if (face == 1u) {
        return vec3<f32>(-1.0, -tc, sc);
    } else if (face == 2u) {
        return vec3<f32>(sc, 1.0, tc);
    } else if (face == 3u) {
        return vec3<f32>(sc, -1.0, -tc);
    } else if (face == 4u) {
        return vec3<f32>(sc, -tc, 1.0);
    }
    return vec3<f32>(-sc, -tc, -1.0);
}

// The real spherical harmonic k (0-8, in irradiance_sh9's order) at the unit direction d
// (Ramamoorthi & Hanrahan 2001, eq. 3; normalizations to f32 precision).
fn sh9_basis(d: vec3<f32>, k: u32) -> f32 {
    if (k == 0u) {
        return 0.2820947918;
    } else if (k == 1u) {
        return 0.4886025119 * d.y;
    } else if (k == 2u) {
        return 0.4886025119 * d.z;
    } else if (k == 3u) {
        return 0.4886025119 * d.x;
    } else if (k == 4u) {
        return 1.0925484306 * d.x * d.y;
    } else if (k == 5u) {
        return 1.0925484306 * d.y * d.z;
    } else if (k == 6u) {
        return 0.3153915653 * (3.0 * d.z * d.z - 1.0);
    } else if (k == 7u) {
        return 1.0925484306 * d.x * d.z;
    }
    return 0.5462742153 * (d.x * d.x - d.y * d.y);
}

// One face's share of the environment's projection onto the spherical harmonic `coefficient`:
// the sum over the face's level-0 texels of L Y_k d omega, L fetched at the texel's centre (where
// a bilinear fetch returns the texel itself) and d omega = (2 / w)^2 / (1 + x^2 + y^2)^(3/2),
// the solid angle of the texel's face area seen from the cube's centre by the midpoint rule.
// (The exact solid angle is a difference of four atan terms, which WGSL's atan2, 4096 ULP, ruins
// for small texels.) Summed over the six faces: c_k = integral of L Y_k, the input of
// irradiance_sh9.
fn sh9_projection(environment: texture_cube<f32>, environment_sampler: sampler, face: f32, coefficient: f32) -> vec3<f32> {
    let w = textureDimensions(environment).x;
    let texel_area = 4.0 / f32(w * w);
    let f = u32(face);
    let k = u32(coefficient);
    var sum = vec3<f32>(0.0);
    for (var j = 0u; j < w; j++) {
        for (var i = 0u; i < w; i++) {
            let d = face_direction(f, (f32(i) + 0.5) / f32(w), (f32(j) + 0.5) / f32(w));
            let sqr_length = dot(d, d);
            let solid_angle = texel_area * inverseSqrt(sqr_length) / sqr_length;
            let radiance = textureSampleLevel(environment, environment_sampler, d, 0.0).rgb;
            sum += radiance * (sh9_basis(d * inverseSqrt(sqr_length), k) * solid_angle);
        }
    }
    return sum;
}
