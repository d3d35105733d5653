//! glTF 2.0 assets in scenes: a real asset renders with every pixel passing; an asset's
//! KHR_lights_punctual light is the same light as the scene file's in photometric units; its
//! triangles' G-buffer lies on them; Debian's deliberately broken assets are refused with the
//! asset and the JSON pointer named.

use super::{common, SAMPLES};
use base64::Engine;
use harness::scene::{render, Scene};
use harness::shader::Source;
use std::path::{Path, PathBuf};

/// Where Debian's assimp-testmodels puts its glTF 2.0 files (scripts/test installs it).
const MODELS: &str = "/usr/share/assimp/models/glTF2";

#[test]
fn a_real_asset_renders_with_every_pixel_passing() {
    let mut scene = super::shipped_scene("gltf_engine.toml");
    // its nodes place 121 496 triangles (some meshes more than once), of which those of no
    // area are left out
    let n = scene.triangles.len();
    assert!((100_000..=121_496).contains(&n), "{n} triangles");
    scene.camera.size = [96, 60];
    let r = render(common::gpu(), &Source::shipped(), &scene, SAMPLES, &|_| {}).unwrap();
    let c = r.counts();
    assert!(r.passed() && r.stable(), "{c:?}");
    // the asset covers a good part of the picture, the floor the rest
    let engine = r
        .pixels
        .iter()
        .flatten()
        .filter(|p| {
            p.material
                .is_some_and(|m| scene.materials[m].name.starts_with("2CylinderEngine"))
        })
        .count();
    assert!(engine > c.pixels / 10, "{engine} of {c:?}");
}

/// A 2 × 2 quad in the plane z = 0 facing +z (two triangles, one material), and a point light
/// of 50 cd at (0.3, 0.5, 2) on a node of its own, as a .gltf with its buffer in a data URI.
fn quad_with_light() -> String {
    let mut bin: Vec<u8> = Vec::new();
    for p in [
        [-1f32, -1.0, 0.0],
        [1.0, -1.0, 0.0],
        [1.0, 1.0, 0.0],
        [-1.0, 1.0, 0.0],
    ] {
        p.iter().for_each(|x| bin.extend(x.to_le_bytes()));
    }
    for _ in 0..4 {
        [0f32, 0.0, 1.0]
            .iter()
            .for_each(|x| bin.extend(x.to_le_bytes()));
    }
    for i in [0u16, 1, 2, 0, 2, 3] {
        bin.extend(i.to_le_bytes());
    }
    let data = base64::engine::general_purpose::STANDARD.encode(&bin);
    format!(
        r#"{{"asset": {{"version": "2.0"}},
  "extensionsUsed": ["KHR_lights_punctual"],
  "extensions": {{"KHR_lights_punctual": {{"lights": [{{"type": "point", "intensity": 50.0}}]}}}},
  "scene": 0, "scenes": [{{"nodes": [0, 1]}}],
  "nodes": [{{"mesh": 0}}, {{"translation": [0.3, 0.5, 2.0], "extensions": {{"KHR_lights_punctual": {{"light": 0}}}}}}],
  "meshes": [{{"primitives": [{{"attributes": {{"POSITION": 0, "NORMAL": 1}}, "indices": 2, "material": 0}}]}}],
  "materials": [{{"name": "grey", "pbrMetallicRoughness": {{"baseColorFactor": [0.8, 0.8, 0.8, 1.0], "metallicFactor": 0.0, "roughnessFactor": 0.5}}}}],
  "buffers": [{{"byteLength": {n}, "uri": "data:application/octet-stream;base64,{data}"}}],
  "bufferViews": [{{"buffer": 0, "byteOffset": 0, "byteLength": 48}}, {{"buffer": 0, "byteOffset": 48, "byteLength": 48}}, {{"buffer": 0, "byteOffset": 96, "byteLength": 12}}],
  "accessors": [
    {{"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3", "min": [-1, -1, 0], "max": [1, 1, 0]}},
    {{"bufferView": 1, "componentType": 5126, "count": 4, "type": "VEC3"}},
    {{"bufferView": 2, "componentType": 5123, "count": 6, "type": "SCALAR"}}]}}"#,
        n = bin.len()
    )
}

