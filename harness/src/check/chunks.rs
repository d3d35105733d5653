//! Work split into chunks of cases, one per work item on every core, and the buffers they fill
//! in place.

use rayon::prelude::*;
use std::mem::MaybeUninit;

/// Cases per CPU work item: large enough to amortize walking the IR, small enough for the cache.
pub const CPU_CHUNK: usize = 1024;

/// The first `len` elements of `v`'s spare capacity in `count` tiles of `width` (the last one
/// shorter; all empty when `width` is 0), for one chunk of cases each.
pub(crate) fn tiles<T: Send>(
    v: &mut Vec<T>,
    len: usize,
    width: usize,
    count: usize,
) -> rayon::vec::IntoIter<&mut [MaybeUninit<T>]> {
    let mut rest = &mut v.spare_capacity_mut()[..len];
    let mut out = Vec::with_capacity(count);
    for _ in 0..count {
        let (here, after) = rest.split_at_mut(width.min(rest.len()));
        out.push(here);
        rest = after;
    }
    out.into_par_iter()
}

/// Moves the rows each chunk kept (`kept[c]` rows of `width` at the front of the c-th share of
/// `rows_per_chunk` rows) down to follow the previous chunk's; returns how many rows there are.
/// Where every chunk kept every case, nothing moves.
pub(crate) fn close_up<T: Copy>(
    buf: &mut [MaybeUninit<T>],
    width: usize,
    rows_per_chunk: usize,
    kept: &[usize],
) -> usize {
    let mut end = 0;
    for (c, &k) in kept.iter().enumerate() {
        let from = c * rows_per_chunk;
        if from != end {
            buf.copy_within(from * width..(from + k) * width, end * width);
        }
        end += k;
    }
    end
}

/// Copies `src` into the front of `dst`, initializing it.
pub(crate) fn write_into<T: Copy>(dst: &mut [MaybeUninit<T>], src: &[T]) {
    for (d, &s) in dst.iter_mut().zip(src) {
        d.write(s);
    }
}
