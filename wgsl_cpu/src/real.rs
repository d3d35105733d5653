//! The `Real` trait: the scalar every reference function and the naga interpreter are generic over.
//!
//! Four implementations:
//! - `f64` and `f32`: plain point evaluation.
//! - [`Interval`]: a tight f64 interval. Each operation is exact real arithmetic on the interval,
//!   rounded outward by f64 ULPs, so the result always contains the exact mathematical value.
//!   A WGSL f32 literal stands for the real number it was rounded from: its interval is the f32
//!   rounding cell around it (half an f32 ULP either side).
//! - [`Envelope`]: every value a conforming f32 implementation may return for the operation, by the
//!   accuracy table of the WGSL specification, section "Floating Point Accuracy". Inputs and
//!   literals are exact f32 values; each operation's exact result interval is rounded outward to
//!   the f32 grid and widened by the operation's stated error.
//!
//! Fused multiply-add: naga's SPIR-V backend never decorates NoContraction, so a Vulkan driver may
//! fuse `a * b + c`. Every envelope of a product contains the exact product as well as its rounding,
//! so the envelope of the sum covers the fused and the unfused evaluation alike.
//!
//! An interval is *indeterminate* when WGSL gives no bound for the operation (a division by a value
//! that may be 0, log of a value that may be ≤ 0, pow of a base that may be ≤ 0, acos outside
//! [-1, 1], an overflow, a NaN input). It is then `[-∞, +∞]`.

use crate::fetch::FetchModel;
use crate::Tri;
use std::fmt::Debug;
use std::ops::{Add, Div, Mul, Neg, Sub};

/// The scalar of the reference and of the interpreter.
pub trait Real:
    Copy
    + Debug
    + Send
    + Sync
    + 'static
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
{
    const NAME: &'static str;
    /// How this scalar reads a filtered texture fetch (`texture::enclosure`), given the device's
    /// (subTexelPrecisionBits, mipmapPrecisionBits).
    fn fetch_model(filter_precision: (u32, u32)) -> FetchModel;
    /// An exact f32 argument.
    fn from_f32(x: f32) -> Self;
    /// A real constant of the reference, known to f64 precision (π, 0.16, ...).
    fn c(x: f64) -> Self;
    /// A WGSL f32 literal.
    fn wgsl_literal(x: f32) -> Self;
    /// A value with no bound (NaN for points, [−∞, ∞] for intervals).
    fn nan() -> Self;

    fn sqrt(self) -> Self;
    fn inverse_sqrt(self) -> Self;
    fn exp(self) -> Self;
    fn exp2(self) -> Self;
    fn ln(self) -> Self;
    fn log2(self) -> Self;
    fn pow(self, y: Self) -> Self;
    fn sin(self) -> Self;
    fn cos(self) -> Self;
    fn tan(self) -> Self {
        self.sin() / self.cos()
    }
    fn acos(self) -> Self;
    fn asin(self) -> Self;
    fn atan(self) -> Self;
    fn atan2(self, x: Self) -> Self;
    fn abs(self) -> Self;
    fn min(self, o: Self) -> Self;
    fn max(self, o: Self) -> Self;
    fn floor(self) -> Self;
    fn ceil(self) -> Self;
    fn round(self) -> Self;
    fn trunc(self) -> Self;
    /// A sum of products, with the dot product's accuracy (WGSL: inherited from the sum of x[i]*y[i]).
    #[inline(always)]
    fn dot(x: &[Self], y: &[Self]) -> Self {
        let mut s = x[0] * y[0];
        for i in 1..x.len() {
            s = s + x[i] * y[i];
        }
        s
    }

    /// Σ x[i]², as dot(x, x): never below 0, since each term is one value times itself (f32
    /// rounds x·x to ≥ 0, and sums of non-negative terms stay non-negative). An interval that
    /// takes the two factors as independent may dip below 0; those override this.
    #[inline(always)]
    fn sum_of_squares(x: &[Self]) -> Self {
        Self::dot(x, x)
    }

    /// Whether this scalar bounds reassociated chains (`reassociated_sum`, `_product`).
    const REASSOCIATES: bool = false;
    /// For every lane i, the value of a chain of additions over `terms[j][i]` whose order an
    /// implementation may change (WGSL §"Reassociation and Fusion"), terms negated where `negate`
    /// says: every order's, the source order's among them. `None` when this scalar does not
    /// model reassociation (its source-order value stands).
    fn reassociated_sum(_terms: &[&[Self]], _negate: &[bool]) -> Option<Vec<Self>> {
        None
    }
    /// The same for a chain of multiplications and divisions (`inverse` marks divisors).
    fn reassociated_product(_factors: &[&[Self]], _inverse: &[bool]) -> Option<Vec<Self>> {
        None
    }

    fn lt(self, o: Self) -> Tri;
    fn le(self, o: Self) -> Tri;
    fn eq(self, o: Self) -> Tri;
    #[inline(always)]
    fn gt(self, o: Self) -> Tri {
        o.lt(self)
    }
    #[inline(always)]
    fn ge(self, o: Self) -> Tri {
        o.le(self)
    }
    #[inline(always)]
    fn ne(self, o: Self) -> Tri {
        self.eq(o).negate()
    }
    /// The smallest value of this type that contains both.
    fn hull(self, o: Self) -> Self;
    /// `a` where the condition holds, `b` where not, their hull where it may go either way.
    #[inline(always)]
    fn select(c: Tri, a: Self, b: Self) -> Self {
        match c {
            Tri::True => a,
            Tri::False => b,
            Tri::Both => a.hull(b),
        }
    }

    fn lo(self) -> f64;
    fn hi(self) -> f64;
    fn mid(self) -> f64 {
        0.5 * (self.lo() + self.hi())
    }
    /// No bound: a NaN, an overflow, or an operation WGSL leaves unbounded.
    fn indeterminate(self) -> bool {
        let (l, h) = (self.lo(), self.hi());
        !(l.is_finite() && h.is_finite())
    }

    // Derived operations, written once for every scalar.
    #[inline(always)]
    fn zero() -> Self {
        Self::c(0.0)
    }
    #[inline(always)]
    fn one() -> Self {
        Self::from_f32(1.0)
    }
    #[inline(always)]
    fn clamp(self, lo: Self, hi: Self) -> Self {
        self.max(lo).min(hi)
    }
    #[inline(always)]
    fn saturate(self) -> Self {
        self.clamp(Self::zero(), Self::one())
    }
    #[inline(always)]
    fn sqr(self) -> Self {
        self * self
    }
    /// x⁵ by multiplications: x·x·x·x·x has none of pow(0, 5)'s trouble.
    #[inline(always)]
    fn pow5(self) -> Self {
        let x2 = self * self;
        x2 * x2 * self
    }
    /// WGSL's mix: inherited from x·(1 − a) + y·a.
    #[inline(always)]
    fn mix(self, y: Self, a: Self) -> Self {
        self * (Self::one() - a) + y * a
    }
}

