//! The check driver: a program, its kernels, random cases from a seed, the hard-case catalog, the
//! bakes and the accuracy-cost studies, run into one [`Report`]. The CLI, the tests and a user's
//! own `cargo test` all run a check through it.

use crate::bake::{check_prefilter, check_sh9, BakeCheck};
use crate::cases::{self, Phys};
use crate::check::{approximation_cost, prepare, run_batch, KernelStats, Prepared, Verdict};
use crate::environment;
use crate::gpu::{AdapterReport, Gpu};
use crate::kernel::{find, registry, Kernel};
use crate::report::{self, Extras, SceneEntry};
use crate::scene::{self, Scene, SceneRender};
use crate::shader::Program;
use crate::study::ibl::{ibl_cost, IblCost, IblSettings};
use crate::study::lights::METHODS;
use crate::study::lights_cost::{lights_cost, LightsCost};
use crate::Error;
use std::path::Path;

/// Cases per batch: one dispatch, then the CPU's verdicts.
pub const BATCH: usize = 1 << 16;

/// Random cases per kernel of the main job.
pub const MAIN_JOB_CASES: usize = 10_000_000;

/// What a running check reports as it goes.
pub enum Progress<'a> {
    /// A kernel's check begins, with the cases it will run (catalog and random).
    Kernel { name: &'a str, cases: usize },
    /// `n` more cases of that kernel are done.
    Cases(usize),
    /// Its check is done.
    KernelDone(&'a KernelStats),
    /// A bake was checked, GPU against CPU.
    Bake(&'a BakeCheck),
    /// A study is under way: what it is doing now.
    Study(&'a str),
    /// A scene is being rendered: which, and what is being done.
    Scene(&'a str),
    /// A scene is done.
    SceneDone {
        name: &'a str,
        render: &'a SceneRender,
    },
}

/// A check to run: which kernels of which program, on how many cases from which seed, with
/// which of the bakes and studies.
pub struct Check<'p> {
    program: &'p Program,
    kernels: Vec<Kernel>,
    kernels_named: bool,
    cases: usize,
    seed: u64,
    catalog: bool,
    bakes: bool,
    lights_cost: bool,
    ibl_cost: bool,
    scenes: Vec<Scene>,
    truth_samples: usize,
    command: String,
}

/// One kernel under check: made ready once, then fed batches of cases.
pub struct KernelCheck<'p> {
    pub prepared: Prepared,
    program: &'p Program,
    pub stats: KernelStats,
}

impl<'p> KernelCheck<'p> {
    pub fn new(kernel: Kernel, program: &'p Program, gpu: &Gpu) -> Result<Self, Error> {
        let stats = KernelStats::new(
            kernel.name,
            kernel.signature(),
            kernel.domain.describe,
            kernel.budget,
        );
        Ok(KernelCheck {
            prepared: prepare(kernel, program, gpu)?,
            program,
            stats,
        })
    }
    /// One batch of cases, run three ways and judged; its verdicts, also folded into the stats.
    pub fn batch(&mut self, gpu: &Gpu, cases: &[Phys]) -> Result<Vec<Verdict>, Error> {
        run_batch(&self.prepared, self.program, gpu, cases, &mut self.stats)
    }
    /// `cases` in batches of [`BATCH`], each reported to `progress`.
    pub fn cases(
        &mut self,
        gpu: &Gpu,
        cases: &[Phys],
        progress: &mut dyn FnMut(Progress),
    ) -> Result<(), Error> {
        for chunk in cases.chunks(BATCH) {
            self.batch(gpu, chunk)?;
            progress(Progress::Cases(chunk.len()));
        }
        Ok(())
    }
    pub fn finish(mut self) -> KernelStats {
        self.stats.finish();
        self.stats
    }
}

impl<'p> Check<'p> {
    /// Every kernel of the registry that `program` defines (all of them for the shipped
    /// library), on the main job's 10⁷ random cases each with the hard-case catalog, the bakes
    /// where the program has them, and no studies.
    pub fn new(program: &'p Program) -> Result<Self, Error> {
        let kernels = crate::kernel::defined_by(program);
        if kernels.is_empty() {
            let names: Vec<String> = registry().iter().map(|k| k.signature()).collect();
            return Err(Error::input(format!(
                "the shader defines none of pbrcheck's kernels:\n  {}",
                names.join("\n  ")
            )));
        }
        Ok(Check {
            program,
            kernels,
            kernels_named: false,
            cases: MAIN_JOB_CASES,
            seed: 1,
            catalog: true,
            bakes: true,
            lights_cost: false,
            ibl_cost: false,
            scenes: vec![],
            truth_samples: 256,
            command: String::new(),
        })
    }
    /// Only these kernels (and no bakes, which belong to a whole library's check).
    pub fn kernels<S: AsRef<str>>(mut self, names: &[S]) -> Result<Self, Error> {
        if names.is_empty() {
            return Ok(self);
        }
        let mut v = Vec::new();
        for n in names {
            let n = n.as_ref();
            v.push(find(n).ok_or_else(|| {
                let names: Vec<&str> = registry().iter().map(|k| k.name).collect();
                Error::input(format!("no kernel {n:?}; kernels: {}", names.join(", ")))
            })?);
        }
        self.kernels = v;
        self.kernels_named = true;
        Ok(self)
    }
    /// Random cases per kernel, on top of the catalog.
    pub fn cases(mut self, n: usize) -> Self {
        self.cases = n;
        self
    }
    /// The seed of the random cases: the same seed draws the same cases.
    pub fn seed(mut self, seed: u64) -> Self {
        self.seed = seed;
        self
    }
    /// Whether the hard-case catalog runs too (it does by default).
    pub fn catalog(mut self, on: bool) -> Self {
        self.catalog = on;
        self
    }
    /// Whether the bakes are checked GPU against CPU (by default, when no kernel is named and
    /// the program has them).
    pub fn bakes(mut self, on: bool) -> Self {
        self.bakes = on;
        self
    }
    /// Whether the area lights' and image based lighting's accuracy is measured against truth.
    pub fn studies(mut self, lights: bool, ibl: bool) -> Self {
        self.lights_cost = lights;
        self.ibl_cost = ibl;
        self
    }
    /// These scenes too, each rendered three ways with `truth_samples` iterations of the truth
    /// per area light and pixel.
    pub fn scenes(mut self, scenes: Vec<Scene>, truth_samples: usize) -> Self {
        self.scenes = scenes;
        self.truth_samples = truth_samples;
        self
    }
    /// The command line the report names.
    pub fn command(mut self, command: impl Into<String>) -> Self {
        self.command = command.into();
        self
    }
    pub fn kernel_list(&self) -> &[Kernel] {
        &self.kernels
    }

    /// Run it all, quietly.
    pub fn run(&self, gpu: &Gpu) -> Result<Report, Error> {
        self.run_with(gpu, &mut |_| {})
    }

    /// Run it all, telling `progress` how it goes.
    pub fn run_with(&self, gpu: &Gpu, progress: &mut dyn FnMut(Progress)) -> Result<Report, Error> {
        let catalog = if self.catalog {
            cases::catalog()
        } else {
            vec![]
        };
        let mut kernels = Vec::new();
        for k in &self.kernels {
            let exact = k.approximates.and_then(find);
            progress(Progress::Kernel {
                name: k.name,
                cases: catalog.len() + self.cases,
            });
            let mut check = KernelCheck::new(*k, self.program, gpu)?;
            if !catalog.is_empty() {
                check.batch(gpu, &catalog)?;
                progress(Progress::Cases(catalog.len()));
            }
            let (mut done, mut seed) = (0, self.seed);
            while done < self.cases {
                let n = BATCH.min(self.cases - done);
                let batch = cases::sample(n, seed);
                seed = seed
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                check.batch(gpu, &batch)?;
                done += n;
                progress(Progress::Cases(n));
            }
            let mut stats = check.finish();
            if let Some(e) = exact {
                stats.approximation = Some(approximation_cost(
                    k,
                    &e,
                    &cases::sample(100_000, self.seed),
                ));
            }
            progress(Progress::KernelDone(&stats));
            kernels.push(stats);
        }
        let bakes = self.run_bakes(gpu, progress)?;
        let lights = self.run_lights_cost(gpu, progress)?;
        let ibl = self.run_ibl_cost(gpu, progress)?;
        let mut scenes = Vec::new();
        for sc in &self.scenes {
            let name = sc.path.display().to_string();
            let r = {
                let tell = std::cell::RefCell::new(&mut *progress);
                scene::render(gpu, &self.program.source, sc, self.truth_samples, &|what| {
                    (tell.borrow_mut())(Progress::Scene(&format!("{name}: {what}")))
                })?
            };
            progress(Progress::SceneDone {
                name: &name,
                render: &r,
            });
            scenes.push((sc.clone(), r));
        }
        Ok(Report {
            kernels,
            bakes,
            lights,
            ibl,
            scenes,
            adapter: gpu.report(),
            command: self.command.clone(),
            seed: self.seed,
            shader_flags: self.program.source.shader_flags(),
        })
    }

    /// The bakes, GPU against CPU, on the furnace, the sun and a real map (small: 32 px faces,
    /// 5 levels, 64 samples; the check is texel by texel, so size adds nothing but time).
    fn run_bakes(
        &self,
        gpu: &Gpu,
        progress: &mut dyn FnMut(Progress),
    ) -> Result<Vec<BakeCheck>, Error> {
        let mut bakes = Vec::new();
        let p = self.program;
        if self.kernels_named || !self.bakes || p.function("prefiltered_radiance").is_none() {
            return Ok(bakes);
        }
        for name in ["white", "sun", "courtyard"] {
            let env = environment::load(name, 32)?;
            let mut checked = check_prefilter(gpu, p, name, &env.cube, 5, 64)?;
            if p.function("sh9_projection").is_some() {
                checked.push(check_sh9(gpu, p, name, &env.cube)?);
            }
            for b in &checked {
                progress(Progress::Bake(b));
            }
            bakes.extend(checked);
        }
        Ok(bakes)
    }

    /// What the light approximations cost, when the program has them (smaller than `pbrcheck
    /// bench lights`: 200 cases per shape, 4096-sample truth, 12 × 8 heat maps).
    fn run_lights_cost(
        &self,
        gpu: &Gpu,
        progress: &mut dyn FnMut(Progress),
    ) -> Result<Option<LightsCost>, Error> {
        let has_lights = METHODS
            .iter()
            .all(|m| self.program.function(m.kernel).is_some());
        if !self.lights_cost || !has_lights {
            return Ok(None);
        }
        let tell = std::cell::RefCell::new(progress);
        let c = lights_cost(gpu, self.program, 200, 4096, (12, 8), &|what| {
            (tell.borrow_mut())(Progress::Study(what))
        })?;
        Ok(Some(c))
    }

    /// What image based lighting costs (smaller than `pbrcheck bench ibl`: 32 px faces,
    /// 1024-sample truth, 8 × 6 cells of one case each, 50 LD probes, 500 DFG points).
    fn run_ibl_cost(
        &self,
        gpu: &Gpu,
        progress: &mut dyn FnMut(Progress),
    ) -> Result<Option<IblCost>, Error> {
        if !self.ibl_cost || self.program.function("prefiltered_radiance").is_none() {
            return Ok(None);
        }
        let settings = IblSettings {
            face_width: 32,
            levels: 5,
            truth_samples: 1024,
            cells: (8, 6),
            cases_per_cell: 1,
            ld_probes: 50,
            dfg_points: 500,
            ..Default::default()
        };
        let tell = std::cell::RefCell::new(progress);
        let c = ibl_cost(gpu, self.program, &settings, &|what| {
            (tell.borrow_mut())(Progress::Study(what))
        })?;
        Ok(Some(c))
    }
}

/// What a check found: each kernel's statistics, the bakes' checks, the studies' tables, and
/// what ran it.
pub struct Report {
    pub kernels: Vec<KernelStats>,
    pub bakes: Vec<BakeCheck>,
    pub lights: Option<LightsCost>,
    pub ibl: Option<IblCost>,
    /// Each scene checked, with its render.
    pub scenes: Vec<(Scene, SceneRender)>,
    pub adapter: AdapterReport,
    pub command: String,
    pub seed: u64,
    /// The `--shader` flags of the program checked (none for the shipped library), for the
    /// commands that reproduce a case.
    pub shader_flags: String,
}

impl Report {
    /// Whether every kernel passed every verdict, every bake stayed within its bound, and every
    /// scene's pixels passed conformance and correctness.
    pub fn passed(&self) -> bool {
        self.kernels.iter().all(|s| s.pass())
            && self.bakes.iter().all(|b| b.pass())
            && self.scenes.iter().all(|(_, r)| r.passed())
    }
    /// The scenes' folder names in the report: each file's stem, numbered where two agree.
    fn scene_folders(&self) -> Vec<String> {
        let mut names: Vec<String> = Vec::new();
        for (sc, _) in &self.scenes {
            let stem = sc
                .path
                .file_stem()
                .map_or("scene".into(), |s| s.to_string_lossy().into_owned());
            let stem: String = stem
                .chars()
                .map(|c| {
                    if c.is_ascii_alphanumeric() || c == '-' || c == '_' {
                        c
                    } else {
                        '_'
                    }
                })
                .collect();
            let mut name = stem.clone();
            let mut k = 2;
            while names.contains(&name) {
                name = format!("{stem}-{k}");
                k += 1;
            }
            names.push(name);
        }
        names
    }
    /// The statistics of one kernel.
    pub fn kernel(&self, name: &str) -> Option<&KernelStats> {
        self.kernels.iter().find(|s| s.kernel == name)
    }
    /// The verdict table, one row per kernel, as the CLI prints it.
    pub fn table(&self) -> String {
        report::table(&self.kernels)
    }
    /// The names of the kernels that failed.
    pub fn failed(&self) -> Vec<&str> {
        self.kernels
            .iter()
            .filter(|s| !s.pass())
            .map(|s| s.kernel.as_str())
            .collect()
    }
    /// index.html, summary.json, junit.xml and the worst cases' CSVs, into `dir`.
    pub fn write(&self, dir: &Path) -> Result<(), Error> {
        let folders = self.scene_folders();
        let entries: Vec<SceneEntry> = self
            .scenes
            .iter()
            .zip(&folders)
            .map(|((sc, r), f)| entry(sc, r, f, &self.command, &self.shader_flags))
            .collect();
        let extras = Extras {
            shader_flags: &self.shader_flags,
            bakes: &self.bakes,
            lights: self.lights.as_ref(),
            ibl: self.ibl.as_ref(),
            scenes: &entries,
        };
        let scene_folders = |d: &Path| {
            for ((sc, r), f) in self.scenes.iter().zip(&folders) {
                scene::output::fill(&d.join(f), sc, r, &self.command, &self.shader_flags)?;
            }
            Ok(())
        };
        report::write_check_report(
            dir,
            &self.kernels,
            &self.adapter,
            &self.command,
            self.seed,
            &extras,
            &scene_folders,
        )
        .map_err(|e| Error::output(dir, e))
    }
}

/// What the check's report says of one scene (its folder `folder` under scenes/).
fn entry(sc: &Scene, r: &SceneRender, folder: &str, command: &str, flags: &str) -> SceneEntry {
    let line = scene::output::line(r);
    let failure = (!r.passed()).then(|| {
        r.failing()
            .iter()
            .find(|p| !(p.verdict.conformance && p.verdict.correctness))
            .map_or(String::new(), |p| {
                format!(
                    "pixel ({}, {}): {}\n{}",
                    p.x,
                    p.y,
                    report::failed_verdicts(&p.verdict),
                    scene::output::reproduce(sc, p.x, p.y, flags)
                )
            })
    });
    SceneEntry {
        name: sc.path.display().to_string(),
        folder: folder.to_string(),
        passed: r.passed(),
        line,
        failure,
        summary: scene::output::summary(sc, r, command, flags),
    }
}
