//! `pbrcheck eval`: one kernel on the inputs of a CSV file.

use crate::{load_program, open_gpu, GpuArgs, ShaderArgs};
use harness::check::{
    interpret_with, prepare, reference_value, reflect, where_unbounded,
    VULKAN_MINIMUM_FILTER_PRECISION,
};
use harness::kernel::{find, registry};
use harness::Error;
use std::path::PathBuf;
use wgsl_cpu::{Envelope, Real};

#[derive(Clone, Copy, clap::ValueEnum)]
pub enum Backend {
    /// The shader on the GPU, through the generated wrapper.
    Gpu,
    /// The shader's IR interpreted on the CPU in f32, with its WGSL f32 envelope as lo/hi columns
    /// (a texture is filtered with Vulkan's minimum precision, 4 bits: no adapter is asked).
    Cpu,
    /// pbrcheck's reference in f64.
    Ref,
}

#[derive(clap::Args)]
pub struct EvalArgs {
    /// The kernel (see `pbrcheck kernels`, which also names the textures a sampling kernel is
    /// bound to on every backend; they are not read from the CSV).
    pub kernel: String,
    #[arg(long, value_enum)]
    pub backend: Backend,
    /// CSV whose header names the kernel's parameters (a vector as name.x, name.y, name.z).
    #[arg(long, value_name = "IN.csv")]
    pub input: PathBuf,
    /// Where to write the results (default: standard output). Inputs are repeated, then `out`
    /// (or out.x, out.y, out.z), and for `--backend cpu` the envelope's `lo` and `hi`.
    #[arg(long, value_name = "OUT.csv")]
    pub output: Option<PathBuf>,
    #[command(flatten)]
    pub shader: ShaderArgs,
    #[command(flatten)]
    pub gpu: GpuArgs,
}

/// The 1-based character column where the `k`th comma-separated cell of `line` starts.
fn column_of(line: &str, k: usize) -> usize {
    let start = line
        .split(',')
        .take(k)
        .map(|c| c.chars().count() + 1)
        .sum::<usize>();
    let cell = line.split(',').nth(k).unwrap_or("");
    start + cell.chars().take_while(|c| c.is_whitespace()).count() + 1
}

/// Parse IN.csv into rows of arguments in the kernel's parameter order.
pub fn read_inputs(path: &PathBuf, columns: &[String]) -> Result<Vec<Vec<f32>>, Error> {
    let p = path.display();
    let text = std::fs::read_to_string(path)
        .map_err(|e| Error::input(format!("{p}: cannot read: {e}")))?;
    let mut lines = text
        .lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty());
    let Some((_, header)) = lines.next() else {
        return Err(Error::input(format!(
            "{p}: empty file; the header must name {}",
            columns.join(",")
        )));
    };
    let names: Vec<&str> = header.split(',').map(|s| s.trim()).collect();
    for (k, n) in names.iter().enumerate() {
        let at = column_of(header, k);
        if !columns.iter().any(|c| c == n) {
            return Err(Error::input(format!(
                "{p}:1:{at}: unknown column {n:?}; the kernel's parameters are {}",
                columns.join(",")
            )));
        }
        if names[..k].contains(n) {
            return Err(Error::input(format!(
                "{p}:1:{at}: column {n:?} named twice"
            )));
        }
    }
    let mut order = Vec::new();
    for c in columns {
        match names.iter().position(|n| n == c) {
            Some(i) => order.push(i),
            None => {
                return Err(Error::input(format!(
                    "{p}:1: missing column {c:?}; the header must name {}",
                    columns.join(",")
                )))
            }
        }
    }
    let mut rows = Vec::new();
    for (i, line) in lines {
        let cells: Vec<&str> = line.split(',').map(|s| s.trim()).collect();
        if cells.len() != names.len() {
            return Err(Error::input(format!(
                "{p}:{}: {} values for {} columns",
                i + 1,
                cells.len(),
                names.len()
            )));
        }
        let mut row = Vec::with_capacity(columns.len());
        for &k in &order {
            // the cell's place, formatted only for an error
            let at = || format!("{p}:{}:{}", i + 1, column_of(line, k));
            let v: f32 = cells[k].parse().map_err(|_| {
                Error::input(format!(
                    "{}: column {}: {:?} is not a number",
                    at(),
                    names[k],
                    cells[k]
                ))
            })?;
            // Rust reads a decimal past f32's range as ±inf and one below it as 0: an input
            // that is not the number written is refused (inf, nan and 0 written as such pass)
            let exact: f64 = cells[k].parse().unwrap_or(f64::NAN);
            if v.is_infinite() && exact.is_finite() || v == 0.0 && exact != 0.0 && !exact.is_nan() {
                return Err(Error::input(format!(
                    "{}: column {}: {} is outside f32's range",
                    at(),
                    names[k],
                    cells[k]
                )));
            }
            row.push(v);
        }
        rows.push(row);
    }
    Ok(rows)
}

