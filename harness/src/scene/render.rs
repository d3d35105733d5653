//! A scene rendered on the GPU and by the CPU reference, every pixel judged like a kernel's case.
//!
//! The GPU rasterizes the G-buffer (raster.rs) and shades it with the composed function
//! `shade_scene` in the generated compute wrapper; the CPU reads the G-buffer back and, on the
//! very f32 inputs the GPU shaded, interprets the same function's naga IR (envelope and interval)
//! and evaluates the cpu_ref twins composed the same way; the ground truth (truth.rs) integrates
//! the BRDF against each light at the same points.
//!
//! The module is composed from only what the scene calls for: `shade_scene` and the library
//! functions it reaches in the call graph (shader::prune); every other function is blanked.

use super::compose::{
    cone_names, cone_stable, cosine_name, cosines_wgsl, environment_term, light_terms, shade_twin,
    shade_wgsl, white, EnvironmentTerm, LightTerm, BACKGROUND, SHADE, SHADE_INPUTS,
};
use super::file::Scene;
use super::flip::{hdr_flip, FlipSummary};
use super::raster::{rasterize, ray_direction, GBuffer};
use super::truth::{truth, EnvironmentTruth, Estimate};
use crate::bake::{bake_dfg, prefilter_cached, DfgAxis, DFG_BAKE_SAMPLES};
use crate::check::cpu_side::{interpret_with, sampled_interval};
use crate::check::{filter_precision, judge, Verdict, CPU_CHUNK};
use crate::gpu::texture::{Bound, CubeTexture, Uploaded};
use crate::gpu::wrapper::compile_wrapper;
use crate::gpu::Gpu;
use crate::kernel::{Textures, HALF_FLOAT_BUDGET};
use crate::shader::prune::{prune, pruned, readable};
use crate::shader::{Program, Source};
use crate::Error;
use rayon::prelude::*;
use wgsl_cpu::interp::Resources;
use wgsl_cpu::{Envelope, Interval, Real};

/// One pixel that sees an object, or the environment behind them: where it is, its inputs, and
/// what each side gave.
#[derive(Clone, Debug, serde::Serialize)]
pub struct Pixel {
    pub x: usize,
    pub y: usize,
    /// Whether the pixel sees the environment, not an object: a case of `shade_background`.
    pub background: bool,
    /// The material the pixel sees (its index in the scene's), None for the background.
    pub material: Option<usize>,
    /// `shade_scene`'s arguments: n, v, p, base_color, metallic, perceptual_roughness,
    /// reflectance; or `shade_background`'s, the ray's direction d.
    pub inputs: Vec<f32>,
    pub gpu: [f32; 3],
    pub envelope: [(f64, f64); 3],
    pub reference: [f64; 3],
    pub verdict: Verdict,
    /// The ground truth at this pixel's point (truth.rs).
    pub truth: Estimate,
    /// The radiance scale the pixel's verdicts judge widths against (compose::white).
    pub white: f64,
}

/// A scene's render and its verdicts.
pub struct SceneRender {
    pub width: usize,
    pub height: usize,
    /// The kernels `shade_scene` (and `shade_background`) call: the effects this scene needs.
    pub effects: Vec<&'static str>,
    /// What was baked for the scene's environment (nothing without one).
    pub bakes: Vec<BakeUse>,
    /// Every function of the composed module: `shade_scene`, what it calls, directly or not.
    pub functions: Vec<String>,
    /// The composed module, as a file to read or lift: the library's functions `shade_scene`
    /// needs, the library's constants and types, and `shade_scene`.
    pub module: String,
    /// The compute shader the GPU ran (the composed module and its generated wrapper).
    pub wgsl: String,
    /// The ground truth's iterations per area light and pixel.
    pub samples: usize,
    /// How long each renderer took.
    pub timings: Timings,
    /// Per pixel, top row first; `None` where no object is seen and no environment is drawn
    /// (radiance 0 on both sides).
    pub pixels: Vec<Option<Pixel>>,
    /// HDR-FLIP of the GPU's image against the truth's, per pixel (top row first) and summed
    /// up; `None` for an image without light.
    pub flip: Option<(Vec<f32>, FlipSummary)>,
}

/// One bake a scene used: what it is, whether it came from the cache, and its wall time.
#[derive(Clone, Debug, serde::Serialize)]
pub struct BakeUse {
    pub what: String,
    pub cached: bool,
    pub seconds: f64,
}

