//! Shader sources: composing files, parsing and validating with naga, reflecting a function's
//! signature, and generating the compute wrapper from that reflection (no hand-written glue).

use naga::{Handle, Module, ScalarKind, TypeInner};
use std::path::{Path, PathBuf};

/// The shipped shading library, embedded so the binary works from any directory.
pub const SHIPPED: &[(&str, &str)] = &[
    (
        "shaders/common.wgsl",
        include_str!("../../shaders/common.wgsl"),
    ),
    ("shaders/brdf.wgsl", include_str!("../../shaders/brdf.wgsl")),
    (
        "shaders/punctual.wgsl",
        include_str!("../../shaders/punctual.wgsl"),
    ),
    ("shaders/area.wgsl", include_str!("../../shaders/area.wgsl")),
    ("shaders/ltc.wgsl", include_str!("../../shaders/ltc.wgsl")),
    (
        "shaders/sampling.wgsl",
        include_str!("../../shaders/sampling.wgsl"),
    ),
    (
        "shaders/area_sampling.wgsl",
        include_str!("../../shaders/area_sampling.wgsl"),
    ),
    ("shaders/ibl.wgsl", include_str!("../../shaders/ibl.wgsl")),
    (
        "shaders/ibl_bake.wgsl",
        include_str!("../../shaders/ibl_bake.wgsl"),
    ),
];

/// Workgroup size of the generated wrapper.
pub const WRAPPER_WORKGROUP: u32 = 64;

/// Several files concatenated into one WGSL module, remembering where each came from.
#[derive(Clone, Debug)]
pub struct Source {
    pub text: String,
    segments: Vec<(PathBuf, usize, usize)>,
}

/// Where an offset of the composed text lies in its file.
#[derive(Clone, Debug)]
pub struct Location {
    pub file: PathBuf,
    pub line: usize,
    pub column: usize,
}

