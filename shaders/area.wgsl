// Area lights (Frostbite section 4.7, Lagarde & de Rousiers 2014): spheres, disks, rectangles and
// tubes of uniform luminance L [cd/m^2]. Each gives the illuminance E it casts, for the diffuse
// lobe, and a representative point for the specular lobe (Karis 2013): sphere lights on the
// mirror ray or on Frostbite's dominant direction, the others on the dominant direction.
// Positions are relative to the shading point.
// Needs common.wgsl and brdf.wgsl.

// pi^2, written out: naga folds a constant expression such as PI * PI into one f32, whose
// rounding need not contain the exact product.
const PI_SQR: f32 = 9.86960440108936;

// Luminance of a light of luminous power phi [lm] spread over its emitting area A, every point
// a Lambertian emitter (phi = L pi A; Frostbite 4.7.1, table 8).
fn sphere_light_luminance(luminous_power: f32, radius: f32) -> f32 {
    return luminous_power / (4.0 * PI_SQR * radius * radius);
}
fn disk_light_luminance(luminous_power: f32, radius: f32) -> f32 {
    return luminous_power / (PI_SQR * radius * radius);
}
fn rectangle_light_luminance(luminous_power: f32, width: f32, height: f32) -> f32 {
    return luminous_power / (PI * width * height);
}
// A tube: a cylinder of the given radius and length closed by two half-spheres,
// A = 2 pi r length + 4 pi r^2.
fn tube_light_luminance(luminous_power: f32, radius: f32, length: f32) -> f32 {
    return luminous_power / (2.0 * PI_SQR * radius * (length + 2.0 * radius));
}

// The largest sin^2 of a cap's angular radius the cap formula is taken to: at 1 the cotangent
// below is 0 and the point is on the light (Frostbite's own clamp, 4.7.2).
const MAX_SIN_SIGMA_SQR: f32 = 0.9999;

// Illuminance, for luminance 1, of a spherical cap of angular radius sigma whose centre is at
// angle theta from n, clipped by the horizon (Snyder 1996; Frostbite 4.7.2, eq. 44-45). Wholly
// above the horizon it is pi sin^2(sigma) cos(theta); wholly below, 0.
fn illuminance_sphere_or_disk(cos_theta: f32, sin_sigma_sqr: f32) -> f32 {
    if (cos_theta * cos_theta > sin_sigma_sqr) {
        return PI * sin_sigma_sqr * saturate(cos_theta);
    }
    // The cap meets the horizon: cos^2(theta) <= sin^2(sigma) < 1 here, so sin(theta) > 0 and
    // Frostbite's clamp of cos(theta) to +-0.999 is not needed.
    let sin_theta = sqrt(1.0 - cos_theta * cos_theta);
    let x = sqrt(1.0 / sin_sigma_sqr - 1.0);
    let y = clamp(-x * (cos_theta / sin_theta), -1.0, 1.0);
    let sin_theta_sqrt_y = sin_theta * sqrt(1.0 - y * y);
    let e = (cos_theta * acos_from_atan(y) - x * sin_theta_sqrt_y) * sin_sigma_sqr + atan(sin_theta_sqrt_y / x);
    return max(e, 0.0);
}

// A sphere light of the given radius centred at to_light. Inside the sphere every direction sees
// the emitter: E = pi L.
fn sphere_light_illuminance(n: vec3<f32>, to_light: vec3<f32>, radius: f32, luminance: f32) -> f32 {
    let sqr_distance = dot(to_light, to_light);
    let sqr_radius = radius * radius;
    if (sqr_distance <= sqr_radius) {
        return PI * luminance;
    }
    let cos_theta = dot(n, to_light) * inverseSqrt(sqr_distance);
    let sin_sigma_sqr = min(sqr_radius / sqr_distance, MAX_SIN_SIGMA_SQR);
    return luminance * illuminance_sphere_or_disk(cos_theta, sin_sigma_sqr);
}