pub fn run(a: EvalArgs) -> Result<u8, Error> {
    let kernel = find(&a.kernel).ok_or_else(|| {
        let names: Vec<&str> = registry().iter().map(|k| k.name).collect();
        Error::input(format!(
            "no kernel {:?}; kernels: {}",
            a.kernel,
            names.join(", ")
        ))
    })?;
    let columns = kernel.param_columns();
    let rows = read_inputs(&a.input, &columns)?;
    let n = rows.len();
    let flat: Vec<f32> = rows.concat();
    let w = kernel.out_stride();
    let outs: Vec<&str> = if w == 1 {
        vec!["out"]
    } else {
        vec!["out.x", "out.y", "out.z"]
    };
    let mut header: Vec<String> = columns.clone();
    header.extend(outs.iter().map(|s| s.to_string()));
    let mut cells: Vec<Vec<String>> = rows
        .iter()
        .map(|r| r.iter().map(|x| format!("{x:e}")).collect())
        .collect();
    match a.backend {
        Backend::Gpu => {
            let program = load_program(&a.shader)?;
            let gpu = open_gpu(&a.gpu)?;
            let p = prepare(kernel, &program, &gpu)?;
            let out = p.run_gpu(&gpu, &flat, n);
            for (i, c) in cells.iter_mut().enumerate() {
                c.extend(out[i * w..(i + 1) * w].iter().map(|x| format!("{x:e}")));
            }
        }
        Backend::Cpu => {
            let program = load_program(&a.shader)?;
            let r = reflect(&kernel, &program)?;
            // A sampling kernel's texture, filtered with Vulkan's minimum precision: no adapter
            // is asked, so the envelope allows any conforming one.
            let textures = kernel.textures()?;
            let resources = textures
                .as_ref()
                .map(|t| t.resources(VULKAN_MINIMUM_FILTER_PRECISION));
            let res = resources.as_ref();
            let point = interpret_with::<f32>(&program, &r, &flat, n, res)?;
            let env = interpret_with::<Envelope>(&program, &r, &flat, n, res)?;
            for s in &outs {
                header.push(format!("lo{}", &s[3..]));
                header.push(format!("hi{}", &s[3..]));
            }
            for (i, c) in cells.iter_mut().enumerate() {
                c.extend(point[i * w..(i + 1) * w].iter().map(|x| format!("{x:e}")));
                let env = &env[i * w..(i + 1) * w];
                for e in env {
                    c.push(format!("{:e}", e.lo));
                    c.push(format!("{:e}", e.hi));
                }
                // where WGSL's accuracy rules gave out, for a person to look at
                if env.iter().any(|e| e.indeterminate()) {
                    if let Some((at, text)) = where_unbounded(&program, &r, &rows[i], res)? {
                        eprintln!("row {}: the envelope has no bound from {at}: {text}", i + 1);
                    }
                }
            }
        }
        Backend::Ref => {
            let textures = kernel.textures()?;
            // the twin reads the textures' values, not their filtering precision
            let resources = textures.as_ref().map(|t| t.resources((0, 0)));
            for (i, c) in cells.iter_mut().enumerate() {
                let value = reference_value(&kernel, &rows[i], resources.as_ref());
                c.extend(value.iter().map(|x| format!("{x:e}")));
            }
        }
    }
    let mut text = header.join(",");
    text.push('\n');
    for c in cells {
        text.push_str(&c.join(","));
        text.push('\n');
    }
    match &a.output {
        Some(path) => {
            let dir = path
                .parent()
                .filter(|d| !d.as_os_str().is_empty())
                .unwrap_or(std::path::Path::new("."));
            let name = path
                .file_name()
                .ok_or_else(|| Error::input(format!("{}: not a file name", path.display())))?;
            harness::report::write_atomic(dir, &name.to_string_lossy(), text.as_bytes())
                .map_err(|e| Error::input(format!("{}: cannot write: {e}", path.display())))?;
        }
        None => out!("{text}"),
    }
    Ok(0)
}
