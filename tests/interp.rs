//! The interpreter on constructs beyond the shipped shaders: loops, branches, ambiguous branches,
//! and a clear error for what it does not support.

use harness::check::interpret;
use harness::shader::{Program, Source};
use wgsl_cpu::{Envelope, Interval};

fn program(src: &str) -> Program {
    Program::compile(Source::one("test.wgsl", src)).unwrap()
}

#[test]
fn loops_and_branches_evaluate_like_the_mathematics() {
    // Σ_{k=0}^{9} x^k by a loop with an early exit, and a branch on the sign of x.
    let p = program(
        "fn series(x: f32) -> f32 {
            var s = 0.0;
            var t = 1.0;
            for (var k = 0; k < 100; k++) {
                if (k == 10) { break; }
                s += t;
                t *= x;
            }
            if (x < 0.0) { return -s; }
            return s;
        }",
    );
    let r = p.reflect("series").unwrap();
    let xs = [0.5f32, -0.25, 2.0];
    let got = interpret::<f64>(&p, &r, &xs, 3).unwrap();
    for (i, &x) in xs.iter().enumerate() {
        let x = x as f64;
        let s: f64 = (0..10).map(|k| x.powi(k)).sum();
        let want = if x < 0.0 { -s } else { s };
        assert!((got[i] - want).abs() < 1e-12, "{} vs {want}", got[i]);
    }
    let env = interpret::<Envelope>(&p, &r, &xs, 3).unwrap();
    for (i, e) in env.iter().enumerate() {
        assert!(e.lo <= got[i] && got[i] <= e.hi, "{e:?} {}", got[i]);
    }
}

#[test]
fn an_ambiguous_branch_takes_the_hull_of_both() {
    // x / 3 · 3 ≥ 1 at x = 1: WGSL's 2.5-ULP division may land on either side of 1.
    let p = program(
        "fn step_at_one(x: f32) -> f32 {
            if (x / 3.0 * 3.0 >= 1.0) { return 10.0; }
            return 20.0;
        }",
    );
    let r = p.reflect("step_at_one").unwrap();
    let env = interpret::<Envelope>(&p, &r, &[1.0], 1).unwrap();
    assert_eq!((env[0].lo, env[0].hi), (10.0, 20.0));
    // In exact mathematics 1/3 · 3 = 1: the tight interval still straddles, so it hulls too,
    // but a clearly separated input takes one branch.
    // (The literal 10.0 stands for the reals that round to it: a cell, not a point.)
    let env = interpret::<Interval>(&p, &r, &[2.0], 1).unwrap();
    assert!(
        env[0].lo <= 10.0 && 10.0 <= env[0].hi && env[0].hi < 11.0,
        "{:?}",
        env[0]
    );
}

#[test]
fn unsupported_constructs_name_themselves_and_their_line() {
    let p = program(
        "fn pick(x: f32) -> f32 {
            switch (i32(x)) {
                case 0: { return 1.0; }
                default: { return 2.0; }
            }
        }",
    );
    let r = p.reflect("pick").unwrap();
    let e = interpret::<f64>(&p, &r, &[0.0], 1).unwrap_err().to_string();
    assert!(e.contains("switch"), "{e}");
    assert!(e.contains("test.wgsl:2:"), "{e}");
}

/// Every order of a left fold over a permutation of `leaves` (each leaf with its operation:
/// `+`/`−` for sums, `×`/`÷` for products), in f32 with IEEE's correctly rounded operations: each
/// is a result WGSL lets an implementation return for the chain (§"Reassociation and Fusion").
fn every_order(leaves: &[(f32, bool)], sum: bool) -> Vec<f32> {
    fn permutations(v: Vec<(f32, bool)>) -> Vec<Vec<(f32, bool)>> {
        if v.len() <= 1 {
            return vec![v];
        }
        let mut out = Vec::new();
        for i in 0..v.len() {
            let mut rest = v.clone();
            let x = rest.remove(i);
            for mut p in permutations(rest) {
                p.insert(0, x);
                out.push(p);
            }
        }
        out
    }
    let apply = |acc: f32, (x, inverse): (f32, bool)| match (sum, inverse) {
        (true, false) => acc + x,
        (true, true) => acc - x,
        (false, false) => acc * x,
        (false, true) => acc / x,
    };
    let start = if sum { 0.0 } else { 1.0 };
    permutations(leaves.to_vec())
        .into_iter()
        .map(|p| p.into_iter().fold(start, apply))
        .collect()
}

