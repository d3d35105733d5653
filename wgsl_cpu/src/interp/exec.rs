//! Statements: control flow over per-lane masks.

use super::builtins::stmt_name;
use super::error::{unsupported, Res};
use super::machine::{Frame, Interp, MAX_LOOP_ITERATIONS};
use super::val::*;
use crate::{Real, Tri};
use naga::{Block, Function, Statement as S};
use std::rc::Rc;

impl<'m> Interp<'m> {
    // ------------------------------------------------------------ statements

    pub(super) fn live<R>(fr: &Frame<R>, mask: &[bool]) -> Vec<bool> {
        let n = mask.len();
        let (r, b, c) = (&fr.returned[..n], &fr.brk[..n], &fr.cont[..n]);
        (0..n).map(|i| mask[i] & !(r[i] | b[i] | c[i])).collect()
    }

    pub(super) fn exec_block<R: Real>(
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
                    // a pointer argument names a variable of this frame: the callee gets it as
                    // one of its own, numbered after its variables, and gives it back
                    let own = self.module.functions[*function].local_variables.len();
                    let mut args = Vec::with_capacity(arguments.len());
                    let mut pointees = Vec::new();
                    for a in arguments {
                        let v = self.eval(f, fr, *a, n)?;
                        match &*v {
                            Val::Ptr(local, comp) => {
                                args.push(Rc::new(Val::Ptr(own + pointees.len(), *comp)));
                                pointees.push(*local);
                            }
                            _ => args.push(v),
                        }
                    }
                    let cells = pointees.iter().map(|&l| fr.locals[l].clone()).collect();
                    let (r, cells) = self.call_masked(*function, args, cells, &live, fr.res)?;
                    for (&l, v) in pointees.iter().zip(cells) {
                        fr.locals[l] = v;
                    }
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
    pub(super) fn exec_both<R: Real>(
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
}
