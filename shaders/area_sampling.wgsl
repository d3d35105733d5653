// Monte Carlo illuminance of area lights: the integrals E = L * integral of <n.l>+ over the light
// that area.wgsl's closed forms and Frostbite's approximations stand for, estimated on a
// strata x strata grid of points over the light's parameter square, all shifted by one random
// offset (u0, u1) in [0, 1)^2 (a Cranley-Patterson rotation: averaged over the offset each
// estimate is unbiased, and the grid stratifies it). For reference renders, and to measure what
// ground truth costs on a GPU. No trigonometry: WGSL bounds sin and cos only to 2^-11 absolute,
// so angles come from a rational map of the circle. Positions are relative to the shading point.
// Needs common.wgsl, area.wgsl and sampling.wgsl.

// What one point p of an emitter, of outward (emitting) normal emitter_normal, contributes per
// unit area and unit luminance: <n.l>+ <-m.l>+ / d^2, l the direction to p. The second cosine is
// also the visibility of a convex emitter's own surface: its far side faces away.
fn area_element_illuminance(n: vec3<f32>, p: vec3<f32>, emitter_normal: vec3<f32>) -> f32 {
    let sqr_distance = dot(p, p);
    let l = p * inverseSqrt(sqr_distance);
    return max(dot(n, l), 0.0) * max(-dot(emitter_normal, l), 0.0) / sqr_distance;
}

// A sphere light by its cap of directions: the cap's points projected onto the plane across its
// axis fill a disk of radius sin(sigma), sampled on the grid (points outside the unit disk drop
// out), each direction weighted by d omega / (dx dy) = 1 / cos of its angle to the axis. Inside
// the sphere every direction sees it: E = pi L.
fn sphere_light_illuminance_mc(n: vec3<f32>, to_light: vec3<f32>, radius: f32, luminance: f32, strata: f32, u0: f32, u1: f32) -> f32 {
    let sqr_distance = dot(to_light, to_light);
    if (sqr_distance <= radius * radius) {
        return PI * luminance;
    }
    let w = to_light * inverseSqrt(sqr_distance);
    let t1 = orthonormal_tangent(w);
    let t2 = cross(w, t1);
    let sin_sigma_sqr = min(radius * radius / sqr_distance, MAX_SIN_SIGMA_SQR);
    let sin_sigma = sqrt(sin_sigma_sqr);
    var sum = 0.0;
    for (var i = 0.0; i < strata; i += 1.0) {
        for (var j = 0.0; j < strata; j += 1.0) {
            let a = 2.0 * (i + u0) / strata - 1.0;
            let b = 2.0 * (j + u1) / strata - 1.0;
            let r2 = a * a + b * b;
            if (r2 <= 1.0) {
                let z = sqrt(1.0 - sin_sigma_sqr * r2);
                let l = (t1 * a + t2 * b) * sin_sigma + w * z;
                sum += max(dot(n, l), 0.0) / z;
            }
        }
    }
    return luminance * 4.0 * sin_sigma_sqr * sum / (strata * strata);
}

// A one-sided disk light by its area: the unit disk sampled on the grid of [-1, 1]^2, scaled to the
// radius in the disk's plane.
fn disk_light_illuminance_mc(n: vec3<f32>, to_light: vec3<f32>, light_normal: vec3<f32>, radius: f32, luminance: f32, strata: f32, u0: f32, u1: f32) -> f32 {
    let t1 = orthonormal_tangent(light_normal);
    let t2 = cross(light_normal, t1);
    var sum = 0.0;
    for (var i = 0.0; i < strata; i += 1.0) {
        for (var j = 0.0; j < strata; j += 1.0) {
            let a = 2.0 * (i + u0) / strata - 1.0;
            let b = 2.0 * (j + u1) / strata - 1.0;
            if (a * a + b * b <= 1.0) {
                let p = to_light + (t1 * a + t2 * b) * radius;
                sum += area_element_illuminance(n, p, light_normal);
            }
        }
    }
    return luminance * 4.0 * radius * radius * sum / (strata * strata);
}

// A one-sided rectangle light (emitting towards right x up) by its area.
fn rectangle_light_illuminance_mc(n: vec3<f32>, to_light: vec3<f32>, right: vec3<f32>, up: vec3<f32>, half_width: f32, half_height: f32, luminance: f32, strata: f32, u0: f32, u1: f32) -> f32 {
    let m = cross(right, up);
    var sum = 0.0;
    for (var i = 0.0; i < strata; i += 1.0) {
        for (var j = 0.0; j < strata; j += 1.0) {
            let x = 2.0 * (i + u0) / strata - 1.0;
            let y = 2.0 * (j + u1) / strata - 1.0;
            let p = to_light + right * (half_width * x) + up * (half_height * y);
            sum += area_element_illuminance(n, p, m);
        }
    }
    return luminance * 4.0 * half_width * half_height * sum / (strata * strata);
}

// A tube light, the capsule of the given radius around the segment p0 p1, by its area: the
// cylinder's body (axial position x, angle from y: dA = length dx radius d theta) and the two
// hemispherical end caps (height x along the axis, uniform in area by Archimedes' hat-box
// theorem: dA = radius^2 dx d theta), every grid point used once for each of the three parts.
fn tube_light_illuminance_mc(n: vec3<f32>, p0: vec3<f32>, p1: vec3<f32>, radius: f32, luminance: f32, strata: f32, u0: f32, u1: f32) -> f32 {
    let along = p1 - p0;
    let sqr_length = dot(along, along);
    // The axis; below a length of 1e-15 the capsule is a sphere, whose frame is arbitrary (and
    // along * inverseSqrt(1e-30) would not be a unit vector).
    let w = select(vec3<f32>(0.0, 0.0, 1.0), along * inverseSqrt(max(sqr_length, 1e-30)), sqr_length > 1e-30);
    let t1 = orthonormal_tangent(w);
    let t2 = cross(w, t1);
    var body = 0.0;
    var caps = 0.0;
    for (var i = 0.0; i < strata; i += 1.0) {
        for (var j = 0.0; j < strata; j += 1.0) {
            let x = (i + u0) / strata;
            let c = circle_point((j + u1) / strata);
            let outward = t1 * c.x + t2 * c.y;
            body += area_element_illuminance(n, p0 + along * x + outward * radius, outward) * c.z;
            let rim = sqrt(max(1.0 - x * x, 0.0));
            let cap1 = outward * rim + w * x;
            let cap0 = outward * rim - w * x;
            caps += (area_element_illuminance(n, p1 + cap1 * radius, cap1) + area_element_illuminance(n, p0 + cap0 * radius, cap0)) * c.z;
        }
    }
    return luminance * radius * (sqrt(sqr_length) * body + radius * caps) / (strata * strata);
}
