//! A kernel made ready to check: its function found in the program and its signature checked
//! against the registry's, its wrapper compiled for the GPU, its textures loaded and uploaded.

use crate::gpu::dispatch::GpuKernel;
use crate::gpu::texture::{Bound, Uploaded};
use crate::gpu::wrapper::compile_wrapper;
use crate::gpu::Gpu;
use crate::kernel::{Kernel, Textures};
use crate::shader::{Program, Reflected, Ty};
use crate::Error;
use wgsl_cpu::interp::Resources;

/// A kernel made ready: its function found and checked in the program, its wrapper compiled.
pub struct Prepared {
    pub kernel: Kernel,
    pub reflected: Reflected,
    pub gpu: GpuKernel,
    /// The composed WGSL the GPU ran (library + generated wrapper).
    pub wgsl: String,
    /// For a kernel that samples textures: its textures, and the same on the GPU.
    pub textures: Option<(Textures, Uploaded)>,
}

/// Vulkan's required minimum filtering precision (subTexelPrecisionBits, mipmapPrecisionBits),
/// for an envelope computed without asking an adapter.
pub const VULKAN_MINIMUM_FILTER_PRECISION: (u32, u32) = (4, 4);

impl Prepared {
    /// Run on the GPU, with the kernel's textures bound when it samples some.
    pub fn run_gpu(&self, gpu: &Gpu, args: &[f32], n: usize) -> Vec<f32> {
        match &self.textures {
            Some((_, t)) => gpu.run_with(&self.gpu, args, n, &t.bound()),
            None => gpu.run_with(&self.gpu, args, n, &Bound::NONE),
        }
    }
    /// What the interpreter binds: the textures, filtered with the adapter's precision.
    pub fn resources(&self, gpu: &Gpu) -> Option<Resources<'_>> {
        let precision = filter_precision(gpu);
        self.textures.as_ref().map(|t| t.0.resources(precision))
    }
}

/// The filtering precision the interpreter models a fetch with: the adapter's, or Vulkan's
/// required minimum where the adapter does not say.
pub fn filter_precision(gpu: &Gpu) -> (u32, u32) {
    gpu.filter_precision
        .unwrap_or(VULKAN_MINIMUM_FILTER_PRECISION)
}

/// Check the function's reflected signature against the kernel's, by name, type and order.
pub fn reflect(kernel: &Kernel, program: &Program) -> Result<Reflected, Error> {
    let Some(r) = program.reflect(kernel.name) else {
        return Err(Error::input(format!(
            "the shader has no function {}; expected `{}`",
            kernel.name,
            kernel.signature()
        )));
    };
    let got: Vec<(String, Ty)> = r.params.clone();
    let want: Vec<(String, Ty)> = kernel
        .params
        .iter()
        .map(|(n, t)| (n.to_string(), *t))
        .collect();
    if got != want || r.result != Some(kernel.result) {
        let at = program
            .module
            .functions
            .get_span(r.handle)
            .to_range()
            .map(|x| program.locate(x.start as u32));
        let ps: Vec<String> = got
            .iter()
            .map(|(n, t)| format!("{n}: {}", t.wgsl()))
            .collect();
        return Err(Error::Input {
            at,
            message: format!(
                "{} has the signature `fn {}({}) -> {}`; pbrcheck expects `{}`",
                kernel.name,
                kernel.name,
                ps.join(", "),
                r.result.map(|t| t.wgsl()).unwrap_or("()"),
                kernel.signature()
            ),
        });
    }
    Ok(r)
}

pub fn prepare(kernel: Kernel, program: &Program, gpu: &Gpu) -> Result<Prepared, Error> {
    let reflected = reflect(&kernel, program)?;
    let (g, wgsl) = compile_wrapper(program, &reflected, kernel.name, gpu)?;
    let textures = match kernel.textures()? {
        Some(t) => {
            let uploaded = gpu.upload(&t)?;
            Some((t, uploaded))
        }
        None => None,
    };
    Ok(Prepared {
        textures,
        kernel,
        reflected,
        gpu: g,
        wgsl,
    })
}