impl std::fmt::Display for Location {
    fn fmt(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        write!(f, "{}:{}:{}", self.file.display(), self.line, self.column)
    }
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
    /// The shipped library: every file of shaders/, in dependency order.
    pub fn shipped() -> Self {
        let mut s = Source::new();
        for (p, t) in SHIPPED {
            s.push(*p, t);
        }
        s
    }
    /// A user's files, read from disk, in the order given.
    pub fn from_files(paths: &[PathBuf]) -> Result<Self, String> {
        let mut s = Source::new();
        for p in paths {
            let t = std::fs::read_to_string(p)
                .map_err(|e| format!("{}: cannot read: {e}", p.display()))?;
            s.push(p.clone(), &t);
        }
        Ok(s)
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

/// A parsed, validated module with its source.
pub struct Program {
    pub source: Source,
    pub module: Module,
    pub info: naga::valid::ModuleInfo,
}

/// A shader that does not parse or validate, with naga's diagnostic at file:line:column.
#[derive(Debug)]
pub struct ShaderError {
    pub message: String,
}

impl std::fmt::Display for ShaderError {
    fn fmt(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        write!(f, "{}", self.message)
    }
}

impl Program {
    pub fn compile(source: Source) -> Result<Program, ShaderError> {
        let module = naga::front::wgsl::parse_str(&source.text).map_err(|e| {
            let at = e
                .location(&source.text)
                .map(|l| source.locate(l.offset as usize).to_string())
                .unwrap_or_else(|| "<unknown>".into());
            ShaderError {
                message: format!("{at}: error: {}", e.message()),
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
                .map(|r| source.locate(r.start).to_string())
                .unwrap_or_else(|| "<unknown>".into());
            ShaderError {
                message: format!("{at}: error: {}", e.as_inner()),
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

    /// Where a byte offset of the composed text is.
    pub fn locate(&self, offset: u32) -> Location {
        self.source.locate(offset as usize)
    }
}

/// The WGSL types a kernel argument or result may have. Textures and samplers are resources, not
/// data: the wrapper binds them and passes them through.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Ty {
    F32,
    Vec3,
    TextureCube,
    Texture2d,
    Sampler,
    /// Anything else, named as WGSL writes it.
    Other,
}

impl Ty {
    fn of(t: &TypeInner) -> Ty {
        match t {
            TypeInner::Scalar(s) if s.kind == ScalarKind::Float && s.width == 4 => Ty::F32,
            TypeInner::Vector { size, scalar }
                if *size == naga::VectorSize::Tri
                    && scalar.kind == ScalarKind::Float
                    && scalar.width == 4 =>
            {
                Ty::Vec3
            }
            TypeInner::Image {
                dim: naga::ImageDimension::Cube,
                arrayed: false,
                class:
                    naga::ImageClass::Sampled {
                        kind: ScalarKind::Float,
                        multi: false,
                    },
            } => Ty::TextureCube,
            TypeInner::Image {
                dim: naga::ImageDimension::D2,
                arrayed: false,
                class:
                    naga::ImageClass::Sampled {
                        kind: ScalarKind::Float,
                        multi: false,
                    },
            } => Ty::Texture2d,
            TypeInner::Sampler { comparison: false } => Ty::Sampler,
            _ => Ty::Other,
        }
    }
    pub fn width(self) -> usize {
        match self {
            Ty::F32 => 1,
            Ty::Vec3 => 3,
            Ty::TextureCube | Ty::Texture2d | Ty::Sampler | Ty::Other => 0,
        }
    }
    pub fn wgsl(self) -> &'static str {
        match self {
            Ty::F32 => "f32",
            Ty::Vec3 => "vec3<f32>",
            Ty::TextureCube => "texture_cube<f32>",
            Ty::Texture2d => "texture_2d<f32>",
            Ty::Sampler => "sampler",
            Ty::Other => "?",
        }
    }
}

pub struct Reflected {
    pub handle: Handle<naga::Function>,
    pub params: Vec<(String, Ty)>,
    pub result: Option<Ty>,
}

impl Reflected {
    pub fn in_stride(&self) -> usize {
        self.params.iter().map(|p| p.1.width()).sum()
    }
    pub fn out_stride(&self) -> usize {
        self.result.map(Ty::width).unwrap_or(0)
    }
    /// Whether a parameter's type is bound, not read from the input.
    pub fn is_resource(t: Ty) -> bool {
        matches!(t, Ty::TextureCube | Ty::Texture2d | Ty::Sampler)
    }
    /// The texture and sampler parameters, in order: the wrapper binds the k-th at 3 + k.
    pub fn resources(&self) -> Vec<Ty> {
        self.params
            .iter()
            .map(|p| p.1)
            .filter(|&t| Self::is_resource(t))
            .collect()
    }

    /// The compute entry point that unpacks one case from `pbrcheck_in`, calls the function and
    /// stores its result into `pbrcheck_out`: generated from the reflected parameter list.
    pub fn wrapper(&self, name: &str) -> String {
        let stride = self.in_stride();
        let mut args = Vec::new();
        let mut resources = String::new();
        let mut k = 0;
        for (_, t) in &self.params {
            if Self::is_resource(*t) {
                let binding = 3 + resources.lines().count();
                resources += &format!(
                    "@group(0) @binding({binding}) var pbrcheck_resource{binding}: {};\n",
                    t.wgsl()
                );
                args.push(format!("pbrcheck_resource{binding}"));
                continue;
            }
            let at = |k: usize| format!("pbrcheck_in[b + {k}u]");
            match t {
                Ty::F32 => args.push(at(k)),
                Ty::Vec3 => args.push(format!(
                    "vec3<f32>({}, {}, {})",
                    at(k),
                    at(k + 1),
                    at(k + 2)
                )),
                _ => {}
            }
            k += t.width();
        }
        let stores = match self.result {
            Some(Ty::Vec3) => (0..3)
                .map(|c| format!("    pbrcheck_out[i * 3u + {c}u] = r[{c}];\n"))
                .collect::<String>(),
            _ => "    pbrcheck_out[i] = r;\n".to_string(),
        };
        format!(
            "\n// ---- generated by pbrcheck from the reflection of {name}\n\
             @group(0) @binding(0) var<storage, read> pbrcheck_in: array<f32>;\n\
             @group(0) @binding(1) var<storage, read_write> pbrcheck_out: array<f32>;\n\
             @group(0) @binding(2) var<uniform> pbrcheck_count: vec4<u32>;\n\
             {resources}\
             @compute @workgroup_size({WRAPPER_WORKGROUP})\n\
             fn pbrcheck_main(@builtin(global_invocation_id) gid: vec3<u32>, @builtin(num_workgroups) nwg: vec3<u32>) {{\n\
             \x20   let i = gid.x + gid.y * nwg.x * {WRAPPER_WORKGROUP}u;\n\
             \x20   if (i >= pbrcheck_count.x) {{ return; }}\n\
             \x20   let b = i * {stride}u;\n\
             \x20   let r = {name}({});\n\
             {stores}}}\n",
            args.join(", "),
        )
    }
}
