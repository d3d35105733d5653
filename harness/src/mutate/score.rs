//! The checks measured by their mutants: each mutant of the functions a kernel reaches is
//! checked on the same cases as the program itself, and counts as killed when a verdict fails
//! that passed unmutated. Score: killed / (killed + survivors); a mutant that does not compile
//! (a guard dropped where the types then disagree) is stillborn and not scored. No mutant is
//! counted as equivalent: one that no case tells apart is a survivor.

use super::{mutants_of, Mutant};
use crate::cases::Phys;
use crate::check::{check_cases, KernelStats};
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
    /// Every kernel that reaches it passed every case.
    Survived { kernels: Vec<String>, cases: u64 },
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

/// Mutate the functions each of `kernels` reaches in `program` and check every mutant on
/// `cases`; `progress(done, total)` after each mutant.
pub fn score(
    program: &Program,
    kernels: &[Kernel],
    gpu: &Gpu,
    cases: &[Phys],
    progress: &mut dyn FnMut(usize, usize, &Outcome),
) -> Result<Score, Error> {
    let mut out = Score {
        cases_per_kernel: cases.len(),
        ..Score::default()
    };
    // each mutant once, with the kernels that reach it
    let mut unique: Vec<(Mutant, Vec<usize>)> = vec![];
    for (k, kernel) in kernels.iter().enumerate() {
        if !check_cases(*kernel, program, gpu, cases)?.pass() {
            out.failing_unmutated.push(kernel.name.to_string());
            continue;
        }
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
    for (i, (mutant, reaching)) in unique.into_iter().enumerate() {
        let status = match Program::compile(mutant.apply(&program.source)) {
            Err(e) => Status::Stillborn {
                error: e.to_string().lines().next().unwrap_or("").to_string(),
            },
            Ok(mutated) => {
                let mut status = None;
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
                    if let Some((verdict, failing)) = killed_by(&s) {
                        status = Some(Status::Killed {
                            kernel: kernels[k].name.to_string(),
                            verdict,
                            failing,
                        });
                        break;
                    }
                }
                status.unwrap_or_else(|| Status::Survived {
                    kernels: reaching.iter().map(|&k| kernels[k].name.into()).collect(),
                    cases: cases.len() as u64,
                })
            }
        };
        match status {
            Status::Killed { .. } => out.killed += 1,
            Status::Survived { .. } => out.survivors += 1,
            Status::Stillborn { .. } => out.stillborn += 1,
        }
        out.outcomes.push(Outcome { mutant, status });
        progress(i + 1, out.total, out.outcomes.last().unwrap());
    }
    let scored = out.killed + out.survivors;
    out.score = if scored == 0 {
        1.0
    } else {
        out.killed as f64 / scored as f64
    };
    Ok(out)
}