// ---------------------------------------------------------------- points

macro_rules! point_real {
    ($t:ty, $name:expr) => {
        impl Real for $t {
            const NAME: &'static str = $name;
            /// A point lookup.
            fn fetch_model(_: (u32, u32)) -> FetchModel {
                FetchModel::Point
            }
            fn from_f32(x: f32) -> Self {
                x as $t
            }
            fn c(x: f64) -> Self {
                x as $t
            }
            fn wgsl_literal(x: f32) -> Self {
                x as $t
            }
            fn nan() -> Self {
                <$t>::NAN
            }
            fn sqrt(self) -> Self {
                <$t>::sqrt(self)
            }
            fn inverse_sqrt(self) -> Self {
                1.0 / <$t>::sqrt(self)
            }
            fn exp(self) -> Self {
                <$t>::exp(self)
            }
            fn exp2(self) -> Self {
                <$t>::exp2(self)
            }
            fn ln(self) -> Self {
                <$t>::ln(self)
            }
            fn log2(self) -> Self {
                <$t>::log2(self)
            }
            fn pow(self, y: Self) -> Self {
                <$t>::powf(self, y)
            }
            fn sin(self) -> Self {
                <$t>::sin(self)
            }
            fn cos(self) -> Self {
                <$t>::cos(self)
            }
            fn tan(self) -> Self {
                <$t>::tan(self)
            }
            fn acos(self) -> Self {
                <$t>::acos(self)
            }
            fn asin(self) -> Self {
                <$t>::asin(self)
            }
            fn atan(self) -> Self {
                <$t>::atan(self)
            }
            fn atan2(self, x: Self) -> Self {
                <$t>::atan2(self, x)
            }
            fn abs(self) -> Self {
                <$t>::abs(self)
            }
            fn min(self, o: Self) -> Self {
                <$t>::min(self, o)
            }
            fn max(self, o: Self) -> Self {
                <$t>::max(self, o)
            }
            fn floor(self) -> Self {
                <$t>::floor(self)
            }
            fn ceil(self) -> Self {
                <$t>::ceil(self)
            }
            fn round(self) -> Self {
                <$t>::round_ties_even(self)
            }
            fn trunc(self) -> Self {
                <$t>::trunc(self)
            }
            fn lt(self, o: Self) -> Tri {
                Tri::from_bool(self < o)
            }
            fn le(self, o: Self) -> Tri {
                Tri::from_bool(self <= o)
            }
            fn eq(self, o: Self) -> Tri {
                Tri::from_bool(self == o)
            }
            fn hull(self, o: Self) -> Self {
                // A point cannot hold two values; the midpoint is the honest single answer.
                0.5 * (self + o)
            }
            fn lo(self) -> f64 {
                self as f64
            }
            fn hi(self) -> f64 {
                self as f64
            }
        }
    };
}
point_real!(f64, "f64");
point_real!(f32, "f32");
