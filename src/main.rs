//! pbrcheck: proves WGSL physically based shading code right, or shows where and by how much it
//! is wrong.

mod bench;
mod cli_check;
mod cli_eval;

use clap::{Parser, Subcommand};
use std::path::PathBuf;
use std::process::ExitCode;

/// Exit codes (DESIGN.md, "Outputs").
pub const EXIT_FAIL: u8 = 1;
pub const EXIT_USAGE: u8 = 2;
pub const EXIT_NO_GPU: u8 = 3;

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
Exit codes: 0 all checks pass; 1 a check failed; 2 bad input or usage; 3 no usable GPU adapter."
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
    /// List the kernels with their signatures and documented domains.
    Kernels,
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

fn main() -> ExitCode {
    let cli = Cli::parse();
    let r = match cli.command {
        Command::Check(a) => cli_check::run(a),
        Command::Eval(a) => cli_eval::run(a),
        Command::Bench { which } => bench::run(which),
        Command::Kernels => {
            for k in harness::kernel::registry() {
                println!("{}\n    domain: {}", k.signature(), k.domain.describe);
            }
            Ok(0)
        }
    };
    match r {
        Ok(code) => ExitCode::from(code),
        Err(e) => {
            eprintln!("pbrcheck: {}", e.message);
            ExitCode::from(e.code)
        }
    }
}

/// An error that ends the run with an exit code.
pub struct Failure {
    pub code: u8,
    pub message: String,
}

impl Failure {
    pub fn usage(m: impl Into<String>) -> Self {
        Failure {
            code: EXIT_USAGE,
            message: m.into(),
        }
    }
}

pub fn open_gpu(a: &GpuArgs) -> Result<harness::gpu::Gpu, Failure> {
    harness::gpu::Gpu::open(a.adapter.as_deref()).map_err(|e| Failure {
        code: EXIT_NO_GPU,
        message: e.message,
    })
}

/// The program to check: the user's files, or the shipped library.
pub fn load_program(s: &ShaderArgs) -> Result<harness::shader::Program, Failure> {
    let source = if s.shaders.is_empty() {
        harness::shader::Source::shipped()
    } else {
        harness::shader::Source::from_files(&s.shaders).map_err(Failure::usage)?
    };
    harness::shader::Program::compile(source).map_err(|e| Failure::usage(e.message))
}