/// Wall times of a render, in seconds: the G-buffer (draw and read back), the GPU's shading
/// (upload, dispatch, read back), the CPU reference's verdicts, and the truth.
#[derive(Clone, Copy, Debug, Default, serde::Serialize)]
pub struct Timings {
    pub gbuffer_s: f64,
    pub shade_s: f64,
    pub reference_s: f64,
    pub truth_s: f64,
    /// HDR-FLIP of the GPU's image against the truth's.
    pub flip_s: f64,
}

/// Counts of the verdicts over the pixels that see an object.
#[derive(Clone, Copy, Debug, Default, serde::Serialize)]
pub struct PixelCounts {
    /// Every pixel judged: those that see an object and those of the background.
    pub pixels: usize,
    /// Of them, the background's.
    pub background: usize,
    /// Where stability is judged: every light's cosine keeps its share of the budget
    /// (`compose::cosine_stable`).
    pub in_domain: usize,
    pub judged: usize,
    pub conformance_failures: usize,
    pub correctness_failures: usize,
    pub stability_failures: usize,
    pub indeterminate: usize,
    pub worst_ulp: f64,
}

impl SceneRender {
    /// An image of one value per pixel: `f` of each pixel, 0 where nothing is seen.
    pub fn image(&self, f: impl Fn(&Pixel) -> [f32; 3]) -> images::Image {
        pixel_image(self.width, self.height, &self.pixels, f)
    }
    pub fn counts(&self) -> PixelCounts {
        let mut c = PixelCounts::default();
        for p in self.pixels.iter().flatten() {
            let v = &p.verdict;
            c.pixels += 1;
            c.background += p.background as usize;
            c.in_domain += v.in_domain as usize;
            c.judged += v.judged as usize;
            c.conformance_failures += (v.judged && !v.conformance) as usize;
            c.correctness_failures += (v.judged && !v.correctness) as usize;
            c.stability_failures += (v.in_domain && !v.stability) as usize;
            c.indeterminate += v.indeterminate as usize;
            c.worst_ulp = c.worst_ulp.max(v.ulp);
        }
        c
    }

    /// Every pixel passes conformance and correctness: the GPU computes what its WGSL says,
    /// and the WGSL what the twins say. (Stability is a property of the scene's pixels, judged
    /// by domains derived for the kernels' canonical frame, which a scene's general frames
    /// exceed in places: docs/FINDINGS.md. It is reported, `stable`, and does not fail it.)
    pub fn passed(&self) -> bool {
        let c = self.counts();
        c.conformance_failures + c.correctness_failures == 0
    }

    /// Every pixel in its stability domain is stable.
    pub fn stable(&self) -> bool {
        self.counts().stability_failures == 0
    }

    /// The pixels that fail a verdict, worst ULP first.
    pub fn failing(&self) -> Vec<&Pixel> {
        let mut f: Vec<&Pixel> = self
            .pixels
            .iter()
            .flatten()
            .filter(|p| {
                let v = &p.verdict;
                (v.judged && !(v.conformance && v.correctness)) || (v.in_domain && !v.stability)
            })
            .collect();
        f.sort_by(|a, b| b.verdict.ulp.total_cmp(&a.verdict.ulp));
        f
    }
}

/// The names of the kernels the lights and the environment call, once each.
fn effects(terms: &[LightTerm], env: Option<&EnvironmentTerm>) -> Vec<&'static str> {
    let mut e: Vec<&'static str> = terms.iter().flat_map(LightTerm::kernels).collect();
    e.extend(env.iter().flat_map(|e| e.kernels()));
    e.sort();
    e.dedup();
    e
}

/// The shade function's inputs for each pixel that sees an object.
fn inputs(scene: &Scene, g: &GBuffer) -> Vec<(usize, Vec<f32>)> {
    g.texels
        .iter()
        .enumerate()
        .filter_map(|(i, t)| {
            let t = t.as_ref()?;
            let m = &scene.materials[t.material];
            let mut x = Vec::with_capacity(SHADE_INPUTS);
            x.extend(t.normal);
            x.extend(t.view);
            x.extend(t.position);
            x.extend(m.base_color);
            x.extend([m.metallic, m.roughness, m.reflectance]);
            Some((i, x))
        })
        .collect()
}

/// A scene's shading, composed: its lights' terms and the module with only what they need.
pub struct Composed {
    pub terms: Vec<LightTerm>,
    pub environment: Option<EnvironmentTerm>,
    /// `shade_scene`, each light's `scene_cosine_k` and what they call (shader::prune).
    pub program: Program,
    /// The module as a file to read or lift: `shade_scene`, the library functions it needs,
    /// the library's constants and types.
    pub module: String,
    /// Every function of `program`.
    pub functions: Vec<String>,
}

