//! The scene file: TOML, read with serde; every error names the file and line:column.

use super::area::Method;
use super::environment::{environment, EnvironmentTable};
pub use super::environment::{SceneEnvironment, SpecularFetch, ENVIRONMENT_SIZES};
use crate::{Error, Location};
use serde::Deserialize;
use std::path::{Path, PathBuf};
use toml::Spanned;

/// A scene as its file gives it, checked: every material a sphere or plane names exists, every
/// vector that must be a direction has a length, every size is positive.
#[derive(Clone, Debug)]
pub struct Scene {
    pub path: PathBuf,
    pub camera: Camera,
    pub materials: Vec<Material>,
    pub spheres: Vec<Sphere>,
    pub planes: Vec<Plane>,
    pub disks: Vec<Disk>,
    pub rectangles: Vec<Rectangle>,
    pub boxes: Vec<Cuboid>,
    pub lights: Vec<Light>,
    pub environment: Option<SceneEnvironment>,
    /// The triangles of the glTF assets the scene places, in world space.
    pub triangles: Vec<super::gltf::Triangle>,
    /// What loading left out or changed (an asset's textures, a map's negative texels, ...).
    pub warnings: Vec<String>,
}

/// A glTF 2.0 asset (.gltf or .glb, relative to the scene file) placed in the scene: its nodes
/// scaled by `scale`, then moved by `translation`; its KHR_lights_punctual lights join the
/// scene's unless `lights = false`; with `camera = true` its perspective camera (on the node of
/// the lowest index) takes the place of the [camera] table's position, direction, up and field of
/// view (the size and exposure stay the table's).
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct GltfTable {
    file: String,
    #[serde(default)]
    translation: [f32; 3],
    #[serde(default = "one")]
    scale: f32,
    #[serde(default = "yes")]
    lights: bool,
    #[serde(default)]
    camera: bool,
}

pub(super) fn one() -> f32 {
    1.0
}
pub(super) fn yes() -> bool {
    true
}

/// A pinhole camera.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Camera {
    pub position: [f32; 3],
    pub target: [f32; 3],
    #[serde(default = "up")]
    pub up: [f32; 3],
    /// Vertical field of view, degrees.
    #[serde(default = "fov")]
    pub fov: f32,
    /// Width and height in pixels.
    pub size: [u32; 2],
    /// Exposure of the previews (EV100, Lagarde & de Rousiers 2014, §5.1); the comparisons are
    /// on radiance.
    #[serde(default)]
    pub ev100: f32,
}

fn up() -> [f32; 3] {
    [0.0, 1.0, 0.0]
}
fn fov() -> f32 {
    45.0
}
fn white() -> [f32; 3] {
    [1.0, 1.0, 1.0]
}
fn half() -> f32 {
    0.5
}

/// Filament's parametrization (base colour, metallic, perceptual roughness, reflectance).
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Material {
    pub name: String,
    pub base_color: [f32; 3],
    #[serde(default)]
    pub metallic: f32,
    pub roughness: f32,
    #[serde(default = "half")]
    pub reflectance: f32,
}

#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Sphere {
    pub center: [f32; 3],
    pub radius: f32,
    pub material: String,
}

/// An infinite plane through `point`, facing `normal`.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Plane {
    pub point: [f32; 3],
    pub normal: [f32; 3],
    pub material: String,
}

/// A one-sided disk: a plane's `normal` side within `radius` of `center`.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Disk {
    pub center: [f32; 3],
    pub normal: [f32; 3],
    pub radius: f32,
    pub material: String,
}

/// A one-sided rectangle: `size` = [width along `right`, height along `up`], facing right × up
/// (up is made perpendicular to right).
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Rectangle {
    pub center: [f32; 3],
    pub right: [f32; 3],
    pub up: [f32; 3],
    pub size: [f32; 2],
    pub material: String,
}

/// An axis-aligned box: `size` its extents along x, y and z.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Cuboid {
    pub center: [f32; 3],
    pub size: [f32; 3],
    pub material: String,
}

