//! The checks measured by their mutants: each mutant of the functions a kernel reaches is
//! checked on the same cases as the program itself, and counts as killed when a verdict fails
//! that passed unmutated. Score: killed / (killed + survivors); a mutant that does not compile
//! (a guard dropped where the types then disagree) is stillborn and not scored. No mutant is
//! counted as equivalent: one that no case tells apart is a survivor.

use super::{mutants_of, Mutant};
use crate::cases::Phys;
use crate::check::{arguments, check_cases, prepare, KernelStats};
use crate::gpu::Gpu;
use crate::kernel::Kernel;
use crate::shader::Program;
use crate::Error;

/// What became of one mutant.
#[derive(Clone, Debug, serde::Serialize)]
#[serde(tag = "status", rename_all = "snake_case")]
pub enum Status {
    /// A kernel's verdict failed: which kernel, which verdict, on how many cases.
    Killed {
        kernel: String,
        verdict: &'static str,
        failing: u64,
    },
    /// Every kernel that reaches it passed every case. `changed`: on how many cases the first
    /// kernel's GPU result differs from the unmutated program's (0: the change is never
    /// reached, or rounds away), and by how much at most, relatively; `why` says it in words.
    Survived {
        kernels: Vec<String>,
        cases: u64,
        changed: usize,
        max_relative_change: f64,
        why: String,
    },
    /// It does not compile.
    Stillborn { error: String },
}

#[derive(Clone, Debug, serde::Serialize)]
pub struct Outcome {
    #[serde(flatten)]
    pub mutant: Mutant,
    #[serde(flatten)]
    pub status: Status,
}

/// The score over a set of kernels.
#[derive(Clone, Debug, Default, serde::Serialize)]
pub struct Score {
    pub total: usize,
    pub killed: usize,
    pub survivors: usize,
    pub stillborn: usize,
    /// killed / (killed + survivors), 1 with nothing to score.
    pub score: f64,
    /// Kernels whose unmutated check fails already: their mutants are not scored.
    pub failing_unmutated: Vec<String>,
    pub cases_per_kernel: usize,
    pub outcomes: Vec<Outcome>,
}

/// The first verdict the mutant's check fails (the unmutated one passed them all), and on how
/// many cases: what `pbrcheck check` would fail it by.
fn killed_by(s: &KernelStats) -> Option<(&'static str, u64)> {
    if s.conformance < s.judged() {
        return Some(("conformance", s.judged() - s.conformance));
    }
    if s.correctness < s.judged() {
        return Some(("correctness", s.judged() - s.correctness));
    }
    if s.stability < s.in_domain {
        return Some(("stability", s.in_domain - s.stability));
    }
    None
}

/// A kernel's arguments on the cases and the unmutated program's GPU results for them.
struct Unmutated {
    args: Vec<f32>,
    n: usize,
    results: Vec<f32>,
}

impl Unmutated {
    fn new(kernel: Kernel, program: &Program, gpu: &Gpu, cases: &[Phys]) -> Result<Self, Error> {
        let a = arguments(&kernel, cases);
        let n = a.kept.len();
        let results = if n == 0 {
            vec![]
        } else {
            prepare(kernel, program, gpu)?.run_gpu(gpu, &a.args, n)
        };
        Ok(Unmutated {
            args: a.args,
            n,
            results,
        })
    }
}

/// On how many cases the GPU's result of `kernel` differs between the unmutated program and
/// `mutated` (any bit of any component), and the largest relative difference there.
fn gpu_changes(
    kernel: Kernel,
    unmutated: &Unmutated,
    mutated: &Program,
    gpu: &Gpu,
) -> Result<(usize, f64), Error> {
    let Unmutated {
        args,
        n,
        results: before,
    } = unmutated;
    if *n == 0 {
        return Ok((0, 0.0));
    }
    let after = prepare(kernel, mutated, gpu)?.run_gpu(gpu, args, *n);
    let stride = before.len() / n;
    let (mut changed, mut largest) = (0, 0f64);
    for (b, m) in before.chunks(stride).zip(after.chunks(stride)) {
        if b.iter().zip(m).any(|(x, y)| x.to_bits() != y.to_bits()) {
            changed += 1;
            for (&x, &y) in b.iter().zip(m) {
                let scale = x.abs().max(y.abs()) as f64;
                if scale > 0.0 {
                    largest = largest.max((x as f64 - y as f64).abs() / scale);
                }
            }
        }
    }
    Ok((changed, largest))
}