/// Compose `scene`'s shading from `library`: `shade_scene` and the cosines appended, then every
/// function they do not reach blanked.
pub fn compose(library: &Source, scene: &Scene) -> Result<Composed, Error> {
    let terms = light_terms(scene);
    let environment = environment_term(scene);
    let env = environment.as_ref();
    let background = env.filter(|e| e.background);
    let mut text = shade_wgsl(scene, &terms, env) + &cosines_wgsl(&terms);
    if let Some(e) = background {
        text += &e.background_wgsl();
    }
    let mut source = library.clone();
    source.push(format!("{} (composed)", scene.path.display()), &text);
    let whole = Program::compile(source)
        .map_err(|e| missing_functions(library, scene, &terms, env).unwrap_or(e))?;
    let shown: &[&str] = if background.is_some() {
        &[SHADE, BACKGROUND]
    } else {
        &[SHADE]
    };
    let mut roots: Vec<String> = shown.iter().map(|s| s.to_string()).collect();
    roots.extend((0..terms.len()).map(cosine_name));
    roots.extend(cone_names(&terms));
    let roots: Vec<&str> = roots.iter().map(String::as_str).collect();
    let program = prune(&whole, &roots)?;
    let module = readable(&pruned(&whole, shown)?);
    let functions = program
        .module
        .functions
        .iter()
        .filter_map(|(_, f)| f.name.clone())
        .collect();
    Ok(Composed {
        terms,
        environment,
        program,
        module,
        functions,
    })
}

/// Why composing `scene` from `library` failed, when the library lacks a function
/// `shade_scene` calls: the scene, the functions and the files, rather than naga's error in the
/// generated text. None when it has them all (the error is then the composed text's own).
fn missing_functions(
    library: &Source,
    scene: &Scene,
    terms: &[LightTerm],
    env: Option<&EnvironmentTerm>,
) -> Option<Error> {
    let lib = Program::compile(library.clone()).ok()?;
    let mut needed = effects(terms, env);
    if env.is_some() || terms.iter().any(|t| matches!(t, LightTerm::Area(_))) {
        needed.extend(["f0_from_reflectance", "f90_micro_occlusion", "Fd_Lambert"]);
    }
    let missing: Vec<&str> = needed
        .into_iter()
        .filter(|f| lib.function(f).is_none())
        .collect();
    if missing.is_empty() {
        return None;
    }
    let files: Vec<String> = library.files().map(|f| f.display().to_string()).collect();
    Some(Error::input(format!(
        "{}: its {} need {}, which {} do not define (the shipped library's shaders/ does: \
         add the files that define them, or leave out --shader to use it)",
        scene.path.display(),
        if env.is_some() {
            "lights and environment"
        } else {
            "lights"
        },
        missing.join(", "),
        files.join(", ")
    )))
}

/// A pixel's verdicts: the GPU's value against the envelope of its WGSL and that WGSL's
/// mathematics against the twin, with the envelope's ends per channel.
fn judge_pixel(
    gpu: [f32; 3],
    envelope: &[Envelope],
    math: &[Interval],
    reference: &[Interval],
    value: [f64; 3],
    in_domain: bool,
    white: f64,
) -> (Verdict, [(f64, f64); 3]) {
    let verdict = judge(
        &gpu,
        envelope,
        math,
        reference,
        &value,
        HALF_FLOAT_BUDGET,
        in_domain,
        white,
        false,
    );
    let ends = [0, 1, 2].map(|c| (envelope[c].lo, envelope[c].hi));
    (verdict, ends)
}

/// The seed of the ground truth's streams.
pub const TRUTH_SEED: u64 = 1;

/// The prefiltered radiance's GGX samples per texel, as `pbrcheck bake` and `bench ibl` bake.
pub const PREFILTER_SAMPLES: u32 = 1024;

/// The DFG table's size, as `pbrcheck bake` and `bench ibl` bake it (so the cache serves all).
pub const DFG_SIZE: usize = 128;

/// A scene's environment on both sides: the split sum's textures (the prefiltered mips and the
/// DFG table) and the map itself for the background, on the CPU and uploaded.
struct Baked {
    shade: Textures,
    shade_gpu: Uploaded,
    background: Option<CubeTexture>,
    uses: Vec<BakeUse>,
}

