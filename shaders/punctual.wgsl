// Punctual lights in photometric units (Frostbite section 4.1, Lagarde & de Rousiers 2014).
// A light gives the illuminance E [lux] it casts on the surface; the luminance reflected towards
// v is f(v, l) E. Needs common.wgsl and brdf.wgsl.

// Luminous intensity [cd] of an isotropic point light of luminous power [lm]: I = phi / (4 pi).
fn point_light_intensity(luminous_power: f32) -> f32 {
    return luminous_power * (0.25 * INV_PI);
}

// Frostbite's spot keeps a point light's intensity whatever its cone (so that narrowing the cone
// does not brighten it): I = phi / pi (Frostbite 4.1.1, eq. 17).
fn spot_light_intensity(luminous_power: f32) -> f32 {
    return luminous_power * INV_PI;
}

// The window that brings the inverse-square falloff to 0 at the influence radius R:
// saturate(1 - (d^2 / R^2)^2)^2 (Frostbite 4.1.2, eq. 26).
fn smooth_distance_att(sqr_distance: f32, inv_sqr_att_radius: f32) -> f32 {
    let factor = sqr_distance * inv_sqr_att_radius;
    let smooth_factor = saturate(1.0 - factor * factor);
    return smooth_factor * smooth_factor;
}

// 1 / d^2, windowed. A real light has a size, so d is taken as at least 1 cm (Frostbite 4.1.2).
fn get_distance_att(unnormalized_light_vector: vec3<f32>, inv_sqr_att_radius: f32) -> f32 {
    let sqr_distance = dot(unnormalized_light_vector, unnormalized_light_vector);
    return smooth_distance_att(sqr_distance, inv_sqr_att_radius) / max(sqr_distance, 0.0001);
}

// The spot's cone: 0 outside the outer cone, 1 inside the inner one, a squared ramp between
// (Frostbite 4.1.2). scale = 1 / max(0.001, cos inner - cos outer), offset = -cos outer * scale.
fn get_angle_att(normalized_light_vector: vec3<f32>, spot_dir: vec3<f32>, light_angle_scale: f32, light_angle_offset: f32) -> f32 {
    let cd = dot(spot_dir, -normalized_light_vector);
    let attenuation = saturate(cd * light_angle_scale + light_angle_offset);
    return attenuation * attenuation;
}

// A point light of intensity I [cd] at to_light from the shading point: f(v, l) I att <n.l>, and
// nothing from below the horizon, where the BRDF is not evaluated (there l may be -v, whose half
// vector has no direction).
fn point_light(n: vec3<f32>, v: vec3<f32>, to_light: vec3<f32>, base_color: vec3<f32>, metallic: f32, perceptual_roughness: f32, reflectance: f32, intensity: f32, inv_sqr_att_radius: f32) -> vec3<f32> {
    let l = normalize(to_light);
    let NoL = dot(n, l);
    if (NoL <= 0.0) {
        return vec3<f32>(0.0);
    }
    let illuminance = intensity * get_distance_att(to_light, inv_sqr_att_radius) * saturate(NoL);
    return brdf_standard(n, v, l, base_color, metallic, perceptual_roughness, reflectance) * illuminance;
}

// A spot light: the point light times its cone; spot_dir is the axis it shines along. Nothing
// from below the horizon, as for the point light.
fn spot_light(n: vec3<f32>, v: vec3<f32>, to_light: vec3<f32>, base_color: vec3<f32>, metallic: f32, perceptual_roughness: f32, reflectance: f32, intensity: f32, inv_sqr_att_radius: f32, spot_dir: vec3<f32>, light_angle_scale: f32, light_angle_offset: f32) -> vec3<f32> {
    let l = normalize(to_light);
    let NoL = dot(n, l);
    if (NoL <= 0.0) {
        return vec3<f32>(0.0);
    }
    let cone = get_angle_att(l, spot_dir, light_angle_scale, light_angle_offset);
    let illuminance = intensity * get_distance_att(to_light, inv_sqr_att_radius) * cone * saturate(NoL);
    return brdf_standard(n, v, l, base_color, metallic, perceptual_roughness, reflectance) * illuminance;
}

// A directional light (the sun) given by its illuminance [lux] on a surface facing it; nothing
// from below the horizon.
fn directional_light(n: vec3<f32>, v: vec3<f32>, l: vec3<f32>, base_color: vec3<f32>, metallic: f32, perceptual_roughness: f32, reflectance: f32, illuminance: f32) -> vec3<f32> {
    let NoL = dot(n, l);
    if (NoL <= 0.0) {
        return vec3<f32>(0.0);
    }
    return brdf_standard(n, v, l, base_color, metallic, perceptual_roughness, reflectance) * (illuminance * saturate(NoL));
}

// Several lights add: a point, a spot and the sun on one surface, as a forward shader sums them.
fn punctual_lights(n: vec3<f32>, v: vec3<f32>, base_color: vec3<f32>, metallic: f32, perceptual_roughness: f32, reflectance: f32, to_point: vec3<f32>, point_intensity: f32, to_spot: vec3<f32>, spot_dir: vec3<f32>, spot_intensity: f32, sun_dir: vec3<f32>, sun_illuminance: f32, inv_sqr_att_radius: f32, light_angle_scale: f32, light_angle_offset: f32) -> vec3<f32> {
    var luminance = point_light(n, v, to_point, base_color, metallic, perceptual_roughness, reflectance, point_intensity, inv_sqr_att_radius);
    luminance += spot_light(n, v, to_spot, base_color, metallic, perceptual_roughness, reflectance, spot_intensity, inv_sqr_att_radius, spot_dir, light_angle_scale, light_angle_offset);
    luminance += directional_light(n, v, sun_dir, base_color, metallic, perceptual_roughness, reflectance, sun_illuminance);
    return luminance;
}
