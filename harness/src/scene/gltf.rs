//! glTF 2.0 assets placed in a scene (the `gltf` crate): their triangle meshes in world space,
//! their metallic-roughness materials (KHR_materials_ior's IoR as the reflectance) and their
//! KHR_lights_punctual lights in pbrcheck's photometric units. Every error names the asset and
//! the JSON pointer of what is wrong; nothing in an asset can make the loader panic or allocate
//! more than its buffers imply.

use super::file::{Light, Material};
use gltf::khr_lights_punctual::Kind;
use std::path::Path;

/// One triangle in world space: its corners, and the normal at each (the mesh's, or the face's).
#[derive(Clone, Copy, Debug)]
pub struct Triangle {
    pub corners: [[f32; 3]; 3],
    pub normals: [[f32; 3]; 3],
    /// The index of its material in the scene's.
    pub material: usize,
}

/// A perspective camera of the asset, in world space: glTF's cameras look along their node's −z
/// with +y up.
#[derive(Clone, Copy, Debug)]
pub struct AssetCamera {
    pub position: [f32; 3],
    pub forward: [f32; 3],
    pub up: [f32; 3],
    /// Vertical field of view, degrees.
    pub fov: f32,
}

/// What an asset brings to a scene.
#[derive(Default)]
pub struct Asset {
    pub triangles: Vec<Triangle>,
    pub materials: Vec<Material>,
    pub lights: Vec<Light>,
    /// Its perspective camera on the node of the lowest index, if it has one.
    pub camera: Option<AssetCamera>,
    /// What is in the asset and not rendered (textures, emission, other primitive modes).
    pub warnings: Vec<String>,
}

/// The most triangles an asset may bring: each is 72 bytes on the GPU, and a pixel sees them
/// all through the rasterizer, so 4 M is a few hundred megabytes and seconds.
pub const MAX_TRIANGLES: usize = 1 << 22;

/// How an asset is placed: its scene's nodes are moved by `scale` (uniform), then `translation`.
#[derive(Clone, Copy, Debug)]
pub struct Placement {
    pub translation: [f32; 3],
    pub scale: f32,
}

/// A JSON pointer into the asset, and what is wrong there.
fn at(pointer: String, what: impl std::fmt::Display) -> String {
    format!("{pointer}: {what}")
}

/// gltf's validation path (`meshes[0].primitives[1].indices`) as a JSON pointer
/// (`/meshes/0/primitives/1/indices`).
fn pointer(path: &str) -> String {
    let mut out = String::new();
    let path = path.replace('"', "");
    for part in path.split('.') {
        let mut rest = part;
        if let Some(i) = rest.find('[') {
            out.push('/');
            out.push_str(&rest[..i]);
            rest = &rest[i..];
            while let Some(end) = rest.find(']') {
                out.push('/');
                out.push_str(&rest[1..end]);
                rest = &rest[end + 1..];
            }
        } else if !rest.is_empty() {
            out.push('/');
            out.push_str(rest);
        }
    }
    out
}

