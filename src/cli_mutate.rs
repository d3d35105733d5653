//! `pbrcheck mutate`: how many wrong versions of a shader its checks catch.

use crate::{load_program, open_gpu, GpuArgs, ShaderArgs, EXIT_FAIL};
use harness::kernel::{defined_by, find, Kernel};
use harness::mutate::score::{score, Status};
use harness::Error;
use indicatif::{ProgressBar, ProgressStyle};

#[derive(clap::Args)]
pub struct MutateArgs {
    /// Mutate what this kernel reaches (repeatable; default: every kernel the shader defines,
    /// which for the shipped library is thousands of mutants and hours).
    #[arg(long = "kernel", value_name = "NAME")]
    pub kernels: Vec<String>,
    /// Random cases each mutant is checked on, on top of the hard-case catalog: 0 to 10⁷.
    #[arg(long, default_value_t = 20_000, value_parser = crate::count(0, 10_000_000))]
    pub cases: usize,
    /// Seed of the random cases.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Exit 1 when fewer than this share of the scored mutants is killed (0 to 1).
    #[arg(long, value_name = "SHARE")]
    pub min_score: Option<f64>,
    /// Print the outcome as JSON (total, killed, survivors, stillborn, score, every mutant).
    #[arg(long)]
    pub json: bool,
    #[command(flatten)]
    pub shader: ShaderArgs,
    #[command(flatten)]
    pub gpu: GpuArgs,
}

pub fn run(a: MutateArgs) -> Result<u8, Error> {
    if let Some(s) = a.min_score.filter(|s| !(0.0..=1.0).contains(s)) {
        return Err(Error::input(format!(
            "--min-score {s}: a share from 0 to 1"
        )));
    }
    let program = load_program(&a.shader)?;
    let kernels: Vec<Kernel> = if a.kernels.is_empty() {
        defined_by(&program)
    } else {
        a.kernels
            .iter()
            .map(|n| {
                find(n)
                    .filter(|k| program.function(k.name).is_some())
                    .ok_or_else(|| {
                        Error::input(format!("no kernel {n:?} in the shader (pbrcheck kernels)"))
                    })
            })
            .collect::<Result<_, _>>()?
    };
    if kernels.is_empty() {
        return Err(Error::input(
            "the shader defines none of pbrcheck's kernels",
        ));
    }
    let mut cases = harness::cases::catalog();
    cases.extend(harness::cases::sample(a.cases, a.seed));
    let gpu = open_gpu(&a.gpu)?;
    let bar = ProgressBar::new(0);
    bar.set_style(
        ProgressStyle::with_template("mutants [{bar:30}] {pos}/{len} {msg} eta {eta}")
            .expect("a valid template")
            .progress_chars("=> "),
    );
    let s = score(&program, &kernels, &gpu, &cases, &mut |s| {
        bar.set_length(s.total as u64);
        bar.set_position(s.outcomes.len() as u64);
        bar.set_message(format!("{} killed, {} survived", s.killed, s.survivors));
    })?;
    bar.finish_and_clear();
    if a.json {
        outln!(
            "{}",
            serde_json::to_string_pretty(&s).map_err(|e| Error::Internal(e.to_string()))?
        );
    } else {
        for k in &s.failing_unmutated {
            outln!(
                "{k}: fails unmutated, its mutants are not scored (pbrcheck check --kernel {k})"
            );
        }
        for o in &s.outcomes {
            if let Status::Survived { kernels, why, .. } = &o.status {
                outln!(
                    "survived  {}  {}: {:?} → {:?} ({}; {})\n          {why}",
                    o.mutant.at,
                    o.mutant.function,
                    o.mutant.from,
                    o.mutant.with,
                    o.mutant.operator,
                    kernels.join(", ")
                );
            }
        }
        outln!(
            "{} mutants of {} kernel(s), {} cases each: {} killed, {} survived, {} stillborn; \
             score {:.3}",
            s.total,
            kernels.len(),
            s.cases_per_kernel,
            s.killed,
            s.survivors,
            s.stillborn,
            s.score
        );
    }
    Ok(match a.min_score {
        Some(m) if s.score < m => EXIT_FAIL,
        _ => 0,
    })
}
