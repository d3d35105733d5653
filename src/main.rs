//! pbrcheck: proves WGSL physically based shading code right, or shows where and by how much it
//! is wrong.

#[macro_use]
mod stdout;
mod bench;
mod bench_scenes;
mod cli_bake;
mod cli_check;
mod cli_eval;
mod cli_mutate;
mod cli_render;

use clap::{Parser, Subcommand};
use harness::Error;
use std::path::PathBuf;
use std::process::ExitCode;

/// Exit codes (docs/DESIGN.md, "Outputs"): 1 when a check fails; an error's own otherwise
/// (`harness::Error::exit_code`: 2 for bad input, 3 for no GPU).
pub const EXIT_FAIL: u8 = 1;

#[derive(Parser)]
#[command(
    name = "pbrcheck",
    version,
    about = "Proves WGSL physically based shading code right, or shows where and by how much it is wrong.",
    long_about = "pbrcheck runs each WGSL shading function on the GPU through wgpu, interprets the same \
naga IR on the CPU with WGSL's f32 accuracy rules (the envelope of every value a conforming GPU may \
return) and in exact interval arithmetic, and evaluates an independent Rust reference. Per case it \
gives four verdicts: conformance (GPU inside the envelope), correctness (the shader's mathematics \
matches the reference's), stability (a determinate envelope within budget) and accuracy (ULP error).\n\n\
Exit codes: 0 all checks pass; 1 a check failed; 2 bad input or usage; 3 no usable GPU adapter.\n\n\
Environment: PBRCHECK_ISA=avx2 or baseline runs the CPU side's column loops on that instruction \
set even where the CPU has a wider one (to measure or test it); PBRCHECK_CACHE is where bakes are \
cached."
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Check kernels: GPU against the f32 envelope and the reference, on random and hard cases.
    Check(cli_check::CheckArgs),
    /// Evaluate one kernel on the inputs of a CSV file.
    Eval(cli_eval::EvalArgs),
    /// Measure what checking costs.
    Bench {
        #[command(subcommand)]
        which: bench::BenchCommand,
    },
    /// Bake an environment's image based lighting on the GPU (prefiltered radiance mips, the DFG
    /// table, SH irradiance) and write it as EXR with PNG previews. Bakes are cached by a hash of
    /// their inputs in $PBRCHECK_CACHE (default ~/.cache/pbrcheck).
    Bake(cli_bake::BakeArgs),
    /// Render a scene on the GPU and with the CPU reference, and judge every pixel as a case of
    /// the scene's shading function (the sum of its lights' kernels): an HTML report with the
    /// images, their difference and each pixel's verdict.
    Render(cli_render::RenderArgs),
    /// Measure the checks by the wrong versions of the shader they catch: mutants generated from
    /// its naga IR (operators swapped, comparisons moved across their boundary, literals
    /// perturbed, sqrt and inverseSqrt exchanged, pow's exponent moved by one, the guards max,
    /// min, clamp and saturate dropped, terms dropped), each checked like the shader on the
    /// catalog and random cases. Killed: a verdict fails; survivors are listed with
    /// file:line:column and why no verdict saw them.
    Mutate(cli_mutate::MutateArgs),
    /// List the kernels with their signatures and documented domains.
    Kernels,
    /// Fit pbrcheck's LTC table for the rectangle light (M per perceptual roughness r and ⟨n·v⟩)
    /// and write it as CSV: r, n·v, M's entries a, b, c, d, the lobe's albedo, and the fit's L1
    /// error ∫|D_ltc − D V ⟨n·l⟩ / E| (0 perfect, 2 disjoint), measured on directions the fit
    /// did not see.
    FitLtc {
        /// Entries along each axis, 2 to 128 (128² fits take about as long as 10⁷ checked cases).
        #[arg(long, default_value_t = 16, value_parser = count(2, 128))]
        size: usize,
        /// The smallest perceptual roughness, in (0, 1) (the fitter does not converge much below
        /// 0.2; at 0 the lobe is a delta, which no LTC represents).
        #[arg(long, default_value_t = 0.2)]
        r_min: f64,
        /// Directions per fit, 16 to 65536.
        #[arg(long, default_value_t = 1024, value_parser = count(16, 1 << 16))]
        samples: usize,
        #[arg(long, value_name = "FILE.csv")]
        out: PathBuf,
    },
}