/// Load the asset at `path`, its materials numbered from `first_material` in the scene.
pub fn load(path: &Path, placement: Placement, first_material: usize) -> Result<Asset, String> {
    let bytes = std::fs::read(path).map_err(|e| format!("cannot read: {e}"))?;
    let gltf = match gltf::Gltf::from_slice(&bytes) {
        Ok(g) => g,
        Err(gltf::Error::Validation(errors)) => {
            let list: Vec<String> = errors
                .iter()
                .take(5)
                .map(|(p, e)| at(pointer(&p.to_string()), e))
                .collect();
            return Err(format!("not a valid glTF 2.0 asset: {}", list.join("; ")));
        }
        Err(e) => return Err(format!("not a glTF 2.0 asset: {e}")),
    };
    let buffers = buffers(&gltf, path)?;
    // the crate's reader slices buffers by the views' ranges: check them first
    for view in gltf.document.views() {
        let have = buffers[view.buffer().index()].len();
        if view
            .offset()
            .checked_add(view.length())
            .is_none_or(|end| end > have)
        {
            return Err(at(
                format!("/bufferViews/{}", view.index()),
                format!(
                    "bytes {} to {} of a buffer of {have}",
                    view.offset(),
                    view.offset().saturating_add(view.length())
                ),
            ));
        }
    }
    for a in gltf.document.accessors() {
        check_accessor(&a)?;
    }
    let mut asset = Asset::default();
    let name = path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    for m in gltf.document.materials() {
        asset
            .materials
            .push(material(&name, &m, &mut asset.warnings)?);
    }
    // the glTF default material (its spec, 3.9.6), for primitives without one
    let default_material = first_material + asset.materials.len();
    asset.materials.push(Material {
        name: format!("{name}: default"),
        base_color: [1.0; 3],
        metallic: 1.0,
        roughness: 1.0,
        reflectance: 0.5,
    });
    let scene = gltf
        .document
        .default_scene()
        .or_else(|| gltf.document.scenes().next())
        .ok_or_else(|| at("/scenes".into(), "no scene to place"))?;
    let place = |m: &Matrix| -> Matrix {
        let mut out = *m;
        for col in out.iter_mut() {
            for x in col.iter_mut().take(3) {
                *x *= placement.scale as f64;
            }
        }
        for (k, t) in placement.translation.iter().enumerate() {
            out[3][k] += *t as f64;
        }
        out
    };
    // depth first, with the path so far: a node that is its own ancestor is an error
    let mut camera_at = usize::MAX;
    let mut stack: Vec<(gltf::Node, Matrix, Vec<usize>)> = scene
        .nodes()
        .map(|n| (n, place(&IDENTITY), vec![]))
        .collect();
    while let Some((node, parent, mut path)) = stack.pop() {
        if path.contains(&node.index()) {
            return Err(at(
                format!("/nodes/{}", node.index()),
                "the node is its own ancestor",
            ));
        }
        path.push(node.index());
        let m = multiply(&parent, &node.transform().matrix());
        if let Some(mesh) = node.mesh() {
            for p in mesh.primitives() {
                primitive(
                    &mesh,
                    &p,
                    &m,
                    &buffers,
                    first_material,
                    default_material,
                    &mut asset,
                )?;
            }
        }
        if let Some(l) = node.light() {
            asset.lights.push(light(&l, &m)?);
        }
        if let Some(c) = node.camera() {
            camera(&node, &c, &m, &mut camera_at, &mut asset)?;
        }
        for c in node.children() {
            stack.push((c, m, path.clone()));
        }
    }
    Ok(asset)
}

/// The asset's buffers: a .glb's binary chunk, or files beside the asset, or data: URIs.
fn buffers(gltf: &gltf::Gltf, path: &Path) -> Result<Vec<Vec<u8>>, String> {
    use base64::Engine;
    let mut out = Vec::new();
    for b in gltf.document.buffers() {
        let ptr = format!("/buffers/{}", b.index());
        let data = match b.source() {
            gltf::buffer::Source::Bin => gltf
                .blob
                .clone()
                .ok_or_else(|| at(ptr.clone(), "refers to a binary chunk the file lacks"))?,
            gltf::buffer::Source::Uri(uri) => {
                if let Some(rest) = uri.strip_prefix("data:") {
                    let encoded = rest
                        .split_once(";base64,")
                        .map(|(_, d)| d)
                        .ok_or_else(|| at(format!("{ptr}/uri"), "a data URI that is not base64"))?;
                    base64::engine::general_purpose::STANDARD
                        .decode(encoded)
                        .map_err(|e| at(format!("{ptr}/uri"), e))?
                } else {
                    let file = path.parent().unwrap_or(Path::new("")).join(uri);
                    std::fs::read(&file)
                        .map_err(|e| at(format!("{ptr}/uri"), format!("{}: {e}", file.display())))?
                }
            }
        };
        if data.len() < b.length() {
            return Err(at(
                format!("{ptr}/byteLength"),
                format!("{} bytes declared, {} present", b.length(), data.len()),
            ));
        }
        out.push(data);
    }
    Ok(out)
}

/// An accessor's elements lie within its view.
fn check_accessor(a: &gltf::Accessor) -> Result<(), String> {
    let ptr = format!("/accessors/{}", a.index());
    if a.sparse().is_some() {
        return Err(at(ptr, "sparse accessors are not supported"));
    }
    let Some(view) = a.view() else {
        return Ok(());
    };
    let size = a.size();
    let stride = view.stride().unwrap_or(size);
    let end = a.count().checked_sub(1).map_or(Some(0), |last| {
        last.checked_mul(stride)
            .and_then(|x| x.checked_add(a.offset()))
            .and_then(|x| x.checked_add(size))
    });
    match end {
        Some(end) if end <= view.length() => Ok(()),
        _ => Err(at(
            ptr,
            format!(
                "{} elements of {size} bytes from byte {} do not fit its view of {}",
                a.count(),
                a.offset(),
                view.length()
            ),
        )),
    }
}