// A one-sided disk light: the cap it subtends when seen head-on, sin^2(sigma) = r^2 / (r^2 + d^2),
// times the cosine of its normal with the direction to the point (Frostbite 4.7.2, eq. 46): exact
// head-on, an approximation when tilted, which `pbrcheck bench lights` measures.
fn disk_light_illuminance(n: vec3<f32>, to_light: vec3<f32>, light_normal: vec3<f32>, radius: f32, luminance: f32) -> f32 {
    let sqr_distance = dot(to_light, to_light);
    let inv_distance = inverseSqrt(sqr_distance);
    let facing = saturate(dot(light_normal, -to_light) * inv_distance);
    let cos_theta = dot(n, to_light) * inv_distance;
    let sqr_radius = radius * radius;
    let sin_sigma_sqr = min(sqr_radius / (sqr_radius + sqr_distance), MAX_SIN_SIGMA_SQR);
    return luminance * facing * illuminance_sphere_or_disk(cos_theta, sin_sigma_sqr);
}

// Solid angle of the spherical quadrilateral with corners p0..p3 (in order): its interior angles
// less 2 pi (Girard's theorem), each the angle between neighbouring edge planes (acos through
// atan, bounded at right angles and at +-1: common.wgsl).
fn rectangle_solid_angle(p0: vec3<f32>, p1: vec3<f32>, p2: vec3<f32>, p3: vec3<f32>) -> f32 {
    let n0 = normalize(cross(p0, p1));
    let n1 = normalize(cross(p1, p2));
    let n2 = normalize(cross(p2, p3));
    let n3 = normalize(cross(p3, p0));
    let g0 = acos_from_atan(clamp(dot(-n0, n1), -1.0, 1.0));
    let g1 = acos_from_atan(clamp(dot(-n1, n2), -1.0, 1.0));
    let g2 = acos_from_atan(clamp(dot(-n2, n3), -1.0, 1.0));
    let g3 = acos_from_atan(clamp(dot(-n3, n0), -1.0, 1.0));
    return max(g0 + g1 + g2 + g3 - 2.0 * PI, 0.0);
}

// A one-sided rectangle light emitting towards right x up: Frostbite's approximation (4.7.3,
// eq. 49), its solid angle times the mean of <n.l> over the four corners and the centre.
// 0 seen from behind. Its corners p0..p3 wind counter-clockwise as seen from the side it emits
// to (Girard's solid angle does not care; Lambert's form factor below does).
fn rectangle_light_illuminance(n: vec3<f32>, to_light: vec3<f32>, right: vec3<f32>, up: vec3<f32>, half_width: f32, half_height: f32, luminance: f32) -> f32 {
    if (dot(cross(right, up), to_light) >= 0.0) {
        return 0.0;
    }
    let w = right * half_width;
    let h = up * half_height;
    let p0 = to_light - w + h;
    let p1 = to_light + w + h;
    let p2 = to_light + w - h;
    let p3 = to_light - w - h;
    let solid_angle = rectangle_solid_angle(p0, p1, p2, p3);
    let cosines = saturate(dot(normalize(p0), n)) + saturate(dot(normalize(p1), n)) + saturate(dot(normalize(p2), n)) + saturate(dot(normalize(p3), n)) + saturate(dot(normalize(to_light), n));
    return luminance * solid_angle * 0.2 * cosines;
}

// The edge term of Lambert's polygon form factor for the arc from a to b: the angle between them
// times the n-component of the unit normal of their plane, theta (a x b).n / |a x b|.
fn form_factor_edge(n: vec3<f32>, a: vec3<f32>, b: vec3<f32>) -> f32 {
    let ua = normalize(a);
    let ub = normalize(b);
    let c = cross(ua, ub);
    let s = length(c);
    let theta = acos_from_atan(clamp(dot(ua, ub), -1.0, 1.0));
    // theta / sin(theta) tends to 1 as the arc shrinks
    let k = select(1.0, theta / s, s > 1e-7);
    return k * dot(c, n);
}