/// A punctual light in photometric units (Lagarde & de Rousiers 2014, §4.1).
#[derive(Clone, Debug, Deserialize)]
#[serde(tag = "kind", rename_all = "lowercase", deny_unknown_fields)]
pub enum Light {
    /// Luminous power in lumens; the attenuation radius in metres (none: the inverse square
    /// law alone).
    Point {
        position: [f32; 3],
        power: f32,
        radius: Option<f32>,
        #[serde(default = "white")]
        color: [f32; 3],
    },
    /// `direction` is the cone's axis, away from the light; `inner` and `outer` the cone's
    /// half-angles in degrees.
    Spot {
        position: [f32; 3],
        direction: [f32; 3],
        power: f32,
        inner: f32,
        outer: f32,
        radius: Option<f32>,
        #[serde(default = "white")]
        color: [f32; 3],
    },
    /// The sun: `direction` toward it, illuminance in lux at normal incidence.
    Directional {
        direction: [f32; 3],
        illuminance: f32,
        #[serde(default = "white")]
        color: [f32; 3],
    },
    /// Area lights (Frostbite 4.7): a Lambertian emitter of `power` lumens spread over its
    /// area; `method` is how the diffuse lobe's illuminance is computed ("frostbite", the
    /// default, or "monte_carlo").
    Sphere {
        position: [f32; 3],
        radius: f32,
        power: f32,
        #[serde(default = "white")]
        color: [f32; 3],
        #[serde(default)]
        method: Method,
    },
    /// One-sided: emits along `direction`.
    Disk {
        position: [f32; 3],
        direction: [f32; 3],
        radius: f32,
        power: f32,
        #[serde(default = "white")]
        color: [f32; 3],
        #[serde(default)]
        method: Method,
    },
    /// One-sided: `size` = [width along `right`, height along `up`] in metres, emitting along
    /// right × up (up is made perpendicular to right).
    Rectangle {
        position: [f32; 3],
        right: [f32; 3],
        up: [f32; 3],
        size: [f32; 2],
        power: f32,
        #[serde(default = "white")]
        color: [f32; 3],
        #[serde(default)]
        method: Method,
    },
    /// A capsule: the cylinder of `radius` about the segment `from`–`to` and two half-spheres.
    Tube {
        from: [f32; 3],
        to: [f32; 3],
        radius: f32,
        power: f32,
        #[serde(default = "white")]
        color: [f32; 3],
        #[serde(default)]
        method: Method,
    },
}

/// A row of spheres over one material parameter: `count` spheres from `start` by `step`, the
/// parameter from `from` to `to` (the seed report's rows over roughness in one entry); with
/// `across`, a grid: each row repeated along `across.step` over a second parameter.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct Sweep {
    parameter: String,
    from: f32,
    to: f32,
    count: u32,
    start: [f32; 3],
    step: [f32; 3],
    radius: f32,
    material: String,
    across: Option<Axis>,
}

/// A grid's second axis.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct Axis {
    parameter: String,
    from: f32,
    to: f32,
    count: u32,
    step: [f32; 3],
}

/// The k-th of `count` values from `from` to `to`.
fn sweep_value(from: f32, to: f32, count: u32, k: u32) -> f32 {
    if count == 1 {
        from
    } else {
        from + (to - from) * (k as f32 / (count - 1) as f32)
    }
}

