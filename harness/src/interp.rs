//! Evaluates a WGSL function's naga IR on the CPU with any [`Real`].
//!
//! The interpreter runs a whole batch at once: every value is a column per component over all
//! cases (lanes), and each IR operation is applied to the whole column before the next, so the
//! cost of walking the IR is paid once per batch rather than once per case. Control flow is
//! executed with per-lane masks, as a GPU runs a divergent branch. Where a branch condition is
//! ambiguous inside the envelope (a comparison that may go either way), both branches run and
//! their results are joined by the hull; if the two branches would leave the function or a loop
//! differently, that lane's result is indeterminate.
//!
//! Supported: f32 / i32 / u32 / bool scalars and vectors, constants, locals, calls, if, loop
//! (for and while lower to it), break, continue, return, the math built-ins shading code uses,
//! and cube textures: `textureSampleLevel` on a `texture_cube<f32>` argument with a trilinear
//! sampler, `textureDimensions` and `textureNumLevels` (see [`Resources`] and `sample_cube`).
//! Anything else is an [`InterpError`] naming the construct and its source location.

#![allow(clippy::needless_range_loop)] // lane loops index several parallel columns

use cpu_ref::cubemap::{Cubemap, Level};
use cpu_ref::texture2d::Texture2d;
use cpu_ref::{lanes, Real, Tri};
use naga::{
    BinaryOperator as Bo, Block, Expression as E, Function, Handle, Literal, MathFunction as Mf,
    Module, ScalarKind, Statement as S, TypeInner, UnaryOperator as Uo,
};
use std::any::Any;
use std::cell::RefCell;
use std::collections::HashMap;
use std::rc::Rc;

/// A construct the interpreter does not evaluate, with where it is.
#[derive(Debug, Clone)]
pub struct InterpError {
    pub construct: String,
    /// Byte offset into the composed source, when naga kept a span.
    pub offset: Option<u32>,
}

impl std::fmt::Display for InterpError {
    fn fmt(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        write!(
            f,
            "unsupported by pbrcheck's interpreter: {}",
            self.construct
        )
    }
}

type Res<T> = Result<T, InterpError>;