/// Why a survivor was not seen, from what it changed on the GPU and how many more cases its
/// check left unjudged than the unmutated one.
fn why(changed: usize, largest: f64, more_unjudged: u64) -> String {
    if changed == 0 {
        "no case's GPU result changed: never reached by the cases, or rounded away".into()
    } else if more_unjudged > 0 {
        format!(
            "changed {changed} cases' GPU results, by {largest:.1e} relative at most, and left \
             {more_unjudged} more cases unjudged: outside the documented domain the mutant's \
             envelope or mathematics has no bound there, and no verdict is given"
        )
    } else {
        format!(
            "changed {changed} cases' GPU results, by {largest:.1e} relative at most: inside the \
             mutant's own envelope, overlapping the reference, and stable or outside the domain"
        )
    }
}

/// Mutate the functions each of `kernels` reaches in `program` and check every mutant on
/// `cases`; `progress` with the score so far after each mutant.
pub fn score(
    program: &Program,
    kernels: &[Kernel],
    gpu: &Gpu,
    cases: &[Phys],
    progress: &mut dyn FnMut(&Score),
) -> Result<Score, Error> {
    let mut out = Score {
        cases_per_kernel: cases.len(),
        ..Score::default()
    };
    // each mutant once, with the kernels that reach it
    let mut unique: Vec<(Mutant, Vec<usize>)> = vec![];
    let mut unjudged = vec![0; kernels.len()];
    // a survivor's kernel's unmutated GPU results, computed once, when the first survives
    let mut unmutated: Vec<Option<Unmutated>> = kernels.iter().map(|_| None).collect();
    for (k, kernel) in kernels.iter().enumerate() {
        let stats = check_cases(*kernel, program, gpu, cases)?;
        if !stats.pass() {
            out.failing_unmutated.push(kernel.name.to_string());
            continue;
        }
        unjudged[k] = stats.unjudged;
        for m in mutants_of(program, kernel.name)? {
            match unique
                .iter_mut()
                .find(|(u, _)| u.range == m.range && u.with == m.with)
            {
                Some((_, ks)) => ks.push(k),
                None => unique.push((m, vec![k])),
            }
        }
    }
    out.total = unique.len();
    for (mutant, reaching) in unique {
        let status = match Program::compile(mutant.apply(&program.source)) {
            Err(e) => Status::Stillborn {
                error: e.to_string().lines().next().unwrap_or("").to_string(),
            },
            Ok(mutated) => {
                let (mut status, mut more_unjudged) = (None, 0);
                for &k in &reaching {
                    let s = match check_cases(kernels[k], &mutated, gpu, cases) {
                        Ok(s) => s,
                        // a check that stops with an error (the interpreter cannot run the
                        // mutant) fails as surely as a verdict
                        Err(_) => {
                            status = Some(Status::Killed {
                                kernel: kernels[k].name.to_string(),
                                verdict: "error",
                                failing: 0,
                            });
                            break;
                        }
                    };
                    more_unjudged = more_unjudged.max(s.unjudged.saturating_sub(unjudged[k]));
                    if let Some((verdict, failing)) = killed_by(&s) {
                        status = Some(Status::Killed {
                            kernel: kernels[k].name.to_string(),
                            verdict,
                            failing,
                        });
                        break;
                    }
                }
                match status {
                    Some(s) => s,
                    None => {
                        let k = reaching[0];
                        if unmutated[k].is_none() {
                            unmutated[k] = Some(Unmutated::new(kernels[k], program, gpu, cases)?);
                        }
                        let before = unmutated[k].as_ref().expect("just computed");
                        let (changed, largest) = gpu_changes(kernels[k], before, &mutated, gpu)?;
                        Status::Survived {
                            kernels: reaching.iter().map(|&k| kernels[k].name.into()).collect(),
                            cases: cases.len() as u64,
                            changed,
                            max_relative_change: largest,
                            why: why(changed, largest, more_unjudged),
                        }
                    }
                }
            }
        };
        match status {
            Status::Killed { .. } => out.killed += 1,
            Status::Survived { .. } => out.survivors += 1,
            Status::Stillborn { .. } => out.stillborn += 1,
        }
        out.outcomes.push(Outcome { mutant, status });
        progress(&out);
    }
    let scored = out.killed + out.survivors;
    out.score = if scored == 0 {
        1.0
    } else {
        out.killed as f64 / scored as f64
    };
    Ok(out)
}