/// The parser of a count option: a whole number in `lo..=hi`, anything else refused by clap with
/// the option's name and the range (exit 2). Each upper limit is stated beside its option: what
/// the work would need in memory or time past it.
pub fn count(lo: u64, hi: u64) -> clap::builder::RangedU64ValueParser<usize> {
    clap::builder::RangedU64ValueParser::<usize>::new().range(lo..=hi)
}

/// Options every GPU command takes.
#[derive(clap::Args, Clone)]
pub struct GpuArgs {
    /// Use the adapter whose name contains this (default: a hardware GPU, else lavapipe).
    #[arg(long)]
    pub adapter: Option<String>,
}

/// Shader files to check instead of the shipped shaders/ (concatenated in the order given).
#[derive(clap::Args, Clone)]
pub struct ShaderArgs {
    /// A WGSL file with same-named functions to check instead of pbrcheck's own (repeatable).
    #[arg(long = "shader", value_name = "FILE.wgsl")]
    pub shaders: Vec<PathBuf>,
}

/// The interpreter allocates a column per operation and frees it a few operations later, on
/// every thread, hundreds of times per batch. glibc's allocator gave a quarter of the envelope
/// interpretation's time to page faults and arena locks (perf on brdf_standard); mimalloc's
/// thread-local free lists keep that memory at hand.
#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;

// mimalloc.h (v3, which libmimalloc-sys 0.1.49 builds): `void mi_option_set(mi_option_t, long)`
// and `long mi_option_get(mi_option_t)`. The crate declares them only with its `extended`
// feature, whose dependency this registry lacks.
extern "C" {
    fn mi_option_set(option: std::ffi::c_int, value: std::ffi::c_long);
    fn mi_option_get(option: std::ffi::c_int) -> std::ffi::c_long;
}
/// `mi_option_purge_delay`'s place in mimalloc.h's `mi_option_e`, and its default (options.c).
const MI_OPTION_PURGE_DELAY: std::ffi::c_int = 15;
const MI_PURGE_DELAY_DEFAULT: std::ffi::c_long = 1000;

/// A batch's columns and results are the same sizes every batch: mimalloc returning their pages
/// to the system between batches made each batch fault them in and zero them again (perf:
/// clear_page in 2 to 3% of a check's samples). Freed memory stays the process's, up to the
/// largest batch's. MIMALLOC_PURGE_DELAY, when set, has the last word; and where the option is not
/// where this mimalloc keeps it (its default is not there), nothing is set.
fn keep_freed_memory() {
    // SAFETY: plain reads and writes of mimalloc's option table, before any thread is started.
    unsafe {
        if std::env::var_os("MIMALLOC_PURGE_DELAY").is_none()
            && mi_option_get(MI_OPTION_PURGE_DELAY) == MI_PURGE_DELAY_DEFAULT
        {
            mi_option_set(MI_OPTION_PURGE_DELAY, -1);
        }
    }
}

/// `PBRCHECK_ISA`, where set, names an instruction set (wgsl_cpu::lanes::isa reads it).
fn isa_variable() -> Result<(), Error> {
    use wgsl_cpu::lanes::{Isa, ISA_VARIABLE};
    match std::env::var(ISA_VARIABLE) {
        Ok(v) if Isa::named(&v).is_none() => Err(Error::input(format!(
            "{ISA_VARIABLE}={v:?}: the instruction sets are avx512, avx2 and baseline"
        ))),
        _ => Ok(()),
    }
}