fn unsupported<T>(what: impl Into<String>, offset: Option<u32>) -> Res<T> {
    Err(InterpError {
        construct: what.into(),
        offset,
    })
}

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
enum Texture<'a> {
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
    fn comps(&self) -> usize {
        match self {
            Val::F(c) => c.len(),
            Val::I(c, _) => c.len(),
            Val::B(c) => c.len(),
            Val::Ptr(..) | Val::Cube(_) | Val::Plane(_) | Val::Sampler(_) => 0,
        }
    }
    fn component(&self, i: usize) -> Val<R> {
        match self {
            Val::F(c) => Val::F(vec![c[i].clone()]),
            Val::I(c, s) => Val::I(vec![c[i].clone()], *s),
            Val::B(c) => Val::B(vec![c[i].clone()]),
            Val::Ptr(l, _) => Val::Ptr(*l, Some(i)),
            Val::Cube(_) | Val::Plane(_) | Val::Sampler(_) => self.clone(),
        }
    }
    /// Copy lanes where `mask` holds from `src` into self.
    fn blend(&mut self, src: &Val<R>, mask: &[bool]) {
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
    fn hull_with(&mut self, src: &Val<R>, mask: &[bool]) {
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
    fn set_nan(&mut self, mask: &[bool]) {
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
fn any(m: &[bool]) -> bool {
    m.iter().fold(false, |a, &k| a | k)
}

fn all(m: &[bool]) -> bool {
    m.iter().fold(true, |a, &k| a & k)
}

/// A constant of the module: scalar components, evaluated once.
#[derive(Clone, Debug)]
enum ConstVal {
    F(Vec<f32>),
    I(Vec<i64>, bool),
    B(Vec<bool>),
}

/// The interpreter over one validated module.
pub struct Interp<'m> {
    pub module: &'m Module,
    /// The columns of literals and constants, filled once per function, expression and lane
    /// count: a function called again (for each call site, each loop pass) would fill them again.
    constants: RefCell<HashMap<ConstantKey, Rc<dyn Any>>>,
}

/// A literal or constant's column: its function (by address), its expression, the lane count.
type ConstantKey = (usize, usize, usize);

struct Frame<'r, R> {
    /// The textures and samplers bound for this call (`Interp::call_with`).
    res: Option<&'r Resources<'r>>,
    exprs: Vec<Option<Rc<Val<R>>>>,
    locals: Vec<Val<R>>,
    args: Vec<Rc<Val<R>>>,
    ret: Option<Val<R>>,
    returned: Vec<bool>,
    brk: Vec<bool>,
    cont: Vec<bool>,
    indet: Vec<bool>,
    /// Return values of branches some lanes may have taken (an ambiguous condition whose one side
    /// returned while the other went on), joined into the result when the function ends.
    pending: Option<Val<R>>,
    pending_mask: Vec<bool>,
    /// Whether each expression bounds its own reassociation (`reassociation_heads`).
    bounds_own_chain: Vec<bool>,
}

const MAX_LOOP_ITERATIONS: usize = 1 << 20;

impl<'m> Interp<'m> {
    pub fn new(module: &'m Module) -> Self {
        Interp {
            module,
            constants: RefCell::new(HashMap::new()),
        }
    }

    /// Call `func` on `n` lanes. Each argument is a value with one column per component. The result
    /// has one column per component; lanes whose control flow diverged ambiguously are NaN.
    pub fn call<R: Real>(
        &self,
        func: Handle<Function>,
        args: Vec<Val<R>>,
        n: usize,
    ) -> Res<Val<R>> {
        let mask = vec![true; n];
        self.call_masked(func, args.into_iter().map(Rc::new).collect(), &mask, None)
    }

    /// `call` for a function that takes textures and samplers: their arguments are `Val::Cube(k)`
    /// (sampling `resources.cubes[k]`), `Val::Plane(k)` (`resources.planes[k]`) and
    /// `Val::Sampler(Filter::Trilinear)`.
    pub fn call_with<R: Real>(
        &self,
        func: Handle<Function>,
        args: Vec<Val<R>>,
        n: usize,
        resources: &Resources,
    ) -> Res<Val<R>> {
        let mask = vec![true; n];
        self.call_masked(
            func,
            args.into_iter().map(Rc::new).collect(),
            &mask,
            Some(resources),
        )
    }

    fn call_masked<R: Real>(
        &self,
        func: Handle<Function>,
        args: Vec<Rc<Val<R>>>,
        mask: &[bool],
        res: Option<&Resources>,
    ) -> Res<Val<R>> {
        let f = &self.module.functions[func];
        let n = mask.len();
        let mut fr = Frame {
            res,
            exprs: vec![None; f.expressions.len()],
            locals: Vec::with_capacity(f.local_variables.len()),
            args,
            ret: None,
            returned: vec![false; n],
            brk: vec![false; n],
            cont: vec![false; n],
            indet: vec![false; n],
            pending: None,
            pending_mask: vec![false; n],
            bounds_own_chain: reassociation_heads(f),
        };
        for (_, lv) in f.local_variables.iter() {
            // Local initializers are constant expressions in the function's arena.
            let v = match lv.init {
                Some(init) => (*self.eval(f, &mut fr, init, n)?).clone(),
                None => self.zero_of(lv.ty, n, None)?,
            };
            fr.locals.push(v);
        }
        if let Some(res) = &f.result {
            fr.ret = Some(self.zero_of(res.ty, n, None)?);
        }
        self.exec_block(f, &mut fr, &f.body, mask)?;
        let mut ret = fr.ret.take().unwrap_or(Val::F(vec![]));
        if let Some(p) = &fr.pending {
            ret.hull_with(p, &fr.pending_mask);
        }
        ret.set_nan(&fr.indet);
        Ok(ret)
    }

    fn zero_of<R: Real>(&self, ty: Handle<naga::Type>, n: usize, span: Option<u32>) -> Res<Val<R>> {
        let (comps, kind, width) = match &self.module.types[ty].inner {
            TypeInner::Scalar(s) => (1, s.kind, s.width),
            TypeInner::Vector { size, scalar } => (*size as usize, scalar.kind, scalar.width),
            other => return unsupported(format!("values of type {other:?}"), span),
        };
        Ok(match kind {
            ScalarKind::Float if width == 4 => Val::F(vec![vec![R::zero(); n]; comps]),
            ScalarKind::Sint => Val::I(vec![vec![0; n]; comps], true),
            ScalarKind::Uint => Val::I(vec![vec![0; n]; comps], false),
            ScalarKind::Bool => Val::B(vec![vec![Tri::False; n]; comps]),
            _ => return unsupported(format!("scalars of kind {kind:?} width {width}"), span),
        })
    }

    fn span_of(f: &Function, h: Handle<naga::Expression>) -> Option<u32> {
        let s = f.expressions.get_span(h);
        if s.is_defined() {
            Some(s.to_range().map(|r| r.start as u32).unwrap_or(0))
        } else {
            None
        }
    }

    // ------------------------------------------------------------ statements

    fn live<R>(fr: &Frame<R>, mask: &[bool]) -> Vec<bool> {
        let n = mask.len();
        let (r, b, c) = (&fr.returned[..n], &fr.brk[..n], &fr.cont[..n]);
        (0..n).map(|i| mask[i] & !(r[i] | b[i] | c[i])).collect()
    }

    fn exec_block<R: Real>(
        &self,
        f: &Function,
        fr: &mut Frame<R>,
        block: &Block,
        mask: &[bool],
    ) -> Res<()> {
        // Only control flow changes which lanes are live: the mask is recomputed after it.
        let mut live = Self::live(fr, mask);
        let mut stale = false;
        for (stmt, span) in block.span_iter() {
            let offset = span.to_range().map(|r| r.start as u32);
            if stale {
                live = Self::live(fr, mask);
            }
            if !live.iter().any(|&b| b) {
                return Ok(());
            }
            stale = !matches!(stmt, S::Emit(_) | S::Store { .. } | S::Call { .. });
            let n = mask.len();
            match stmt {
                S::Emit(range) => {
                    for h in range.clone() {
                        if R::REASSOCIATES && !fr.bounds_own_chain[h.index()] {
                            // an inner operation of a chain whose head bounds it: evaluated only
                            // if the head falls back to its source order (a chain over values
                            // that are not floats), and then from this emit's operands, not from
                            // a loop's earlier pass
                            fr.exprs[h.index()] = None;
                            continue;
                        }
                        let v = self.eval_uncached(f, fr, h, n)?;
                        fr.exprs[h.index()] = Some(v);
                    }
                }
                S::Block(b) => self.exec_block(f, fr, b, &live)?,
                S::If {
                    condition,
                    accept,
                    reject,
                } => {
                    let c = self.eval(f, fr, *condition, n)?;
                    let Val::B(c) = &*c else {
                        return unsupported("a non-boolean if condition", offset);
                    };
                    let c = &c[0];
                    let t: Vec<bool> = live.iter().zip(c).map(|(&l, &c)| l && c.may()).collect();
                    let e: Vec<bool> = live
                        .iter()
                        .zip(c)
                        .map(|(&l, &c)| l && c != Tri::True)
                        .collect();
                    let both: Vec<bool> = live
                        .iter()
                        .zip(c)
                        .map(|(&l, &c)| l && c == Tri::Both)
                        .collect();
                    if !both.iter().any(|&b| b) {
                        self.exec_block(f, fr, accept, &t)?;
                        self.exec_block(f, fr, reject, &e)?;
                    } else {
                        self.exec_both(f, fr, accept, reject, &t, &e, &both)?;
                    }
                }
                S::Loop {
                    body,
                    continuing,
                    break_if,
                } => {
                    let saved_brk = std::mem::replace(&mut fr.brk, vec![false; n]);
                    let saved_cont = std::mem::replace(&mut fr.cont, vec![false; n]);
                    let mut iterations = 0;
                    loop {
                        let live_now = Self::live(fr, &live);
                        if !live_now.iter().any(|&b| b) {
                            break;
                        }
                        self.exec_block(f, fr, body, &live_now)?;
                        fr.cont = vec![false; n];
                        let live_now = Self::live(fr, &live);
                        self.exec_block(f, fr, continuing, &live_now)?;
                        if let Some(bi) = break_if {
                            let c = self.eval(f, fr, *bi, n)?;
                            let Val::B(c) = &*c else {
                                return unsupported("a non-boolean break-if", offset);
                            };
                            for i in 0..n {
                                if live_now[i] {
                                    match c[0][i] {
                                        Tri::True => fr.brk[i] = true,
                                        Tri::Both => {
                                            fr.brk[i] = true;
                                            fr.indet[i] = true;
                                        }
                                        Tri::False => {}
                                    }
                                }
                            }
                        }
                        iterations += 1;
                        if iterations > MAX_LOOP_ITERATIONS {
                            return unsupported(
                                format!("a loop that ran past {MAX_LOOP_ITERATIONS} iterations"),
                                offset,
                            );
                        }
                    }
                    fr.brk = saved_brk;
                    fr.cont = saved_cont;
                }
                S::Break => {
                    for i in 0..n {
                        if live[i] {
                            fr.brk[i] = true;
                        }
                    }
                }
                S::Continue => {
                    for i in 0..n {
                        if live[i] {
                            fr.cont[i] = true;
                        }
                    }
                }
                S::Return { value } => {
                    if let Some(v) = value {
                        let v = self.eval(f, fr, *v, n)?;
                        if let Some(r) = fr.ret.as_mut() {
                            r.blend(&v, &live);
                        }
                    }
                    for i in 0..n {
                        if live[i] {
                            fr.returned[i] = true;
                        }
                    }
                }
                S::Store { pointer, value } => {
                    let p = self.eval(f, fr, *pointer, n)?;
                    let Val::Ptr(local, comp) = &*p else {
                        return unsupported(
                            "a store through a pointer that is not a local",
                            offset,
                        );
                    };
                    let v = self.eval(f, fr, *value, n)?;
                    let (local, comp) = (*local, *comp);
                    match comp {
                        None => fr.locals[local].blend(&v, &live),
                        Some(c) => {
                            let mut whole = fr.locals[local].clone();
                            let mut part = whole.component(c);
                            part.blend(&v, &live);
                            set_component(&mut whole, c, part);
                            fr.locals[local] = whole;
                        }
                    }
                }
                S::Call {
                    function,
                    arguments,
                    result,
                } => {
                    let mut args = Vec::with_capacity(arguments.len());
                    for a in arguments {
                        args.push(self.eval(f, fr, *a, n)?);
                    }
                    let r = self.call_masked(*function, args, &live, fr.res)?;
                    if let Some(h) = result {
                        fr.exprs[h.index()] = Some(Rc::new(r));
                    }
                }
                S::Kill => return unsupported("discard", offset),
                S::Switch { .. } => return unsupported("switch", offset),
                other => return unsupported(format!("the statement {}", stmt_name(other)), offset),
            }
        }
        Ok(())
    }

    /// Both branches of an `if` for lanes whose condition is ambiguous: run each from the same
    /// state and join them by the hull.
    #[allow(clippy::too_many_arguments)]
    fn exec_both<R: Real>(
        &self,
        f: &Function,
        fr: &mut Frame<R>,
        accept: &Block,
        reject: &Block,
        t: &[bool],
        e: &[bool],
        both: &[bool],
    ) -> Res<()> {
        let saved = (
            fr.locals.clone(),
            fr.ret.clone(),
            fr.returned.clone(),
            fr.brk.clone(),
            fr.cont.clone(),
        );
        self.exec_block(f, fr, accept, t)?;
        let a = (
            std::mem::replace(&mut fr.locals, saved.0),
            std::mem::replace(&mut fr.ret, saved.1),
            std::mem::replace(&mut fr.returned, saved.2),
            std::mem::replace(&mut fr.brk, saved.3),
            std::mem::replace(&mut fr.cont, saved.4),
        );
        self.exec_block(f, fr, reject, e)?;
        let n = t.len();
        // Per lane: take the accept branch's state, hull both, or keep the reject branch's.
        let mut take_a: Vec<bool> = (0..n).map(|i| t[i] && !both[i]).collect();
        let mut hull = vec![false; n];
        let (mut pend_a, mut pend_b) = (vec![false; n], vec![false; n]);
        for i in 0..n {
            if !both[i] {
                continue;
            }
            match (a.2[i], fr.returned[i]) {
                (true, true) => hull[i] = true,
                (false, false) => {
                    if fr.brk[i] != a.3[i] || fr.cont[i] != a.4[i] {
                        // One side leaves the loop and the other does not: no single bound.
                        fr.indet[i] = true;
                        fr.returned[i] = true;
                    } else {
                        hull[i] = true;
                    }
                }
                // accept returned, reject goes on: remember the accept's return value
                (true, false) => pend_a[i] = true,
                // reject returned, accept goes on: remember the reject's, continue as accept
                (false, true) => {
                    pend_b[i] = true;
                    take_a[i] = true;
                }
            }
        }
        if let (Some(ra), Some(rb)) = (a.1.as_ref(), fr.ret.as_ref()) {
            let pending = fr.pending.get_or_insert_with(|| ra.clone());
            for (mask, src) in [(&pend_a, ra), (&pend_b, rb)] {
                let fresh: Vec<bool> = (0..n).map(|i| mask[i] && !fr.pending_mask[i]).collect();
                let again: Vec<bool> = (0..n).map(|i| mask[i] && fr.pending_mask[i]).collect();
                pending.blend(src, &fresh);
                pending.hull_with(src, &again);
            }
            for i in 0..n {
                fr.pending_mask[i] |= pend_a[i] || pend_b[i];
            }
        }
        for (dst, src) in fr.locals.iter_mut().zip(&a.0) {
            dst.blend(src, &take_a);
            dst.hull_with(src, &hull);
        }
        if let (Some(dst), Some(src)) = (fr.ret.as_mut(), a.1.as_ref()) {
            dst.blend(src, &take_a);
            dst.hull_with(src, &hull);
        }
        for i in 0..n {
            if take_a[i] {
                fr.returned[i] = a.2[i];
                fr.brk[i] = a.3[i];
                fr.cont[i] = a.4[i];
            }
        }
        // integer locals that differ between hulled branches have no single value
        for (dst, src) in fr.locals.iter().zip(&a.0) {
            if let (Val::I(d, _), Val::I(s, _)) = (dst, src) {
                for (dc, sc) in d.iter().zip(s) {
                    for i in 0..n {
                        if hull[i] && dc[i] != sc[i] {
                            fr.indet[i] = true;
                        }
                    }
                }
            }
        }
        Ok(())
    }

    // ------------------------------------------------------------ expressions

    fn eval<R: Real>(
        &self,
        f: &Function,
        fr: &mut Frame<R>,
        h: Handle<naga::Expression>,
        n: usize,
    ) -> Res<Rc<Val<R>>> {
        if let Some(v) = &fr.exprs[h.index()] {
            return Ok(v.clone());
        }
        let v = self.eval_uncached(f, fr, h, n)?;
        fr.exprs[h.index()] = Some(v.clone());
        Ok(v)
    }

    fn eval_uncached<R: Real>(
        &self,
        f: &Function,
        fr: &mut Frame<R>,
        h: Handle<naga::Expression>,
        n: usize,
    ) -> Res<Rc<Val<R>>> {
        let span = Self::span_of(f, h);
        if let E::Literal(_) | E::Constant(_) = &f.expressions[h] {
            let key = (f as *const Function as usize, h.index(), n);
            if let Some(v) = self.constants.borrow().get(&key) {
                if let Ok(v) = v.clone().downcast::<Val<R>>() {
                    return Ok(v);
                }
            }
            let v = Rc::new(match &f.expressions[h] {
                E::Literal(l) => const_to_val(literal(l, span)?, n),
                E::Constant(c) => {
                    let init = self.module.constants[*c].init;
                    const_to_val(self.eval_const(init, span)?, n)
                }
                _ => unreachable!(),
            });
            self.constants.borrow_mut().insert(key, v.clone());
            return Ok(v);
        }
        let v: Val<R> = match &f.expressions[h] {
            E::ZeroValue(ty) => self.zero_of(*ty, n, span)?,
            E::FunctionArgument(i) => return Ok(fr.args[*i as usize].clone()),
            E::LocalVariable(l) => Val::Ptr(l.index(), None),
            E::Load { pointer } => {
                let p = self.eval(f, fr, *pointer, n)?;
                match &*p {
                    Val::Ptr(l, None) => fr.locals[*l].clone(),
                    Val::Ptr(l, Some(c)) => fr.locals[*l].component(*c),
                    _ => return unsupported("a load through a non-local pointer", span),
                }
            }
            E::Compose { components, .. } => {
                let mut out: Option<Val<R>> = None;
                for c in components {
                    let v = self.eval(f, fr, *c, n)?;
                    out = Some(match out {
                        None => (*v).clone(),
                        Some(o) => concat(o, &v, span)?,
                    });
                }
                out.unwrap()
            }
            E::Splat { size, value } => {
                let v = self.eval(f, fr, *value, n)?;
                let k = *size as usize;
                match &*v {
                    Val::F(c) => Val::F(vec![c[0].clone(); k]),
                    Val::I(c, s) => Val::I(vec![c[0].clone(); k], *s),
                    Val::B(c) => Val::B(vec![c[0].clone(); k]),
                    _ => return unsupported("splat of a pointer or resource", span),
                }
            }
            E::Swizzle {
                size,
                vector,
                pattern,
            } => {
                let v = self.eval(f, fr, *vector, n)?;
                let idx: Vec<usize> = pattern[..*size as usize]
                    .iter()
                    .map(|c| *c as usize)
                    .collect();
                match &*v {
                    Val::F(c) => Val::F(idx.iter().map(|&i| c[i].clone()).collect()),
                    Val::I(c, s) => Val::I(idx.iter().map(|&i| c[i].clone()).collect(), *s),
                    Val::B(c) => Val::B(idx.iter().map(|&i| c[i].clone()).collect()),
                    _ => return unsupported("swizzle of a pointer or resource", span),
                }
            }
            E::AccessIndex { base, index } => {
                let v = self.eval(f, fr, *base, n)?;
                let i = *index as usize;
                match &*v {
                    Val::Ptr(l, None) => Val::Ptr(*l, Some(i)),
                    Val::Ptr(_, Some(_)) => return unsupported("nested access", span),
                    other => other.component(i),
                }
            }
            E::Access { base, index } => {
                let v = self.eval(f, fr, *base, n)?;
                let ix = self.eval(f, fr, *index, n)?;
                let Val::I(ix, _) = &*ix else {
                    return unsupported("a non-integer index", span);
                };
                match &*v {
                    Val::F(c) => {
                        let k = c.len() as i64;
                        Val::F(vec![(0..n)
                            .map(|lane| c[ix[0][lane].clamp(0, k - 1) as usize][lane])
                            .collect()])
                    }
                    _ => return unsupported("a dynamic index into this value", span),
                }
            }
            E::Unary { op, expr } => {
                let v = self.eval(f, fr, *expr, n)?;
                match (op, &*v) {
                    (Uo::Negate, Val::F(c)) => Val::F(each(c, lanes::neg)),
                    (Uo::Negate, Val::I(c, s)) => {
                        let s = *s;
                        Val::I(
                            c.iter()
                                .map(|col| col.iter().map(|&x| wrap(-x, s)).collect())
                                .collect(),
                            s,
                        )
                    }
                    (Uo::LogicalNot, Val::B(c)) => Val::B(
                        c.iter()
                            .map(|col| col.iter().map(|x| x.negate()).collect())
                            .collect(),
                    ),
                    (Uo::BitwiseNot, Val::I(c, s)) => {
                        let s = *s;
                        Val::I(
                            c.iter()
                                .map(|col| col.iter().map(|&x| wrap(!x, s)).collect())
                                .collect(),
                            s,
                        )
                    }
                    _ => return unsupported(format!("the unary operator {op:?} here"), span),
                }
            }
            E::Binary { op, left, right } => {
                if let Some(bound) = self.chain_bound(f, fr, h, n)? {
                    // the bound holds the source order too: the chain's inner operations are
                    // not evaluated
                    Val::F(bound)
                } else {
                    let a = self.eval(f, fr, *left, n)?;
                    let b = self.eval(f, fr, *right, n)?;
                    binary(*op, &a, &b, span)?
                }
            }
            E::Select {
                condition,
                accept,
                reject,
            } => {
                let c = self.eval(f, fr, *condition, n)?;
                let a = self.eval(f, fr, *accept, n)?;
                let b = self.eval(f, fr, *reject, n)?;
                let Val::B(c) = &*c else {
                    return unsupported("a non-boolean select condition", span);
                };
                match (&*a, &*b) {
                    (Val::F(a), Val::F(b)) => Val::F(each3(c, a, b, lanes::select)),
                    (Val::I(a, s), Val::I(b, _)) => {
                        let mut out = a.clone();
                        for (k, col) in out.iter_mut().enumerate() {
                            let cc = &c[if c.len() == 1 { 0 } else { k }];
                            for i in 0..n {
                                match cc[i] {
                                    Tri::True => {}
                                    Tri::False => col[i] = b[k][i],
                                    Tri::Both => {
                                        if col[i] != b[k][i] {
                                            return unsupported(
                                                "an integer select whose condition is ambiguous",
                                                span,
                                            );
                                        }
                                    }
                                }
                            }
                        }
                        Val::I(out, *s)
                    }
                    (Val::B(a), Val::B(b)) => Val::B(
                        a.iter()
                            .zip(b)
                            .enumerate()
                            .map(|(k, (ac, bc))| {
                                let cc = &c[if c.len() == 1 { 0 } else { k }];
                                (0..n)
                                    .map(|i| match cc[i] {
                                        Tri::True => ac[i],
                                        Tri::False => bc[i],
                                        Tri::Both if ac[i] == bc[i] => ac[i],
                                        Tri::Both => Tri::Both,
                                    })
                                    .collect()
                            })
                            .collect(),
                    ),
                    _ => return unsupported("select over these operands", span),
                }
            }
            E::Relational { fun, argument } => {
                let v = self.eval(f, fr, *argument, n)?;
                let Val::B(c) = &*v else {
                    return unsupported(format!("{fun:?} on non-booleans"), span);
                };
                let fold = |all: bool| -> Vec<Tri> {
                    (0..n)
                        .map(|i| {
                            let mut acc = Tri::from_bool(all);
                            for col in c {
                                acc = if all { acc.and(col[i]) } else { acc.or(col[i]) };
                            }
                            acc
                        })
                        .collect()
                };
                match fun {
                    naga::RelationalFunction::All => Val::B(vec![fold(true)]),
                    naga::RelationalFunction::Any => Val::B(vec![fold(false)]),
                    other => {
                        return unsupported(format!("the relational function {other:?}"), span)
                    }
                }
            }
            E::Math {
                fun,
                arg,
                arg1,
                arg2,
                ..
            } => {
                let a = self.eval(f, fr, *arg, n)?;
                let b = match arg1 {
                    Some(h) => Some(self.eval(f, fr, *h, n)?),
                    None => None,
                };
                let c = match arg2 {
                    Some(h) => Some(self.eval(f, fr, *h, n)?),
                    None => None,
                };
                // dot(x, x) of one value: a sum of squares, never below 0
                if *fun == Mf::Dot && *arg1 == Some(*arg) {
                    let Val::F(cols) = &*a else {
                        return unsupported("an integer dot product", span);
                    };
                    Val::F(vec![lanes_sum_of_squares(cols, span)?])
                } else {
                    math(*fun, &a, b.as_deref(), c.as_deref(), span)?
                }
            }
            E::As {
                expr,
                kind,
                convert,
            } => {
                let v = self.eval(f, fr, *expr, n)?;
                if convert.is_none() {
                    return unsupported("bitcast", span);
                }
                cast(&v, *kind, span)?
            }
            E::ImageSample {
                image,
                sampler,
                gather,
                coordinate,
                array_index,
                offset,
                level,
                depth_ref,
                clamp_to_edge,
            } => {
                let lod = match level {
                    naga::SampleLevel::Exact(l) => Some(*l),
                    naga::SampleLevel::Zero => None,
                    other => {
                        return unsupported(
                            format!(
                                "texture sampling with level {} (only textureSampleLevel)",
                                format!("{other:?}")
                                    .split([' ', '(', '{'])
                                    .next()
                                    .unwrap_or("?")
                            ),
                            span,
                        )
                    }
                };
                if gather.is_some()
                    || array_index.is_some()
                    || offset.is_some()
                    || depth_ref.is_some()
                    || *clamp_to_edge
                {
                    return unsupported(
                        "texture gathers, arrays, offsets, depth comparisons or clamp-to-edge \
                         sampling",
                        span,
                    );
                }
                let texture = self.texture_of(f, fr, *image, n, span)?;
                let s = self.eval(f, fr, *sampler, n)?;
                if !matches!(&*s, Val::Sampler(Filter::Trilinear)) {
                    return unsupported("sampling with a sampler that is not an argument", span);
                }
                let d = self.eval(f, fr, *coordinate, n)?;
                let Val::F(d) = &*d else {
                    return unsupported("a non-float texture coordinate", span);
                };
                let lod = match lod {
                    Some(l) => match &*self.eval(f, fr, l, n)? {
                        Val::F(c) => c[0].clone(),
                        Val::I(c, _) => c[0].iter().map(|&x| R::c(x as f64)).collect(),
                        _ => return unsupported("a level of detail of this kind", span),
                    },
                    None => vec![R::zero(); n],
                };
                let precision = fr.res.map(|r| r.filter_precision).unwrap_or((0, 0));
                Val::F(match texture {
                    Texture::Cube(cube) => sample_cube(cube, d, &lod, precision),
                    // one level: every lod reads level 0 (Vulkan clamps it to the chain)
                    Texture::Plane(t) => sample_plane(t, d, precision),
                })
            }
            E::ImageQuery { image, query } => {
                let texture = self.texture_of(f, fr, *image, n, span)?;
                // A table's (width, height) and its one level; a cube's chain.
                let levels: Vec<(i64, i64)> = match texture {
                    Texture::Cube(c) => c
                        .levels
                        .iter()
                        .map(|l| (l.width as i64, l.width as i64))
                        .collect(),
                    Texture::Plane(t) => vec![(t.width as i64, t.height as i64)],
                };
                match query {
                    naga::ImageQuery::Size { level } => {
                        let sizes: Vec<(i64, i64)> = match level {
                            None => vec![levels[0]; n],
                            Some(l) => {
                                let Val::I(l, _) = &*self.eval(f, fr, *l, n)? else {
                                    return unsupported("a non-integer texture level", span);
                                };
                                let mut v = Vec::with_capacity(n);
                                for &k in &l[0] {
                                    // WGSL: a level outside the chain gives an indeterminate
                                    // value, which an integer cannot carry.
                                    if !(0..levels.len() as i64).contains(&k) {
                                        return unsupported(
                                            "textureDimensions of a level outside the chain",
                                            span,
                                        );
                                    }
                                    v.push(levels[k as usize]);
                                }
                                v
                            }
                        };
                        let (widths, heights) = sizes.into_iter().unzip();
                        Val::I(vec![widths, heights], false)
                    }
                    naga::ImageQuery::NumLevels => {
                        Val::I(vec![vec![levels.len() as i64; n]], false)
                    }
                    other => return unsupported(format!("the image query {other:?}"), span),
                }
            }
            E::CallResult(_) => return unsupported("a call result used before its call", span),
            other => return unsupported(format!("the expression {}", expr_name(other)), span),
        };
        Ok(Rc::new(v))
    }

    /// The texture a texture expression names.
    fn texture_of<'r, R: Real>(
        &self,
        f: &Function,
        fr: &mut Frame<'r, R>,
        image: Handle<naga::Expression>,
        n: usize,
        span: Option<u32>,
    ) -> Res<Texture<'r>> {
        let v = self.eval(f, fr, image, n)?;
        let bound = match &*v {
            Val::Cube(k) => fr
                .res
                .and_then(|r| r.cubes.get(*k).copied())
                .map(Texture::Cube),
            Val::Plane(k) => fr
                .res
                .and_then(|r| r.planes.get(*k).copied())
                .map(Texture::Plane),
            _ => {
                return unsupported(
                    "a texture that is not a texture_cube<f32> or texture_2d<f32> argument",
                    span,
                )
            }
        };
        match bound {
            Some(t) => Ok(t),
            None => unsupported(
                "a texture argument with nothing bound to it (interpret_with / call_with take \
                 the resources)",
                span,
            ),
        }
    }

    /// WGSL lets an implementation reassociate chains of + and − and of × and ÷ (§"Reassociation
    /// and Fusion"): where `h` heads such a chain of three or more leaves, the scalar's bound for
    /// any order, the source order's among them. `None` where `h` heads no chain, or the scalar
    /// bounds none.
    fn chain_bound<R: Real>(
        &self,
        f: &Function,
        fr: &mut Frame<R>,
        h: Handle<naga::Expression>,
        n: usize,
    ) -> Res<Option<Vec<Vec<R>>>> {
        if !R::REASSOCIATES || !fr.bounds_own_chain[h.index()] {
            return Ok(None);
        }
        let Some(sum) = chain_kind(&f.expressions[h]) else {
            return Ok(None);
        };
        let mut leaves = Vec::new();
        chain_leaves(f, h, false, sum, &mut leaves, &mut Vec::new());
        if leaves.len() < 3 {
            return Ok(None);
        }
        let mut held = Vec::with_capacity(leaves.len());
        for (l, _) in &leaves {
            let v = self.eval(f, fr, *l, n)?;
            if !matches!(&*v, Val::F(_)) {
                return Ok(None);
            }
            held.push(v);
        }
        let vals: Vec<&Vec<Vec<R>>> = held
            .iter()
            .map(|v| match &**v {
                Val::F(c) => c,
                _ => unreachable!(),
            })
            .collect();
        let flags: Vec<bool> = leaves.iter().map(|l| l.1).collect();
        // a scalar leaf of a vector chain stands for every component
        let width = vals.iter().map(|v| v.len()).max().unwrap_or(1);
        let mut out = Vec::with_capacity(width);
        for k in 0..width {
            let leaf_cols: Vec<&[R]> = vals.iter().map(|v| col(v, k).as_slice()).collect();
            let any = if sum {
                R::reassociated_sum(&leaf_cols, &flags)
            } else {
                R::reassociated_product(&leaf_cols, &flags)
            };
            let Some(bound) = any else {
                return Ok(None);
            };
            out.push(bound);
        }
        Ok(Some(out))
    }

    fn eval_const(&self, h: Handle<naga::Expression>, span: Option<u32>) -> Res<ConstVal> {
        let ge = &self.module.global_expressions;
        Ok(match &ge[h] {
            E::Literal(l) => literal(l, span)?,
            E::Constant(c) => self.eval_const(self.module.constants[*c].init, span)?,
            E::Compose { components, .. } => {
                let mut out: Option<ConstVal> = None;
                for c in components {
                    let v = self.eval_const(*c, span)?;
                    out = Some(match (out, v) {
                        (None, v) => v,
                        (Some(ConstVal::F(mut a)), ConstVal::F(b)) => {
                            a.extend(b);
                            ConstVal::F(a)
                        }
                        (Some(ConstVal::I(mut a, s)), ConstVal::I(b, _)) => {
                            a.extend(b);
                            ConstVal::I(a, s)
                        }
                        (Some(ConstVal::B(mut a)), ConstVal::B(b)) => {
                            a.extend(b);
                            ConstVal::B(a)
                        }
                        _ => return unsupported("a mixed constant composite", span),
                    });
                }
                out.unwrap()
            }
            E::Splat { size, value } => match self.eval_const(*value, span)? {
                ConstVal::F(v) => ConstVal::F(vec![v[0]; *size as usize]),
                ConstVal::I(v, s) => ConstVal::I(vec![v[0]; *size as usize], s),
                ConstVal::B(v) => ConstVal::B(vec![v[0]; *size as usize]),
            },
            E::ZeroValue(ty) => match &self.module.types[*ty].inner {
                TypeInner::Scalar(s) => zero_const(s.kind, 1),
                TypeInner::Vector { size, scalar } => zero_const(scalar.kind, *size as usize),
                other => return unsupported(format!("a zero constant of type {other:?}"), span),
            },
            other => {
                return unsupported(
                    format!("the constant expression {}", expr_name(other)),
                    span,
                )
            }
        })
    }
}

