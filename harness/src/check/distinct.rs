//! The distinct argument rows of a chunk of cases: where a chunk repeats rows, its CPU side is
//! computed once per distinct row (cpu_side.rs).

/// Rows looked at before a chunk whose rows are nearly all distinct is left as it is.
const PROBE: usize = 128;

/// `a`'s distinct rows of `stride` values (compared bit for bit), in the order they first
/// appear, and for each of its `m` rows the index of its distinct row. `None` where that would
/// save fewer than a quarter of the rows (told by the first `PROBE` rows, then by all), or where
/// rows have no values.
pub(crate) fn distinct_rows(a: &[f32], stride: usize, m: usize) -> Option<(Vec<f32>, Vec<usize>)> {
    if stride == 0 || m < 2 {
        return None;
    }
    let mask = (2 * m).next_power_of_two() - 1;
    // open addressing: each slot holds a distinct row's index, or nothing
    let mut slots = vec![u32::MAX; mask + 1];
    let mut distinct: Vec<f32> = Vec::new();
    let mut of_row = Vec::with_capacity(m);
    let worth = |d: usize, rows: usize| 4 * d <= 3 * rows;
    for (i, row) in a[..m * stride].chunks_exact(stride).enumerate() {
        if i == PROBE && !worth(distinct.len() / stride, PROBE) {
            return None;
        }
        let mut h = hash(row) as usize & mask;
        loop {
            let j = slots[h] as usize;
            if slots[h] == u32::MAX {
                let j = distinct.len() / stride;
                slots[h] = j as u32;
                of_row.push(j);
                distinct.extend_from_slice(row);
                break;
            }
            let seen = &distinct[j * stride..(j + 1) * stride];
            if seen
                .iter()
                .zip(row)
                .all(|(x, y)| x.to_bits() == y.to_bits())
            {
                of_row.push(j);
                break;
            }
            h = (h + 1) & mask;
        }
    }
    worth(distinct.len() / stride, m).then_some((distinct, of_row))
}

/// The rows of `once` (`width` values each) in the order `of_row` names them.
pub(crate) fn spread<T: Copy>(once: &[T], of_row: &[usize], width: usize) -> Vec<T> {
    of_row
        .iter()
        .flat_map(|&j| &once[j * width..(j + 1) * width])
        .copied()
        .collect()
}

/// FxHash's multiply-rotate over the bits, its high half folded down (the table uses the low
/// bits).
fn hash(row: &[f32]) -> u64 {
    let h = row.iter().fold(0u64, |h, x| {
        (h.rotate_left(5) ^ x.to_bits() as u64).wrapping_mul(0x517c_c1b7_2722_0a95)
    });
    h ^ (h >> 32)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::check::{cpu_side, reflect};
    use crate::kernel::find;
    use crate::shader::{Program, Source};

    #[test]
    fn repeated_rows_are_found_and_distinct_ones_left_alone() {
        // rows 0, 1, 0, 2, 1, ... of three values each
        let rows = [[1.0f32, 2.0, 3.0], [1.0, 2.0, -3.0], [0.0, -0.0, 1.0]];
        let order: Vec<usize> = (0..300).map(|i| (i * i + i / 7) % 3).collect();
        let a: Vec<f32> = order.iter().flat_map(|&k| rows[k]).collect();
        let (distinct, of_row) = distinct_rows(&a, 3, order.len()).unwrap();
        assert_eq!(distinct.len(), 9);
        for (i, &j) in of_row.iter().enumerate() {
            assert_eq!(&distinct[3 * j..3 * j + 3], &a[3 * i..3 * i + 3]);
        }
        // 0 and −0 are different arguments
        assert_ne!(of_row[0..3], [of_row[0]; 3]);
        let all: Vec<f32> = (0..900).map(|i| i as f32).collect();
        assert!(distinct_rows(&all, 3, 300).is_none());
    }

    /// The CPU side of a batch whose cases each appear eight times in a row (computed once per
    /// distinct row) is, bit for bit, that of the distinct cases alone (computed row by row).
    #[test]
    fn repeated_cases_get_the_results_of_their_row() {
        let program = Program::compile(Source::shipped()).unwrap();
        let kernel = find("brdf_standard").unwrap();
        let reflected = reflect(&kernel, &program).unwrap();
        let batch = crate::cases::sample(300, 3);
        let args = crate::check::arguments(&kernel, &batch).args;
        let stride = reflected.in_stride();
        let n = args.len() / stride;
        let repeated: Vec<f32> = (0..8 * n)
            .flat_map(|i| args[(i / 8) * stride..(i / 8 + 1) * stride].iter().copied())
            .collect();
        let once = cpu_side(&program, &reflected, &kernel, &args, n).unwrap();
        let many = cpu_side(&program, &reflected, &kernel, &repeated, 8 * n).unwrap();
        let w = reflected.out_stride();
        let bits = |e: &[(f64, f64)]| {
            e.iter()
                .map(|(a, b)| (a.to_bits(), b.to_bits()))
                .collect::<Vec<_>>()
        };
        for i in 0..8 * n {
            let (r, k) = (i * w..(i + 1) * w, (i / 8) * w..(i / 8 + 1) * w);
            let env = |v: &[wgsl_cpu::Envelope]| v.iter().map(|e| (e.lo, e.hi)).collect::<Vec<_>>();
            let int = |v: &[wgsl_cpu::Interval]| v.iter().map(|e| (e.lo, e.hi)).collect::<Vec<_>>();
            assert_eq!(
                bits(&env(&many.envelope[r.clone()])),
                bits(&env(&once.envelope[k.clone()])),
                "case {i}"
            );
            assert_eq!(
                bits(&int(&many.math[r.clone()])),
                bits(&int(&once.math[k.clone()]))
            );
            assert_eq!(
                bits(&int(&many.reference[r.clone()])),
                bits(&int(&once.reference[k.clone()]))
            );
            assert_eq!(
                many.reference_value[r].to_vec(),
                once.reference_value[k].to_vec()
            );
        }
    }
}
