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
    cone_names, cone_stable, cosine_name, cosines_wgsl, light_terms, shade_twin, shade_wgsl, white,
    LightTerm, SHADE, SHADE_INPUTS,
};
use super::file::Scene;
use super::raster::{rasterize, GBuffer};
use super::truth::{truth, Estimate};
use crate::check::{interpret, judge, Verdict, CPU_CHUNK};
use crate::gpu::wrapper::compile_wrapper;
use crate::gpu::Gpu;
use crate::kernel::HALF_FLOAT_BUDGET;
use crate::shader::prune::{prune, pruned, readable};
use crate::shader::{Program, Source};
use crate::Error;
use rayon::prelude::*;
use wgsl_cpu::{Envelope, Interval, Real};

/// One pixel that sees an object: where it is, its inputs, and what each side gave.
#[derive(Clone, Debug, serde::Serialize)]
pub struct Pixel {
    pub x: usize,
    pub y: usize,
    /// `shade_scene`'s arguments: n, v, p, base_color, metallic, perceptual_roughness,
    /// reflectance.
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
    /// The kernels `shade_scene` calls: the effects this scene needs.
    pub effects: Vec<&'static str>,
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
    /// Per pixel, top row first; `None` where no object is seen (radiance 0 on both sides).
    pub pixels: Vec<Option<Pixel>>,
}

/// Wall times of a render, in seconds: the G-buffer (draw and read back), the GPU's shading
/// (upload, dispatch, read back), the CPU reference's verdicts, and the truth.
#[derive(Clone, Copy, Debug, Default, serde::Serialize)]
pub struct Timings {
    pub gbuffer_s: f64,
    pub shade_s: f64,
    pub reference_s: f64,
    pub truth_s: f64,
}

/// Counts of the verdicts over the pixels that see an object.
#[derive(Clone, Copy, Debug, Default, serde::Serialize)]
pub struct PixelCounts {
    pub pixels: usize,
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
    pub fn counts(&self) -> PixelCounts {
        let mut c = PixelCounts::default();
        for p in self.pixels.iter().flatten() {
            let v = &p.verdict;
            c.pixels += 1;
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

/// The names of the kernels the lights call, once each.
fn effects(terms: &[LightTerm]) -> Vec<&'static str> {
    let mut e: Vec<&'static str> = terms.iter().flat_map(LightTerm::kernels).collect();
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
    let mut source = library.clone();
    source.push(
        format!("{} (composed)", scene.path.display()),
        &(shade_wgsl(scene, &terms) + &cosines_wgsl(&terms)),
    );
    let whole = Program::compile(source)
        .map_err(|e| missing_functions(library, scene, &terms).unwrap_or(e))?;
    let mut roots = vec![SHADE.to_string()];
    roots.extend((0..terms.len()).map(cosine_name));
    roots.extend(cone_names(&terms));
    let roots: Vec<&str> = roots.iter().map(String::as_str).collect();
    let program = prune(&whole, &roots)?;
    let module = readable(&pruned(&whole, &[SHADE])?);
    let functions = program
        .module
        .functions
        .iter()
        .filter_map(|(_, f)| f.name.clone())
        .collect();
    Ok(Composed {
        terms,
        program,
        module,
        functions,
    })
}

/// Why composing `scene` from `library` failed, when the library lacks a function
/// `shade_scene` calls: the scene, the functions and the files, rather than naga's error in the
/// generated text. None when it has them all (the error is then the composed text's own).
fn missing_functions(library: &Source, scene: &Scene, terms: &[LightTerm]) -> Option<Error> {
    let lib = Program::compile(library.clone()).ok()?;
    let mut needed = effects(terms);
    if terms.iter().any(|t| matches!(t, LightTerm::Area(_))) {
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
        "{}: its lights need {}, which {} do not define (the shipped library's shaders/ does: \
         add the files that define them, or leave out --shader to use it)",
        scene.path.display(),
        missing.join(", "),
        files.join(", ")
    )))
}

/// The seed of the ground truth's streams.
pub const TRUTH_SEED: u64 = 1;

/// Render `scene` with `library` (the shipped shaders or the user's), judge every pixel, and
/// integrate the truth with `samples` iterations per area light and pixel; `progress` hears
/// what is being done.
pub fn render(
    gpu: &Gpu,
    library: &Source,
    scene: &Scene,
    samples: usize,
    progress: &dyn Fn(&str),
) -> Result<SceneRender, Error> {
    let Composed {
        terms,
        program,
        module,
        functions,
    } = compose(library, scene)?;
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
        gpu.run(&kernel, &args, n)
    };
    let shade_s = clock.elapsed().as_secs_f64();
    progress("the CPU reference");
    let clock = std::time::Instant::now();
    let judged: Vec<Result<Vec<Pixel>, Error>> = cases
        .par_chunks(CPU_CHUNK)
        .enumerate()
        .map(|(k, chunk)| {
            let m = chunk.len();
            let start = k * CPU_CHUNK;
            let a = &args[start * SHADE_INPUTS..(start + m) * SHADE_INPUTS];
            let env = interpret::<Envelope>(&program, &reflected, a, m)?;
            let math = interpret::<Interval>(&program, &reflected, a, m)?;
            // each light's cosine at each pixel: (n, p)
            let np: Vec<f32> = chunk
                .iter()
                .flat_map(|(_, x)| [x[0], x[1], x[2], x[6], x[7], x[8]])
                .collect();
            let mut stable = vec![true; m];
            for (c, t) in cosines.iter().zip(&terms) {
                let e = interpret::<Envelope>(&program, c, &np, m)?;
                for (s, e) in stable.iter_mut().zip(&e) {
                    *s &= t.stable(e.lo, e.hi);
                }
            }
            let p: Vec<f32> = chunk.iter().flat_map(|(_, x)| [x[6], x[7], x[8]]).collect();
            for c in &cones {
                let e = interpret::<Envelope>(&program, c, &p, m)?;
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
                    let r = shade_twin(&terms, &xi).to_array();
                    let rv = shade_twin(&terms, &xf).to_array();
                    let e = &env[j * 3..j * 3 + 3];
                    let ma = &math[j * 3..j * 3 + 3];
                    let white = white(&terms, [x[6], x[7], x[8]]);
                    let in_domain = stable[j];
                    let verdict = judge(
                        &gpu_px,
                        e,
                        ma,
                        &r,
                        &rv,
                        HALF_FLOAT_BUDGET,
                        in_domain,
                        white,
                        false,
                    );
                    Pixel {
                        x: i % g.width,
                        y: i / g.width,
                        inputs: x.clone(),
                        gpu: gpu_px,
                        envelope: [0, 1, 2].map(|c| (e[c].lo, e[c].hi)),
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
    let reference_s = clock.elapsed().as_secs_f64();
    progress(&format!("the truth ({samples} samples per area light)"));
    let clock = std::time::Instant::now();
    pixels.par_iter_mut().enumerate().for_each(|(i, p)| {
        if let Some(p) = p {
            p.truth = truth(&terms, i, &p.inputs, samples, TRUTH_SEED);
        }
    });
    let timings = Timings {
        gbuffer_s,
        shade_s,
        reference_s,
        truth_s: clock.elapsed().as_secs_f64(),
    };
    Ok(SceneRender {
        timings,
        width: g.width,
        height: g.height,
        effects: effects(&terms),
        functions,
        module,
        wgsl,
        samples,
        pixels,
    })
}