fn temp_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("pbrcheck-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

const CAMERA: &str =
    "[camera]\nposition = [0.4, 0.3, 3.0]\ntarget = [0.0, 0.0, 0.0]\nfov = 40.0\nsize = [32, 32]\n";

#[test]
fn an_assets_light_is_the_scene_files_light_in_photometric_units() {
    let dir = temp_dir("gltf-light");
    std::fs::write(dir.join("quad.gltf"), quad_with_light()).unwrap();
    let with_light = Scene::parse(
        &dir.join("a.toml"),
        &format!("{CAMERA}\n[[gltf]]\nfile = \"quad.gltf\"\n"),
    )
    .unwrap();
    // KHR_lights_punctual: a point light's intensity is in candela, and an isotropic source of
    // I cd emits Φ = 4π I lm
    let power = 4.0 * std::f32::consts::PI * 50.0;
    let declared = Scene::parse(
        &dir.join("b.toml"),
        &format!(
            "{CAMERA}\n[[gltf]]\nfile = \"quad.gltf\"\nlights = false\n\n[[light]]\n\
             kind = \"point\"\nposition = [0.3, 0.5, 2.0]\npower = {power:?}\n"
        ),
    )
    .unwrap();
    let gpu = common::gpu();
    let a = render(gpu, &Source::shipped(), &with_light, SAMPLES, &|_| {}).unwrap();
    let b = render(gpu, &Source::shipped(), &declared, SAMPLES, &|_| {}).unwrap();
    assert!(a.passed() && b.passed());
    let lit: Vec<_> = a.pixels.iter().flatten().collect();
    assert!(lit.len() > 32 * 32 / 4, "{} pixels see the quad", lit.len());
    for (p, q) in a.pixels.iter().zip(&b.pixels) {
        assert_eq!(p.as_ref().map(|p| p.gpu), q.as_ref().map(|q| q.gpu));
    }
    // the G-buffer lies on the triangles: z = 0, facing +z. The hit t = ⟨e₂, q⟩ / det and the
    // point eye + t d each round a few times at the operands' magnitudes (|eye| ≈ 3): sixteen
    // roundings of 2⁻²⁴ at 3 bound |z| with room to spare
    let bound = 16.0 * 3.0 / (1u64 << 24) as f32;
    for p in lit {
        let (n, pos) = (&p.inputs[0..3], &p.inputs[6..9]);
        assert!(pos[2].abs() <= bound, "({}, {}): z = {}", p.x, p.y, pos[2]);
        assert_eq!(n, [0.0, 0.0, 1.0]);
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_broken_asset_is_named_with_where_it_is_broken() {
    let dir = temp_dir("gltf-broken");
    for (asset, what) in [
        (
            "IndexOutOfRange/IndexOutOfRange.gltf",
            "/accessors/0: index 255 of 24",
        ),
        (
            "IndexOutOfRange/AllIndicesOutOfRange.gltf",
            "/accessors/0: index",
        ),
        ("MissingBin/BoxTextured.gltf", "/buffers/0/uri"),
        ("RecursiveNodes/RecursiveNodes.gltf", "its own ancestor"),
        (
            "BoxWithInfinites-glTF-Binary/BoxWithInfinites.glb",
            "/attributes/POSITION",
        ),
        ("wrongTypes/badNumber.gltf", "expected f32"),
        ("wrongTypes/badArray.gltf", "expected a sequence"),
        ("TestNoRootNode/NoScene.gltf", "/scene"),
    ] {
        let file = Path::new(MODELS).join(asset);
        assert!(
            file.is_file(),
            "{}: scripts/test installs assimp-testmodels",
            file.display()
        );
        let text = format!(
            "{CAMERA}\n[[gltf]]\nfile = \"{}\"\n\n[[light]]\nkind = \"point\"\n\
             position = [0.0, 2.0, 3.0]\npower = 1000.0\n",
            file.display()
        );
        let e = Scene::parse(&dir.join("scene.toml"), &text)
            .unwrap_err()
            .to_string();
        // the scene's [[gltf]] table, the asset, and where in it
        assert!(e.contains("scene.toml:7:1"), "{e}");
        assert!(
            e.contains(&file.display().to_string()) && e.contains(what),
            "{e}"
        );
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn an_assets_perspective_camera_can_frame_the_scene() {
    // assimp-testmodels' Cameras.gltf: a perspective camera (yfov 0.7 rad) and an orthographic
    // one, both at (0.5, 0.5, 3) looking along −z, over a unit square
    let file = Path::new(MODELS).join("cameras/Cameras.gltf");
    let dir = temp_dir("gltf-camera");
    let text = |camera: bool| {
        format!(
            "{CAMERA}\n[[gltf]]\nfile = \"{}\"\ncamera = {camera}\n\n[[light]]\nkind = \"point\"\n\
             position = [0.5, 0.5, 2.0]\npower = 1000.0\n",
            file.display()
        )
    };
    let scene = Scene::parse(&dir.join("scene.toml"), &text(true)).unwrap();
    let c = &scene.camera;
    assert_eq!(c.position, [0.5, 0.5, 3.0]);
    assert_eq!(c.target, [0.5, 0.5, 2.0]);
    assert_eq!(c.up, [0.0, 1.0, 0.0]);
    assert!((c.fov - 0.7f32.to_degrees()).abs() < 1e-4, "{}", c.fov);
    // the size and exposure stay the file's; the orthographic camera is said to be unused
    assert_eq!(c.size, [32, 32]);
    assert!(
        scene.warnings.iter().any(|w| w.contains("orthographic")),
        "{:?}",
        scene.warnings
    );
    // the square faces the camera, which sees it in the middle of the picture
    let r = render(common::gpu(), &Source::shipped(), &scene, SAMPLES, &|_| {}).unwrap();
    assert!(r.passed());
    assert!(r.pixels[16 * 32 + 16].is_some());
    // without camera = true the file's camera stays
    let kept = Scene::parse(&dir.join("scene.toml"), &text(false)).unwrap();
    assert_eq!(kept.camera.position, [0.4, 0.3, 3.0]);
    // an asset without a perspective camera cannot frame it
    std::fs::write(dir.join("quad.gltf"), quad_with_light()).unwrap();
    let e = Scene::parse(
        &dir.join("scene.toml"),
        &format!("{CAMERA}\n[[gltf]]\nfile = \"quad.gltf\"\ncamera = true\n"),
    )
    .unwrap_err()
    .to_string();
    assert!(
        e.contains("scene.toml:7:1") && e.contains("no perspective camera"),
        "{e}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}
