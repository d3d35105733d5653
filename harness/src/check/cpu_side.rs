//! The CPU side of a batch: the WGSL interpreted with the envelope and the interval, and the
//! reference's value and interval, a chunk of cases at a time on every core.

use super::chunks::{write_into, CPU_CHUNK};
use super::distinct::{distinct_rows, spread};
use crate::kernel::Kernel;
use crate::shader::{Program, Reflected, Ty};
use crate::{Error, Location};
use rayon::prelude::*;
use wgsl_cpu::interp::{Filter, Interp, Resources, Val};
use wgsl_cpu::{Envelope, Interval, Real};

/// CPU results of a batch, component-major per case: envelope and interval of the WGSL, and the
/// reference: its f64 value, and an interval that contains its tight interval's overlap with the
/// WGSL's (`cpu_side_with`).
pub struct CpuResults {
    pub envelope: Vec<Envelope>,
    pub math: Vec<Interval>,
    pub reference: Vec<Interval>,
    pub reference_value: Vec<f64>,
}

/// The reference's interval on one case's f32 arguments.
pub fn reference_interval(
    kernel: &Kernel,
    row: &[f32],
    resources: Option<&Resources>,
) -> Vec<Interval> {
    match (kernel.sampled, resources) {
        (Some(_), Some(_)) => sampled_interval(&reference_value(kernel, row, resources)),
        _ => {
            let x: Vec<Interval> = row.iter().map(|&v| Interval::from_f32(v)).collect();
            (kernel.twin.interval)(&x).to_vec()
        }
    }
}

/// A sampling kernel's twin is f64 only: it rounds each of its few thousand operations by 2⁻⁵³,
/// and 1e-12 relative around its value holds them with room to spare.
pub fn sampled_interval(value: &[f64]) -> Vec<Interval> {
    value
        .iter()
        .map(|&v| {
            let pad = 1e-12 * v.abs() + 1e-300;
            Interval {
                lo: v - pad,
                hi: v + pad,
            }
        })
        .collect()
}

/// The reference's f64 value on one case's f32 arguments.
pub fn reference_value(kernel: &Kernel, row: &[f32], resources: Option<&Resources>) -> Vec<f64> {
    let x: Vec<f64> = row.iter().map(|&v| v as f64).collect();
    match (kernel.sampled, resources) {
        (Some(s), Some(r)) => (s.twin)(r, &x),
        _ => (kernel.twin.f64)(&x).to_vec(),
    }
}

/// Interpret the WGSL function over columns of arguments with scalar R; row-major result.
pub fn interpret<R: Real>(
    program: &Program,
    reflected: &Reflected,
    args: &[f32],
    n: usize,
) -> Result<Vec<R>, Error> {
    interpret_with(program, reflected, args, n, None)
}

/// `interpret` for a function that may take textures and samplers: its k-th
/// `texture_cube<f32>` parameter is bound to `resources.cubes[k]`, its k-th `texture_2d<f32>` to
/// `resources.planes[k]`, and every sampler to the trilinear sampler, as the generated wrapper
/// binds them (harness/src/texture.rs). Without resources, sampling is an error naming the line.
pub fn interpret_with<R: Real>(
    program: &Program,
    reflected: &Reflected,
    args: &[f32],
    n: usize,
    resources: Option<&Resources>,
) -> Result<Vec<R>, Error> {
    let interp = Interp::new(&program.module);
    interpret_in(&interp, program, reflected, args, n, resources)
}

/// Where one case's envelope lost its bound: the first operation of the WGSL (its place in the
/// user's file, and its text) whose value the interpreter found unbounded on this case alone, or
/// `None` when every value was bounded.
pub fn where_unbounded(
    program: &Program,
    reflected: &Reflected,
    row: &[f32],
    resources: Option<&Resources>,
) -> Result<Option<(Location, String)>, Error> {
    let interp = Interp::tracing(&program.module);
    interpret_in::<Envelope>(&interp, program, reflected, row, 1, resources)?;
    Ok(interp.first_unbounded().map(|(start, end)| {
        let text = program.source.text[start as usize..end as usize].to_string();
        (program.locate(start), text)
    }))
}