/// A material with one parameter set, or None for a parameter a sweep cannot vary.
fn with_parameter(m: &Material, parameter: &str, x: f32) -> Option<Material> {
    let mut m = m.clone();
    match parameter {
        "roughness" => m.roughness = x,
        "metallic" => m.metallic = x,
        "reflectance" => m.reflectance = x,
        _ => return None,
    }
    Some(m)
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct SceneFile {
    camera: Spanned<Camera>,
    #[serde(default)]
    material: Vec<Spanned<Material>>,
    #[serde(default)]
    sphere: Vec<Spanned<Sphere>>,
    #[serde(default)]
    plane: Vec<Spanned<Plane>>,
    #[serde(default)]
    disk: Vec<Spanned<Disk>>,
    #[serde(default)]
    rectangle: Vec<Spanned<Rectangle>>,
    #[serde(default, rename = "box")]
    cuboid: Vec<Spanned<Cuboid>>,
    #[serde(default)]
    light: Vec<Spanned<Light>>,
    #[serde(default)]
    sweep: Vec<Spanned<Sweep>>,
    environment: Option<Spanned<EnvironmentTable>>,
    #[serde(default)]
    gltf: Vec<Spanned<GltfTable>>,
}

/// The most pixels a scene renders: each is a case the CPU interprets twice (about 10⁶ a
/// second on two cores), so 4 Mpx is a few seconds a light.
pub const MAX_PIXELS: u64 = 1 << 22;

impl Scene {
    pub fn load(path: &Path) -> Result<Scene, Error> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| Error::input(format!("{}: cannot read: {e}", path.display())))?;
        Scene::parse(path, &text)
    }

    /// `text` as the scene file `path`.
    pub fn parse(path: &Path, text: &str) -> Result<Scene, Error> {
        let at = |offset: usize| locate(path, text, offset);
        let fail = |offset: usize, message: String| Error::Input {
            at: Some(at(offset)),
            message,
        };
        let file: SceneFile = toml::from_str(text).map_err(|e| Error::Input {
            at: e.span().map(|s| at(s.start)),
            message: e.message().to_string(),
        })?;
        let camera_at = file.camera.span().start;
        let mut camera = file.camera.into_inner();
        let [w, h] = camera.size;
        if w == 0 || h == 0 || w as u64 * h as u64 > MAX_PIXELS {
            return Err(fail(
                camera_at,
                format!("camera size {w} × {h}: at least 1 × 1 and at most {MAX_PIXELS} pixels"),
            ));
        }
        if !(camera.fov > 0.0 && camera.fov < 180.0) {
            return Err(fail(
                camera_at,
                format!("camera fov {}: in (0°, 180°)", camera.fov),
            ));
        }
        let forward = sub(camera.target, camera.position);
        if !is_direction(forward) || !is_direction(cross(forward, camera.up)) {
            return Err(fail(
                camera_at,
                "camera: the target must differ from the position, and up from the view direction"
                    .into(),
            ));
        }
        let mut materials = Vec::new();
        for m in &file.material {
            let s = m.span().start;
            let m = m.get_ref();
            let unit = |x: f32| (0.0..=1.0).contains(&x);
            if !(m.base_color.iter().all(|&c| unit(c))
                && unit(m.metallic)
                && unit(m.roughness)
                && unit(m.reflectance))
            {
                return Err(fail(
                    s,
                    format!(
                        "material {:?}: base_color, metallic, roughness and reflectance in [0, 1]",
                        m.name
                    ),
                ));
            }
            if materials.iter().any(|o: &Material| o.name == m.name) {
                return Err(fail(s, format!("material {:?} defined twice", m.name)));
            }
            materials.push(m.clone());
        }
        let material = |name: &str, s: usize| {
            if materials.iter().any(|m| m.name == name) {
                Ok(())
            } else {
                Err(fail(s, format!("no material {name:?}")))
            }
        };
        let mut spheres = Vec::new();
        for sp in &file.sphere {
            let s = sp.span().start;
            let sp = sp.get_ref();
            material(&sp.material, s)?;
            if !(sp.radius > 0.0 && sp.radius.is_finite() && finite(sp.center)) {
                return Err(fail(
                    s,
                    "sphere: a finite center and a positive radius".into(),
                ));
            }
            spheres.push(sp.clone());
        }
        let mut planes = Vec::new();
        for p in &file.plane {
            let s = p.span().start;
            let p = p.get_ref();
            material(&p.material, s)?;
            if !is_direction(p.normal) || !finite(p.point) {
                return Err(fail(s, "plane: a finite point and a nonzero normal".into()));
            }
            planes.push(Plane {
                normal: normalize(p.normal),
                ..p.clone()
            });
        }
        let mut disks = Vec::new();
        for d in &file.disk {
            let s = d.span().start;
            let d = d.get_ref();
            material(&d.material, s)?;
            if !(finite(d.center) && is_direction(d.normal) && size(d.radius)) {
                return Err(fail(
                    s,
                    "disk: a finite center, a nonzero normal and a positive radius".into(),
                ));
            }
            disks.push(Disk {
                normal: normalize(d.normal),
                ..d.clone()
            });
        }
        let mut rectangles = Vec::new();
        for r in &file.rectangle {
            let s = r.span().start;
            let r = r.get_ref();
            material(&r.material, s)?;
            if !(finite(r.center)
                && is_direction(r.right)
                && is_direction(cross(r.right, r.up))
                && r.size.iter().all(|&x| size(x)))
            {
                return Err(fail(
                    s,
                    "rectangle: a finite center, right and up nonzero and not along each \
                     other, a positive size"
                        .into(),
                ));
            }
            let (right, up) = right_and_up(r.right, r.up);
            rectangles.push(Rectangle {
                right,
                up,
                ..r.clone()
            });
        }
        let mut boxes = Vec::new();
        for b in &file.cuboid {
            let s = b.span().start;
            let b = b.get_ref();
            material(&b.material, s)?;
            if !(finite(b.center) && b.size.iter().all(|&x| size(x))) {
                return Err(fail(s, "box: a finite center and a positive size".into()));
            }
            boxes.push(b.clone());
        }
        let mut swept = Vec::new();
        for sw in &file.sweep {
            let s = sw.span().start;
            let sw = sw.get_ref();
            material(&sw.material, s)?;
            let base = materials
                .iter()
                .find(|m| m.name == sw.material)
                .unwrap()
                .clone();
            let (rows, across) = match &sw.across {
                Some(a) => (a.count, Some(a)),
                None => (1, None),
            };
            if !(1..=64).contains(&sw.count)
                || !(1..=64).contains(&rows)
                || sw.radius.is_nan()
                || sw.radius <= 0.0
            {
                return Err(fail(
                    s,
                    "sweep: 1 to 64 spheres a row, 1 to 64 rows, of a positive radius".into(),
                ));
            }
            let unit = |x: f32| (0.0..=1.0).contains(&x);
            if !(unit(sw.from) && unit(sw.to) && across.is_none_or(|a| unit(a.from) && unit(a.to)))
            {
                return Err(fail(s, "sweep: from and to in [0, 1]".into()));
            }
            for name in std::iter::once(&sw.parameter).chain(across.map(|a| &a.parameter)) {
                if with_parameter(&base, name, 0.0).is_none() {
                    return Err(fail(
                        s,
                        format!("sweep parameter {name:?}: roughness, metallic or reflectance"),
                    ));
                }
            }
            for row in 0..rows {
                for k in 0..sw.count {
                    let x = sweep_value(sw.from, sw.to, sw.count, k);
                    let mut m = with_parameter(&base, &sw.parameter, x).expect("checked");
                    let mut name = format!("{} ({} {x:.3}", base.name, sw.parameter);
                    let mut center = [0, 1, 2].map(|i| sw.start[i] + sw.step[i] * k as f32);
                    if let Some(a) = across {
                        let y = sweep_value(a.from, a.to, a.count, row);
                        m = with_parameter(&m, &a.parameter, y).expect("checked");
                        name += &format!(", {} {y:.3}", a.parameter);
                        center = [0, 1, 2].map(|i| center[i] + a.step[i] * row as f32);
                    }
                    m.name = name + ")";
                    swept.push((m, center, sw.radius));
                }
            }
        }
        for (m, center, radius) in swept {
            spheres.push(Sphere {
                center,
                radius,
                material: m.name.clone(),
            });
            materials.push(m);
        }
        let mut lights = Vec::new();
        for l in &file.light {
            let s = l.span().start;
            let light = l.get_ref().clone();
            let ok = match &light {
                Light::Point {
                    position,
                    power,
                    radius,
                    ..
                } => {
                    finite(*position)
                        && (0.0..f32::INFINITY).contains(power)
                        && radius.is_none_or(|r| r > 0.0)
                }
                Light::Spot {
                    position,
                    direction,
                    power,
                    inner,
                    outer,
                    radius,
                    ..
                } => {
                    finite(*position)
                        && is_direction(*direction)
                        && (0.0..f32::INFINITY).contains(power)
                        && 0.0 <= *inner
                        && inner < outer
                        && *outer <= 90.0
                        && radius.is_none_or(|r| r > 0.0)
                }
                Light::Directional {
                    direction,
                    illuminance,
                    ..
                } => is_direction(*direction) && (0.0..f32::INFINITY).contains(illuminance),
                Light::Sphere {
                    position,
                    radius,
                    power,
                    ..
                } => finite(*position) && size(*radius) && (0.0..f32::INFINITY).contains(power),
                Light::Disk {
                    position,
                    direction,
                    radius,
                    power,
                    ..
                } => {
                    finite(*position)
                        && is_direction(*direction)
                        && size(*radius)
                        && (0.0..f32::INFINITY).contains(power)
                }
                Light::Rectangle {
                    position,
                    right,
                    up,
                    size: wh,
                    power,
                    ..
                } => {
                    finite(*position)
                        && is_direction(*right)
                        && is_direction(cross(*right, *up))
                        && wh.iter().all(|&x| size(x))
                        && (0.0..f32::INFINITY).contains(power)
                }
                Light::Tube {
                    from,
                    to,
                    radius,
                    power,
                    ..
                } => {
                    finite(*from)
                        && is_direction(sub(*to, *from))
                        && size(*radius)
                        && (0.0..f32::INFINITY).contains(power)
                }
            };
            if !ok {
                return Err(fail(
                    s,
                    "light: finite positions, nonzero directions (a rectangle's up not along \
                     its right, a tube's ends apart), power and illuminance ≥ 0, radii and \
                     sizes > 0, 0 ≤ inner < outer ≤ 90°"
                        .into(),
                ));
            }
            lights.push(light);
        }
        let environment = match &file.environment {
            Some(e) => Some(environment(path, e.get_ref()).map_err(|m| fail(e.span().start, m))?),
            None => None,
        };
        let mut warnings: Vec<String> = environment
            .iter()
            .flat_map(|e: &SceneEnvironment| e.warnings.clone())
            .collect();
        let mut triangles = Vec::new();
        for g in &file.gltf {
            let s = g.span().start;
            let g = g.get_ref();
            if !(finite(g.translation) && size(g.scale)) {
                return Err(fail(
                    s,
                    "gltf: a finite translation and a positive scale".into(),
                ));
            }
            let asset_path = path.parent().unwrap_or(Path::new("")).join(&g.file);
            let placement = super::gltf::Placement {
                translation: g.translation,
                scale: g.scale,
            };
            let asset = super::gltf::load(&asset_path, placement, materials.len())
                .map_err(|m| fail(s, format!("{}: {m}", asset_path.display())))?;
            for m in &asset.materials {
                if materials.iter().any(|o: &Material| o.name == m.name) {
                    return Err(fail(s, format!("material {:?} defined twice", m.name)));
                }
            }
            materials.extend(asset.materials);
            triangles.extend(asset.triangles);
            if g.lights {
                lights.extend(asset.lights);
            }
            if g.camera {
                let Some(c) = asset.camera else {
                    return Err(fail(
                        s,
                        format!("{}: no perspective camera", asset_path.display()),
                    ));
                };
                camera.position = c.position;
                camera.target = [0, 1, 2].map(|i| c.position[i] + c.forward[i]);
                camera.up = c.up;
                camera.fov = c.fov;
            }
            warnings.extend(asset.warnings);
        }
        if spheres.is_empty()
            && planes.is_empty()
            && disks.is_empty()
            && rectangles.is_empty()
            && boxes.is_empty()
            && triangles.is_empty()
        {
            return Err(fail(
                0,
                "the scene has no object: no sphere, plane, disk, rectangle, box, sweep or \
                 glTF triangle"
                    .into(),
            ));
        }
        Ok(Scene {
            path: path.to_path_buf(),
            camera,
            materials,
            spheres,
            planes,
            disks,
            rectangles,
            boxes,
            lights,
            environment,
            triangles,
            warnings,
        })
    }

    pub fn material_index(&self, name: &str) -> usize {
        self.materials
            .iter()
            .position(|m| m.name == name)
            .expect("a checked scene's materials exist")
    }
}