// Where the segment from p (above the horizon, n.p > 0) to q (below) crosses it.
fn horizon_crossing(n: vec3<f32>, p: vec3<f32>, q: vec3<f32>) -> vec3<f32> {
    let zp = dot(n, p);
    let zq = dot(n, q);
    return p + (q - p) * (zp / (zp - zq));
}

// The part of one polygon edge p -> q above the horizon, as a form-factor term.
fn clipped_edge(n: vec3<f32>, p: vec3<f32>, q: vec3<f32>) -> f32 {
    let above_p = dot(n, p) > 0.0;
    let above_q = dot(n, q) > 0.0;
    if (above_p && above_q) {
        return form_factor_edge(n, p, q);
    }
    if (above_p) {
        return form_factor_edge(n, p, horizon_crossing(n, p, q));
    }
    if (above_q) {
        return form_factor_edge(n, horizon_crossing(n, q, p), q);
    }
    return 0.0;
}

// The same rectangle's exact illuminance: Lambert's form factor of the polygon clipped to the
// upper hemisphere, E / L = 1/2 sum_i theta_i (n . unit normal of edge i) (Lambert 1760; Arvo
// 1995). Clipping a convex polygon by a plane adds one edge along the horizon, from where the
// polygon goes below to where it comes back.
fn rectangle_light_illuminance_exact(n: vec3<f32>, to_light: vec3<f32>, right: vec3<f32>, up: vec3<f32>, half_width: f32, half_height: f32, luminance: f32) -> f32 {
    if (dot(cross(right, up), to_light) >= 0.0) {
        return 0.0;
    }
    let w = right * half_width;
    let h = up * half_height;
    let p0 = to_light - w + h;
    let p1 = to_light + w + h;
    let p2 = to_light + w - h;
    let p3 = to_light - w - h;
    var sum = clipped_edge(n, p0, p1) + clipped_edge(n, p1, p2) + clipped_edge(n, p2, p3) + clipped_edge(n, p3, p0);
    // The horizon edge runs from where the boundary goes below the horizon to where it comes back.
    var leaves = vec3<f32>(0.0);
    var returns = vec3<f32>(0.0);
    var crossed = false;
    if (dot(n, p0) > 0.0 && dot(n, p1) <= 0.0) { leaves = horizon_crossing(n, p0, p1); crossed = true; }
    if (dot(n, p1) > 0.0 && dot(n, p2) <= 0.0) { leaves = horizon_crossing(n, p1, p2); crossed = true; }
    if (dot(n, p2) > 0.0 && dot(n, p3) <= 0.0) { leaves = horizon_crossing(n, p2, p3); crossed = true; }
    if (dot(n, p3) > 0.0 && dot(n, p0) <= 0.0) { leaves = horizon_crossing(n, p3, p0); crossed = true; }
    if (dot(n, p1) > 0.0 && dot(n, p0) <= 0.0) { returns = horizon_crossing(n, p1, p0); }
    if (dot(n, p2) > 0.0 && dot(n, p1) <= 0.0) { returns = horizon_crossing(n, p2, p1); }
    if (dot(n, p3) > 0.0 && dot(n, p2) <= 0.0) { returns = horizon_crossing(n, p3, p2); }
    if (dot(n, p0) > 0.0 && dot(n, p3) <= 0.0) { returns = horizon_crossing(n, p0, p3); }
    if (crossed) {
        sum += form_factor_edge(n, leaves, returns);
    }
    return luminance * max(0.5 * sum, 0.0);
}

// The point of the segment from p0 to p1 nearest the shading point (the origin); a zero-length
// segment is its one point (the max keeps the division bounded).
fn closest_point_on_segment(p0: vec3<f32>, p1: vec3<f32>) -> vec3<f32> {
    let ab = p1 - p0;
    let t = saturate(-dot(p0, ab) / max(dot(ab, ab), 1e-30));
    return p0 + ab * t;
}

