//! IEEE 754 binary16 ("half") conversions, by hand: EXR stores most texels as halves.

/// Exact half -> f32 (every half is an f32): subnormals, infinities and NaN payloads included.
pub(crate) fn to_f32(h: u16) -> f32 {
    let sign = u32::from(h & 0x8000) << 16;
    let exponent = u32::from((h >> 10) & 0x1f);
    let mantissa = u32::from(h & 0x3ff);
    if exponent == 0 {
        // Zero or subnormal: mantissa * 2^-24, which f32 holds exactly.
        let magnitude = mantissa as f32 * f32::powi(2.0, -24);
        return if sign != 0 { -magnitude } else { magnitude };
    }
    let bits = match exponent {
        0x1f => sign | 0x7f80_0000 | (mantissa << 13),
        _ => sign | ((exponent + 112) << 23) | (mantissa << 13),
    };
    f32::from_bits(bits)
}

/// f32 -> half, rounding to nearest even; overflow gives infinity, NaN stays NaN.
pub(crate) fn from_f32(f: f32) -> u16 {
    let bits = f.to_bits();
    let sign = ((bits >> 16) & 0x8000) as u16;
    let magnitude = bits & 0x7fff_ffff;
    if magnitude >= 0x7f80_0000 {
        // Infinity, or NaN with its top payload bits (forced nonzero so it stays a NaN).
        let payload = ((magnitude & 0x007f_ffff) >> 13) as u16;
        let nan_bit = u16::from(magnitude > 0x7f80_0000 && payload == 0);
        return sign | 0x7c00 | payload | nan_bit;
    }
    if magnitude >= 0x4780_0000 {
        // >= 65536 rounds to infinity; 65520..65536 is handled by the rounding below.
        return sign | 0x7c00;
    }
    if magnitude >= 0x3880_0000 {
        // Normal half: rebias the exponent, round the 13 dropped bits to nearest even.
        let rebased = magnitude - 0x3800_0000;
        let rounded = (rebased + 0x0fff + ((rebased >> 13) & 1)) >> 13;
        return sign | rounded as u16;
    }
    if magnitude < 0x3300_0001 {
        // At most half the smallest subnormal: rounds to (signed) zero.
        return sign;
    }
    // Subnormal half: shift the full 24-bit significand, round to nearest even.
    let exponent = magnitude >> 23;
    let significand = 0x0080_0000 | (magnitude & 0x007f_ffff);
    let shift = 126 - exponent;
    let kept = significand >> shift;
    let rest = significand << (32 - shift);
    let round_up = rest > 0x8000_0000 || (rest == 0x8000_0000 && kept & 1 != 0);
    sign | (kept + u32::from(round_up)) as u16
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_half_round_trips_through_f32() {
        for h in 0..=u16::MAX {
            let f = to_f32(h);
            if f.is_nan() {
                assert!(to_f32(from_f32(f)).is_nan(), "{h:04x}");
            } else {
                assert_eq!(from_f32(f), h, "{h:04x} -> {f:e}");
            }
        }
    }

    #[test]
    fn known_values_and_rounding() {
        assert_eq!(to_f32(0x3c00), 1.0);
        assert_eq!(to_f32(0x0001), 2f32.powi(-24));
        assert_eq!(to_f32(0x8001), -(2f32.powi(-24)));
        assert_eq!(to_f32(0x7bff), 65504.0);
        assert_eq!(to_f32(0x7c00), f32::INFINITY);
        assert_eq!(from_f32(65520.0), 0x7c00);
        assert_eq!(from_f32(65519.0), 0x7bff);
        // 1 + 2^-11 is halfway between 1 and the next half: ties go to even (1).
        assert_eq!(from_f32(1.0 + 2f32.powi(-11)), 0x3c00);
        assert_eq!(from_f32(2f32.powi(-25)), 0x0000);
        assert_eq!(from_f32(2f32.powi(-25) * 1.5), 0x0001);
    }
}