fn interpret_in<R: Real>(
    interp: &Interp,
    program: &Program,
    reflected: &Reflected,
    args: &[f32],
    n: usize,
    resources: Option<&Resources>,
) -> Result<Vec<R>, Error> {
    let stride = reflected.in_stride();
    let mut vals = Vec::with_capacity(reflected.params.len());
    let mut k = 0;
    let (mut cubes, mut planes) = (0, 0);
    for (_, t) in &reflected.params {
        match t {
            Ty::TextureCube => {
                vals.push(Val::Cube(cubes));
                cubes += 1;
                continue;
            }
            Ty::Texture2d => {
                vals.push(Val::Plane(planes));
                planes += 1;
                continue;
            }
            Ty::Sampler => {
                vals.push(Val::Sampler(Filter::Trilinear));
                continue;
            }
            _ => {}
        }
        let w = t.width();
        let rows = args[..n * stride].chunks_exact(stride);
        let cols: Vec<Vec<R>> = (0..w)
            .map(|c| rows.clone().map(|row| R::from_f32(row[k + c])).collect())
            .collect();
        vals.push(Val::F(cols));
        k += w;
    }
    let out = match resources {
        Some(r) => interp.call_with::<R>(reflected.handle, vals, n, r),
        None => interp.call::<R>(reflected.handle, vals, n),
    }
    .map_err(|e| program.interp_error(e))?;
    let cols = out
        .into_floats()
        .ok_or_else(|| Error::input("the function does not return floats"))?;
    let w = cols.len();
    let mut row = vec![R::zero(); n * w];
    for (c, col) in cols.iter().enumerate() {
        for (r, &v) in row.chunks_exact_mut(w).zip(&col[..n]) {
            r[c] = v;
        }
    }
    Ok(row)
}

pub fn cpu_side(
    program: &Program,
    reflected: &Reflected,
    kernel: &Kernel,
    args: &[f32],
    n: usize,
) -> Result<CpuResults, Error> {
    cpu_side_with(program, reflected, kernel, args, n, None)
}

/// `cpu_side` with the textures a kernel samples bound (see `interpret_with`).
pub fn cpu_side_with(
    program: &Program,
    reflected: &Reflected,
    kernel: &Kernel,
    args: &[f32],
    n: usize,
    resources: Option<&Resources>,
) -> Result<CpuResults, Error> {
    let out_w = reflected.out_stride();
    let len = n * out_w;
    let mut r = CpuResults {
        envelope: Vec::with_capacity(len),
        math: Vec::with_capacity(len),
        reference: Vec::with_capacity(len),
        reference_value: Vec::with_capacity(len),
    };
    // Each chunk writes its rows straight into the results, on the thread that computed them:
    // nothing is joined or copied afterwards.
    let rows = CPU_CHUNK * out_w;
    let shares = r.envelope.spare_capacity_mut()[..len]
        .par_chunks_mut(rows)
        .zip(r.math.spare_capacity_mut()[..len].par_chunks_mut(rows))
        .zip(r.reference.spare_capacity_mut()[..len].par_chunks_mut(rows))
        .zip(r.reference_value.spare_capacity_mut()[..len].par_chunks_mut(rows));
    for_each_cpu_chunk(
        program,
        reflected,
        kernel,
        (args, n),
        resources,
        shares,
        |_, chunk, (((env_out, math_out), ref_out), value_out)| {
            write_into(env_out, &chunk.envelope);
            write_into(math_out, &chunk.math);
            write_into(ref_out, &chunk.reference);
            write_into(value_out, &chunk.reference_value);
        },
    )?;
    // SAFETY: every chunk of all four spare capacities was written in full above (the chunks
    // cover 0..len, and cpu_chunk returns m rows of each or fails the call, which returns early).
    unsafe {
        r.envelope.set_len(len);
        r.math.set_len(len);
        r.reference.set_len(len);
        r.reference_value.set_len(len);
    }
    Ok(r)
}

/// The CPU side a chunk of `CPU_CHUNK` cases at a time, in parallel: each chunk's results go to
/// `each`, with the chunk's index and its item of `outs` (one per chunk: where it may write),
/// on the thread that computed them, while they are in its cache; they are then dropped.
/// run_batch judges this way; bench's (c) measures it.
pub fn for_each_cpu_chunk<O: Send, T: Send>(
    program: &Program,
    reflected: &Reflected,
    kernel: &Kernel,
    (args, n): (&[f32], usize),
    resources: Option<&Resources>,
    outs: impl IndexedParallelIterator<Item = O>,
    each: impl Fn(usize, &CpuResults, O) -> T + Sync,
) -> Result<Vec<T>, Error> {
    let stride = reflected.in_stride();
    let chunks = n.div_ceil(CPU_CHUNK);
    assert_eq!(outs.len(), chunks, "one output per chunk of cases");
    (0..chunks)
        .into_par_iter()
        .zip(outs)
        .map(|(c, o)| {
            let (s, e) = (c * CPU_CHUNK, ((c + 1) * CPU_CHUNK).min(n));
            let a = &args[s * stride..e * stride];
            let chunk = cpu_chunk(program, reflected, kernel, a, e - s, resources)?;
            Ok(each(c, &chunk, o))
        })
        .collect()
}

