//! Shader sources: composing files, parsing and validating with naga, reflecting a function's
//! signature, and generating the compute wrapper from that reflection (no hand-written glue).

use crate::{Error, Location};
pub mod prune;
mod reflect;

pub use reflect::{Reflected, Ty, WRAPPER_WORKGROUP};

use naga::{Handle, Module};
use std::path::{Path, PathBuf};

/// The shipped shading library, embedded so the binary works from any directory.
pub const SHIPPED: &[(&str, &str)] = &[
    (
        "shaders/common.wgsl",
        include_str!("../../../shaders/common.wgsl"),
    ),
    (
        "shaders/brdf.wgsl",
        include_str!("../../../shaders/brdf.wgsl"),
    ),
    (
        "shaders/sheen.wgsl",
        include_str!("../../../shaders/sheen.wgsl"),
    ),
    (
        "shaders/anisotropy.wgsl",
        include_str!("../../../shaders/anisotropy.wgsl"),
    ),
    (
        "shaders/clear_coat.wgsl",
        include_str!("../../../shaders/clear_coat.wgsl"),
    ),
    (
        "shaders/occlusion.wgsl",
        include_str!("../../../shaders/occlusion.wgsl"),
    ),
    (
        "shaders/punctual.wgsl",
        include_str!("../../../shaders/punctual.wgsl"),
    ),
    (
        "shaders/area.wgsl",
        include_str!("../../../shaders/area.wgsl"),
    ),
    (
        "shaders/ltc.wgsl",
        include_str!("../../../shaders/ltc.wgsl"),
    ),
    (
        "shaders/sampling.wgsl",
        include_str!("../../../shaders/sampling.wgsl"),
    ),
    (
        "shaders/area_sampling.wgsl",
        include_str!("../../../shaders/area_sampling.wgsl"),
    ),
    (
        "shaders/ibl.wgsl",
        include_str!("../../../shaders/ibl.wgsl"),
    ),
    (
        "shaders/ibl_bake.wgsl",
        include_str!("../../../shaders/ibl_bake.wgsl"),
    ),
];

/// Several files concatenated into one WGSL module, remembering where each came from.
#[derive(Clone, Debug)]
pub struct Source {
    pub text: String,
    segments: Vec<(PathBuf, usize, usize)>,
}

impl Source {
    pub fn new() -> Self {
        Source {
            text: String::new(),
            segments: vec![],
        }
    }
    pub fn push(&mut self, file: impl Into<PathBuf>, text: &str) {
        let start = self.text.len();
        self.text.push_str(text);
        if !text.ends_with('\n') {
            self.text.push('\n');
        }
        self.segments.push((file.into(), start, self.text.len()));
    }
    /// One file's text, named `file` in errors.
    pub fn one(file: impl Into<PathBuf>, text: &str) -> Self {
        let mut s = Source::new();
        s.push(file, text);
        s
    }
    /// The shipped library: every file of shaders/, in dependency order.
    pub fn shipped() -> Self {
        let mut s = Source::new();
        for (p, t) in SHIPPED {
            s.push(*p, t);
        }
        s
    }
    /// A user's files, read from disk, in the order given.
    pub fn from_files(paths: &[PathBuf]) -> Result<Self, Error> {
        let mut s = Source::new();
        for p in paths {
            let t = std::fs::read_to_string(p)
                .map_err(|e| Error::input(format!("{}: cannot read: {e}", p.display())))?;
            // editors on Windows begin UTF-8 files with a byte order mark, which WGSL's grammar
            // does not know: it is not part of the text
            s.push(p.clone(), t.strip_prefix('\u{feff}').unwrap_or(&t));
        }
        Ok(s)
    }
    /// The same files with the text at `range` of the composed text replaced by `with` (a
    /// mutant): the segment that holds it grows or shrinks, the ones after it move.
    pub fn replaced(&self, range: std::ops::Range<usize>, with: &str) -> Source {
        let mut text = self.text.clone();
        text.replace_range(range.clone(), with);
        let delta = with.len() as isize - range.len() as isize;
        let shift = |x: usize| (x as isize + delta) as usize;
        let segments = self
            .segments
            .iter()
            .map(|(f, s, e)| {
                if *s > range.start {
                    (f.clone(), shift(*s), shift(*e))
                } else if *e > range.start {
                    (f.clone(), *s, shift(*e))
                } else {
                    (f.clone(), *s, *e)
                }
            })
            .collect();
        Source { text, segments }
    }
    /// The files composed, in order.
    pub fn files(&self) -> impl Iterator<Item = &Path> {
        self.segments.iter().map(|(f, _, _)| f.as_path())
    }
    /// The `--shader` flags that compose the same program: none for the shipped library.
    pub fn shader_flags(&self) -> String {
        if self.text == Source::shipped().text {
            return String::new();
        }
        self.files()
            .map(|f| format!(" --shader {}", f.display()))
            .collect()
    }
    pub fn locate(&self, offset: usize) -> Location {
        for (file, start, end) in &self.segments {
            if offset >= *start && offset < *end {
                let before = &self.text[*start..offset];
                let line = before.matches('\n').count() + 1;
                let column =
                    offset - before.rfind('\n').map(|p| start + p + 1).unwrap_or(*start) + 1;
                return Location {
                    file: file.clone(),
                    line,
                    column,
                };
            }
        }
        Location {
            file: Path::new("<generated>").into(),
            line: 0,
            column: 0,
        }
    }
}