/// Bake what `scene`'s environment needs, on the GPU from the shipped library (or read it
/// from the cache); None without an environment: a scene without one bakes nothing.
fn bake(gpu: &Gpu, scene: &Scene, progress: &dyn Fn(&str)) -> Result<Option<Baked>, Error> {
    let Some(e) = &scene.environment else {
        return Ok(None);
    };
    let program = Program::compile(Source::shipped())?;
    let width = e.cube.face_width();
    let levels = crate::study::ibl::levels_for(width);
    progress("baking the prefiltered radiance");
    let clock = std::time::Instant::now();
    let (ld, ld_hit) = prefilter_cached(gpu, &program, &e.cube, levels, PREFILTER_SAMPLES)?;
    let mut uses = vec![BakeUse {
        what: format!(
            "prefiltered radiance of {}: {levels} levels of {width} px faces, \
             {PREFILTER_SAMPLES} samples a texel",
            e.map
        ),
        cached: ld_hit,
        seconds: clock.elapsed().as_secs_f64(),
    }];
    progress("baking the DFG table");
    let clock = std::time::Instant::now();
    let (dfg, dfg_hit) = bake_dfg(
        gpu,
        &program,
        DFG_SIZE,
        DfgAxis::Roughness,
        DFG_BAKE_SAMPLES,
    )?;
    uses.push(BakeUse {
        what: format!("DFG table: {DFG_SIZE}², {DFG_BAKE_SAMPLES} samples a texel"),
        cached: dfg_hit,
        seconds: clock.elapsed().as_secs_f64(),
    });
    let shade = Textures {
        cube: ld,
        table: Some(dfg.texture()),
    };
    let shade_gpu = gpu.upload(&shade)?;
    let background = if e.background {
        Some(gpu.upload_cube(&e.cube)?)
    } else {
        None
    };
    Ok(Some(Baked {
        shade,
        shade_gpu,
        background,
        uses,
    }))
}