/// Most leaves a reassociation chain is followed to; deeper sub-chains count as one leaf.
const MAX_CHAIN: usize = 16;

/// The leaves of the +/− chain (or ×/÷ chain) headed by `h`, with their sign (or inversion);
/// `inner` gets the chain's operations below `h`.
fn chain_leaves(
    f: &Function,
    h: Handle<naga::Expression>,
    flip: bool,
    sum: bool,
    out: &mut Vec<(Handle<naga::Expression>, bool)>,
    inner: &mut Vec<Handle<naga::Expression>>,
) {
    let e = &f.expressions[h];
    let room = out.len() + 2 <= MAX_CHAIN;
    let (left, right, flip_right) = match *e {
        E::Binary { op, left, right } if room && chain_kind(e) == Some(sum) => {
            (left, right, flip ^ matches!(op, Bo::Subtract | Bo::Divide))
        }
        _ => return out.push((h, flip)),
    };
    for (x, flip) in [(left, flip), (right, flip_right)] {
        if chain_kind(&f.expressions[x]) == Some(sum) {
            inner.push(x);
        }
        chain_leaves(f, x, flip, sum, out, inner);
    }
}

/// The chain an operation belongs to: `Some(true)` for + and −, `Some(false)` for × and ÷.
fn chain_kind(e: &E) -> Option<bool> {
    match *e {
        E::Binary { op, .. } => match op {
            Bo::Add | Bo::Subtract => Some(true),
            Bo::Multiply | Bo::Divide => Some(false),
            _ => None,
        },
        _ => None,
    }
}

