//! The interpreter over one module: calls, frames, and the columns of constants.

use super::error::{unsupported, Res};
use super::reassociation::reassociation_heads;
use super::val::*;
use crate::{Real, Tri};
use naga::{Function, Handle, Module, ScalarKind, TypeInner};
use std::any::Any;
use std::cell::RefCell;
use std::collections::HashMap;
use std::rc::Rc;

/// The interpreter over one validated module.
pub struct Interp<'m> {
    pub module: &'m Module,
    /// The columns of literals and constants, filled once per function, expression and lane
    /// count: a function called again (for each call site, each loop pass) would fill them again.
    pub(super) constants: RefCell<HashMap<ConstantKey, Rc<dyn Any>>>,
    /// When tracing (`first_unbounded`): the source range of the first expression evaluated
    /// whose value has no bound.
    pub(super) trace: Option<RefCell<Option<(u32, u32)>>>,
}

/// A literal or constant's column: its function (by address), its expression, the lane count.
pub(super) type ConstantKey = (usize, usize, usize);

pub(super) struct Frame<'r, R> {
    /// The textures and samplers bound for this call (`Interp::call_with`).
    pub(super) res: Option<&'r Resources<'r>>,
    pub(super) exprs: Vec<Option<Rc<Val<R>>>>,
    pub(super) locals: Vec<Val<R>>,
    pub(super) args: Vec<Rc<Val<R>>>,
    pub(super) ret: Option<Val<R>>,
    pub(super) returned: Vec<bool>,
    pub(super) brk: Vec<bool>,
    pub(super) cont: Vec<bool>,
    pub(super) indet: Vec<bool>,
    /// Return values of branches some lanes may have taken (an ambiguous condition whose one side
    /// returned while the other went on), joined into the result when the function ends.
    pub(super) pending: Option<Val<R>>,
    pub(super) pending_mask: Vec<bool>,
    /// Whether each expression bounds its own reassociation (`reassociation_heads`).
    pub(super) bounds_own_chain: Vec<bool>,
}

pub(super) const MAX_LOOP_ITERATIONS: usize = 1 << 20;

impl<'m> Interp<'m> {
    pub fn new(module: &'m Module) -> Self {
        Interp {
            module,
            constants: RefCell::new(HashMap::new()),
            trace: None,
        }
    }

    /// The same interpreter, tracing: `first_unbounded` then says where a value lost its bound.
    pub fn tracing(module: &'m Module) -> Self {
        Interp {
            trace: Some(RefCell::new(None)),
            ..Interp::new(module)
        }
    }

    /// Where (a byte range of the module's source) the first expression evaluated since this
    /// interpreter was made, on any lane, had no bound: for one case interpreted with `Envelope`,
    /// the operation whose WGSL accuracy rule gave out. (Only statements a lane executes are
    /// evaluated, so with one lane a branch not taken cannot be it; both operands of a `select`
    /// are evaluated, so an unbounded one that is not selected can.) `None` when nothing was
    /// unbounded, or when not tracing.
    pub fn first_unbounded(&self) -> Option<(u32, u32)> {
        self.trace.as_ref().and_then(|t| *t.borrow())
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
        let args = args.into_iter().map(Rc::new).collect();
        Ok(self.call_masked(func, args, vec![], &mask, None)?.0)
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
        let args = args.into_iter().map(Rc::new).collect();
        Ok(self
            .call_masked(func, args, vec![], &mask, Some(resources))?
            .0)
    }

    /// Call `func` on the lanes of `mask`. `cells` are the caller's variables that pointer
    /// arguments point to: they become the callee's variables after its own (the arguments'
    /// `Val::Ptr` already numbered so), and come back, with what the callee stored, beside the
    /// result. Copying in and out is exact for WGSL, whose alias analysis forbids writing through
    /// one of two pointers to the same variable (WGSL, "Alias Analysis").
    pub(super) fn call_masked<R: Real>(
        &self,
        func: Handle<Function>,
        args: Vec<Rc<Val<R>>>,
        cells: Vec<Val<R>>,
        mask: &[bool],
        res: Option<&Resources>,
    ) -> Res<(Val<R>, Vec<Val<R>>)> {
        let f = &self.module.functions[func];
        let n = mask.len();
        let mut fr = Frame {
            res,
            exprs: vec![None; f.expressions.len()],
            locals: Vec::with_capacity(f.local_variables.len() + cells.len()),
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
        let own = fr.locals.len();
        fr.locals.extend(cells);
        if let Some(res) = &f.result {
            fr.ret = Some(self.zero_of(res.ty, n, None)?);
        }
        self.exec_block(f, &mut fr, &f.body, mask)?;
        let mut ret = fr.ret.take().unwrap_or(Val::F(vec![]));
        if let Some(p) = &fr.pending {
            ret.hull_with(p, &fr.pending_mask);
        }
        ret.set_nan(&fr.indet);
        Ok((ret, fr.locals.split_off(own)))
    }

    pub(super) fn zero_of<R: Real>(
        &self,
        ty: Handle<naga::Type>,
        n: usize,
        span: Option<u32>,
    ) -> Res<Val<R>> {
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

    /// The source range of an expression, where naga kept one.
    pub(super) fn range_of(f: &Function, h: Handle<naga::Expression>) -> Option<(u32, u32)> {
        f.expressions
            .get_span(h)
            .to_range()
            .map(|r| (r.start as u32, r.end as u32))
    }

    pub(super) fn span_of(f: &Function, h: Handle<naga::Expression>) -> Option<u32> {
        let s = f.expressions.get_span(h);
        if s.is_defined() {
            Some(s.to_range().map(|r| r.start as u32).unwrap_or(0))
        } else {
            None
        }
    }
}