/// Render `scene` with `library` (the shipped shaders or the user's), judge every pixel, and
/// integrate the truth with `samples` iterations per area light (and environment) and pixel;
/// `progress` hears what is being done.
pub fn render(
    gpu: &Gpu,
    library: &Source,
    scene: &Scene,
    samples: usize,
    progress: &dyn Fn(&str),
) -> Result<SceneRender, Error> {
    let Composed {
        terms,
        environment,
        program,
        module,
        functions,
    } = compose(library, scene)?;
    let env = environment.as_ref();
    let composed = |name: &str| {
        program
            .reflect(name)
            .ok_or_else(|| Error::Internal(format!("{name} is not in the composed module")))
    };
    let reflected = composed(SHADE)?;
    let cosines = (0..terms.len())
        .map(|k| composed(&cosine_name(k)))
        .collect::<Result<Vec<_>, _>>()?;
    let cones = cone_names(&terms)
        .iter()
        .map(|name| composed(name))
        .collect::<Result<Vec<_>, _>>()?;
    let baked = bake(gpu, scene, progress)?;
    let resources = baked
        .as_ref()
        .map(|b| b.shade.resources(filter_precision(gpu)));
    let bound = baked.as_ref().map_or(Bound::NONE, |b| b.shade_gpu.bound());
    progress("G-buffer");
    let clock = std::time::Instant::now();
    let g = rasterize(gpu, scene)?;
    let gbuffer_s = clock.elapsed().as_secs_f64();
    let cases = inputs(scene, &g);
    let args: Vec<f32> = cases.iter().flat_map(|(_, x)| x.iter().copied()).collect();
    let n = cases.len();
    progress("shading on the GPU");
    let (kernel, wgsl) = compile_wrapper(&program, &reflected, SHADE, gpu)?;
    let clock = std::time::Instant::now();
    let out = if n == 0 {
        vec![]
    } else {
        gpu.run_with(&kernel, &args, n, &bound)
    };
    let mut shade_s = clock.elapsed().as_secs_f64();
    progress("the CPU reference");
    let clock = std::time::Instant::now();
    let judged: Vec<Result<Vec<Pixel>, Error>> = cases
        .par_chunks(CPU_CHUNK)
        .enumerate()
        .map(|(k, chunk)| {
            let m = chunk.len();
            let start = k * CPU_CHUNK;
            let a = &args[start * SHADE_INPUTS..(start + m) * SHADE_INPUTS];
            let r = resources.as_ref();
            let env_values = interpret_with::<Envelope>(&program, &reflected, a, m, r)?;
            let math = interpret_with::<Interval>(&program, &reflected, a, m, r)?;
            // each light's cosine at each pixel: (n, p)
            let np: Vec<f32> = chunk
                .iter()
                .flat_map(|(_, x)| [x[0], x[1], x[2], x[6], x[7], x[8]])
                .collect();
            // a filtered fetch is held to no f16 precision (kernel/ibl.rs, FILTERED): with an
            // environment no pixel is in a stability domain
            let mut stable = vec![env.is_none(); m];
            for (c, t) in cosines.iter().zip(&terms) {
                let e = interpret_with::<Envelope>(&program, c, &np, m, None)?;
                for (s, e) in stable.iter_mut().zip(&e) {
                    *s &= t.stable(e.lo, e.hi);
                }
            }
            let p: Vec<f32> = chunk.iter().flat_map(|(_, x)| [x[6], x[7], x[8]]).collect();
            for c in &cones {
                let e = interpret_with::<Envelope>(&program, c, &p, m, None)?;
                for (s, e) in stable.iter_mut().zip(&e) {
                    *s &= cone_stable(e.lo, e.hi);
                }
            }
            Ok(chunk
                .iter()
                .enumerate()
                .map(|(j, (i, x))| {
                    let gpu_px = [0, 1, 2].map(|c| out[(start + j) * 3 + c]);
                    let xi: Vec<Interval> = x.iter().map(|&v| Interval::from_f32(v)).collect();
                    let xf: Vec<f64> = x.iter().map(|&v| v as f64).collect();
                    let mut r = shade_twin(&terms, &xi).to_array();
                    let mut rv = shade_twin(&terms, &xf).to_array();
                    let mut white = white(&terms, [x[6], x[7], x[8]]);
                    if let (Some(e), Some(b)) = (env, &baked) {
                        let table = b.shade.table.as_ref().expect("the DFG table");
                        let ibl = e.twin(&b.shade.cube, table, &xf);
                        let pad = sampled_interval(&ibl);
                        for c in 0..3 {
                            r[c] = r[c] + pad[c];
                            rv[c] += ibl[c];
                        }
                        white += e.white();
                    }
                    let e = &env_values[j * 3..j * 3 + 3];
                    let ma = &math[j * 3..j * 3 + 3];
                    let in_domain = stable[j];
                    let (verdict, envelope) = judge_pixel(gpu_px, e, ma, &r, rv, in_domain, white);
                    Pixel {
                        x: i % g.width,
                        y: i / g.width,
                        background: false,
                        material: g.texels[*i].map(|t| t.material),
                        inputs: x.clone(),
                        gpu: gpu_px,
                        envelope,
                        reference: rv,
                        verdict,
                        truth: Estimate::default(),
                        white,
                    }
                })
                .collect())
        })
        .collect();
    let mut pixels: Vec<Option<Pixel>> = vec![None; g.width * g.height];
    for chunk in judged {
        for p in chunk? {
            let i = p.y * g.width + p.x;
            pixels[i] = Some(p);
        }
    }
    if let (
        Some(e),
        Some(Baked {
            background: Some(texture),
            ..
        }),
    ) = (env.filter(|e| e.background), &baked)
    {
        let cube = &scene.environment.as_ref().expect("an environment").cube;
        let (background, s) = shade_background(gpu, &program, scene, &g, e, cube, texture)?;
        shade_s += s;
        for p in background {
            let i = p.y * g.width + p.x;
            pixels[i] = Some(p);
        }
    }
    let reference_s = clock.elapsed().as_secs_f64();
    progress(&format!("the truth ({samples} samples per area light)"));
    let clock = std::time::Instant::now();
    let env_truth = env
        .zip(scene.environment.as_ref())
        .map(|(t, e)| EnvironmentTruth::new(&e.cube, t.intensity, t.energy_compensation));
    pixels.par_iter_mut().enumerate().for_each(|(i, p)| {
        if let Some(p) = p.as_mut().filter(|p| !p.background) {
            p.truth = truth(
                &terms,
                env_truth.as_ref(),
                i,
                &p.inputs,
                samples,
                TRUTH_SEED,
            );
        }
    });
    let truth_s = clock.elapsed().as_secs_f64();
    progress("HDR-FLIP of the GPU's image against the truth's");
    let clock = std::time::Instant::now();
    let flip = flip_against_truth(g.width, g.height, &pixels);
    let timings = Timings {
        gbuffer_s,
        shade_s,
        reference_s,
        truth_s,
        flip_s: clock.elapsed().as_secs_f64(),
    };
    Ok(SceneRender {
        flip,
        timings,
        width: g.width,
        height: g.height,
        effects: effects(&terms, env),
        bakes: baked.map(|b| b.uses).unwrap_or_default(),
        functions,
        module,
        wgsl,
        samples,
        pixels,
    })
}