/// Which operations bound their own reassociation. An operation inside a longer chain whose
/// only use is that chain needs no bound of its own: the chain's bound already holds every
/// order of all its leaves, the sub-chain's among them. A named expression (`let`) may have
/// other uses and keeps its bound; every other expression the WGSL front end builds has one
/// user. Users come after their operands in the arena, so a reverse sweep meets each chain's
/// head before its inner operations.
fn reassociation_heads(f: &Function) -> Vec<bool> {
    let mut own = vec![true; f.expressions.len()];
    let mut inner = Vec::new();
    for (h, e) in f.expressions.iter().rev() {
        if !own[h.index()] {
            continue;
        }
        if let Some(sum) = chain_kind(e) {
            inner.clear();
            chain_leaves(f, h, false, sum, &mut Vec::new(), &mut inner);
            for x in &inner {
                if !f.named_expressions.contains_key(x) {
                    own[x.index()] = false;
                }
            }
        }
    }
    own
}

fn zero_const(kind: ScalarKind, k: usize) -> ConstVal {
    match kind {
        ScalarKind::Sint => ConstVal::I(vec![0; k], true),
        ScalarKind::Uint => ConstVal::I(vec![0; k], false),
        ScalarKind::Bool => ConstVal::B(vec![false; k]),
        _ => ConstVal::F(vec![0.0; k]),
    }
}

