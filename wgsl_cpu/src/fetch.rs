//! How a scalar type reads a filtered texture fetch: the texture model is a property of the
//! scalar (`Real::fetch_model`).

/// How a scalar reads a fetch: a point lookup (f64, f32), the exact mathematics of the filter
/// over a box of arguments (Interval), or everything a device of the given filtering precision
/// may return for a box (Envelope).
#[derive(Clone, Copy)]
pub enum FetchModel {
    Point,
    Boxed {
        /// Absolute error of the device's face coordinates s, t ∈ [0, 1].
        st: f64,
        /// The grid (divisions per texel, 2^subTexelPrecisionBits) texel coordinates snap to;
        /// 0 for none.
        sub_texel: f64,
        /// The grid (2^mipmapPrecisionBits) the blend between levels snaps to; 0 for none.
        mip: f64,
        /// Error of the blend's own arithmetic, relative to the largest texel read.
        arithmetic: f64,
        /// Whether subnormal direction components may be flushed to zero (f32 devices may).
        ftz: bool,
    },
}