fn material(
    asset: &str,
    m: &gltf::Material,
    warnings: &mut Vec<String>,
) -> Result<Material, String> {
    let i = m.index().unwrap_or(0);
    let ptr = format!("/materials/{i}");
    let pbr = m.pbr_metallic_roughness();
    let [r, g, b, _] = pbr.base_color_factor();
    let unit = |x: f32| (0.0..=1.0).contains(&x);
    if ![r, g, b, pbr.metallic_factor(), pbr.roughness_factor()]
        .iter()
        .all(|&x| unit(x))
    {
        return Err(at(
            ptr,
            "baseColorFactor, metallicFactor and roughnessFactor in [0, 1]",
        ));
    }
    let name = m.name().unwrap_or("").to_string();
    if pbr.base_color_texture().is_some() || pbr.metallic_roughness_texture().is_some() {
        warnings.push(format!(
            "{asset}: material {name}: its textures are not applied (the factors are)"
        ));
    }
    if m.emissive_factor().iter().any(|&e| e > 0.0) {
        warnings.push(format!(
            "{asset}: material {name}: its emission is not rendered"
        ));
    }
    // KHR_materials_ior: f0 = ((n − 1)/(n + 1))², and Filament's reflectance r has f0 = 0.16 r²
    let ior = m.ior().unwrap_or(1.5);
    if !(ior >= 1.0 && ior.is_finite()) {
        return Err(at(
            format!("{ptr}/extensions/KHR_materials_ior/ior"),
            "an IoR ≥ 1",
        ));
    }
    let f0 = ((ior - 1.0) / (ior + 1.0)).powi(2);
    let reflectance = (f0 / 0.16).sqrt();
    if reflectance > 1.0 {
        warnings.push(format!(
            "{asset}: material {name}: IoR {ior} has f0 {f0:.3}, beyond reflectance 1 (f0 0.16): clamped"
        ));
    }
    Ok(Material {
        name: format!("{asset}: #{i} {name}"),
        base_color: [r, g, b],
        metallic: pbr.metallic_factor(),
        roughness: pbr.roughness_factor(),
        reflectance: reflectance.min(1.0),
    })
}

type Matrix = [[f64; 4]; 4];

const IDENTITY: Matrix = [
    [1.0, 0.0, 0.0, 0.0],
    [0.0, 1.0, 0.0, 0.0],
    [0.0, 0.0, 1.0, 0.0],
    [0.0, 0.0, 0.0, 1.0],
];

/// a · b for column-major matrices (glTF's order).
fn multiply(a: &Matrix, b: &[[f32; 4]; 4]) -> Matrix {
    let mut out = [[0.0; 4]; 4];
    for (c, col) in out.iter_mut().enumerate() {
        for (r, x) in col.iter_mut().enumerate() {
            *x = (0..4).map(|k| a[k][r] * b[c][k] as f64).sum();
        }
    }
    out
}

fn point(m: &Matrix, p: [f32; 3]) -> [f64; 3] {
    std::array::from_fn(|r| (0..3).map(|k| m[k][r] * p[k] as f64).sum::<f64>() + m[3][r])
}

fn direction(m: &Matrix, d: [f64; 3]) -> [f64; 3] {
    std::array::from_fn(|r| (0..3).map(|k| m[k][r] * d[k]).sum())
}

/// A normal through the matrix: by its cofactors (the inverse transpose up to a scale), so that
/// it stays perpendicular to the surface under any scale or shear.
fn normal(m: &Matrix, n: [f32; 3]) -> [f64; 3] {
    let c = |i: usize| [m[i][0], m[i][1], m[i][2]];
    let (a, b, d) = (c(0), c(1), c(2));
    let cross = |u: [f64; 3], v: [f64; 3]| {
        [
            u[1] * v[2] - u[2] * v[1],
            u[2] * v[0] - u[0] * v[2],
            u[0] * v[1] - u[1] * v[0],
        ]
    };
    let (x, y, z) = (cross(b, d), cross(d, a), cross(a, b));
    let n = n.map(|v| v as f64);
    std::array::from_fn(|r| x[r] * n[0] + y[r] * n[1] + z[r] * n[2])
}

