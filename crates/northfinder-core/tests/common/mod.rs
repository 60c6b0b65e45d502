//! Test-only reference model, written out by hand from DESIGN.md §2–3 and published constants.
//!
//! Nothing here calls the crate's formulas: the sensor model, gravity and the body axes are
//! re-derived so that a sign or convention error shared by the implementation and its own forward
//! model cannot pass unnoticed.
#![allow(dead_code)]

use std::f64::consts::{PI, TAU};

use northfinder_core::{Sample, Solution};

/// One degree, rad.
pub const DEG: f64 = PI / 180.0;
/// One degree per hour, rad/s.
pub const DEG_H: f64 = DEG / 3600.0;
/// One micro-g, m/s² (g₀ = 9.80665 m/s², 3rd CGPM 1901).
pub const UG: f64 = 9.806_65e-6;
/// One arcminute, rad.
pub const ARCMIN: f64 = DEG / 60.0;

/// WGS84 Earth rate, rad/s (NIMA TR8350.2 §3.2.4).
pub const OMEGA: f64 = 7.292_115e-5;
/// WGS84 semi-major axis, m (NIMA TR8350.2 Table 3.1).
pub const A_WGS84: f64 = 6_378_137.0;
/// WGS84 flattening (NIMA TR8350.2 Table 3.1).
pub const F_WGS84: f64 = 1.0 / 298.257_223_563;
/// WGS84 first eccentricity squared (NIMA TR8350.2 Table 3.3).
pub const E2_WGS84: f64 = 6.694_379_990_14e-3;
/// WGS84 normal gravity at the equator, m/s² (NIMA TR8350.2 Table 3.4).
pub const GAMMA_E: f64 = 9.780_325_335_9;
/// WGS84 normal gravity at the pole, m/s² (NIMA TR8350.2 Table 3.4).
pub const GAMMA_P: f64 = 9.832_184_937_9;
/// WGS84 Somigliana constant k = bγ_p/(aγ_e) − 1 (NIMA TR8350.2 Table 3.4). Computing it from the
/// rounded γ_p instead moves g by ~1e-12 relative, which shows in a 1e-9 check of a 100 µg bias.
pub const K_WGS84: f64 = 1.931_852_652_41e-3;
/// WGS84 m = ω²a²b/GM (NIMA TR8350.2 Table 3.4).
pub const M_WGS84: f64 = 3.449_786_506_84e-3;

/// The magic skew from first principles: the angle between (1,1,1)/√3 and (0,0,1).
pub fn magic_skew() -> f64 {
    (1.0 / 3.0_f64.sqrt()).acos()
}

/// Somigliana normal gravity with the second-order free-air correction (NIMA TR8350.2 eqs. 4-1
/// and 4-3): `γ₀ = γ_e (1 + k sin²φ)/√(1 − e² sin²φ)`,
/// `γ_h = γ₀ [1 − (2/a)(1 + f + m − 2f sin²φ) h + (3/a²) h²]`.
pub fn gravity(lat: f64, h: f64) -> f64 {
    let k = K_WGS84;
    let s2 = lat.sin().powi(2);
    let g0 = GAMMA_E * (1.0 + k * s2) / (1.0 - E2_WGS84 * s2).sqrt();
    g0 * (1.0 - 2.0 / A_WGS84 * (1.0 + F_WGS84 + M_WGS84 - 2.0 * F_WGS84 * s2) * h
        + 3.0 / (A_WGS84 * A_WGS84) * h * h)
}

/// A vehicle attitude in radians (azimuth clockwise from north, pitch nose up, roll right down).
#[derive(Clone, Copy, Debug)]
pub struct Truth {
    pub azimuth: f64,
    pub pitch: f64,
    pub roll: f64,
}

impl Truth {
    pub fn deg(azimuth: f64, pitch: f64, roll: f64) -> Self {
        Self {
            azimuth: azimuth * DEG,
            pitch: pitch * DEG,
            roll: roll * DEG,
        }
    }
}

