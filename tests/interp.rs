//! The interpreter on constructs beyond the shipped shaders: loops, branches, ambiguous branches,
//! and a clear error for what it does not support.

use cpu_ref::{Envelope, Interval};
use harness::check::interpret;
use harness::shader::{Program, Source};

fn program(src: &str) -> Program {
    let mut s = Source::new();
    s.push("test.wgsl", src);
    Program::compile(s).unwrap()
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
    let e = interpret::<f64>(&p, &r, &[0.0], 1).unwrap_err();
    assert!(e.contains("switch"), "{e}");
    assert!(e.contains("test.wgsl:2:"), "{e}");
}