#[test]
fn a_chain_in_any_order_stays_inside_the_envelope() {
    // a + b − c + d, its sub-chains unbounded on their own (their one use is the chain), and a
    // named sub-chain s = a + b + c used twice, which must hold every order by itself.
    let p = program(
        "fn chain_sum(a: f32, b: f32, c: f32, d: f32) -> f32 { return a + b - c + d; }
         fn chain_product(a: f32, b: f32, c: f32, d: f32) -> f32 { return a * b / c * d; }
         fn shared_sum(a: f32, b: f32, c: f32, d: f32) -> vec2<f32> {
             let s = a + b + c;
             return vec2<f32>(s, s + d);
         }",
    );
    // cancellation makes the orders differ: (1e8 + 1) − 1e8 is 0 in f32, (1e8 − 1e8) + 1 is 1
    let mut rng = cpu_ref::truth::sampling::Rng::new(5);
    let mut quads = vec![
        [1e8f32, 1.0, 1e8, 0.5],
        [3.0e7, -0.75, 3.0e7, 1.25],
        [1.0e-3, 7.0e6, -7.0e6, 3.0],
        // a product whose partial a·b is subnormal in some orders (rounded to 2⁻¹⁵⁰ absolute,
        // then magnified by ÷ c), and a subnormal argument
        [1.0e-30, 1.0e-15, 1.0e-30, 1.0],
        [1.0e-20, 3.0e-19, 7.0e-25, 0.25],
        [3.0e-39, 2.0, 0.5, 7.0],
    ];
    for _ in 0..200 {
        let mut q = [0f32; 4];
        for x in &mut q {
            let e = rng.below(40) as i32 - 20;
            *x = ((rng.uniform() * 2.0 - 1.0) * 2f64.powi(e)) as f32;
        }
        quads.push(q);
    }
    let n = quads.len();
    let args: Vec<f32> = quads.iter().flatten().copied().collect();
    let env = |name: &str| {
        let r = p.reflect(name).unwrap();
        interpret::<Envelope>(&p, &r, &args, n).unwrap()
    };
    let (sums, products, shared) = (env("chain_sum"), env("chain_product"), env("shared_sum"));
    let inside = |e: &Envelope, x: f32| !x.is_finite() || (e.lo <= x as f64 && x as f64 <= e.hi);
    for (i, &[a, b, c, d]) in quads.iter().enumerate() {
        for x in every_order(&[(a, false), (b, false), (c, true), (d, false)], true) {
            assert!(
                inside(&sums[i], x),
                "{a} + {b} − {c} + {d}: {x} outside {:?}",
                sums[i]
            );
        }
        if c != 0.0 {
            for x in every_order(&[(a, false), (b, false), (c, true), (d, false)], false) {
                let e = &products[i];
                assert!(inside(e, x), "{a} × {b} ÷ {c} × {d}: {x} outside {e:?}");
            }
        }
        for x in every_order(&[(a, false), (b, false), (c, false)], true) {
            let e = &shared[2 * i];
            assert!(inside(e, x), "s = {a} + {b} + {c}: {x} outside {e:?}");
        }
    }
}

#[test]
fn a_pointer_parameter_reads_and_writes_the_callers_variable() {
    // `square_into` has no variable of its own and `twice_plus` one: both must reach the
    // caller's `a2` and `v`, not a variable of their own frame by the same number.
    let p = program(
        "fn square_into(x: f32, out: ptr<function, f32>) {
            *out = x * x;
        }
        fn twice_plus(p: ptr<function, vec2<f32>>, s: f32) -> f32 {
            var t = 2.0;
            (*p).y = (*p).x * t + s;
            return (*p).y;
        }
        fn f(x: f32) -> f32 {
            var unused = 7.0;
            var a2: f32;
            square_into(x, &a2);
            var v = vec2<f32>(a2, 0.0);
            let r = twice_plus(&v, 1.0);
            return v.y + r + a2 + unused * 0.0;
        }",
    );
    let r = p.reflect("f").unwrap();
    let xs = [0.5f32, 3.0];
    let got = interpret::<f64>(&p, &r, &xs, 2).unwrap();
    for (i, &x) in xs.iter().enumerate() {
        let a2 = (x * x) as f64;
        let y = 2.0 * a2 + 1.0;
        assert_eq!(got[i], y + y + a2, "x = {x}");
    }
}