fn main() -> ExitCode {
    keep_freed_memory();
    let cli = Cli::parse();
    if let Err(e) = isa_variable() {
        eprintln!("pbrcheck: {e}");
        return ExitCode::from(e.exit_code());
    }
    let r = match cli.command {
        Command::Check(a) => cli_check::run(a),
        Command::Eval(a) => cli_eval::run(a),
        Command::Bake(a) => cli_bake::run(a),
        Command::Render(a) => cli_render::run(a),
        Command::Mutate(a) => cli_mutate::run(a),
        Command::Bench { which } => bench::run(which),
        Command::FitLtc {
            size,
            r_min,
            samples,
            out,
        } => fit_ltc(size, r_min, samples, &out),
        Command::Kernels => {
            for k in harness::kernel::registry() {
                outln!("{}\n    domain: {}", k.signature(), k.domain.describe);
                if let Some(t) = k.textures_described() {
                    outln!("    textures: {t}");
                }
            }
            Ok(0)
        }
    };
    match r {
        Ok(code) => ExitCode::from(code),
        Err(e) => {
            eprintln!("pbrcheck: {e}");
            ExitCode::from(e.exit_code())
        }
    }
}

fn fit_ltc(size: usize, r_min: f64, samples: usize, out: &std::path::Path) -> Result<u8, Error> {
    if !(r_min > 0.0 && r_min < 1.0) {
        return Err(Error::input(format!("--r-min {r_min}: must be in (0, 1)")));
    }
    let bar = indicatif::ProgressBar::new_spinner();
    bar.set_message(format!("fitting {size} × {size} LTC entries"));
    bar.enable_steady_tick(std::time::Duration::from_millis(200));
    let t = cpu_ref::ltc::LtcTable::fit(size, r_min, samples, 300);
    bar.finish_and_clear();
    let mut csv = String::from("r,NoV,a,b,c,d,albedo,fit_l1_error\n");
    for i in 0..size {
        for j in 0..size {
            let k = i * size + j;
            let m = t.entries[k];
            csv.push_str(&format!(
                "{},{},{:e},{:e},{:e},{:e},{:e},{:e}\n",
                t.roughness(i),
                t.cos_view(j),
                m.a,
                m.b,
                m.c,
                m.d,
                t.albedo[k],
                t.fit_error[k]
            ));
        }
    }
    harness::report::write_file(out, csv.as_bytes()).map_err(|e| Error::output(out, e))?;
    let mut e = t.fit_error.clone();
    e.sort_by(|a, b| a.total_cmp(b));
    eprintln!(
        "wrote {}: fit L1 error median {:.3}, max {:.3} (largest at grazing view and small r)",
        out.display(),
        e[e.len() / 2],
        e[e.len() - 1]
    );
    Ok(0)
}

/// Run `work` with a spinner that shows what it reports, each message after `prefix`; the
/// spinner is cleared when it returns.
pub fn with_spinner<T>(prefix: &str, work: impl FnOnce(&dyn Fn(&str)) -> T) -> T {
    let bar = indicatif::ProgressBar::new_spinner();
    bar.enable_steady_tick(std::time::Duration::from_millis(200));
    let out = work(&|what| bar.set_message(format!("{prefix}{what}")));
    bar.finish_and_clear();
    out
}

pub fn open_gpu(a: &GpuArgs) -> Result<harness::gpu::Gpu, Error> {
    harness::gpu::Gpu::open(a.adapter.as_deref())
}

/// The program to check: the user's files, or the shipped library.
pub fn load_program(s: &ShaderArgs) -> Result<harness::shader::Program, Error> {
    let source = if s.shaders.is_empty() {
        harness::shader::Source::shipped()
    } else {
        harness::shader::Source::from_files(&s.shaders)?
    };
    harness::shader::Program::compile(source)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The hand-declared option is mimalloc's purge delay: at its documented default until set,
    /// and -1 after keep_freed_memory; or, where MIMALLOC_PURGE_DELAY is set, that value before
    /// and after. A mimalloc whose options moved fails here, not silently.
    #[test]
    fn the_purge_delay_option_is_where_mimalloc_keeps_it() {
        let get = || unsafe { mi_option_get(MI_OPTION_PURGE_DELAY) };
        let (before, after) = match std::env::var("MIMALLOC_PURGE_DELAY") {
            Ok(v) => {
                let v = v.parse().expect("MIMALLOC_PURGE_DELAY is a number");
                (v, v)
            }
            Err(_) => (MI_PURGE_DELAY_DEFAULT, -1),
        };
        assert_eq!(get(), before);
        keep_freed_memory();
        assert_eq!(get(), after);
    }
}
