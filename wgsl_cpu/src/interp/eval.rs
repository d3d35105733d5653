//! Expressions.

use super::builtins::*;
use super::error::{unsupported, Res};
use super::machine::{Frame, Interp};
use super::reassociation::*;
use super::val::*;
use crate::{lanes, Real, Tri};
use naga::{Expression as E, Function, Handle, MathFunction as Mf, TypeInner, UnaryOperator as Uo};
use std::rc::Rc;

impl<'m> Interp<'m> {
    // ------------------------------------------------------------ expressions

    pub(super) fn eval<R: Real>(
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

    pub(super) fn eval_uncached<R: Real>(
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
            E::Compose { components, ty } => {
                if let TypeInner::Matrix { .. }
                | TypeInner::Array { .. }
                | TypeInner::Struct { .. } = self.module.types[*ty].inner
                {
                    return unsupported("matrices, arrays and structures", span);
                }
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
            e @ E::ImageSample { .. } => self.image_sample(f, fr, e, n, span)?,
            E::ImageQuery { image, query } => self.image_query(f, fr, *image, query, n, span)?,
            E::CallResult(_) => return unsupported("a call result used before its call", span),
            other => return unsupported(format!("the expression {}", expr_name(other)), span),
        };
        if let (Some(trace), Val::F(cols)) = (&self.trace, &v) {
            if trace.borrow().is_none() && cols.iter().flatten().any(|x| x.indeterminate()) {
                *trace.borrow_mut() = Self::range_of(f, h);
            }
        }
        Ok(Rc::new(v))
    }

    pub(super) fn eval_const(
        &self,
        h: Handle<naga::Expression>,
        span: Option<u32>,
    ) -> Res<ConstVal> {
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

    /// WGSL lets an implementation reassociate chains of + and − and of × and ÷ (§"Reassociation
    /// and Fusion"): where `h` heads such a chain of three or more leaves, the scalar's bound for
    /// any order, the source order's among them. `None` where `h` heads no chain, or the scalar
    /// bounds none.
    pub(super) fn chain_bound<R: Real>(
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
}
