//! Columns of lanes: one scalar operation applied to every case of a batch at once.
//!
//! The interpreter evaluates each IR operation over a whole batch: one column per vector
//! component, one lane per case. The operations of [`Envelope`](crate::Envelope) and
//! [`Interval`](crate::Interval) are written without data-dependent branches, so that a loop over
//! lanes becomes SIMD code. [`lane_op!`] writes such a loop once and compiles it three times, for
//! AVX-512, for AVX2 with FMA, and for the target's baseline, and the widest the CPU has runs.
//!
//! The three are one source: IEEE 754 operations give the same bits in a vector lane as in a
//! scalar register, and Rust neither reassociates nor contracts floating-point arithmetic, so
//! every [`Isa`] returns the same values (the tests at the end hold them to it).
//!
//! On AVX-512 and AVX2, the sums and products of the two interval types (with mix, the cross
//! product's terms, and the interval's dot products) and the envelope's quotient and roots run as
//! kernels of their own (avx512/, avx2/, chosen by dispatch.rs) that round each end with the
//! instruction or with MXCSR instead of from a residual. They give the same bits too, but for one
//! case stated there (an interval product below 2⁻⁹⁰⁰, which they round one f64 step tighter).
//!
//! A loop's lane function is `#[inline(always)]`, and so is every operation of the two interval
//! types: a closure handed to a generic loop would be a function of its own, called from three
//! copies, and would not inline into the wide one. [`map`], [`zip`] and [`zip3`] are those
//! generic loops, for the operations that have no vector form anyway (libm's functions,
//! integers, booleans).

use crate::{Real, Tri};

/// An instruction set the loops are compiled for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Isa {
    Avx512,
    Avx2,
    Portable,
}

/// The variable that names the widest instruction set to use: `avx512`, `avx2` or `baseline`.
pub const ISA_VARIABLE: &str = "PBRCHECK_ISA";

/// The widest instruction set this CPU runs, or the one `PBRCHECK_ISA` names where that is
/// narrower (detected once; a name that is none of the three is ignored here, and refused by the
/// command line).
pub fn isa() -> Isa {
    static BEST: std::sync::OnceLock<Isa> = std::sync::OnceLock::new();
    *BEST.get_or_init(|| {
        let best = widest();
        match std::env::var(ISA_VARIABLE)
            .ok()
            .and_then(|v| Isa::named(&v))
        {
            Some(cap) if cap.rank() > best.rank() => cap,
            _ => best,
        }
    })
}

fn widest() -> Isa {
    #[cfg(target_arch = "x86_64")]
    {
        use std::arch::is_x86_feature_detected as has;
        let avx2 = has!("avx2") && has!("fma") && has!("bmi2") && has!("lzcnt");
        if avx2 && has!("avx512f") && has!("avx512dq") && has!("avx512vl") && has!("avx512bw") {
            return Isa::Avx512;
        }
        if avx2 {
            return Isa::Avx2;
        }
    }
    Isa::Portable
}

thread_local! {
    static FORCED: std::cell::Cell<Option<Isa>> = const { std::cell::Cell::new(None) };
}

/// The widest instruction set any thread may use ([`limit`]): 0 any, 1 AVX2, 2 portable.
static LIMIT: std::sync::atomic::AtomicU8 = std::sync::atomic::AtomicU8::new(0);

impl Isa {
    /// Its place from the widest, 0 to 2.
    fn rank(self) -> u8 {
        match self {
            Isa::Avx512 => 0,
            Isa::Avx2 => 1,
            Isa::Portable => 2,
        }
    }
    /// The name `--isa` takes and the JSON gives.
    pub fn name(self) -> &'static str {
        match self {
            Isa::Avx512 => "avx512",
            Isa::Avx2 => "avx2",
            Isa::Portable => "baseline",
        }
    }
    /// The instruction set of that name.
    pub fn named(name: &str) -> Option<Isa> {
        [Isa::Avx512, Isa::Avx2, Isa::Portable]
            .into_iter()
            .find(|i| i.name() == name)
    }
}

