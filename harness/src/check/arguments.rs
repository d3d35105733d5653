//! A batch's f32 arguments: each case inside the kernel's defined domain, as the kernel reads it,
//! whether it lies in the documented domain, and its scene white.

use super::chunks::*;
use crate::cases::Phys;
use crate::kernel::Kernel;
use rayon::prelude::*;

/// The cases where the kernel is defined, their f32 arguments flattened, and whether each lies
/// in the kernel's documented domain.
pub struct Arguments {
    /// Which of the cases are inside the kernel's defined domain (their indices, in order): the
    /// rows of `args` belong to these.
    pub kept: Vec<usize>,
    pub args: Vec<f32>,
    pub in_domain: Vec<bool>,
    /// Each case's scene white (Kernel::white).
    pub white: Vec<f64>,
}

/// The f32 arguments of the cases inside the kernel's defined domain. What a kernel reads of a
/// case takes a few sines and cosines: chunks of cases run on every core, each writing the cases it keeps to
/// the front of its own share of the results, and the shares then close up in order.
pub fn arguments(kernel: &Kernel, cases: &[Phys]) -> Arguments {
    let (m, s) = (cases.len(), kernel.in_stride());
    let mut a = Arguments {
        kept: Vec::with_capacity(m),
        args: Vec::with_capacity(m * s),
        in_domain: Vec::with_capacity(m),
        white: Vec::with_capacity(m),
    };
    let chunks = m.div_ceil(CPU_CHUNK);
    let kept_in: Vec<usize> = cases
        .par_chunks(CPU_CHUNK)
        .zip(tiles(&mut a.kept, m, CPU_CHUNK, chunks))
        .zip(tiles(&mut a.args, m * s, CPU_CHUNK * s, chunks))
        .zip(tiles(&mut a.in_domain, m, CPU_CHUNK, chunks))
        .zip(tiles(&mut a.white, m, CPU_CHUNK, chunks))
        .enumerate()
        .map(|(c, ((((chunk, kept), args), in_domain), white))| {
            let mut k = 0;
            for (i, p) in chunk.iter().enumerate() {
                let (surface, light) = (p.surface(), p.light());
                if (kernel.defined.contains)(&surface, &light) {
                    let row = (kernel.args)(&surface, &light);
                    assert_eq!(
                        row.len(),
                        s,
                        "{}'s arguments do not fill its stride",
                        kernel.name
                    );
                    kept[k].write(c * CPU_CHUNK + i);
                    write_into(&mut args[k * s..(k + 1) * s], &row);
                    in_domain[k].write((kernel.domain.contains)(&surface, &light));
                    white[k].write((kernel.white)(&surface, &light));
                    k += 1;
                }
            }
            k
        })
        .collect();
    // SAFETY (each set_len): close_up leaves the first `kept` rows of each buffer written, each
    // chunk having written the first rows of its own share (asserted to fill the stride).
    unsafe {
        let kept = close_up(a.kept.spare_capacity_mut(), 1, CPU_CHUNK, &kept_in);
        a.kept.set_len(kept);
        close_up(a.args.spare_capacity_mut(), s, CPU_CHUNK, &kept_in);
        a.args.set_len(kept * s);
        close_up(a.in_domain.spare_capacity_mut(), 1, CPU_CHUNK, &kept_in);
        a.in_domain.set_len(kept);
        close_up(a.white.spare_capacity_mut(), 1, CPU_CHUNK, &kept_in);
        a.white.set_len(kept);
    }
    a
}

#[cfg(test)]
mod tests {
    use super::*;

    /// What `arguments` means, one case after the other: the parallel chunks and their closing
    /// up must give exactly this, for kernels that keep every case and kernels that drop some.
    fn arguments_one_by_one(kernel: &Kernel, cases: &[Phys]) -> Arguments {
        let mut a = Arguments {
            kept: vec![],
            args: vec![],
            in_domain: vec![],
            white: vec![],
        };
        for (i, p) in cases.iter().enumerate() {
            let (s, light) = (p.surface(), p.light());
            if (kernel.defined.contains)(&s, &light) {
                a.kept.push(i);
                a.args.extend_from_slice(&(kernel.args)(&s, &light));
                a.in_domain.push((kernel.domain.contains)(&s, &light));
                a.white.push((kernel.white)(&s, &light));
            }
        }
        a
    }

    #[test]
    fn arguments_in_chunks_are_the_arguments_case_by_case() {
        // more than two chunks and a partial one, so the closing up moves rows across chunks
        let cases = crate::cases::sample(2 * CPU_CHUNK + 777, 3);
        let mut dropping = 0;
        for kernel in crate::kernel::registry() {
            let (a, b) = (
                arguments(&kernel, &cases),
                arguments_one_by_one(&kernel, &cases),
            );
            assert_eq!(a.kept, b.kept, "{}", kernel.name);
            let bits = |v: &[f32]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
            assert_eq!(bits(&a.args), bits(&b.args), "{}", kernel.name);
            assert_eq!(a.in_domain, b.in_domain, "{}", kernel.name);
            let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
            assert_eq!(bits(&a.white), bits(&b.white), "{}", kernel.name);
            dropping += (b.kept.len() < cases.len()) as usize;
        }
        assert!(
            dropping > 0,
            "no kernel dropped a case: the closing up went untested"
        );
    }
}