fn literal(l: &Literal, span: Option<u32>) -> Res<ConstVal> {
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

fn const_to_val<R: Real>(c: ConstVal, n: usize) -> Val<R> {
    match c {
        ConstVal::F(v) => Val::F(v.iter().map(|&x| vec![R::wgsl_literal(x); n]).collect()),
        ConstVal::I(v, s) => Val::I(v.iter().map(|&x| vec![x; n]).collect(), s),
        ConstVal::B(v) => Val::B(v.iter().map(|&x| vec![Tri::from_bool(x); n]).collect()),
    }
}

fn concat<R: Real>(a: Val<R>, b: &Val<R>, span: Option<u32>) -> Res<Val<R>> {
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

fn set_component<R: Real>(whole: &mut Val<R>, c: usize, part: Val<R>) {
    match (whole, part) {
        (Val::F(w), Val::F(mut p)) => w[c] = p.remove(0),
        (Val::I(w, _), Val::I(mut p, _)) => w[c] = p.remove(0),
        (Val::B(w), Val::B(mut p)) => w[c] = p.remove(0),
        _ => {}
    }
}

fn wrap(x: i64, signed: bool) -> i64 {
    if signed {
        x as i32 as i64
    } else {
        x as u32 as i64
    }
}

fn map_cols<R: Real>(c: &[Vec<R>], f: impl Fn(R) -> R + Copy) -> Vec<Vec<R>> {
    c.iter().map(|col| lanes::map(col, f)).collect()
}

/// A column operation (`cpu_ref::lanes`) on every component.
fn each<T, U>(c: &[Vec<T>], op: impl Fn(&[T]) -> Vec<U>) -> Vec<Vec<U>> {
    c.iter().map(|col| op(col)).collect()
}

/// A column operation on every component of two values, either of them a scalar broadcast.
fn each2<T, U>(a: &[Vec<T>], b: &[Vec<T>], op: impl Fn(&[T], &[T]) -> Vec<U>) -> Vec<Vec<U>> {
    let k = a.len().max(b.len());
    (0..k).map(|i| op(col(a, i), col(b, i))).collect()
}

/// The same for three values.
fn each3<A, B, C, U>(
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
fn col<T>(c: &[Vec<T>], k: usize) -> &Vec<T> {
    &c[if c.len() == 1 { 0 } else { k }]
}

fn zip_cols<T: Copy, U>(a: &[Vec<T>], b: &[Vec<T>], f: impl Fn(T, T) -> U + Copy) -> Vec<Vec<U>> {
    each2(a, b, |x, y| lanes::zip(x, y, f))
}

fn zip3_cols<A: Copy, B: Copy, C: Copy, U>(
    a: &[Vec<A>],
    b: &[Vec<B>],
    c: &[Vec<C>],
    f: impl Fn(A, B, C) -> U + Copy,
) -> Vec<Vec<U>> {
    each3(a, b, c, |x, y, z| lanes::zip3(x, y, z, f))
}

fn binary<R: Real>(op: Bo, a: &Val<R>, b: &Val<R>, span: Option<u32>) -> Res<Val<R>> {
    Ok(match (a, b) {
        (Val::F(a), Val::F(b)) => match op {
            Bo::Add => Val::F(each2(a, b, lanes::add)),
            Bo::Subtract => Val::F(each2(a, b, lanes::sub)),
            Bo::Multiply => Val::F(each2(a, b, lanes::mul)),
            Bo::Divide => Val::F(each2(a, b, lanes::div)),
            Bo::Less => Val::B(each2(a, b, lanes::lt)),
            Bo::LessEqual => Val::B(each2(a, b, lanes::le)),
            Bo::Greater => Val::B(each2(a, b, lanes::gt)),
            Bo::GreaterEqual => Val::B(each2(a, b, lanes::ge)),
            Bo::Equal => Val::B(each2(a, b, lanes::eq)),
            Bo::NotEqual => Val::B(each2(a, b, lanes::ne)),
            _ => return unsupported(format!("the float operator {op:?}"), span),
        },
        (Val::I(a, s), Val::I(b, _)) => {
            let s = *s;
            let ar = |f: fn(i64, i64) -> i64| Val::I(zip_cols(a, b, |x, y| wrap(f(x, y), s)), s);
            match op {
                Bo::Add => ar(|x, y| x + y),
                Bo::Subtract => ar(|x, y| x - y),
                Bo::Multiply => ar(|x, y| x.wrapping_mul(y)),
                // WGSL: integer division by zero yields the dividend.
                Bo::Divide => ar(|x, y| if y == 0 { x } else { x / y }),
                Bo::Modulo => ar(|x, y| if y == 0 { 0 } else { x % y }),
                Bo::And => ar(|x, y| x & y),
                Bo::InclusiveOr => ar(|x, y| x | y),
                Bo::ExclusiveOr => ar(|x, y| x ^ y),
                Bo::ShiftLeft => ar(|x, y| x << (y & 31)),
                Bo::ShiftRight => ar(|x, y| x >> (y & 31)),
                Bo::Less => Val::B(zip_cols(a, b, |x, y| Tri::from_bool(x < y))),
                Bo::LessEqual => Val::B(zip_cols(a, b, |x, y| Tri::from_bool(x <= y))),
                Bo::Greater => Val::B(zip_cols(a, b, |x, y| Tri::from_bool(x > y))),
                Bo::GreaterEqual => Val::B(zip_cols(a, b, |x, y| Tri::from_bool(x >= y))),
                Bo::Equal => Val::B(zip_cols(a, b, |x, y| Tri::from_bool(x == y))),
                Bo::NotEqual => Val::B(zip_cols(a, b, |x, y| Tri::from_bool(x != y))),
                _ => return unsupported(format!("the integer operator {op:?}"), span),
            }
        }
        (Val::B(a), Val::B(b)) => match op {
            Bo::LogicalAnd | Bo::And => Val::B(zip_cols(a, b, |x, y| x.and(y))),
            Bo::LogicalOr | Bo::InclusiveOr => Val::B(zip_cols(a, b, |x, y| x.or(y))),
            Bo::Equal => Val::B(zip_cols(a, b, |x, y| x.xor(y).negate())),
            Bo::NotEqual | Bo::ExclusiveOr => Val::B(zip_cols(a, b, |x, y| x.xor(y))),
            _ => return unsupported(format!("the boolean operator {op:?}"), span),
        },
        _ => {
            return unsupported(
                format!("the operator {op:?} on mixed kinds (matrices?)"),
                span,
            )
        }
    })
}

fn floats<R>(v: &Val<R>, span: Option<u32>) -> Res<&Vec<Vec<R>>> {
    match v {
        Val::F(c) => Ok(c),
        _ => unsupported("a float built-in on a non-float value", span),
    }
}

/// Per lane: the dot product of two vectors of 2, 3 or 4 components.
fn lanes_dot<R: Real>(a: &[Vec<R>], b: &[Vec<R>], span: Option<u32>) -> Res<Vec<R>> {
    Ok(match (a, b) {
        ([x0, x1], [y0, y1]) => lanes::dot2(x0, x1, y0, y1),
        ([x0, x1, x2], [y0, y1, y2]) => lanes::dot3(x0, x1, x2, y0, y1, y2),
        ([x0, x1, x2, x3], [y0, y1, y2, y3]) => lanes::dot4(x0, x1, x2, x3, y0, y1, y2, y3),
        _ => return unsupported("a dot product of these operands", span),
    })
}

/// Per lane: the sum of the squares of a vector's 2, 3 or 4 components.
fn lanes_sum_of_squares<R: Real>(a: &[Vec<R>], span: Option<u32>) -> Res<Vec<R>> {
    Ok(match a {
        [x] => lanes::sum_of_squares1(x),
        [x0, x1] => lanes::sum_of_squares2(x0, x1),
        [x0, x1, x2] => lanes::sum_of_squares3(x0, x1, x2),
        [x0, x1, x2, x3] => lanes::sum_of_squares4(x0, x1, x2, x3),
        _ => return unsupported("the length of a value of this size", span),
    })
}

fn math<'v, R: Real>(
    fun: Mf,
    a: &'v Val<R>,
    b: Option<&'v Val<R>>,
    c: Option<&'v Val<R>>,
    span: Option<u32>,
) -> Res<Val<R>> {
    // Integer min/max/clamp/abs/reverseBits: exact.
    if let Val::I(ai, s) = a {
        let s = *s;
        let bi = match b {
            Some(Val::I(x, _)) => Some(x),
            _ => None,
        };
        let ci = match c {
            Some(Val::I(x, _)) => Some(x),
            _ => None,
        };
        return Ok(match (fun, bi, ci) {
            (Mf::Abs, _, _) => Val::I(
                ai.iter()
                    .map(|c| c.iter().map(|x| x.abs()).collect())
                    .collect(),
                s,
            ),
            // Values are kept as i64; a u32's bits reverse within its 32.
            (Mf::ReverseBits, _, _) if !s => Val::I(
                ai.iter()
                    .map(|c| {
                        c.iter()
                            .map(|&x| (x as u32).reverse_bits() as i64)
                            .collect()
                    })
                    .collect(),
                s,
            ),
            (Mf::Min, Some(b), _) => Val::I(zip_cols(ai, b, i64::min), s),
            (Mf::Max, Some(b), _) => Val::I(zip_cols(ai, b, i64::max), s),
            (Mf::Clamp, Some(b), Some(c)) => {
                let lo = zip_cols(ai, b, i64::max);
                Val::I(zip_cols(&lo, c, i64::min), s)
            }
            _ => return unsupported(format!("the integer built-in {fun:?}"), span),
        });
    }
    let a = floats(a, span)?;
    let b = match b {
        Some(v) => Some(floats(v, span)?),
        None => None,
    };
    let c = match c {
        Some(v) => Some(floats(v, span)?),
        None => None,
    };
    let un = |f: fn(R) -> R| Val::F(map_cols(a, f));
    let need = |x: Option<&'v Vec<Vec<R>>>| -> Res<&'v Vec<Vec<R>>> {
        x.map_or_else(
            || unsupported(format!("{fun:?} without its operands"), span),
            Ok,
        )
    };
    Ok(match fun {
        Mf::Abs => Val::F(each(a, lanes::abs)),
        Mf::Sqrt => Val::F(each(a, lanes::sqrt)),
        Mf::InverseSqrt => Val::F(each(a, lanes::inverse_sqrt)),
        Mf::Exp => un(R::exp),
        Mf::Exp2 => un(R::exp2),
        Mf::Log => un(R::ln),
        Mf::Log2 => un(R::log2),
        Mf::Sin => un(R::sin),
        Mf::Cos => un(R::cos),
        Mf::Tan => un(R::tan),
        Mf::Acos => un(R::acos),
        Mf::Asin => un(R::asin),
        Mf::Atan => un(R::atan),
        Mf::Floor => un(R::floor),
        Mf::Ceil => un(R::ceil),
        Mf::Round => un(R::round),
        Mf::Trunc => un(R::trunc),
        Mf::Fract => un(|x| x - x.floor()),
        Mf::Saturate => Val::F(each(a, lanes::saturate)),
        Mf::Sign => un(|x| {
            R::select(
                x.gt(R::zero()),
                R::one(),
                R::select(x.lt(R::zero()), -R::one(), R::zero()),
            )
        }),
        Mf::Radians => un(|x| x * R::wgsl_literal(std::f32::consts::PI / 180.0)),
        Mf::Degrees => un(|x| x * R::wgsl_literal(180.0 / std::f32::consts::PI)),
        Mf::Atan2 => Val::F(zip_cols(a, need(b)?, R::atan2)),
        Mf::Pow => Val::F(zip_cols(a, need(b)?, R::pow)),
        Mf::Min => Val::F(each2(a, need(b)?, lanes::min)),
        Mf::Max => Val::F(each2(a, need(b)?, lanes::max)),
        Mf::Step => Val::F(zip_cols(a, need(b)?, |edge, x| {
            R::select(x.ge(edge), R::one(), R::zero())
        })),
        Mf::Clamp => {
            let lo = each2(a, need(b)?, lanes::max);
            Val::F(each2(&lo, need(c)?, lanes::min))
        }
        Mf::Mix => Val::F(each3(a, need(b)?, need(c)?, lanes::mix)),
        Mf::Fma => {
            // WGSL's fma is inherited from e1 * e2 + e3.
            let p = each2(a, need(b)?, lanes::mul);
            Val::F(each2(&p, need(c)?, lanes::add))
        }
        Mf::SmoothStep => {
            // Inherited from t * t * (3 − 2t), t = clamp((x − low) / (high − low), 0, 1).
            Val::F(zip3_cols(a, need(b)?, need(c)?, |lo, hi, x| {
                let t = ((x - lo) / (hi - lo)).saturate();
                t * t * (R::c(3.0) - R::c(2.0) * t)
            }))
        }
        Mf::Dot => Val::F(vec![lanes_dot(a, need(b)?, span)?]),
        Mf::Length => Val::F(vec![lanes::sqrt(&lanes_sum_of_squares(a, span)?)]),
        Mf::Distance => {
            let d = each2(a, need(b)?, lanes::sub);
            Val::F(vec![lanes::sqrt(&lanes_sum_of_squares(&d, span)?)])
        }
        Mf::Normalize => {
            let len = lanes::sqrt(&lanes_sum_of_squares(a, span)?);
            Val::F(a.iter().map(|c| lanes::div(c, &len)).collect())
        }
        Mf::Cross => {
            let b = need(b)?;
            if a.len() != 3 || b.len() != 3 {
                return unsupported("a cross product of these operands", span);
            }
            let m = |i: usize, j: usize| lanes::cross_term(&a[i], &b[j], &a[j], &b[i]);
            Val::F(vec![m(1, 2), m(2, 0), m(0, 1)])
        }
        Mf::Reflect => {
            // e1 − 2 dot(e2, e1) e2
            let b = need(b)?;
            let d = vec![lanes_dot(b, a, span)?];
            Val::F(zip3_cols(a, b, &d, |e1, e2, d| e1 - R::c(2.0) * d * e2))
        }
        other => return unsupported(format!("the built-in {other:?}"), span),
    })
}

fn cast<R: Real>(v: &Val<R>, kind: ScalarKind, span: Option<u32>) -> Res<Val<R>> {
    Ok(match (v, kind) {
        (Val::F(c), ScalarKind::Float) => Val::F(c.clone()),
        (Val::I(c, _), ScalarKind::Float) => Val::F(
            c.iter()
                .map(|col| col.iter().map(|&x| R::c(x as f64)).collect())
                .collect(),
        ),
        (Val::I(c, _), ScalarKind::Sint) => Val::I(
            c.iter()
                .map(|col| col.iter().map(|&x| wrap(x, true)).collect())
                .collect(),
            true,
        ),
        (Val::I(c, _), ScalarKind::Uint) => Val::I(
            c.iter()
                .map(|col| col.iter().map(|&x| wrap(x, false)).collect())
                .collect(),
            false,
        ),
        (Val::B(c), ScalarKind::Float) => Val::F(
            c.iter()
                .map(|col| {
                    col.iter()
                        .map(|&t| R::select(t, R::one(), R::zero()))
                        .collect()
                })
                .collect(),
        ),
        (Val::F(c), ScalarKind::Sint | ScalarKind::Uint) => {
            let signed = kind == ScalarKind::Sint;
            let mut out = Vec::new();
            for col in c {
                let mut o = Vec::with_capacity(col.len());
                for &x in col {
                    let (l, h) = (x.lo().trunc(), x.hi().trunc());
                    if l != h {
                        return unsupported(
                            "a float-to-integer conversion of an ambiguous value",
                            span,
                        );
                    }
                    let (min, max) = if signed {
                        (i32::MIN as f64, i32::MAX as f64)
                    } else {
                        (0.0, u32::MAX as f64)
                    };
                    o.push(l.clamp(min, max) as i64);
                }
                out.push(o);
            }
            Val::I(out, signed)
        }
        (Val::B(c), ScalarKind::Sint | ScalarKind::Uint) => Val::I(
            c.iter()
                .map(|col| col.iter().map(|&t| (t == Tri::True) as i64).collect())
                .collect(),
            kind == ScalarKind::Sint,
        ),
        _ => return unsupported(format!("a conversion to {kind:?}"), span),
    })
}

fn expr_name(e: &naga::Expression) -> String {
    let s = format!("{e:?}");
    s.split([' ', '(', '{']).next().unwrap_or("?").to_string()
}

fn stmt_name(s: &naga::Statement) -> String {
    let t = format!("{s:?}");
    t.split([' ', '(', '{']).next().unwrap_or("?").to_string()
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

// ------------------------------------------------------------ cube textures

/// Cells a texel-coordinate rectangle is followed through one by one; beyond, the range of every
/// texel it reaches bounds it (the lookup is a convex combination of texels).
const MAX_CELLS: i64 = 64;

/// How a scalar reads a fetch: a point lookup (f64, f32), the exact mathematics of the filter
/// over a box of arguments (Interval), or everything a device of the given filtering precision
/// may return for a box (Envelope).
#[derive(Clone, Copy)]
enum FetchModel {
    Point,
    Boxed {
        /// Absolute error of the device's face coordinates s, t ∈ [0, 1].
        st: f64,
        /// The grid (divisions per texel, 2^subTexelPrecisionBits) texel coordinates snap to;
        /// 0 for none.
        sub_texel: f64,
        /// The grid (2^mipmapPrecisionBits) the blend between levels snaps to; 0 for none.
        mip: f64,
        /// Error of the blend's own arithmetic, relative to the largest texel read.
        arithmetic: f64,
        /// Whether subnormal direction components may be flushed to zero (f32 devices may).
        ftz: bool,
    },
}

fn fetch_model<R: Real>(precision: (u32, u32)) -> FetchModel {
    match R::NAME {
        "f64" | "f32" => FetchModel::Point,
        // f64 arithmetic of the projection below: a few f64 ULPs.
        "interval" => FetchModel::Boxed {
            st: 1e-15,
            sub_texel: 0.0,
            mip: 0.0,
            arithmetic: 1e-15,
            ftz: false,
        },
        _ => FetchModel::Boxed {
            // The device projects the (exact f32) direction itself: sc / ma (a division or a
            // reciprocal and a product, each a few f32 ULPs of a value ≤ 1), then · 0.5 + 0.5.
            // 2⁻¹⁸ is 32 ULPs of 1: generous, and still only w · 2⁻¹⁸ texels (6e-5 at w = 16,
            // below the weights' own 2⁻⁸).
            st: 2f64.powi(-18),
            sub_texel: 2f64.powi(precision.0 as i32),
            mip: 2f64.powi(precision.1 as i32),
            // The weighted sum of four (eight) f32 texels in f32: a few roundings of values no
            // larger than the largest texel.
            arithmetic: 8.0 * f32::EPSILON as f64,
            ftz: true,
        },
    }
}

/// `textureSampleLevel(t, s, d, lod)` on a cube with the trilinear sampler, per lane: four
/// columns (rgb, and alpha 1 as uploaded).
///
/// f64 and f32 take each lane's point: exactly `Cubemap::sample_level(d, lod)`; a zero (or
/// non-finite) direction, which selects no face, is NaN.
///
/// Envelope and Interval take each lane's box of directions D = X × Y × Z and interval of lods
/// Λ, and return an interval containing `sample_level(d', λ')` for every d' ∈ D and λ' ∈ Λ, where
/// (for Envelope) d' and λ' also range over the device's own errors. The derivation:
///
/// 1. Faces. A device picks a face by comparing the magnitudes of the f32 direction it was
///    given: face +x only where x ≥ |y| and x ≥ |z| (ties may go to either face, so both are
///    kept), and so on. Face F is possible for D where its signed major component M can reach
///    max(min|other₁|, min|other₂|); there ma ∈ [max(M.lo, min|o₁|, min|o₂|), M.hi]. If that lower
///    end is ≤ 0, D holds the origin, where no face is defined: the lane is indeterminate.
///    On F, sc / ma ∈ (interval quotient of sc's range by ma's) ∩ [−1, 1] (the face's rule makes
///    |sc| ≤ ma), likewise tc, so s = ½(sc/ma + 1) and t lie in a rectangle, widened by the
///    device's projection error `st`. The rectangle holds every (s, t) the box can reach on F
///    (it is a superset, as the product of the two ranges). For Envelope, subnormal components
///    may be flushed to zero first (WGSL lets f32 devices flush), so the box is widened to 0.
/// 2. One level. In texel coordinates x = s w − ½, y = t w − ½ the seamless bilinear lookup is
///    piecewise bilinear: on each cell [i, i+1] × [j, j+1] (i, j ∈ −1..w−1, texels beyond a face's
///    edge taken across it, corners the mean of three, as `Level::texel`) it is
///    a(1−fx)(1−fy) + b fx(1−fy) + c(1−fx)fy + e fx fy, and continuous across cells. A bilinear
///    function is linear along every axis-parallel line, so its extremes over a rectangle lie at
///    the rectangle's corners: over rectangle ∩ cell, the min and max of the four corner values
///    are exact, and the range over the rectangle is the hull over the cells it meets. Vulkan:
///    "sub-texel values calculated during image sampling will snap to" 2^b divisions per texel,
///    b = subTexelPrecisionBits: a device filters at a point of the 2⁻ᵇ grid, by whichever rule
///    it rounds, so the rectangle [x₀, x₁] first grows to [⌊2ᵇ x₀⌋, ⌈2ᵇ x₁⌉] / 2ᵇ (which holds the
///    exact point and every snapped one; integers are on the grid, so no cell is crossed).
///    When it meets more than `MAX_CELLS` cells (a wide box), the range of all texels it reaches
///    bounds it instead: every value is a convex combination of those texels.
/// 3. Levels. With Λ clamped to the chain [0, levels − 1], a lod in [k, k+1] reads
///    g = (1 − f) A + f B, f = λ − k, A level k's and B level k+1's bilinear value at the same
///    direction. Over the box, A ∈ [A.lo, A.hi] and B ∈ [B.lo, B.hi] (step 2), and f ∈ [f₀, f₁]
///    grown to [⌊2ᵐ f₀⌋, ⌈2ᵐ f₁⌉] / 2ᵐ, m = mipmapPrecisionBits (Vulkan: the lod "gets snapped
///    to" 2ᵐ divisions when weighting the levels; an integral lod reads its level alone, an
///    explicit lod being the f32 the shader passed). g is linear in each of A, B and f separately, so over that product box its
///    extremes lie among the eight corners; the product box contains the true (A(d), B(d), f),
///    so the corners' hull contains every value. Λ spanning several levels: the hull over each
///    [k, k+1] it meets.
/// 4. The device's arithmetic of the blend (a few f32 roundings, `arithmetic` times the largest
///    texel read), and outward rounding to the scalar (f32 for Envelope).
///
/// For Interval the device terms are zero: it is the exact filter of the WGSL's mathematics.
fn sample_cube<R: Real>(
    cube: &Cubemap,
    d: &[Vec<R>],
    lod: &[R],
    precision: (u32, u32),
) -> Vec<Vec<R>> {
    let n = lod.len();
    let model = fetch_model::<R>(precision);
    let mut out: Vec<Vec<R>> = (0..4).map(|_| Vec::with_capacity(n)).collect();
    for i in 0..n {
        let rgb: Option<[R; 3]> = match model {
            FetchModel::Point => {
                let p = [d[0][i].lo(), d[1][i].lo(), d[2][i].lo()];
                let nonzero = p.iter().any(|&x| x != 0.0) && p.iter().all(|x| x.is_finite());
                nonzero.then(|| cube.sample_level(p, lod[i].lo()).map(R::c))
            }
            FetchModel::Boxed { .. } => {
                let b = [0, 1, 2].map(|c| (d[c][i].lo(), d[c][i].hi()));
                sample_box(cube, b, (lod[i].lo(), lod[i].hi()), model)
                    .map(|r| r.map(|(lo, hi)| R::c(lo).hull(R::c(hi))))
            }
        };
        let rgb = rgb.unwrap_or([R::nan(); 3]);
        for c in 0..3 {
            out[c].push(rgb[c]);
        }
        out[3].push(R::one());
    }
    out
}

/// A direction's component and its sign.
type Signed = (usize, f64);

/// (signed major component, sc, tc) of each face: Vulkan's table (`cubemap::face_coordinates`).
const FACES: [(Signed, Signed, Signed); 6] = [
    ((0, 1.0), (2, -1.0), (1, -1.0)),
    ((0, -1.0), (2, 1.0), (1, -1.0)),
    ((1, 1.0), (0, 1.0), (2, 1.0)),
    ((1, -1.0), (0, 1.0), (2, -1.0)),
    ((2, 1.0), (0, 1.0), (1, -1.0)),
    ((2, -1.0), (0, -1.0), (1, -1.0)),
];

type Range = (f64, f64);

fn signed(r: Range, sign: f64) -> Range {
    if sign > 0.0 {
        r
    } else {
        (-r.1, -r.0)
    }
}

fn min_abs(r: Range) -> f64 {
    if r.0 <= 0.0 && r.1 >= 0.0 {
        0.0
    } else {
        r.0.abs().min(r.1.abs())
    }
}

/// The (s, t) rectangle of each face the direction box can select (step 1 of `sample_cube`);
/// `None` when the box holds the origin.
fn face_rectangles(b: [Range; 3], st: f64) -> Option<Vec<(usize, Range, Range)>> {
    let mut out = Vec::new();
    for (face, &((m, ms), (sc, ss), (tc, ts))) in FACES.iter().enumerate() {
        let major = signed(b[m], ms);
        let others = [b[(m + 1) % 3], b[(m + 2) % 3]].map(min_abs);
        let floor = others[0].max(others[1]);
        if major.1 <= 0.0 || major.1 < floor {
            continue;
        }
        let ma = (major.0.max(floor), major.1);
        if ma.0 <= 0.0 {
            return None;
        }
        let quotient = |r: Range| -> Range {
            let q = [r.0 / ma.0, r.0 / ma.1, r.1 / ma.0, r.1 / ma.1];
            let lo = q.iter().cloned().fold(f64::INFINITY, f64::min).max(-1.0);
            let hi = q.iter().cloned().fold(f64::NEG_INFINITY, f64::max).min(1.0);
            (0.5 * (lo + 1.0) - st, 0.5 * (hi + 1.0) + st)
        };
        out.push((
            face,
            quotient(signed(b[sc], ss)),
            quotient(signed(b[tc], ts)),
        ));
    }
    (!out.is_empty()).then_some(out)
}

/// The range of one level's bilinear lookup over a rectangle of texel coordinates on one face
/// (step 2 of `sample_cube`), and the largest magnitude of the texels read.
fn level_range(level: &Level, face: usize, x: Range, y: Range) -> ([Range; 3], f64) {
    let w = level.width as i64;
    bilinear_range(x, y, (w, w), |i, j| level.texel(face, i, j))
}

/// The range of a bilinear lookup over a rectangle of texel coordinates of a w × h image whose
/// texel (i, j) is `texel(i, j)` for i, j ∈ −1..=w, h (beyond the edge, whatever the addressing
/// gives), and the largest magnitude of the texels read.
fn bilinear_range(
    x: Range,
    y: Range,
    (w, h): (i64, i64),
    texel: impl Fn(i64, i64) -> [f64; 3],
) -> ([Range; 3], f64) {
    let cell = |v: f64, w: i64| (v.floor() as i64).clamp(-1, w - 1);
    let (i0, i1, j0, j1) = (cell(x.0, w), cell(x.1, w), cell(y.0, h), cell(y.1, h));
    let mut r = [(f64::INFINITY, f64::NEG_INFINITY); 3];
    let mut mag = 0f64;
    let take = |r: &mut [Range; 3], c: usize, v: f64| {
        r[c] = (r[c].0.min(v), r[c].1.max(v));
    };
    if (i1 - i0 + 1) * (j1 - j0 + 1) > MAX_CELLS {
        for j in j0..=j1 + 1 {
            for i in i0..=i1 + 1 {
                let t = texel(i, j);
                for c in 0..3 {
                    mag = mag.max(t[c].abs());
                    take(&mut r, c, t[c]);
                }
            }
        }
        return (r, mag);
    }
    for j in j0..=j1 {
        for i in i0..=i1 {
            let [a, b, c, e] = [
                texel(i, j),
                texel(i + 1, j),
                texel(i, j + 1),
                texel(i + 1, j + 1),
            ];
            let fx = [x.0, x.1].map(|v| (v - i as f64).clamp(0.0, 1.0));
            let fy = [y.0, y.1].map(|v| (v - j as f64).clamp(0.0, 1.0));
            for k in 0..3 {
                mag = mag.max(a[k].abs().max(b[k].abs()).max(c[k].abs()).max(e[k].abs()));
                for &u in &fx {
                    for &v in &fy {
                        let val = (a[k] * (1.0 - u) + b[k] * u) * (1.0 - v)
                            + (c[k] * (1.0 - u) + e[k] * u) * v;
                        take(&mut r, k, val);
                    }
                }
            }
        }
    }
    (r, mag)
}

/// `textureSampleLevel(t, s, uv, lod)` on a 2D table of one level with the trilinear sampler
/// (clamp-to-edge addressing), per lane: four columns (rgb, and alpha 1 as uploaded). Every lod
/// reads level 0, the only one.
///
/// f64 and f32 take each lane's point: exactly `Texture2d::sample(u, v)`.
///
/// Envelope and Interval take each lane's box U × V and return an interval holding the fetch at
/// every point of it, and (for Envelope) at every point the device's own errors reach: steps 2
/// and 4 of `sample_cube` on the one image, with texel coordinates x = u w − ½, y = v h − ½
/// (the device's conversion off by `st` in u and v, snapped to its sub-texel grid), and texels
/// beyond the edge the edge's own (clamp to edge). A NaN or infinite coordinate is
/// indeterminate.
fn sample_plane<R: Real>(t: &Texture2d, uv: &[Vec<R>], precision: (u32, u32)) -> Vec<Vec<R>> {
    let n = uv[0].len();
    let model = fetch_model::<R>(precision);
    let (w, h) = (t.width as i64, t.height as i64);
    let texel = |i: i64, j: i64| cpu_ref::texture2d::texel(t.width, t.height, &t.texels, i, j);
    let mut out: Vec<Vec<R>> = (0..4).map(|_| Vec::with_capacity(n)).collect();
    for i in 0..n {
        let rgb: Option<[R; 3]> = match model {
            FetchModel::Point => {
                let (u, v) = (uv[0][i].lo(), uv[1][i].lo());
                (u.is_finite() && v.is_finite()).then(|| t.sample(u, v).map(R::c))
            }
            FetchModel::Boxed {
                st,
                sub_texel,
                arithmetic,
                ..
            } => {
                let (u, v) = (
                    (uv[0][i].lo(), uv[0][i].hi()),
                    (uv[1][i].lo(), uv[1][i].hi()),
                );
                let finite = [u.0, u.1, v.0, v.1].iter().all(|x| x.is_finite());
                finite.then(|| {
                    let texels = |r: Range, w: i64| {
                        let w = w as f64;
                        snap(((r.0 - st) * w - 0.5, (r.1 + st) * w - 0.5), sub_texel)
                    };
                    let (r, mag) = bilinear_range(texels(u, w), texels(v, h), (w, h), texel);
                    let pad = arithmetic * mag;
                    r.map(|(lo, hi)| R::c(lo - pad).hull(R::c(hi + pad)))
                })
            }
        };
        let rgb = rgb.unwrap_or([R::nan(); 3]);
        for c in 0..3 {
            out[c].push(rgb[c]);
        }
        out[3].push(R::one());
    }
    out
}

/// The range grown to the grid of `divisions` per unit that a device snaps it to (none for 0).
fn snap(r: Range, divisions: f64) -> Range {
    if divisions == 0.0 {
        r
    } else {
        (
            (r.0 * divisions).floor() / divisions,
            (r.1 * divisions).ceil() / divisions,
        )
    }
}

/// The enclosure of `sample_cube` for one lane's box; `None` where it is indeterminate.
fn sample_box(cube: &Cubemap, b: [Range; 3], lod: Range, model: FetchModel) -> Option<[Range; 3]> {
    let FetchModel::Boxed {
        st,
        sub_texel,
        mip,
        arithmetic,
        ftz,
    } = model
    else {
        unreachable!()
    };
    if b.iter().any(|r| !(r.0.is_finite() && r.1.is_finite())) {
        return None;
    }
    let tiny = f32::MIN_POSITIVE as f64;
    let b = if ftz {
        b.map(|(lo, hi)| {
            (
                if lo.abs() < tiny { lo.min(0.0) } else { lo },
                if hi.abs() < tiny { hi.max(0.0) } else { hi },
            )
        })
    } else {
        b
    };
    let faces = face_rectangles(b, st)?;
    // Step 2 per level, cached: the hull over the faces the box can select.
    let mut ranges: Vec<Option<([Range; 3], f64)>> = vec![None; cube.levels.len()];
    let mut level = |k: usize| -> ([Range; 3], f64) {
        if let Some(r) = ranges[k] {
            return r;
        }
        let l = &cube.levels[k];
        let w = l.width as f64;
        let mut acc = ([(f64::INFINITY, f64::NEG_INFINITY); 3], 0f64);
        for &(face, s, t) in &faces {
            let x = snap((s.0 * w - 0.5, s.1 * w - 0.5), sub_texel);
            let y = snap((t.0 * w - 0.5, t.1 * w - 0.5), sub_texel);
            let (r, mag) = level_range(l, face, x, y);
            for c in 0..3 {
                acc.0[c] = (acc.0[c].0.min(r[c].0), acc.0[c].1.max(r[c].1));
            }
            acc.1 = acc.1.max(mag);
        }
        ranges[k] = Some(acc);
        acc
    };
    // Step 3: the lod's segments between levels.
    let top = (cube.levels.len() - 1) as f64;
    let (l0, l1) = if lod.0.is_nan() || lod.1.is_nan() {
        (0.0, top)
    } else {
        (lod.0.clamp(0.0, top), lod.1.clamp(0.0, top))
    };
    let mut out = [(f64::INFINITY, f64::NEG_INFINITY); 3];
    let mut mag = 0f64;
    if top == 0.0 {
        let (r, m) = level(0);
        out = r;
        mag = m;
    } else {
        let last = top as usize - 1;
        let k0 = (l0.floor() as usize).min(last);
        let k1 = ((l1.ceil() as usize).max(1) - 1).clamp(k0, last);
        for k in k0..=k1 {
            let (f0, f1) = snap(
                (
                    (l0 - k as f64).clamp(0.0, 1.0),
                    (l1 - k as f64).clamp(0.0, 1.0),
                ),
                mip,
            );
            let (a, ma) = level(k);
            let (bb, mb) = level(k + 1);
            mag = mag.max(ma).max(mb);
            for c in 0..3 {
                for av in [a[c].0, a[c].1] {
                    for bv in [bb[c].0, bb[c].1] {
                        for f in [f0, f1] {
                            let g = av * (1.0 - f) + bv * f;
                            out[c] = (out[c].0.min(g), out[c].1.max(g));
                        }
                    }
                }
            }
        }
    }
    // Step 4.
    let pad = arithmetic * mag;
    Some(out.map(|(lo, hi)| (lo - pad, hi + pad)))
}