/// The body axes expressed in ENU, built geometrically (not from the rotation product):
/// level and facing azimuth A, forward = [sin A, cos A, 0] and right = [cos A, −sin A, 0];
/// pitching the nose up by θ about right, then rolling the right side down by γ about forward.
/// Rows of `C_n^b` are these axes, because `v_b,i = e_i · v_n`.
pub fn body_axes_in_nav(t: &Truth) -> [[f64; 3]; 3] {
    let (sa, ca) = t.azimuth.sin_cos();
    let (st, ct) = t.pitch.sin_cos();
    let (sg, cg) = t.roll.sin_cos();
    let fwd0 = [sa, ca, 0.0];
    let right0 = [ca, -sa, 0.0];
    let up0 = [0.0, 0.0, 1.0];
    // Pitch about right: forward tilts toward up.
    let fwd: [f64; 3] = core::array::from_fn(|i| ct * fwd0[i] + st * up0[i]);
    let up1: [f64; 3] = core::array::from_fn(|i| -st * fwd0[i] + ct * up0[i]);
    // Roll about forward: right tilts down (away from up).
    let right: [f64; 3] = core::array::from_fn(|i| cg * right0[i] - sg * up1[i]);
    let up: [f64; 3] = core::array::from_fn(|i| sg * right0[i] + cg * up1[i]);
    [right, fwd, up]
}

/// Body-frame Earth rate W (DESIGN.md §3, written out with sψ = −sin A, cψ = cos A).
pub fn earth_rate_body(lat: f64, t: &Truth) -> [f64; 3] {
    let (sp, cp) = lat.sin_cos();
    let (spsi, cpsi) = (-t.azimuth.sin(), t.azimuth.cos());
    let (st, ct) = t.pitch.sin_cos();
    let (sg, cg) = t.roll.sin_cos();
    let wx = OMEGA * cp * (cg * spsi + sg * st * cpsi) - OMEGA * sp * sg * ct;
    let wy = OMEGA * cp * ct * cpsi + OMEGA * sp * st;
    let wz = OMEGA * cp * (sg * spsi - cg * st * cpsi) + OMEGA * sp * cg * ct;
    [wx, wy, wz]
}

/// Ideal gyro, DESIGN.md §3: `ω(α) = sin β (W_y cos α − W_x sin α) + cos β (W_z + α̇)`.
pub fn hand_gyro(lat: f64, t: &Truth, skew: f64, alpha: f64, alpha_rate: f64) -> f64 {
    let [wx, wy, wz] = earth_rate_body(lat, t);
    let (sb, cb) = skew.sin_cos();
    sb * (wy * alpha.cos() - wx * alpha.sin()) + cb * (wz + alpha_rate)
}

/// Ideal accelerometer, DESIGN.md §3:
/// `f(α) = g sin β (sθ cos α + sγ cθ sin α) + g cos β cγ cθ`.
pub fn hand_accel(g: f64, t: &Truth, skew: f64, alpha: f64) -> f64 {
    let (st, ct) = t.pitch.sin_cos();
    let (sg, cg) = t.roll.sin_cos();
    let (sb, cb) = skew.sin_cos();
    g * sb * (st * alpha.cos() + sg * ct * alpha.sin()) + g * cb * cg * ct
}

/// A sinusoidal platform-rate ripple `α̇(t) = ω·(1 + ε·sin(2π f t + φ₀))`.
#[derive(Clone, Copy, Debug)]
pub struct Ripple {
    pub relative: f64,
    pub frequency_hz: f64,
    pub phase: f64,
}

/// A synthetic record, described by its physics.
#[derive(Clone, Copy, Debug)]
pub struct Run {
    pub latitude: f64,
    pub height: f64,
    pub truth: Truth,
    pub skew: f64,
    /// Mean platform rate, rad/s (signed: negative spins clockwise seen from above).
    pub rate: f64,
    /// Platform angle at t = 0, rad.
    pub start: f64,
    pub sample_rate: f64,
    pub samples: usize,
    pub wrapped: bool,
    /// Gyro constant drift, rad/s.
    pub drift: f64,
    /// Accelerometer constant bias, m/s².
    pub bias: f64,
    pub ripple: Option<Ripple>,
    /// Sample-time jitter as a fraction of the nominal interval (uniform in ±jitter), with a seed.
    pub jitter: Option<(f64, u64)>,
}

