//! Rounding toward −∞ from MXCSR: the mode's change, and each instruction that obeys it.

use std::arch::asm;
use std::arch::x86_64::*;

/// MXCSR's rounding-control field (bits 13 and 14) and its value for "toward −∞".
const ROUNDING_CONTROL: u32 = 0x6000;
const TOWARD_NEGATIVE: u32 = 0x2000;

/// This thread's MXCSR.
pub fn mxcsr() -> u32 {
    let mut csr = 0u32;
    // SAFETY: stmxcsr stores four bytes at the address given, a u32 of this frame (SSE is
    // baseline on x86-64)
    unsafe { asm!("stmxcsr [{p}]", p = in(reg) &mut csr, options(nostack, preserves_flags)) };
    csr
}

/// MXCSR as the caller had it, and the same rounding toward −∞: each set by one `ldmxcsr`.
pub(super) struct Modes {
    saved: u32,
    down: u32,
}

impl Modes {
    #[inline]
    pub(super) fn new() -> Modes {
        let saved = mxcsr();
        Modes {
            saved,
            down: (saved & !ROUNDING_CONTROL) | TOWARD_NEGATIVE,
        }
    }
    /// Round toward −∞ from here.
    #[inline]
    pub(super) fn down(&self) {
        load(&self.down);
    }
    /// Round as the caller did from here.
    #[inline]
    pub(super) fn restore(&self) {
        load(&self.saved);
    }
}

#[inline]
fn load(csr: &u32) {
    // SAFETY: ldmxcsr reads four bytes at the address given; only the rounding mode changes
    unsafe { asm!("ldmxcsr [{p}]", p = in(reg) csr, options(nostack, preserves_flags, readonly)) };
}

/// MXCSR rounding toward −∞ while this lives, and as it was again once it is dropped.
pub(super) struct Downward(Modes);

impl Downward {
    #[inline]
    pub(super) fn new() -> Downward {
        let modes = Modes::new();
        modes.down();
        Downward(modes)
    }
}

impl Drop for Downward {
    #[inline]
    fn drop(&mut self) {
        self.0.restore();
    }
}

/// `fn name(a, b) -> r`: one instruction whose rounding is MXCSR's, as an `asm!` block of its
/// own (not `pure`: it stays between the mode's change and its restoration).
macro_rules! rounded {
    ($(#[$m:meta])* $name:ident = $insn:literal ($($x:ident: $t:ty),+) -> $out:ty) => {
        $(#[$m])*
        #[inline]
        #[target_feature(enable = "avx2,fma")]
        pub(super) fn $name($($x: $t),+) -> $out {
            let r: $out;
            // SAFETY: one arithmetic instruction on registers, reading and writing no memory
            unsafe {
                asm!(
                    concat!($insn, " {r}", $(", {", stringify!($x), "}"),+),
                    r = lateout(ymm_reg) r,
                    $($x = in(ymm_reg) $x,)+
                    options(nomem, nostack, preserves_flags)
                )
            };
            r
        }
    };
}

rounded!(add_pd = "vaddpd" (a: __m256d, b: __m256d) -> __m256d);
rounded!(mul_pd = "vmulpd" (a: __m256d, b: __m256d) -> __m256d);
rounded!(div_pd = "vdivpd" (a: __m256d, b: __m256d) -> __m256d);
rounded!(sqrt_pd = "vsqrtpd" (a: __m256d) -> __m256d);
rounded!(add_ps = "vaddps" (a: __m256, b: __m256) -> __m256);
rounded!(mul_ps = "vmulps" (a: __m256, b: __m256) -> __m256);

/// Four f64 to four f32, rounded as MXCSR says.
#[inline]
#[target_feature(enable = "avx2,fma")]
pub(super) fn cvtpd_ps(a: __m256d) -> __m128 {
    let r: __m128;
    // SAFETY: as for `rounded!`
    unsafe {
        asm!(
            "vcvtpd2ps {r}, {a}",
            r = lateout(xmm_reg) r,
            a = in(ymm_reg) a,
            options(nomem, nostack, preserves_flags)
        )
    };
    r
}
