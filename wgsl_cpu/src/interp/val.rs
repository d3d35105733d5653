//! Values over all lanes, and the column helpers the interpreter applies them with.

use super::error::{unsupported, Res};
use crate::texture::cubemap::Cubemap;
use crate::texture::texture2d::Texture2d;
use crate::{lanes, Real, Tri};
use naga::{Literal, ScalarKind};

/// A value over all lanes: one column per vector component.
#[derive(Clone, Debug)]
pub enum Val<R> {
    F(Vec<Vec<R>>),
    /// Integers, exact; `signed` tells i32 from u32 for wrapping.
    I(Vec<Vec<i64>>, bool),
    B(Vec<Vec<Tri>>),
    /// A pointer to a local variable, or to one component of it.
    Ptr(usize, Option<usize>),
    /// A `texture_cube<f32>` argument: the cubemap `Resources::cubes[k]`, the same for all lanes.
    Cube(usize),
    /// A `texture_2d<f32>` argument: the table `Resources::planes[k]`.
    Plane(usize),
    /// A `sampler` argument.
    Sampler(Filter),
}

/// A texture argument's data.
#[derive(Clone, Copy)]
pub(super) enum Texture<'a> {
    Cube(&'a Cubemap),
    Plane(&'a Texture2d),
}

/// How a sampler filters. pbrcheck binds one kind (harness/src/texture.rs): linear within a level
/// and linear between levels, seamless across cube faces.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Filter {
    Trilinear,
}

/// What a function's texture arguments are bound to, for `Interp::call_with`: the same data the
/// GPU was given, and the device's filtering precision.
#[derive(Clone, Debug)]
pub struct Resources<'a> {
    /// `Val::Cube(k)` samples `cubes[k]`.
    pub cubes: Vec<&'a Cubemap>,
    /// `Val::Plane(k)` samples `planes[k]`.
    pub planes: Vec<&'a Texture2d>,
    /// Vulkan's (subTexelPrecisionBits, mipmapPrecisionBits) as the adapter reports them
    /// (`Gpu::filter_precision`; lavapipe reports (8, 4)): the envelope of a fetch allows a
    /// bilinear weight that far from exact, and the blend between levels likewise.
    pub filter_precision: (u32, u32),
}

impl<'a> Resources<'a> {
    /// One cube texture, as the generated wrapper binds it to every cube argument.
    pub fn cube(cube: &'a Cubemap, filter_precision: (u32, u32)) -> Self {
        Resources {
            cubes: vec![cube],
            planes: vec![],
            filter_precision,
        }
    }
}