// A tube light from p0 to p1 of the given radius, as Frostbite builds it (4.7.4): its body seen
// from the side is a rectangle of the tube's length and diameter turned to face the point, and its
// two end caps together are a sphere, placed at the point of the axis nearest the shading point
// (Frostbite's sphere term is the cap's pi L sin^2(sigma) <n.l>; this one is the whole cap,
// horizon included). Seen along its axis the body has no rectangle.
fn tube_light_illuminance(n: vec3<f32>, p0: vec3<f32>, p1: vec3<f32>, radius: f32, luminance: f32) -> f32 {
    let caps = sphere_light_illuminance(n, closest_point_on_segment(p0, p1), radius, luminance);
    let along = p1 - p0;
    let centre = 0.5 * (p0 + p1);
    // right = the axis, up = axis x centre: right x up points from the tube to the point
    let side = cross(along, centre);
    let side2 = dot(side, side);
    if (side2 <= 1e-30 * dot(along, along) * dot(centre, centre)) {
        return caps;
    }
    let right = along * inverseSqrt(dot(along, along));
    let up = side * inverseSqrt(side2);
    let body = rectangle_light_illuminance(n, centre, right, up, 0.5 * length(along), radius, luminance);
    return body + caps;
}

// Frostbite's dominant direction for area lights (4.7.5): the mirror direction pulled towards n
// as the lobe widens, lerp(n, r, 1 - a), since the lobe's peak leaves the mirror direction at high
// roughness (the off-specular peak).
fn specular_dominant_dir_area(n: vec3<f32>, r_dir: vec3<f32>, a: f32) -> vec3<f32> {
    return normalize(mix(n, r_dir, 1.0 - a));
}

// The direction to the point of the sphere nearest the ray along ray_dir (Karis 2013): the point of
// the ray closest to the centre, and the sphere's point towards it.
fn sphere_representative_direction(ray_dir: vec3<f32>, to_light: vec3<f32>, radius: f32) -> vec3<f32> {
    let center_to_ray = dot(to_light, ray_dir) * ray_dir - to_light;
    let offset = saturate(radius * inverseSqrt(max(dot(center_to_ray, center_to_ray), 1e-30)));
    return normalize(to_light + center_to_ray * offset);
}

// Karis 2013's energy normalization for a representative point: a light of radius R at distance
// d widens the lobe to a' = saturate(a + R / (2 d)), and (a / a')^2 keeps the lobe's energy.
fn sphere_normalization(a: f32, radius: f32, sqr_distance: f32) -> f32 {
    let a_widened = saturate(a + 0.5 * radius * inverseSqrt(sqr_distance));
    return (a / a_widened) * (a / a_widened);
}

// The specular lobe f(v, l) at the representative direction l times the illuminance e the light
// casts, as if all of it arrived from l; `normalization` carries the lobe's widening (Karis 2013).
fn representative_point_specular(n: vec3<f32>, v: vec3<f32>, l: vec3<f32>, illuminance: f32, f0: vec3<f32>, f90: f32, a: f32, normalization: f32) -> vec3<f32> {
    let h = half_vector(n, v, l);
    let NoV = abs(dot(n, v)) + 1e-5;
    let NoL = saturate(dot(n, l));
    let NoH = saturate(dot(n, h));
    let LoH = saturate(dot(l, h));
    let lobe = D_GGX_Lagrange(NoH, cross(n, h), a) * V_SmithGGXCorrelated(NoV, NoL, a) * normalization;
    return F_Schlick(f0, f90, LoH) * (lobe * illuminance);
}

// The specular lobe lit by a sphere light from the representative direction l, with
// E = L pi sin^2(sigma) <n.l>, the illuminance of a point light of the sphere's intensity there.
fn sphere_light_specular_from(n: vec3<f32>, v: vec3<f32>, l: vec3<f32>, to_light: vec3<f32>, radius: f32, luminance: f32, f0: vec3<f32>, f90: f32, a: f32) -> vec3<f32> {
    let sqr_distance = dot(to_light, to_light);
    let sin_sigma_sqr = min(radius * radius / sqr_distance, MAX_SIN_SIGMA_SQR);
    let illuminance = luminance * PI * sin_sigma_sqr * saturate(dot(n, l));
    return representative_point_specular(n, v, l, illuminance, f0, f90, a, sphere_normalization(a, radius, sqr_distance));
}

