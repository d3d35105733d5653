//! The reference's f64 value lies inside the reference's own tight interval, for every kernel on
//! the hard-case catalog and random cases: each interval operation rounds outward from the exact
//! result over its operands, and f64's round-to-nearest of the same operation on values inside
//! those operands lands inside it (a select whose condition is ambiguous takes the hull of both
//! sides, so it holds whichever side f64 takes). `check::cpu_side` relies on this to skip the
//! interval where the f64 value already proves that the WGSL's mathematics overlaps it.

use harness::cases::{catalog, sample};
use harness::check::arguments;
use harness::kernel::registry;
use wgsl_cpu::{Interval, Real};

#[test]
fn the_f64_reference_lies_inside_the_interval_reference() {
    let mut cases = catalog();
    cases.extend(sample(20_000, 11));
    for k in registry().into_iter().filter(|k| k.sampled.is_none()) {
        let a = arguments(&k, &cases);
        let s = k.in_stride();
        // a kernel without arguments (Fd_Lambert) has one value
        let rows: Vec<&[f32]> = if s == 0 {
            vec![&[]]
        } else {
            a.args.chunks(s).collect()
        };
        let mut checked = 0;
        for &row in &rows {
            let x: Vec<f64> = row.iter().map(|&v| v as f64).collect();
            let i: Vec<Interval> = row.iter().map(|&v| Interval::from_f32(v)).collect();
            let (p, iv) = ((k.twin.f64)(&x), (k.twin.interval)(&i));
            for (c, (p, iv)) in p.iter().zip(&iv).enumerate() {
                if !(iv.lo.is_finite() && iv.hi.is_finite()) {
                    continue;
                }
                assert!(
                    iv.lo <= *p && *p <= iv.hi,
                    "{}: component {c} of {row:?}: f64 {p:e} outside [{:e}, {:e}]",
                    k.name,
                    iv.lo,
                    iv.hi
                );
                checked += 1;
            }
        }
        let want = if s == 0 { 1 } else { 10_000 };
        assert!(checked >= want, "{}: only {checked} values checked", k.name);
    }
}