impl<R: Real> Val<R> {
    pub(super) fn comps(&self) -> usize {
        match self {
            Val::F(c) => c.len(),
            Val::I(c, _) => c.len(),
            Val::B(c) => c.len(),
            Val::Ptr(..) | Val::Cube(_) | Val::Plane(_) | Val::Sampler(_) => 0,
        }
    }
    pub(super) fn component(&self, i: usize) -> Val<R> {
        match self {
            Val::F(c) => Val::F(vec![c[i].clone()]),
            Val::I(c, s) => Val::I(vec![c[i].clone()], *s),
            Val::B(c) => Val::B(vec![c[i].clone()]),
            Val::Ptr(l, _) => Val::Ptr(*l, Some(i)),
            Val::Cube(_) | Val::Plane(_) | Val::Sampler(_) => self.clone(),
        }
    }
    /// Copy lanes where `mask` holds from `src` into self.
    pub(super) fn blend(&mut self, src: &Val<R>, mask: &[bool]) {
        fn go<T: Copy>(d: &mut [Vec<T>], s: &[Vec<T>], m: &[bool]) {
            // every lane (the usual case: no branch has split them) is a copy
            if all(m) {
                for (dc, sc) in d.iter_mut().zip(s) {
                    let l = dc.len().min(sc.len());
                    dc[..l].copy_from_slice(&sc[..l]);
                }
                return;
            }
            for (dc, sc) in d.iter_mut().zip(s) {
                for ((dv, sv), &k) in dc.iter_mut().zip(sc).zip(m) {
                    if k {
                        *dv = *sv;
                    }
                }
            }
        }
        match (self, src) {
            (Val::F(d), Val::F(s)) => go(d, s, mask),
            (Val::I(d, _), Val::I(s, _)) => go(d, s, mask),
            (Val::B(d), Val::B(s)) => go(d, s, mask),
            _ => {}
        }
    }
    /// Hull lanes where `mask` holds with `src`.
    pub(super) fn hull_with(&mut self, src: &Val<R>, mask: &[bool]) {
        match (self, src) {
            (Val::F(d), Val::F(s)) => {
                for (dc, sc) in d.iter_mut().zip(s) {
                    for ((dv, sv), &k) in dc.iter_mut().zip(sc).zip(mask) {
                        if k {
                            *dv = dv.hull(*sv);
                        }
                    }
                }
            }
            (Val::B(d), Val::B(s)) => {
                for (dc, sc) in d.iter_mut().zip(s) {
                    for ((dv, sv), &k) in dc.iter_mut().zip(sc).zip(mask) {
                        if k && *dv != *sv {
                            *dv = Tri::Both;
                        }
                    }
                }
            }
            (Val::I(d, _), Val::I(s, _)) => {
                // Integers cannot hold two values: a lane where they differ is marked by the caller.
                let _ = (d, s);
            }
            _ => {}
        }
    }
    pub(super) fn set_nan(&mut self, mask: &[bool]) {
        if !any(mask) {
            return;
        }
        if let Val::F(d) = self {
            for c in d.iter_mut() {
                for (v, &k) in c.iter_mut().zip(mask) {
                    if k {
                        *v = R::nan();
                    }
                }
            }
        }
    }
}

/// Whether any lane is set: a reduction without an early exit, which vectorizes.
pub(super) fn any(m: &[bool]) -> bool {
    m.iter().fold(false, |a, &k| a | k)
}

pub(super) fn all(m: &[bool]) -> bool {
    m.iter().fold(true, |a, &k| a & k)
}

/// A constant of the module: scalar components, evaluated once.
#[derive(Clone, Debug)]
pub(super) enum ConstVal {
    F(Vec<f32>),
    I(Vec<i64>, bool),
    B(Vec<bool>),
}
pub(super) fn zero_const(kind: ScalarKind, k: usize) -> ConstVal {
    match kind {
        ScalarKind::Sint => ConstVal::I(vec![0; k], true),
        ScalarKind::Uint => ConstVal::I(vec![0; k], false),
        ScalarKind::Bool => ConstVal::B(vec![false; k]),
        _ => ConstVal::F(vec![0.0; k]),
    }
}

pub(super) fn literal(l: &Literal, span: Option<u32>) -> Res<ConstVal> {
    Ok(match *l {
        Literal::F32(x) => ConstVal::F(vec![x]),
        // A concrete f32 context rounds an abstract float to the nearest f32.
        Literal::AbstractFloat(x) => ConstVal::F(vec![x as f32]),
        Literal::I32(x) => ConstVal::I(vec![x as i64], true),
        Literal::U32(x) => ConstVal::I(vec![x as i64], false),
        Literal::AbstractInt(x) => ConstVal::I(vec![x], true),
        Literal::Bool(b) => ConstVal::B(vec![b]),
        other => return unsupported(format!("the literal {other:?}"), span),
    })
}

pub(super) fn const_to_val<R: Real>(c: ConstVal, n: usize) -> Val<R> {
    match c {
        ConstVal::F(v) => Val::F(v.iter().map(|&x| vec![R::wgsl_literal(x); n]).collect()),
        ConstVal::I(v, s) => Val::I(v.iter().map(|&x| vec![x; n]).collect(), s),
        ConstVal::B(v) => Val::B(v.iter().map(|&x| vec![Tri::from_bool(x); n]).collect()),
    }
}