// Specular from a sphere light by Karis's representative point on the mirror ray.
fn sphere_light_specular(n: vec3<f32>, v: vec3<f32>, to_light: vec3<f32>, radius: f32, luminance: f32, f0: vec3<f32>, f90: f32, perceptual_roughness: f32) -> vec3<f32> {
    let r = clamp(perceptual_roughness, MIN_PERCEPTUAL_ROUGHNESS, 1.0);
    let l = sphere_representative_direction(reflect(-v, n), to_light, radius);
    return sphere_light_specular_from(n, v, l, to_light, radius, luminance, f0, f90, r * r);
}

// The same with the representative point on Frostbite's dominant direction instead of the mirror ray.
fn sphere_light_specular_dominant(n: vec3<f32>, v: vec3<f32>, to_light: vec3<f32>, radius: f32, luminance: f32, f0: vec3<f32>, f90: f32, perceptual_roughness: f32) -> vec3<f32> {
    let r = clamp(perceptual_roughness, MIN_PERCEPTUAL_ROUGHNESS, 1.0);
    let a = r * r;
    let ray = specular_dominant_dir_area(n, reflect(-v, n), a);
    let l = sphere_representative_direction(ray, to_light, radius);
    return sphere_light_specular_from(n, v, l, to_light, radius, luminance, f0, f90, a);
}

// Where the ray along ray_dir meets the plane through to_light with normal light_normal. A ray that
// runs parallel to the plane or away from it, or meets it farther than 2^16 light distances, is
// taken to that far point in its own direction within the plane, from the plane's foot point:
// past it the representative point of a bounded light no longer moves (once clamped, only the
// in-plane direction matters), and the cap keeps the point finite. The two branches agree where
// they meet, at t = 2^16 |to_light|.
fn ray_plane_point(ray_dir: vec3<f32>, to_light: vec3<f32>, light_normal: vec3<f32>) -> vec3<f32> {
    let along = dot(ray_dir, light_normal);
    let height = dot(to_light, light_normal);
    let far = 65536.0 * length(to_light);
    if (along * height > 0.0 && abs(height) < far * abs(along)) {
        return ray_dir * (height / along);
    }
    return light_normal * height + (ray_dir - light_normal * along) * far;
}

// Frostbite's representative point for a disk (4.7.5): where the dominant direction meets the
// disk's plane, pulled back onto the disk.
fn disk_representative_point(ray_dir: vec3<f32>, to_light: vec3<f32>, light_normal: vec3<f32>, radius: f32) -> vec3<f32> {
    let offset = ray_plane_point(ray_dir, to_light, light_normal) - to_light;
    return to_light + offset * min(1.0, radius * inverseSqrt(max(dot(offset, offset), 1e-30)));
}

// The same for a rectangle: the plane point clamped to the rectangle in its own axes.
fn rectangle_representative_point(ray_dir: vec3<f32>, to_light: vec3<f32>, right: vec3<f32>, up: vec3<f32>, half_width: f32, half_height: f32) -> vec3<f32> {
    let offset = ray_plane_point(ray_dir, to_light, cross(right, up)) - to_light;
    let x = clamp(dot(offset, right), -half_width, half_width);
    let y = clamp(dot(offset, up), -half_height, half_height);
    return to_light + right * x + up * y;
}

// The point of the axis from p0 to p1 nearest the ray along ray_dir (Karis 2013, eq. 19): with
// d = p1 - p0, t = ((r.p0)(r.d) - p0.d) / (|d|^2 - (r.d)^2), clamped to the segment. A ray parallel
// to the axis, or a zero-length axis, leaves t to the clamp (the max keeps the division bounded).
fn tube_representative_point(ray_dir: vec3<f32>, p0: vec3<f32>, p1: vec3<f32>) -> vec3<f32> {
    let d = p1 - p0;
    let rd = dot(ray_dir, d);
    let t = (dot(ray_dir, p0) * rd - dot(p0, d)) / max(dot(d, d) - rd * rd, 1e-30);
    return p0 + d * saturate(t);
}