fn unit(v: [f64; 3]) -> Option<[f32; 3]> {
    let l = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    (l > 0.0 && l.is_finite()).then(|| v.map(|x| (x / l) as f32))
}

#[allow(clippy::too_many_arguments)]
fn primitive(
    mesh: &gltf::Mesh,
    p: &gltf::Primitive,
    m: &Matrix,
    buffers: &[Vec<u8>],
    first_material: usize,
    default_material: usize,
    asset: &mut Asset,
) -> Result<(), String> {
    let ptr = format!("/meshes/{}/primitives/{}", mesh.index(), p.index());
    if p.mode() != gltf::mesh::Mode::Triangles {
        asset.warnings.push(format!(
            "{ptr}: a primitive of mode {:?} is not rendered (triangles only)",
            p.mode()
        ));
        return Ok(());
    }
    let Some(accessor) = p.get(&gltf::Semantic::Positions) else {
        return Err(at(format!("{ptr}/attributes"), "no POSITION"));
    };
    let reader = p.reader(|b| buffers.get(b.index()).map(Vec::as_slice));
    let positions: Vec<[f32; 3]> = reader
        .read_positions()
        .ok_or_else(|| at(format!("{ptr}/attributes/POSITION"), "cannot be read"))?
        .collect();
    if positions.len() != accessor.count() {
        return Err(at(
            format!("/accessors/{}", accessor.index()),
            "cannot be read whole",
        ));
    }
    if let Some(k) = positions
        .iter()
        .position(|q| !q.iter().all(|x| x.is_finite()))
    {
        return Err(at(
            format!("/accessors/{}", accessor.index()),
            format!("position {k} is not finite: {:?}", positions[k]),
        ));
    }
    let normals: Option<Vec<[f32; 3]>> = reader.read_normals().map(Iterator::collect);
    if normals.as_ref().is_some_and(|n| n.len() != positions.len()) {
        return Err(at(
            format!("{ptr}/attributes/NORMAL"),
            "not one normal per position",
        ));
    }
    let indices: Vec<u32> = match reader.read_indices() {
        Some(i) => i.into_u32().collect(),
        None => (0..positions.len() as u32).collect(),
    };
    if let Some(bad) = indices.iter().find(|&&i| i as usize >= positions.len()) {
        return Err(at(
            format!("/accessors/{}", p.indices().map_or(0, |a| a.index())),
            format!("index {bad} of {} positions", positions.len()),
        ));
    }
    if asset.triangles.len() + indices.len() / 3 > MAX_TRIANGLES {
        return Err(at(ptr, format!("more than {MAX_TRIANGLES} triangles")));
    }
    let material = p
        .material()
        .index()
        .map_or(default_material, |i| first_material + i);
    for t in indices.chunks_exact(3) {
        let corners = [0, 1, 2].map(|k| point(m, positions[t[k] as usize]));
        let c32 = corners.map(|c| c.map(|x| x as f32));
        let e1 = [0, 1, 2].map(|i| corners[1][i] - corners[0][i]);
        let e2 = [0, 1, 2].map(|i| corners[2][i] - corners[0][i]);
        let face = [
            e1[1] * e2[2] - e1[2] * e2[1],
            e1[2] * e2[0] - e1[0] * e2[2],
            e1[0] * e2[1] - e1[1] * e2[0],
        ];
        // a triangle of no area covers no pixel
        let Some(face) = unit(face) else { continue };
        let normals = [0, 1, 2].map(|k| {
            normals
                .as_ref()
                .and_then(|n| unit(normal(m, n[t[k] as usize])))
                .unwrap_or(face)
        });
        asset.triangles.push(Triangle {
            corners: c32,
            normals,
            material,
        });
    }
    Ok(())
}