fn locate(path: &Path, text: &str, offset: usize) -> Location {
    let offset = offset.min(text.len());
    let before = &text[..offset];
    let line = before.matches('\n').count() + 1;
    let column = before.chars().rev().take_while(|&c| c != '\n').count() + 1;
    Location {
        file: path.to_path_buf(),
        line,
        column,
    }
}

pub fn sub(a: [f32; 3], b: [f32; 3]) -> [f32; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}
pub fn cross(a: [f32; 3], b: [f32; 3]) -> [f32; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}
pub fn normalize(a: [f32; 3]) -> [f32; 3] {
    let l = (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt();
    [a[0] / l, a[1] / l, a[2] / l]
}
fn finite(a: [f32; 3]) -> bool {
    a.iter().all(|x| x.is_finite())
}
/// A rectangle's unit right and up, up made perpendicular to right: right × (up × right) is
/// up's part across it.
pub fn right_and_up(right: [f32; 3], up: [f32; 3]) -> ([f32; 3], [f32; 3]) {
    let right = normalize(right);
    (right, normalize(cross(cross(right, up), right)))
}

/// A length: positive and finite.
fn size(x: f32) -> bool {
    x > 0.0 && x.is_finite()
}
fn is_direction(a: [f32; 3]) -> bool {
    let l2 = a[0] * a[0] + a[1] * a[1] + a[2] * a[2];
    finite(a) && l2 > 1e-12 && l2.is_finite()
}
