//! A scene's image based lighting as its file's `[environment]` table gives it: the map, its
//! intensity and resampled size, where the split sum fetches, whether it is drawn behind the
//! objects and whether its specular is compensated for multiple scattering; checked and loaded.

use super::file::{one, yes};
use serde::Deserialize;
use std::path::Path;
use std::sync::Arc;
use wgsl_cpu::texture::cubemap::Cubemap;

/// Where the split sum fetches prefiltered radiance: in Frostbite's dominant direction
/// (listing 22), or in the mirror direction (what the dominant direction corrects at r ≥ 0.8).
#[derive(Clone, Copy, Debug, Default, Deserialize, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum SpecularFetch {
    #[default]
    Dominant,
    Mirror,
}

/// Image based lighting as the file gives it: `map`, a shipped map's or a synthetic sky's name
/// (`pbrcheck bake --help` lists them) or an image file relative to the scene file, its
/// radiance times `intensity`, resampled to a cubemap of faces `size` texels wide.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct EnvironmentTable {
    map: String,
    #[serde(default = "one")]
    intensity: f32,
    #[serde(default = "face_width")]
    size: u32,
    #[serde(default)]
    specular: SpecularFetch,
    /// Drawn where no object is seen.
    #[serde(default = "yes")]
    background: bool,
    /// The split sum's specular scaled by Kulla & Conty's multiple-scattering compensation.
    #[serde(default)]
    energy_compensation: bool,
}

fn face_width() -> u32 {
    64
}

/// The face widths an environment may be resampled to: powers of two, small enough that the
/// prefiltered chain bakes in seconds on a software GPU.
pub const ENVIRONMENT_SIZES: std::ops::RangeInclusive<u32> = 4..=512;

/// A scene's environment, loaded: its level-0 cubemap (the truth and the background read it;
/// the prefiltered mips are baked from it at render time), and how the split sum uses it.
#[derive(Clone)]
pub struct SceneEnvironment {
    /// The map as the file names it.
    pub map: String,
    pub cube: Arc<Cubemap>,
    pub intensity: f32,
    pub specular: SpecularFetch,
    pub background: bool,
    /// Whether the split sum's specular term is scaled by `energy_compensation` (Kulla & Conty
    /// 2017, as Filament applies it to image based lighting), and the truth integrates the
    /// same compensated lobe.
    pub energy_compensation: bool,
    /// What loading clamped or changed (negative texels, ...).
    pub warnings: Vec<String>,
}

impl std::fmt::Debug for SceneEnvironment {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("SceneEnvironment")
            .field("map", &self.map)
            .field("face_width", &self.cube.face_width())
            .field("intensity", &self.intensity)
            .field("specular", &self.specular)
            .field("background", &self.background)
            .field("energy_compensation", &self.energy_compensation)
            .finish()
    }
}

/// The environment table, checked and its map loaded: a name pbrcheck knows, or a file beside
/// the scene.
pub(super) fn environment(scene: &Path, e: &EnvironmentTable) -> Result<SceneEnvironment, String> {
    if !ENVIRONMENT_SIZES.contains(&e.size) || !e.size.is_power_of_two() {
        return Err(format!(
            "environment size {}: a power of two from {} to {}",
            e.size,
            ENVIRONMENT_SIZES.start(),
            ENVIRONMENT_SIZES.end()
        ));
    }
    if !(e.intensity >= 0.0 && e.intensity.is_finite()) {
        return Err(format!(
            "environment intensity {}: finite and ≥ 0",
            e.intensity
        ));
    }
    let spec = if crate::environment::names().contains(&e.map.as_str()) {
        e.map.clone()
    } else {
        let file = scene.parent().unwrap_or(Path::new("")).join(&e.map);
        if !file.is_file() {
            return Err(format!(
                "environment map {:?}: no file {} and not one of {}",
                e.map,
                file.display(),
                crate::environment::names().join(", ")
            ));
        }
        file.display().to_string()
    };
    let loaded = crate::environment::load(&spec, e.size as usize)
        .map_err(|err| format!("environment map {:?}: {err}", e.map))?;
    Ok(SceneEnvironment {
        map: e.map.clone(),
        cube: Arc::new(loaded.cube),
        intensity: e.intensity,
        specular: e.specular,
        background: e.background,
        energy_compensation: e.energy_compensation,
        warnings: loaded.warnings,
    })
}