/// Every thread's loops, from now on, no wider than `isa` (or the widest below it that the CPU
/// has): so that each path can be measured on one machine, side by side.
pub fn limit(isa: Isa) {
    LIMIT.store(isa.rank(), std::sync::atomic::Ordering::Relaxed);
}

/// The instruction set this thread's loops run on: the CPU's widest, or one no wider that
/// [`limit`] or (for this thread) [`on`] asked for.
#[inline]
pub fn current() -> Isa {
    let best = isa();
    let cap = LIMIT.load(std::sync::atomic::Ordering::Relaxed);
    let forced = FORCED.with(|f| f.get()).map_or(0, Isa::rank);
    match best.rank().max(cap).max(forced) {
        0 => Isa::Avx512,
        1 => Isa::Avx2,
        _ => Isa::Portable,
    }
}

/// Runs `f` with this thread's loops on `isa` (or the widest below it that the CPU has).
pub fn on<T>(isa: Isa, f: impl FnOnce() -> T) -> T {
    let before = FORCED.with(|c| c.replace(Some(isa)));
    let out = f();
    FORCED.with(|c| c.set(before));
    out
}

/// Every instruction set this CPU runs, the widest first.
pub fn available() -> Vec<Isa> {
    let best = isa();
    [Isa::Avx512, Isa::Avx2, Isa::Portable]
        .into_iter()
        .skip_while(|&i| i != best)
        .collect()
}

/// The one length of a batch's columns.
#[doc(hidden)]
#[inline(always)]
pub fn common_len(lens: &[usize]) -> usize {
    let n = lens[0];
    assert!(
        lens.iter().all(|&l| l == n),
        "columns of one batch have one length"
    );
    n
}