/// The camera `c` at `node` (transform `m`): kept when it is perspective and its node's index is
/// the lowest so far (`lowest`), so that "the asset's camera" does not depend on traversal order.
fn camera(
    node: &gltf::Node,
    c: &gltf::Camera,
    m: &Matrix,
    lowest: &mut usize,
    asset: &mut Asset,
) -> Result<(), String> {
    let ptr = format!("/cameras/{}", c.index());
    match c.projection() {
        gltf::camera::Projection::Perspective(p) => {
            let fov = p.yfov().to_degrees();
            if !(fov > 0.0 && fov < 180.0) {
                return Err(at(format!("{ptr}/perspective/yfov"), "in (0, π)"));
            }
            let forward = unit(direction(m, [0.0, 0.0, -1.0]));
            let up = unit(direction(m, [0.0, 1.0, 0.0]));
            let (Some(forward), Some(up)) = (forward, up) else {
                return Err(at(
                    format!("/nodes/{}", node.index()),
                    "the camera's transform has no direction",
                ));
            };
            if node.index() < *lowest {
                *lowest = node.index();
                asset.camera = Some(AssetCamera {
                    position: point(m, [0.0; 3]).map(|x| x as f32),
                    forward,
                    up,
                    fov,
                });
            }
        }
        gltf::camera::Projection::Orthographic(_) => asset.warnings.push(format!(
            "{ptr}: an orthographic camera is not used (pbrcheck's camera is a pinhole)"
        )),
    }
    Ok(())
}

/// A KHR_lights_punctual light at its node: candela for point and spot lights, lux for the sun.
/// pbrcheck's point light takes lumens, 4π cd; its spot light Frostbite's lumens, π cd (listing
/// 4: a spot's intensity is its power over π); the light shines along the node's −z.
fn light(l: &gltf::khr_lights_punctual::Light, m: &Matrix) -> Result<Light, String> {
    let ptr = format!("/extensions/KHR_lights_punctual/lights/{}", l.index());
    let intensity = l.intensity();
    if !(intensity >= 0.0 && intensity.is_finite()) {
        return Err(at(format!("{ptr}/intensity"), "finite and ≥ 0"));
    }
    let position = point(m, [0.0; 3]).map(|x| x as f32);
    let toward = unit(direction(m, [0.0, 0.0, -1.0]))
        .ok_or_else(|| at(ptr.clone(), "its node's transform has no direction"))?;
    let radius = l.range().filter(|r| *r > 0.0);
    let pi = std::f32::consts::PI;
    Ok(match l.kind() {
        Kind::Directional => Light::Directional {
            direction: toward.map(|x| -x),
            illuminance: intensity,
            color: l.color(),
        },
        Kind::Point => Light::Point {
            position,
            power: 4.0 * pi * intensity,
            radius,
            color: l.color(),
        },
        Kind::Spot {
            inner_cone_angle,
            outer_cone_angle,
        } => {
            let (inner, outer) = (inner_cone_angle.to_degrees(), outer_cone_angle.to_degrees());
            if !(0.0 <= inner && inner < outer && outer <= 90.0) {
                return Err(at(
                    format!("{ptr}/spot"),
                    "0 ≤ innerConeAngle < outerConeAngle ≤ π/2",
                ));
            }
            Light::Spot {
                position,
                direction: toward,
                power: pi * intensity,
                inner,
                outer,
                radius,
                color: l.color(),
            }
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn validation_paths_become_json_pointers() {
        assert_eq!(
            pointer("meshes[0].primitives[12].indices"),
            "/meshes/0/primitives/12/indices"
        );
        assert_eq!(pointer("asset.version"), "/asset/version");
        assert_eq!(
            pointer("meshes[0].primitives[0].attributes[\"POSITION\"].min"),
            "/meshes/0/primitives/0/attributes/POSITION/min"
        );
    }

    #[test]
    fn normals_stay_perpendicular_under_a_non_uniform_scale() {
        // a plane x = y scaled by 2 along x: its normal (1, −1, 0)/√2 must follow the surface
        let m: Matrix = [
            [2.0, 0.0, 0.0, 0.0],
            [0.0, 1.0, 0.0, 0.0],
            [0.0, 0.0, 1.0, 0.0],
            [0.0, 0.0, 0.0, 1.0],
        ];
        let n = normal(&m, [1.0, -1.0, 0.0]);
        // a tangent of the scaled plane: (1, 1, 0) becomes (2, 1, 0)
        let t = direction(&m, [1.0, 1.0, 0.0]);
        assert!((n[0] * t[0] + n[1] * t[1] + n[2] * t[2]).abs() < 1e-12);
    }
}
