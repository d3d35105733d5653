//! A function of a program compiled for the GPU inside the compute wrapper generated from its
//! reflected signature (no hand-written glue).

use super::dispatch::GpuKernel;
use super::Gpu;
use crate::shader::{Program, Reflected};
use crate::Error;

/// The program with the generated wrapper of one reflected function, compiled for the GPU; and
/// the composed WGSL the GPU runs.
pub fn compile_wrapper(
    program: &Program,
    reflected: &Reflected,
    name: &str,
    gpu: &Gpu,
) -> Result<(GpuKernel, String), Error> {
    let wgsl = format!("{}{}", program.source.text, reflected.wrapper(name));
    // wgpu parses the text again with naga, on the calling thread
    let g = crate::shader::on_front_end_stack(|| {
        gpu.compile_kernel(
            &wgsl,
            reflected.in_stride(),
            reflected.out_stride(),
            &reflected.resources(),
        )
    })?
    .map_err(|e| Error::input(format!("{name}: the GPU wrapper did not compile: {e}")))?;
    Ok((g, wgsl))
}

/// The function `name` of the program in its wrapper, compiled.
pub fn compile_function(gpu: &Gpu, program: &Program, name: &str) -> Result<GpuKernel, Error> {
    let reflected = program
        .reflect(name)
        .ok_or_else(|| Error::input(format!("the shader has no function {name}")))?;
    Ok(compile_wrapper(program, &reflected, name, gpu)?.0)
}