/// Defines `fn name(cols...; consts...) -> Vec<Out>`: the lane function applied to lane i of
/// every column (and to the same constants in every lane), compiled for each [`Isa`] and run on
/// [`current`].
#[macro_export]
macro_rules! lane_op {
    (
        $(#[$m:meta])*
        $vis:vis fn $name:ident $(<$R:ident: $bound:path>)?
            ($($a:ident: $ta:ty),+ $(; $($p:ident: $tp:ty),+)?) -> $out:ty $body:block
    ) => {
        $(#[$m])*
        // a vector of four components dotted with another is eight columns
        #[allow(clippy::too_many_arguments)]
        $vis fn $name $(<$R: $bound>)? ($($a: &[$ta]),+ $($(, $p: $tp)+)?) -> Vec<$out> {
            #[inline(always)]
            #[allow(clippy::too_many_arguments)]
            fn lane $(<$R: $bound>)? ($($a: $ta),+ $($(, $p: $tp)+)?) -> $out $body
            #[inline(always)]
            #[allow(clippy::too_many_arguments)]
            fn all $(<$R: $bound>)? ($($a: &[$ta]),+ $($(, $p: $tp)+)?) -> Vec<$out> {
                let n = $crate::lanes::common_len(&[$($a.len()),+]);
                $(let $a = &$a[..n];)+
                let mut out = Vec::with_capacity(n);
                let dst = &mut out.spare_capacity_mut()[..n];
                for i in 0..n {
                    dst[i].write(lane($($a[i]),+ $($(, $p)+)?));
                }
                // SAFETY: the first n elements were all written above.
                unsafe { out.set_len(n) };
                out
            }
            #[cfg(target_arch = "x86_64")]
            {
                #[target_feature(enable = "avx512f,avx512dq,avx512vl,avx512bw,avx2,fma,bmi1,bmi2,lzcnt,popcnt")]
                #[allow(clippy::too_many_arguments)]
                fn wide $(<$R: $bound>)? ($($a: &[$ta]),+ $($(, $p: $tp)+)?) -> Vec<$out> {
                    all($($a),+ $($(, $p)+)?)
                }
                #[target_feature(enable = "avx2,fma,bmi1,bmi2,lzcnt,popcnt")]
                #[allow(clippy::too_many_arguments)]
                fn narrow $(<$R: $bound>)? ($($a: &[$ta]),+ $($(, $p: $tp)+)?) -> Vec<$out> {
                    all($($a),+ $($(, $p)+)?)
                }
                match $crate::lanes::current() {
                    // SAFETY: `current` names only instruction sets the CPU was found to run.
                    $crate::lanes::Isa::Avx512 => return unsafe { wide($($a),+ $($(, $p)+)?) },
                    $crate::lanes::Isa::Avx2 => return unsafe { narrow($($a),+ $($(, $p)+)?) },
                    $crate::lanes::Isa::Portable => {}
                }
            }
            all($($a),+ $($(, $p)+)?)
        }
    };
}
pub use lane_op;

// ---------------------------------------------------------------- generic loops

/// `f(a[i])` for every lane.
pub fn map<A: Copy, U>(a: &[A], f: impl Fn(A) -> U) -> Vec<U> {
    a.iter().map(|&x| f(x)).collect()
}

/// `f(a[i], b[i])` for every lane.
pub fn zip<A: Copy, B: Copy, U>(a: &[A], b: &[B], f: impl Fn(A, B) -> U) -> Vec<U> {
    common_len(&[a.len(), b.len()]);
    a.iter().zip(b).map(|(&x, &y)| f(x, y)).collect()
}

/// `f(a[i], b[i], c[i])` for every lane.
pub fn zip3<A: Copy, B: Copy, C: Copy, U>(
    a: &[A],
    b: &[B],
    c: &[C],
    f: impl Fn(A, B, C) -> U,
) -> Vec<U> {
    common_len(&[a.len(), b.len(), c.len()]);
    a.iter()
        .zip(b)
        .zip(c)
        .map(|((&x, &y), &z)| f(x, y, z))
        .collect()
}

// ---------------------------------------------------------------- the operations of a Real

/// `pub fn name(columns) -> Vec<R>`: on AVX-512, the kernel that rounds with the instruction
/// where R has one (avx512.rs), else the lanes' loop.
macro_rules! with_kernel {
    ($(#[$m:meta])* pub fn $name:ident = $lanes:ident($($a:ident),+)) => {
        $(#[$m])*
        #[allow(clippy::too_many_arguments)]
        pub fn $name<R: Real>($($a: &[R]),+) -> Vec<R> {
            #[cfg(target_arch = "x86_64")]
            match current() {
                Isa::Avx512 => {
                    if let Some(v) = crate::avx512::$name($($a),+) {
                        return v;
                    }
                }
                Isa::Avx2 => {
                    if let Some(v) = crate::avx2::$name($($a),+) {
                        return v;
                    }
                }
                Isa::Portable => {}
            }
            $lanes($($a),+)
        }
    };
}

lane_op!(
    fn add_lanes<R: Real>(a: R, b: R) -> R {
        a + b
    }
);
with_kernel!(pub fn add = add_lanes(a, b));
lane_op!(
    fn sub_lanes<R: Real>(a: R, b: R) -> R {
        a - b
    }
);
with_kernel!(pub fn sub = sub_lanes(a, b));
lane_op!(
    fn mul_lanes<R: Real>(a: R, b: R) -> R {
        a * b
    }
);
with_kernel!(pub fn mul = mul_lanes(a, b));
lane_op!(
    fn div_lanes<R: Real>(a: R, b: R) -> R {
        a / b
    }
);
with_kernel!(pub fn div = div_lanes(a, b));
lane_op!(
    pub fn neg<R: Real>(a: R) -> R {
        -a
    }
);
lane_op!(
    pub fn abs<R: Real>(a: R) -> R {
        a.abs()
    }
);
lane_op!(
    fn sqrt_lanes<R: Real>(a: R) -> R {
        a.sqrt()
    }
);
with_kernel!(pub fn sqrt = sqrt_lanes(a));
lane_op!(
    fn inverse_sqrt_lanes<R: Real>(a: R) -> R {
        a.inverse_sqrt()
    }
);
with_kernel!(pub fn inverse_sqrt = inverse_sqrt_lanes(a));
lane_op!(
    pub fn saturate<R: Real>(a: R) -> R {
        a.saturate()
    }
);
lane_op!(
    pub fn min<R: Real>(a: R, b: R) -> R {
        a.min(b)
    }
);
lane_op!(
    pub fn max<R: Real>(a: R, b: R) -> R {
        a.max(b)
    }
);
lane_op!(
    fn mix_lanes<R: Real>(a: R, b: R, t: R) -> R {
        a.mix(b, t)
    }
);
with_kernel!(pub fn mix = mix_lanes(a, b, t));
lane_op!(
    pub fn hull<R: Real>(a: R, b: R) -> R {
        a.hull(b)
    }
);
lane_op!(
    pub fn select<R: Real>(c: Tri, a: R, b: R) -> R {
        R::select(c, a, b)
    }
);
lane_op!(
    pub fn lt<R: Real>(a: R, b: R) -> Tri {
        a.lt(b)
    }
);
lane_op!(
    pub fn le<R: Real>(a: R, b: R) -> Tri {
        a.le(b)
    }
);
lane_op!(
    pub fn gt<R: Real>(a: R, b: R) -> Tri {
        a.gt(b)
    }
);
lane_op!(
    pub fn ge<R: Real>(a: R, b: R) -> Tri {
        a.ge(b)
    }
);
lane_op!(
    pub fn eq<R: Real>(a: R, b: R) -> Tri {
        a.eq(b)
    }
);
lane_op!(
    pub fn ne<R: Real>(a: R, b: R) -> Tri {
        a.ne(b)
    }
);
lane_op!(
    /// a·b − c·d: one component of a cross product.
    fn cross_term_lanes<R: Real>(a: R, b: R, c: R, d: R) -> R {
        a * b - c * d
    }
);
with_kernel!(pub fn cross_term = cross_term_lanes(a, b, c, d));
lane_op!(
    fn dot2_lanes<R: Real>(x0: R, x1: R, y0: R, y1: R) -> R {
        R::dot(&[x0, x1], &[y0, y1])
    }
);
with_kernel!(pub fn dot2 = dot2_lanes(x0, x1, y0, y1));
lane_op!(
    fn dot3_lanes<R: Real>(x0: R, x1: R, x2: R, y0: R, y1: R, y2: R) -> R {
        R::dot(&[x0, x1, x2], &[y0, y1, y2])
    }
);
with_kernel!(pub fn dot3 = dot3_lanes(x0, x1, x2, y0, y1, y2));
lane_op!(
    fn dot4_lanes<R: Real>(x0: R, x1: R, x2: R, x3: R, y0: R, y1: R, y2: R, y3: R) -> R {
        R::dot(&[x0, x1, x2, x3], &[y0, y1, y2, y3])
    }
);
with_kernel!(pub fn dot4 = dot4_lanes(x0, x1, x2, x3, y0, y1, y2, y3));
lane_op!(
    fn sum_of_squares1_lanes<R: Real>(x0: R) -> R {
        R::sum_of_squares(&[x0])
    }
);
with_kernel!(pub fn sum_of_squares1 = sum_of_squares1_lanes(x0));
lane_op!(
    fn sum_of_squares2_lanes<R: Real>(x0: R, x1: R) -> R {
        R::sum_of_squares(&[x0, x1])
    }
);
with_kernel!(pub fn sum_of_squares2 = sum_of_squares2_lanes(x0, x1));
lane_op!(
    fn sum_of_squares3_lanes<R: Real>(x0: R, x1: R, x2: R) -> R {
        R::sum_of_squares(&[x0, x1, x2])
    }
);
with_kernel!(pub fn sum_of_squares3 = sum_of_squares3_lanes(x0, x1, x2));
lane_op!(
    fn sum_of_squares4_lanes<R: Real>(x0: R, x1: R, x2: R, x3: R) -> R {
        R::sum_of_squares(&[x0, x1, x2, x3])
    }
);
with_kernel!(pub fn sum_of_squares4 = sum_of_squares4_lanes(x0, x1, x2, x3));

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Envelope, Interval};

    /// Random envelopes and intervals around f32 values of every sign and size, with zeros,
    /// subnormals, points, huge values and the indeterminate one among them.
    fn columns(n: usize, seed: u64) -> (Vec<Envelope>, Vec<Interval>) {
        let mut x = seed;
        let mut next = move || {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            x
        };
        let special = [
            0.0f32,
            -0.0,
            1.0,
            -1.0,
            1e-40,
            -1e-40,
            f32::MIN_POSITIVE,
            3e38,
            -3e38,
            0.5,
        ];
        let mut env = Vec::with_capacity(n);
        let mut int = Vec::with_capacity(n);
        for _ in 0..n {
            let r = next();
            let pick = |r: u64| -> f32 {
                if r.is_multiple_of(5) {
                    special[(r >> 8) as usize % special.len()]
                } else {
                    // a random f32 with exponent in a wide range
                    let e = ((r >> 8) % 80) as i32 - 40;
                    let m = ((r >> 20) % (1 << 23)) as f32 / (1 << 23) as f32 + 1.0;
                    let s = if (r >> 60) & 1 == 1 { -1.0 } else { 1.0 };
                    s * m * 2f32.powi(e)
                }
            };
            let (a, b) = (pick(r), pick(next()));
            let (lo, hi) = (a.min(b) as f64, a.max(b) as f64);
            if r % 97 == 0 {
                env.push(Envelope::INDETERMINATE);
                int.push(Interval::new(f64::NEG_INFINITY, f64::INFINITY));
            } else {
                env.push(Envelope::new(lo, hi));
                // an interval need not lie on the f32 grid
                int.push(Interval::new(lo - lo.abs() * 1e-12, hi + hi.abs() * 3e-13));
            }
        }
        (env, int)
    }

    #[track_caller]
    fn same<T: PartialEq + std::fmt::Debug>(what: &str, a: &[T], b: &[T]) {
        for (i, (x, y)) in a.iter().zip(b).enumerate() {
            assert!(x == y, "{what}, lane {i}: {x:?} against {y:?}");
        }
    }

    /// Each lane's ends, as bits.
    fn bits<R: Real>(v: &[R]) -> Vec<(u64, u64)> {
        v.iter()
            .map(|e| (e.lo().to_bits(), e.hi().to_bits()))
            .collect()
    }

    /// The scalar operation lane by lane, as bits.
    fn scalar<R: Real>(a: &[R], b: &[R], f: fn(R, R) -> R) -> Vec<(u64, u64)> {
        bits(&a.iter().zip(b).map(|(&x, &y)| f(x, y)).collect::<Vec<_>>())
    }

    /// Every instruction set gives the bits of the scalar operations, lane by lane.
    #[test]
    fn every_instruction_set_gives_the_scalar_bits() {
        let n = 4099; // not a multiple of any vector width
        let (ea, ia) = columns(n, 0x9E37_79B9_7F4A_7C15);
        let (eb, ib) = columns(n, 0xD1B5_4A32_D192_ED03);
        let (ec, ic) = columns(n, 0x8CB9_2BA7_2F3D_8DD7);
        let tri: Vec<Tri> = lt(&ea, &eb);
        for isa in available() {
            on(isa, || {
                let w = format!("{isa:?}");
                same(&w, &bits(&add(&ea, &eb)), &scalar(&ea, &eb, |x, y| x + y));
                same(&w, &bits(&sub(&ea, &eb)), &scalar(&ea, &eb, |x, y| x - y));
                same(&w, &bits(&mul(&ea, &eb)), &scalar(&ea, &eb, |x, y| x * y));
                same(&w, &bits(&div(&ea, &eb)), &scalar(&ea, &eb, |x, y| x / y));
                same(
                    &w,
                    &bits(&min(&ea, &eb)),
                    &scalar(&ea, &eb, |x, y| x.min(y)),
                );
                same(
                    &w,
                    &bits(&hull(&ea, &eb)),
                    &scalar(&ea, &eb, |x, y| x.hull(y)),
                );
                let scalar1 = |f: fn(Envelope) -> Envelope| -> Vec<(u64, u64)> {
                    bits(&ea.iter().map(|&x| f(x)).collect::<Vec<_>>())
                };
                same(&w, &bits(&sqrt(&ea)), &scalar1(|x| x.sqrt()));
                same(
                    &w,
                    &bits(&inverse_sqrt(&ea)),
                    &scalar1(|x| x.inverse_sqrt()),
                );
                same(&w, &bits(&abs(&ea)), &scalar1(|x| x.abs()));
                same(&w, &bits(&saturate(&ea)), &scalar1(|x| x.saturate()));
                let scalar_mix: Vec<Envelope> = (0..n).map(|i| ea[i].mix(eb[i], ec[i])).collect();
                same(&w, &bits(&mix(&ea, &eb, &ec)), &bits(&scalar_mix));
                let scalar_dot: Vec<Envelope> = (0..n)
                    .map(|i| Envelope::dot(&[ea[i], eb[i], ec[i]], &[ec[i], ea[i], eb[i]]))
                    .collect();
                same(
                    &w,
                    &bits(&dot3(&ea, &eb, &ec, &ec, &ea, &eb)),
                    &bits(&scalar_dot),
                );
                let scalar_sel: Vec<Envelope> = (0..n)
                    .map(|i| Envelope::select(tri[i], ea[i], eb[i]))
                    .collect();
                same(&w, &bits(&select(&tri, &ea, &eb)), &bits(&scalar_sel));
                let scalar_lt: Vec<Tri> = (0..n).map(|i| ea[i].lt(eb[i])).collect();
                same(&w, &lt(&ea, &eb), &scalar_lt);

                let scalar_cross: Vec<Envelope> =
                    (0..n).map(|i| ea[i] * eb[i] - ec[i] * ea[i]).collect();
                same(
                    &w,
                    &bits(&cross_term(&ea, &eb, &ec, &ea)),
                    &bits(&scalar_cross),
                );

                let each_e = |f: &dyn Fn(usize) -> Envelope| (0..n).map(f).collect::<Vec<_>>();
                let (a, b, c) = (&ea, &eb, &ec);
                same(
                    &w,
                    &bits(&dot2(a, b, c, a)),
                    &bits(&each_e(&|i| Envelope::dot(&[a[i], b[i]], &[c[i], a[i]]))),
                );
                same(
                    &w,
                    &bits(&dot4(a, b, c, a, c, a, b, b)),
                    &bits(&each_e(&|i| {
                        Envelope::dot(&[a[i], b[i], c[i], a[i]], &[c[i], a[i], b[i], b[i]])
                    })),
                );
                same(
                    &w,
                    &bits(&sum_of_squares1(a)),
                    &bits(&each_e(&|i| Envelope::sum_of_squares(&[a[i]]))),
                );
                same(
                    &w,
                    &bits(&sum_of_squares3(a, b, c)),
                    &bits(&each_e(&|i| Envelope::sum_of_squares(&[a[i], b[i], c[i]]))),
                );

                same(&w, &bits(&add(&ia, &ib)), &scalar(&ia, &ib, |x, y| x + y));
                same(&w, &bits(&sub(&ia, &ib)), &scalar(&ia, &ib, |x, y| x - y));
                same(&w, &bits(&mul(&ia, &ib)), &scalar(&ia, &ib, |x, y| x * y));
                let each = |f: &dyn Fn(usize) -> Interval| (0..n).map(f).collect::<Vec<_>>();
                let (a, b, c) = (&ia, &ib, &ic);
                same(
                    &w,
                    &bits(&mix(a, b, c)),
                    &bits(&each(&|i| a[i].mix(b[i], c[i]))),
                );
                same(
                    &w,
                    &bits(&cross_term(a, b, c, a)),
                    &bits(&each(&|i| a[i] * b[i] - c[i] * a[i])),
                );
                same(
                    &w,
                    &bits(&dot2(a, b, c, a)),
                    &bits(&each(&|i| Interval::dot(&[a[i], b[i]], &[c[i], a[i]]))),
                );
                same(
                    &w,
                    &bits(&dot3(a, b, c, c, a, b)),
                    &bits(&each(&|i| {
                        Interval::dot(&[a[i], b[i], c[i]], &[c[i], a[i], b[i]])
                    })),
                );
                same(
                    &w,
                    &bits(&dot4(a, b, c, a, c, a, b, b)),
                    &bits(&each(&|i| {
                        Interval::dot(&[a[i], b[i], c[i], a[i]], &[c[i], a[i], b[i], b[i]])
                    })),
                );
                same(
                    &w,
                    &bits(&sum_of_squares1(a)),
                    &bits(&each(&|i| Interval::sum_of_squares(&[a[i]]))),
                );
                same(
                    &w,
                    &bits(&sum_of_squares2(a, b)),
                    &bits(&each(&|i| Interval::sum_of_squares(&[a[i], b[i]]))),
                );
                same(
                    &w,
                    &bits(&sum_of_squares4(a, b, c, a)),
                    &bits(&each(&|i| {
                        Interval::sum_of_squares(&[a[i], b[i], c[i], a[i]])
                    })),
                );
                same(&w, &bits(&div(&ia, &ib)), &scalar(&ia, &ib, |x, y| x / y));
                let isq: Vec<Interval> = ia.iter().map(|&x| x.sqrt()).collect();
                same(&w, &bits(&sqrt(&ia)), &bits(&isq));
                let idot: Vec<Interval> = (0..n)
                    .map(|i| Interval::sum_of_squares(&[ia[i], ib[i], ic[i]]))
                    .collect();
                same(&w, &bits(&sum_of_squares3(&ia, &ib, &ic)), &bits(&idot));
            });
        }
    }

    /// The AVX2 kernels round toward −∞ from MXCSR: each puts the rounding mode back as it
    /// found it (the bits above show that they round as they must while it is set).
    #[cfg(target_arch = "x86_64")]
    #[test]
    fn the_avx2_kernels_restore_the_rounding_mode() {
        if !available().contains(&Isa::Avx2) {
            return;
        }
        let (e, i) = columns(37, 7);
        let before = crate::avx2::mxcsr();
        on(Isa::Avx2, || {
            let _ = (
                add(&e, &e),
                mul(&e, &e),
                mix(&e, &e, &e),
                dot3(&i, &i, &i, &i, &i, &i),
                div(&e, &e),
                sqrt(&e),
                inverse_sqrt(&e),
                Envelope::reassociated_product(&[&e, &e, &e], &[false, true, false]),
            );
        });
        assert_eq!(crate::avx2::mxcsr(), before);
        // and nearest rounding holds after them: 1 − 2⁻⁶⁰ is 1 to nearest, below 1 rounded down
        let x = std::hint::black_box(1.0f64) - std::hint::black_box(2f64.powi(-60));
        assert_eq!(x, 1.0);
    }

    /// A reassociable chain's envelope (folded in registers on AVX-512) has the portable
    /// loops' bits: chains of products and quotients of every length from two to six, over
    /// envelopes of every sign and size.
    #[test]
    fn every_instruction_set_bounds_a_chain_with_the_same_bits() {
        let n = 1027;
        let mut cols: Vec<Vec<Envelope>> = (0..6).map(|k| columns(n, 0x51ED_270B + k).0).collect();
        // and the same factors made ≥ 0, whose blocks take the kernels' path for factors of
        // one sign
        let magnitudes: Vec<Vec<Envelope>> = cols
            .iter()
            .map(|c| c.iter().map(|e| e.abs()).collect())
            .collect();
        cols.extend(magnitudes);
        let flags = [false, true, false, false, true, false];
        for (len, from) in (2..=6).flat_map(|len| [(len, 0), (len, 6)]) {
            let factors: Vec<&[Envelope]> = cols[from..from + len].iter().map(|c| &c[..]).collect();
            for inverse in [&[false; 6][..len], &flags[..len]] {
                let portable = on(Isa::Portable, || {
                    Envelope::reassociated_product(&factors, inverse).unwrap()
                });
                for isa in available() {
                    let got = on(isa, || {
                        Envelope::reassociated_product(&factors, inverse).unwrap()
                    });
                    same(
                        &format!("{isa:?}, {inverse:?}"),
                        &bits(&got),
                        &bits(&portable),
                    );
                }
            }
        }
    }

    /// An envelope made with ends off the f32 grid (only `Envelope::new` can) still gets an
    /// enclosure on every instruction set: the AVX-512 kernels round such ends outward first.
    #[test]
    fn envelopes_off_the_f32_grid_stay_enclosed() {
        let a: Vec<Envelope> = (1..=37)
            .map(|k| Envelope::new(0.1 * k as f64, 0.3 * k as f64))
            .collect();
        let b: Vec<Envelope> = (1..=37)
            .map(|k| Envelope::new(-0.7 / k as f64, 0.2 / k as f64))
            .collect();
        for isa in available() {
            let (s, p) = on(isa, || (add(&a, &b), mul(&a, &b)));
            for i in 0..a.len() {
                let (x, y) = (a[i], b[i]);
                assert!(
                    s[i].lo <= x.lo + y.lo && s[i].hi >= x.hi + y.hi,
                    "{isa:?}: {:?}",
                    s[i]
                );
                // x ≥ 0, so the product's ends are x.hi·y.lo and x.hi·y.hi
                assert!(
                    p[i].lo <= x.hi * y.lo && p[i].hi >= x.hi * y.hi,
                    "{isa:?}: {:?}",
                    p[i]
                );
                for e in [s[i].lo, s[i].hi, p[i].lo, p[i].hi] {
                    assert_eq!(e, e as f32 as f64, "{isa:?}: {e} is off the f32 grid");
                }
            }
        }
    }

    /// Below 2⁻⁹⁰⁰ an interval product may differ by instruction set (avx512.rs): each one still
    /// holds the exact product, checked by FMA (whose residuals there are still normal f64s),
    /// and none is wider than the portable one.
    #[test]
    fn tiny_interval_products_enclose_on_every_instruction_set() {
        let a: Vec<Interval> = (1..=64)
            .map(|k| Interval::new(k as f64 * 1.3e-141, k as f64 * 1.7e-141))
            .collect();
        let b: Vec<Interval> = (1..=64)
            .map(|k| Interval::new(k as f64 * 2.9e-140, k as f64 * 3.1e-140))
            .collect();
        let portable = on(Isa::Portable, || mul(&a, &b));
        for isa in available() {
            let p = on(isa, || mul(&a, &b));
            for i in 0..a.len() {
                let (lo, hi) = (p[i].lo, p[i].hi);
                assert!(
                    lo > 0.0 && lo < 1e-270,
                    "{isa:?}: {lo:e} is not a tiny product"
                );
                assert!(
                    a[i].lo.mul_add(b[i].lo, -lo) >= 0.0,
                    "{isa:?}, lane {i}: {lo:e}"
                );
                assert!(
                    a[i].hi.mul_add(b[i].hi, -hi) <= 0.0,
                    "{isa:?}, lane {i}: {hi:e}"
                );
                assert!(
                    portable[i].lo <= lo && hi <= portable[i].hi,
                    "{isa:?}, lane {i}"
                );
            }
        }
    }

    /// The directed operations enclose the exact result: an f64 interval operation checked
    /// against exact rational arithmetic on the endpoints' products (f32 endpoints multiply
    /// exactly in f64, so the Interval product of two f32 points must be that point).
    #[test]
    fn products_and_sums_of_f32_points_are_exact_and_quotients_enclose() {
        let (e, _) = columns(2000, 42);
        for w in e.windows(2) {
            let (a, b) = (w[0].lo, w[1].lo);
            if !(a.is_finite() && b.is_finite()) {
                continue;
            }
            let p = Interval::new(a, a) * Interval::new(b, b);
            assert_eq!((p.lo, p.hi), (a * b, a * b), "{a:e} × {b:e}");
            if b != 0.0 {
                let q = Interval::new(a, a) / Interval::new(b, b);
                // q.lo · b ≤ a ≤ q.hi · b for b > 0 (reversed for b < 0), checked exactly by FMA
                let (lo_r, hi_r) = (q.lo.mul_add(b, -a), q.hi.mul_add(b, -a));
                if b > 0.0 {
                    assert!(lo_r <= 0.0 && hi_r >= 0.0, "{a:e} / {b:e}: {q:?}");
                } else {
                    assert!(lo_r >= 0.0 && hi_r <= 0.0, "{a:e} / {b:e}: {q:?}");
                }
                assert!(q.hi - q.lo <= 2.0 * (q.lo.next_up() - q.lo).abs().max(1e-300));
            }
        }
    }
}