impl Run {
    /// The paper scenario of DESIGN.md §6 without noise.
    pub fn paper() -> Self {
        Self {
            latitude: 30.0 * DEG,
            height: 50.0,
            truth: Truth::deg(60.0, 1.5, -2.0),
            skew: magic_skew(),
            rate: 5.0 * DEG,
            start: 0.0,
            sample_rate: 100.0,
            samples: 7200,
            wrapped: true,
            drift: 0.01 * DEG_H,
            bias: 100.0 * UG,
            ripple: None,
            jitter: None,
        }
    }

    /// Samples per revolution at the mean rate.
    pub fn samples_per_rev(&self) -> f64 {
        TAU / self.rate.abs() * self.sample_rate
    }

    /// The platform angle and rate at time t.
    pub fn platform(&self, t: f64) -> (f64, f64) {
        match self.ripple {
            None => (self.start + self.rate * t, self.rate),
            Some(r) => {
                let w = TAU * r.frequency_hz;
                let angle = self.start
                    + self.rate * (t + r.relative / w * (r.phase.cos() - (w * t + r.phase).cos()));
                let rate = self.rate * (1.0 + r.relative * (w * t + r.phase).sin());
                (angle, rate)
            }
        }
    }

    pub fn sample(&self, t: f64) -> Sample {
        let g = gravity(self.latitude, self.height);
        let (alpha, rate) = self.platform(t);
        let gyro = hand_gyro(self.latitude, &self.truth, self.skew, alpha, rate) + self.drift;
        let accel = hand_accel(g, &self.truth, self.skew, alpha) + self.bias;
        let encoder = if self.wrapped {
            let w = alpha.rem_euclid(TAU);
            if w >= TAU {
                0.0
            } else {
                w
            }
        } else {
            alpha
        };
        Sample {
            time: t,
            encoder,
            gyro,
            accel,
        }
    }

    pub fn generate(&self) -> Vec<Sample> {
        let mut rng = self.jitter.map(|(j, seed)| (j, Rng::new(seed)));
        (0..self.samples)
            .map(|k| {
                let dk = match rng.as_mut() {
                    Some((j, r)) if k > 0 => r.uniform(-*j, *j),
                    _ => 0.0,
                };
                self.sample((k as f64 + dk) / self.sample_rate)
            })
            .collect()
    }
}

/// SplitMix64: a tiny deterministic generator for drawing test cases.
pub struct Rng(u64);

impl Rng {
    pub fn new(seed: u64) -> Self {
        Self(seed)
    }

    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in [lo, hi).
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        let u = (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64;
        lo + (hi - lo) * u
    }

    /// Standard normal (Box–Muller).
    pub fn normal(&mut self) -> f64 {
        let u = self.uniform(f64::MIN_POSITIVE, 1.0);
        let v = self.uniform(0.0, 1.0);
        (-2.0 * u.ln()).sqrt() * (std::f64::consts::TAU * v).cos()
    }
}

/// |x| ≤ tol, and false for NaN (a failed solve must not pass a tolerance check).
pub fn within(x: f64, tol: f64) -> bool {
    x.abs() <= tol
}

/// a − b wrapped to (−180°, 180°], both in degrees.
pub fn deg_diff(a: f64, b: f64) -> f64 {
    let d = (a - b).rem_euclid(360.0);
    if d > 180.0 {
        d - 360.0
    } else {
        d
    }
}

/// Attitude errors, degrees: azimuth (wrapped to (−180, 180]), pitch, roll.
pub fn attitude_errors(sol: &Solution, truth: &Truth) -> [f64; 3] {
    let a = &sol.attitude;
    [
        deg_diff(a.azimuth / DEG, truth.azimuth / DEG),
        (a.pitch - truth.pitch) / DEG,
        (a.roll - truth.roll) / DEG,
    ]
}

/// Samples that cover `revs` whole revolutions and a further fraction `frac` < 0.9 of one.
pub fn samples_for(run: &Run, revs: u32, frac: f64) -> usize {
    ((f64::from(revs) + frac) * run.samples_per_rev()).ceil() as usize + 1
}