impl Default for Source {
    fn default() -> Self {
        Self::new()
    }
}

/// The stack naga's WGSL front end runs on. It lowers an expression by recursion, more than
/// 400 bytes a level of nesting: a 20 000-term sum overflowed the main thread's 8 MiB
/// (tests/cli_hostile.rs). 256 MiB is address space, touched only as deep as a source goes. (The interpreter does not recurse with the
/// nesting: each statement's expressions are evaluated in order, their operands already known.)
pub const FRONT_END_STACK: usize = 256 << 20;

/// Run `work` (naga's parsing and validation, for pbrcheck or inside wgpu) on a thread with
/// `FRONT_END_STACK`.
pub fn on_front_end_stack<T: Send>(work: impl FnOnce() -> T + Send) -> Result<T, Error> {
    std::thread::scope(|s| {
        std::thread::Builder::new()
            .name("wgsl front end".into())
            .stack_size(FRONT_END_STACK)
            .spawn_scoped(s, work)
            .map_err(|e| Error::Internal(format!("cannot start the WGSL front end: {e}")))?
            .join()
            .map_err(|_| Error::Internal("the WGSL front end panicked".into()))
    })
}

/// A parsed, validated module with its source.
pub struct Program {
    pub source: Source,
    pub module: Module,
    pub info: naga::valid::ModuleInfo,
}

impl Program {
    /// The user's files, read, composed in the order given, parsed and validated.
    pub fn from_files<P: AsRef<Path>>(paths: &[P]) -> Result<Program, Error> {
        let paths: Vec<PathBuf> = paths.iter().map(|p| p.as_ref().to_path_buf()).collect();
        Program::compile(Source::from_files(&paths)?)
    }
    /// The shipped library (shaders/).
    pub fn shipped() -> Program {
        Program::compile(Source::shipped()).expect("the shipped shaders compile")
    }

    /// Parse and validate `source`, on a thread with the stack naga's recursion needs
    /// (`on_front_end_stack`).
    pub fn compile(source: Source) -> Result<Program, Error> {
        on_front_end_stack(|| Program::compile_here(source))?
    }

    fn compile_here(source: Source) -> Result<Program, Error> {
        let module = naga::front::wgsl::parse_str(&source.text).map_err(|e| {
            let at = e
                .location(&source.text)
                .map(|l| source.locate(l.offset as usize));
            Error::Input {
                at,
                message: format!("error: {}", e.message()),
            }
        })?;
        let mut v = naga::valid::Validator::new(
            naga::valid::ValidationFlags::all(),
            naga::valid::Capabilities::default(),
        );
        let info = v.validate(&module).map_err(|e| {
            let at = e
                .spans()
                .next()
                .and_then(|(sp, _)| sp.to_range())
                .map(|r| source.locate(r.start));
            Error::Input {
                at,
                message: format!("error: {}", e.as_inner()),
            }
        })?;
        Ok(Program {
            source,
            module,
            info,
        })
    }

    pub fn function(&self, name: &str) -> Option<Handle<naga::Function>> {
        self.module
            .functions
            .iter()
            .find(|(_, f)| f.name.as_deref() == Some(name))
            .map(|(h, _)| h)
    }

    /// A module-scope f32 constant's value.
    pub fn constant_f32(&self, name: &str) -> Option<f32> {
        let (_, c) = self
            .module
            .constants
            .iter()
            .find(|(_, c)| c.name.as_deref() == Some(name))?;
        match self.module.global_expressions[c.init] {
            naga::Expression::Literal(naga::Literal::F32(x)) => Some(x),
            naga::Expression::Literal(naga::Literal::AbstractFloat(x)) => Some(x as f32),
            _ => None,
        }
    }

    /// The reflected signature of a function: parameter names and types, and the result type.
    pub fn reflect(&self, name: &str) -> Option<Reflected> {
        let h = self.function(name)?;
        let f = &self.module.functions[h];
        let ty = |t: Handle<naga::Type>| Ty::of(&self.module.types[t].inner);
        Some(Reflected {
            handle: h,
            params: f
                .arguments
                .iter()
                .map(|a| (a.name.clone().unwrap_or_default(), ty(a.ty)))
                .collect(),
            result: f.result.as_ref().map(|r| ty(r.ty)),
        })
    }

    /// What the interpreter could not evaluate, at its place in the user's file.
    pub fn interp_error(&self, e: wgsl_cpu::interp::InterpError) -> Error {
        match e.offset {
            Some(o) => Error::at(self.locate(o), e.to_string()),
            None => Error::input(e.to_string()),
        }
    }

    /// Where a byte offset of the composed text is.
    pub fn locate(&self, offset: u32) -> Location {
        self.source.locate(offset as usize)
    }
}

/// The shipped library with `from` replaced by `to` in one shader file (the checks' mutants);
/// panics when `from` is not there, so a mutant can never silently test the original.
pub fn mutated_library(file: &str, from: &str, to: &str) -> Result<Program, Error> {
    let mut source = Source::new();
    let mut found = false;
    for (path, text) in SHIPPED {
        if path.ends_with(file) {
            assert!(text.contains(from), "{file} no longer contains {from:?}");
            found = true;
            source.push(*path, &text.replace(from, to));
        } else {
            source.push(*path, text);
        }
    }
    assert!(found, "no shipped file {file}");
    Program::compile(source)
}
