//! Angle wrapping, and the floor it needs.

use core::f64::consts::{PI, TAU};

/// ⌊x⌋, fast where the streaming core needs it: for |x| < 2⁵² the truncation toward zero, less
/// one for a negative non-integer (exact, as every such float's integer part fits an i64); beyond,
/// and for NaN, `libm::floor` (whose portable version costs a few dozen instructions on a CPU
/// without SSE4.1's rounding instruction).
#[inline]
pub fn floor(x: f64) -> f64 {
    if libm::fabs(x) < 4.5e15 {
        let t = x as i64 as f64;
        if t > x {
            t - 1.0
        } else {
            t
        }
    } else {
        libm::floor(x)
    }
}

/// Wraps an angle to [0, 2π).
pub fn wrap_two_pi(a: f64) -> f64 {
    let w = a - TAU * floor(a / TAU);
    // Round-off can land on exactly 2π (or a hair below 0) for inputs near a multiple of 2π.
    if (0.0..TAU).contains(&w) {
        w
    } else {
        0.0
    }
}

/// Wraps an angle to (−π, π].
pub fn wrap_pi(a: f64) -> f64 {
    let w = wrap_two_pi(a);
    if w > PI {
        w - TAU
    } else {
        w
    }
}