// Specular from a disk light: the lobe at the representative point on Frostbite's dominant
// direction, lit by the disk's illuminance, widened as a sphere of the disk's radius would widen
// it (Karis's normalization; the disk's own is pbrcheck's choice, which `bench lights` measures).
fn disk_light_specular(n: vec3<f32>, v: vec3<f32>, to_light: vec3<f32>, light_normal: vec3<f32>, radius: f32, luminance: f32, f0: vec3<f32>, f90: f32, perceptual_roughness: f32) -> vec3<f32> {
    let r = clamp(perceptual_roughness, MIN_PERCEPTUAL_ROUGHNESS, 1.0);
    let a = r * r;
    let ray = specular_dominant_dir_area(n, reflect(-v, n), a);
    let l = normalize(disk_representative_point(ray, to_light, light_normal, radius));
    let illuminance = disk_light_illuminance(n, to_light, light_normal, radius, luminance);
    return representative_point_specular(n, v, l, illuminance, f0, f90, a, sphere_normalization(a, radius, dot(to_light, to_light)));
}

// Specular from a rectangle light, as for the disk, lit by Frostbite's rectangle illuminance and
// widened as by a sphere of the rectangle's area, R = 2 sqrt(w h / pi) for half sizes w and h.
fn rectangle_light_specular(n: vec3<f32>, v: vec3<f32>, to_light: vec3<f32>, right: vec3<f32>, up: vec3<f32>, half_width: f32, half_height: f32, luminance: f32, f0: vec3<f32>, f90: f32, perceptual_roughness: f32) -> vec3<f32> {
    let r = clamp(perceptual_roughness, MIN_PERCEPTUAL_ROUGHNESS, 1.0);
    let a = r * r;
    let ray = specular_dominant_dir_area(n, reflect(-v, n), a);
    let l = normalize(rectangle_representative_point(ray, to_light, right, up, half_width, half_height));
    let illuminance = rectangle_light_illuminance(n, to_light, right, up, half_width, half_height, luminance);
    let equal_area_radius = 2.0 * sqrt(half_width * half_height / PI);
    return representative_point_specular(n, v, l, illuminance, f0, f90, a, sphere_normalization(a, equal_area_radius, dot(to_light, to_light)));
}

// Specular from a tube light (Karis 2013): the axis point nearest the dominant direction, then the
// sphere of the tube's radius there as for a sphere light, lit by the tube's illuminance. The lobe
// widens across the axis by the radius ((a / a')^2, as for a sphere) and along it by the length,
// in one dimension only: a / a'' with a'' = saturate(a + length / (4 d)), the sphere's rule for the
// line's angular half-length (length / 2) / d.
fn tube_light_specular(n: vec3<f32>, v: vec3<f32>, p0: vec3<f32>, p1: vec3<f32>, radius: f32, luminance: f32, f0: vec3<f32>, f90: f32, perceptual_roughness: f32) -> vec3<f32> {
    let r = clamp(perceptual_roughness, MIN_PERCEPTUAL_ROUGHNESS, 1.0);
    let a = r * r;
    let ray = specular_dominant_dir_area(n, reflect(-v, n), a);
    let on_axis = tube_representative_point(ray, p0, p1);
    let l = sphere_representative_direction(ray, on_axis, radius);
    let illuminance = tube_light_illuminance(n, p0, p1, radius, luminance);
    let sqr_distance = dot(on_axis, on_axis);
    let a_along = saturate(a + 0.25 * length(p1 - p0) * inverseSqrt(sqr_distance));
    let normalization = sphere_normalization(a, radius, sqr_distance) * (a / a_along);
    return representative_point_specular(n, v, l, illuminance, f0, f90, a, normalization);
}
