//! Reassociation (WGSL §"Reassociation and Fusion"): the chains of + and − and of × and ÷ an
//! implementation may evaluate in any order, and where each is bounded.

use naga::{BinaryOperator as Bo, Expression as E, Function, Handle};

/// Most leaves a reassociation chain is followed to; deeper sub-chains count as one leaf.
pub(super) const MAX_CHAIN: usize = 16;

/// The leaves of the +/− chain (or ×/÷ chain) headed by `h`, with their sign (or inversion);
/// `inner` gets the chain's operations below `h`.
pub(super) fn chain_leaves(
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
pub(super) fn chain_kind(e: &E) -> Option<bool> {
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
pub(super) fn reassociation_heads(f: &Function) -> Vec<bool> {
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