/// An image of one value per pixel (`f` of the pixel; 0 where nothing is seen), top row first.
fn pixel_image(
    width: usize,
    height: usize,
    pixels: &[Option<Pixel>],
    f: impl Fn(&Pixel) -> [f32; 3],
) -> images::Image {
    images::Image {
        width,
        height,
        rgb: pixels
            .iter()
            .map(|p| p.as_ref().map_or([0.0; 3], &f))
            .collect(),
    }
}

/// HDR-FLIP of the GPU's radiance against the truth's.
fn flip_against_truth(
    width: usize,
    height: usize,
    pixels: &[Option<Pixel>],
) -> Option<(Vec<f32>, FlipSummary)> {
    let truth = pixel_image(width, height, pixels, |p| {
        p.truth.radiance.map(|x| x as f32)
    });
    hdr_flip(&truth, &pixel_image(width, height, pixels, |p| p.gpu))
}

/// The pixels that see no object, shaded by `shade_background` on the GPU and judged on the
/// CPU like the others; their truth is the map's radiance itself (the twin, exact). Also the
/// GPU's wall time.
fn shade_background(
    gpu: &Gpu,
    program: &Program,
    scene: &Scene,
    g: &GBuffer,
    e: &EnvironmentTerm,
    cube: &wgsl_cpu::texture::cubemap::Cubemap,
    texture: &CubeTexture,
) -> Result<(Vec<Pixel>, f64), Error> {
    let reflected = program
        .reflect(BACKGROUND)
        .ok_or_else(|| Error::Internal(format!("{BACKGROUND} is not in the composed module")))?;
    let misses: Vec<usize> = (0..g.texels.len())
        .filter(|&i| g.texels[i].is_none())
        .collect();
    let args: Vec<f32> = misses
        .iter()
        .flat_map(|&i| ray_direction(scene, i % g.width, i / g.width))
        .collect();
    let n = misses.len();
    if n == 0 {
        return Ok((vec![], 0.0));
    }
    let (kernel, _) = compile_wrapper(program, &reflected, BACKGROUND, gpu)?;
    let clock = std::time::Instant::now();
    let out = gpu.run_with(&kernel, &args, n, &Bound::cube(texture));
    let seconds = clock.elapsed().as_secs_f64();
    let resources = Resources {
        cubes: vec![cube],
        planes: vec![],
        filter_precision: filter_precision(gpu),
    };
    let white = e.white();
    let judged: Vec<Result<Vec<Pixel>, Error>> = misses
        .par_chunks(CPU_CHUNK)
        .enumerate()
        .map(|(k, chunk)| {
            let m = chunk.len();
            let start = k * CPU_CHUNK;
            let a = &args[start * 3..(start + m) * 3];
            let r = Some(&resources);
            let env_values = interpret_with::<Envelope>(program, &reflected, a, m, r)?;
            let math = interpret_with::<Interval>(program, &reflected, a, m, r)?;
            Ok(chunk
                .iter()
                .enumerate()
                .map(|(j, &i)| {
                    let d = &a[3 * j..3 * j + 3];
                    let gpu_px = [0, 1, 2].map(|c| out[(start + j) * 3 + c]);
                    let rv = e.background_twin(cube, [0, 1, 2].map(|c| d[c] as f64));
                    let ri = sampled_interval(&rv);
                    let ev = &env_values[j * 3..j * 3 + 3];
                    let ma = &math[j * 3..j * 3 + 3];
                    let (verdict, envelope) = judge_pixel(gpu_px, ev, ma, &ri, rv, false, white);
                    Pixel {
                        x: i % g.width,
                        y: i / g.width,
                        background: true,
                        material: None,
                        inputs: d.to_vec(),
                        gpu: gpu_px,
                        envelope,
                        reference: rv,
                        verdict,
                        truth: Estimate {
                            radiance: rv,
                            std_error: [0.0; 3],
                        },
                        white,
                    }
                })
                .collect())
        })
        .collect();
    let mut pixels = Vec::with_capacity(n);
    for chunk in judged {
        pixels.extend(chunk?);
    }
    Ok((pixels, seconds))
}
