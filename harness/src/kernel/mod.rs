//! The kernel registry: a WGSL function, its CPU twin in cpu_ref, and its parameter domains.
//! Adding a kernel is one entry in the file named after its shader file (kernel/brdf.rs for
//! shaders/brdf.wgsl, ...); the wrapper comes from naga's reflection of the function.

mod anisotropy;
mod area;
mod area_sampling;
mod brdf;
mod clear_coat;
mod domains;
mod entry;
mod ibl;
mod ibl_bake;
mod light_args;
mod ltc;
mod occlusion;
mod punctual;
mod sheen;

pub use area_sampling::CHECK_STRATA;
pub use brdf::D_GGX_PLAIN_FLOOR;
pub use entry::*;
pub use ibl::DFG_CHECK_SAMPLES;
pub use light_args::rectangle_corners;
pub use ltc::ltc_table;

/// Every kernel pbrcheck checks: one list per shader file.
pub fn registry() -> Vec<Kernel> {
    [
        brdf::brdf_kernels(),
        anisotropy::anisotropy_kernels(),
        sheen::sheen_kernels(),
        clear_coat::clear_coat_kernels(),
        punctual::punctual_kernels(),
        area::area_kernels(),
        ltc::ltc_kernels(),
        area_sampling::area_sampling_kernels(),
        ibl::ibl_kernels(),
        ibl_bake::ibl_bake_kernels(),
        occlusion::occlusion_kernels(),
    ]
    .concat()
}

pub fn find(name: &str) -> Option<Kernel> {
    registry().into_iter().find(|k| k.name == name)
}

/// The kernels of the registry that `program` defines (all of them for the shipped library).
pub fn defined_by(program: &crate::shader::Program) -> Vec<Kernel> {
    registry()
        .into_iter()
        .filter(|k| program.function(k.name).is_some())
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::check::reflect;
    use crate::shader::Program;

    /// A registry entry is its WGSL function and its twin: the shipped library defines the
    /// function with the entry's signature, in one of the files the entry names, and the twin
    /// returns one value per component of the result. (A twin that does not exist does not
    /// compile: `twin!` names the cpu_ref function.)
    #[test]
    fn every_entry_has_its_wgsl_function_in_its_files_and_a_twin() {
        let program = Program::shipped();
        let all = registry();
        for k in &all {
            let r = reflect(k, &program).unwrap_or_else(|e| panic!("{}: {e}", k.name));
            let span = program.module.functions.get_span(r.handle).to_range();
            let at = program.locate(span.expect("a span").start as u32);
            let file = at.file.to_string_lossy().into_owned();
            assert!(
                k.files.iter().any(|f| file.ends_with(f)),
                "{} is defined in {file}, which its entry does not list ({:?})",
                k.name,
                k.files
            );
            if k.sampled.is_none() {
                let args = vec![0.5f64; k.in_stride()];
                let out = (k.twin.f64)(&args);
                assert_eq!(out.len(), k.out_stride(), "{}'s twin", k.name);
            }
        }
        let mut names: Vec<&str> = all.iter().map(|k| k.name).collect();
        names.sort();
        names.dedup();
        assert_eq!(names.len(), all.len(), "a kernel is registered twice");
    }
}
