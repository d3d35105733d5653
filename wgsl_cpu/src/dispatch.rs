//! The typed entry points of the instruction sets' own kernels (avx512/, avx2/): which
//! operations have them, and the dispatch from a column of any [`Real`](crate::Real) to the
//! kernel of its type.

/// The columns as `T`, which `R` is.
///
/// # Safety
/// `R` is `T`.
pub(crate) unsafe fn cast<R, T>(a: &[R]) -> &[T] {
    unsafe { std::slice::from_raw_parts(a.as_ptr() as *const T, a.len()) }
}

pub(crate) fn into_columns<T: 'static, R: 'static>(v: Vec<T>) -> Vec<R> {
    assert_eq!(std::any::TypeId::of::<R>(), std::any::TypeId::of::<T>());
    let mut v = std::mem::ManuallyDrop::new(v);
    // SAFETY: R and T are one type (checked above)
    unsafe { Vec::from_raw_parts(v.as_mut_ptr() as *mut R, v.len(), v.capacity()) }
}

/// The typed entry points of an instruction set's kernels. For each operation, the column
/// functions (made by the calling module's own `envelope_columns!` and `interval_columns!`, which
/// enable its features), and `pub fn name<R: Real>(columns) -> Option<Vec<R>>`: the one of R's
/// type, `None` for other scalars. The caller checks that the CPU runs the module's instruction
/// set.
macro_rules! typed_kernels {
    () => {};
    ($name:ident($($a:ident),+) envelope: $e:ident = $ef:ident interval: $i:ident = $if_:ident;
        $($rest:tt)*) => {
        envelope_columns!($e($($a),+) = $ef);
        interval_columns!($i($($a),+) = $if_);
        $crate::dispatch::typed_kernels!(@entry $name($($a),+)
            $crate::dispatch::typed_kernels!(@on Envelope, $e($($a),+));
            $crate::dispatch::typed_kernels!(@on Interval, $i($($a),+)););
        $crate::dispatch::typed_kernels!($($rest)*);
    };
    ($name:ident($($a:ident),+) interval: $i:ident = $if_:ident; $($rest:tt)*) => {
        interval_columns!($i($($a),+) = $if_);
        $crate::dispatch::typed_kernels!(@entry $name($($a),+)
            $crate::dispatch::typed_kernels!(@on Interval, $i($($a),+)););
        $crate::dispatch::typed_kernels!($($rest)*);
    };
    ($name:ident($($a:ident),+) envelope: $e:ident = $ef:ident; $($rest:tt)*) => {
        envelope_columns!($e($($a),+) = $ef);
        $crate::dispatch::typed_kernels!(@entry $name($($a),+)
            $crate::dispatch::typed_kernels!(@on Envelope, $e($($a),+)););
        $crate::dispatch::typed_kernels!($($rest)*);
    };
    (@entry $name:ident($($a:ident),+) $($on:tt)*) => {
        #[allow(clippy::too_many_arguments)]
        pub fn $name<R: $crate::Real>($($a: &[R]),+) -> Option<Vec<R>> {
            $($on)*
            None
        }
    };
    (@on $t:ident, $f:ident($($a:ident),+)) => {
        if std::any::TypeId::of::<R>() == std::any::TypeId::of::<$crate::$t>() {
            // SAFETY: R is $t, and the caller checked the instruction set.
            return Some($crate::dispatch::into_columns(unsafe {
                $f($($crate::dispatch::cast::<R, $crate::$t>($a)),+)
            }));
        }
    };
}
pub(crate) use typed_kernels;

/// The sums and products every instruction set with kernels of its own has them for (avx512/,
/// avx2/): each module's lane functions have these names.
macro_rules! packed_kernels {
    () => {
        $crate::dispatch::typed_kernels! {
            add(a, b) envelope: envelope_add_columns = envelope_add
                interval: interval_add_columns = interval_add;
            sub(a, b) envelope: envelope_sub_columns = envelope_sub
                interval: interval_sub_columns = interval_sub;
            mul(a, b) envelope: envelope_mul_columns = envelope_mul
                interval: interval_mul_columns = interval_mul;
            mix(a, b, t) envelope: envelope_mix_columns = envelope_mix
                interval: interval_mix_columns = interval_mix;
            cross_term(a, b, c, d) envelope: envelope_cross_term_columns = envelope_cross_term
                interval: interval_cross_term_columns = interval_cross_term;
            dot2(x0, x1, y0, y1) interval: interval_dot2_columns = interval_dot2;
            dot3(x0, x1, x2, y0, y1, y2) interval: interval_dot3_columns = interval_dot3;
            dot4(x0, x1, x2, x3, y0, y1, y2, y3) interval: interval_dot4_columns = interval_dot4;
            sum_of_squares1(x0) interval: interval_sum_of_squares1_columns = interval_sum_of_squares1;
            sum_of_squares2(x0, x1)
                interval: interval_sum_of_squares2_columns = interval_sum_of_squares2;
            sum_of_squares3(x0, x1, x2)
                interval: interval_sum_of_squares3_columns = interval_sum_of_squares3;
            sum_of_squares4(x0, x1, x2, x3)
                interval: interval_sum_of_squares4_columns = interval_sum_of_squares4;
        }
    };
}
pub(crate) use packed_kernels;

/// The envelope's quotient and roots, which every instruction set with kernels of its own has
/// (avx512/, avx2/).
macro_rules! ends_kernels {
    () => {
        $crate::dispatch::typed_kernels! {
            div(a, b) envelope: envelope_div_columns = envelope_div;
            sqrt(a) envelope: envelope_sqrt_columns = envelope_sqrt;
            inverse_sqrt(a) envelope: envelope_inverse_sqrt_columns = envelope_inverse_sqrt;
        }
    };
}
pub(crate) use ends_kernels;