pub(super) fn concat<R: Real>(a: Val<R>, b: &Val<R>, span: Option<u32>) -> Res<Val<R>> {
    Ok(match (a, b) {
        (Val::F(mut a), Val::F(b)) => {
            a.extend(b.iter().cloned());
            Val::F(a)
        }
        (Val::I(mut a, s), Val::I(b, _)) => {
            a.extend(b.iter().cloned());
            Val::I(a, s)
        }
        (Val::B(mut a), Val::B(b)) => {
            a.extend(b.iter().cloned());
            Val::B(a)
        }
        _ => return unsupported("a composite of mixed kinds", span),
    })
}

pub(super) fn set_component<R: Real>(whole: &mut Val<R>, c: usize, part: Val<R>) {
    match (whole, part) {
        (Val::F(w), Val::F(mut p)) => w[c] = p.remove(0),
        (Val::I(w, _), Val::I(mut p, _)) => w[c] = p.remove(0),
        (Val::B(w), Val::B(mut p)) => w[c] = p.remove(0),
        _ => {}
    }
}

pub(super) fn wrap(x: i64, signed: bool) -> i64 {
    if signed {
        x as i32 as i64
    } else {
        x as u32 as i64
    }
}

pub(super) fn map_cols<R: Real>(c: &[Vec<R>], f: impl Fn(R) -> R + Copy) -> Vec<Vec<R>> {
    c.iter().map(|col| lanes::map(col, f)).collect()
}

/// A column operation (`cpu_ref::lanes`) on every component.
pub(super) fn each<T, U>(c: &[Vec<T>], op: impl Fn(&[T]) -> Vec<U>) -> Vec<Vec<U>> {
    c.iter().map(|col| op(col)).collect()
}

/// A column operation on every component of two values, either of them a scalar broadcast.
pub(super) fn each2<T, U>(
    a: &[Vec<T>],
    b: &[Vec<T>],
    op: impl Fn(&[T], &[T]) -> Vec<U>,
) -> Vec<Vec<U>> {
    let k = a.len().max(b.len());
    (0..k).map(|i| op(col(a, i), col(b, i))).collect()
}

/// The same for three values.
pub(super) fn each3<A, B, C, U>(
    a: &[Vec<A>],
    b: &[Vec<B>],
    c: &[Vec<C>],
    op: impl Fn(&[A], &[B], &[C]) -> Vec<U>,
) -> Vec<Vec<U>> {
    let k = a.len().max(b.len()).max(c.len());
    (0..k)
        .map(|i| op(col(a, i), col(b, i), col(c, i)))
        .collect()
}

/// Component k of a value that may be a scalar broadcast against a vector.
pub(super) fn col<T>(c: &[Vec<T>], k: usize) -> &Vec<T> {
    &c[if c.len() == 1 { 0 } else { k }]
}

pub(super) fn zip_cols<T: Copy, U>(
    a: &[Vec<T>],
    b: &[Vec<T>],
    f: impl Fn(T, T) -> U + Copy,
) -> Vec<Vec<U>> {
    each2(a, b, |x, y| lanes::zip(x, y, f))
}

pub(super) fn zip3_cols<A: Copy, B: Copy, C: Copy, U>(
    a: &[Vec<A>],
    b: &[Vec<B>],
    c: &[Vec<C>],
    f: impl Fn(A, B, C) -> U + Copy,
) -> Vec<Vec<U>> {
    each3(a, b, c, |x, y, z| lanes::zip3(x, y, z, f))
}

impl<R: Real> Val<R> {
    /// The float columns of a result.
    pub fn into_floats(self) -> Option<Vec<Vec<R>>> {
        match self {
            Val::F(c) => Some(c),
            _ => None,
        }
    }
    pub fn width(&self) -> usize {
        self.comps()
    }
}
