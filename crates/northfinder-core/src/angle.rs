//! Angle wrapping, and the floor it needs; an angle held as its sine and cosine ([`Turn`]).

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

/// A difference of two angles taken the short way round, in (−π, π]: the difference itself when
/// it is there already (an unwrapped encoder's step, or a wrapped one's between wraps), so that
/// the usual step costs a comparison and no round-off; [`wrap_pi`] otherwise (NaN gives 0, as
/// there).
#[inline]
pub fn short(d: f64) -> f64 {
    if -PI < d && d <= PI {
        d
    } else {
        wrap_pi(d)
    }
}

#[cfg(test)]
mod tests {
    use super::{floor, short, wrap_pi};
    use core::f64::consts::PI;

    /// The short way round: a step in (−π, π] to the bit, one beyond it wrapped, the ends as
    /// [`wrap_pi`] puts them.
    #[test]
    fn short_is_the_step_itself_or_wrapped() {
        for d in [0.0, 1e-9, -1e-9, 0.1, -3.0, PI, PI - 1e-12] {
            assert_eq!(short(d).to_bits(), d.to_bits(), "{d}");
        }
        assert_eq!(short(-PI), PI);
        for d in [4.0, -4.0, 7.0, 100.0, -2.0 * PI + 0.25] {
            assert_eq!(short(d), wrap_pi(d), "{d}");
            assert!(short(d) > -PI && short(d) <= PI, "{d}");
        }
        assert!((short(2.0 * PI + 0.25) - 0.25).abs() < 1e-15);
    }

    /// Against libm's floor, at integers, just either side of them, both signs, and beyond 2⁵².
    #[test]
    fn floor_matches_libm() {
        let mut xs = [
            0.0,
            -0.0,
            0.5,
            -0.5,
            1.0,
            -1.0,
            3.999_999_999,
            -3.000_000_001,
            1e15 + 0.5,
        ];
        xs[8] = -xs[8];
        for x in xs.into_iter().chain([4.6e15, -4.6e15, 1e300, -1e300]) {
            for y in [
                x,
                libm::nextafter(x, f64::INFINITY),
                libm::nextafter(x, -f64::INFINITY),
            ] {
                assert_eq!(floor(y), libm::floor(y), "{y:e}");
            }
        }
        assert!(floor(f64::NAN).is_nan());
        assert_eq!(floor(f64::INFINITY), f64::INFINITY);
    }
}

/// An angle held as its sine and cosine: what rotation matrices and sensor axes are made of, so
/// that a caller who already has them (a phasor, a sum of angles) need not take a sine again.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Turn {
    /// sin a.
    pub sin: f64,
    /// cos a.
    pub cos: f64,
}

impl Turn {
    /// The turn of angle `a` (rad).
    #[inline]
    pub fn of(a: f64) -> Self {
        let (sin, cos) = libm::sincos(a);
        Self { sin, cos }
    }

    /// The turn of `a + b`: `sin(a+b) = sin a·cos b + cos a·sin b`,
    /// `cos(a+b) = cos a·cos b − sin a·sin b`.
    #[inline]
    pub fn plus(self, b: Self) -> Self {
        Self {
            sin: self.sin * b.cos + self.cos * b.sin,
            cos: self.cos * b.cos - self.sin * b.sin,
        }
    }
}