/// The CPU results of `m` cases (a chunk): the WGSL's envelope and interval from the
/// interpreter, the reference's value and interval. Exactly m rows of each, or an error.
///
/// Every result is a function of its case's argument bits alone (the lanes of an interpretation
/// are independent, and the resources are the batch's), so a chunk whose cases repeat a few
/// argument rows is computed once per distinct row and copied out: a kernel with a finite input
/// space (sh9_projection has 54) costs its distinct rows, not its cases.
fn cpu_chunk(
    program: &Program,
    reflected: &Reflected,
    kernel: &Kernel,
    a: &[f32],
    m: usize,
    resources: Option<&Resources>,
) -> Result<CpuResults, Error> {
    let stride = reflected.in_stride();
    let Some((distinct, of_row)) = distinct_rows(a, stride, m) else {
        return cpu_rows(program, reflected, kernel, a, m, resources);
    };
    // distinct_rows finds rows only where they have values: stride > 0
    let d = distinct.len() / stride;
    let once = cpu_rows(program, reflected, kernel, &distinct, d, resources)?;
    let w = reflected.out_stride();
    Ok(CpuResults {
        envelope: spread(&once.envelope, &of_row, w),
        math: spread(&once.math, &of_row, w),
        reference: spread(&once.reference, &of_row, w),
        reference_value: spread(&once.reference_value, &of_row, w),
    })
}

/// `cpu_chunk` on every row.
fn cpu_rows(
    program: &Program,
    reflected: &Reflected,
    kernel: &Kernel,
    a: &[f32],
    m: usize,
    resources: Option<&Resources>,
) -> Result<CpuResults, Error> {
    let (stride, out_w) = (reflected.in_stride(), reflected.out_stride());
    let envelope = interpret_with::<Envelope>(program, reflected, a, m, resources)?;
    let math = interpret_with::<Interval>(program, reflected, a, m, resources)?;
    if envelope.len() != m * out_w || math.len() != m * out_w {
        return Err(Error::internal(
            "the interpretation returned the wrong number of values",
        ));
    }
    let sampled = kernel.sampled.is_some() && resources.is_some();
    let mut reference = Vec::with_capacity(m * out_w);
    let mut value = Vec::with_capacity(m * out_w);
    let mut x = vec![0f64; stride];
    for i in 0..m {
        let row = &a[i * stride..(i + 1) * stride];
        let wrong = |got: usize| {
            Error::internal(format!(
                "{}'s reference returned {got} values for {out_w} outputs",
                kernel.name
            ))
        };
        if sampled {
            // the twin is f64 only: its interval is its value, padded
            let p = reference_value(kernel, row, resources);
            if p.len() != out_w {
                return Err(wrong(p.len()));
            }
            reference.extend(sampled_interval(&p));
            value.extend_from_slice(&p);
            continue;
        }
        for (x, &r) in x.iter_mut().zip(row) {
            *x = r as f64;
        }
        let p = (kernel.twin.f64)(&x);
        if p.len() != out_w {
            return Err(wrong(p.len()));
        }
        value.extend_from_slice(&p);
        // Correctness asks whether the WGSL's tight interval overlaps the reference's. The
        // reference's f64 value lies inside the reference's interval (tests/reference.rs), so
        // where it also lies inside the WGSL's, they overlap, and that point stands for the
        // reference's interval; elsewhere the interval is computed.
        let math_i = &math[i * out_w..(i + 1) * out_w];
        if p.iter().zip(math_i).all(|(&p, m)| m.lo <= p && p <= m.hi) {
            reference.extend(p.iter().map(|&p| Interval { lo: p, hi: p }));
        } else {
            let r = reference_interval(kernel, row, resources);
            if r.len() != out_w {
                return Err(wrong(r.len()));
            }
            reference.extend_from_slice(&r);
        }
    }
    Ok(CpuResults {
        envelope,
        math,
        reference,
        reference_value: value,
    })
}
