//! Whether the once-per-revolution signal keeps its phase in the encoder's angle: the
//! accelerometer's, which is strong (its noise is 10⁻⁴ of it) and carries no drift of its own.
//!
//! If the encoder's angle is the platform's true angle times 1 + s (counts per revolution off,
//! a gear ratio, an encoder on the wrong shaft), every signal that turns once per true
//! revolution slips in encoder phase by 2π·s each revolution, and the heading takes about π·s
//! rad from it (0.001 of scale: 11′). The accelerometer's fit with a phase drift,
//!
//! ```text
//! a = D + I·cos α + Q·sin α + τ·(I'·cos α + Q'·sin α)
//! ```
//!
//! (α the encoder's angle, τ the time), gives its phase's rate `φ̇ = (Q'·I − I'·Q)/(I² + Q²)`
//! (rad/s), and the encoder's scale error as seen `s = φ̇/ω` (ω the spin): a signal
//! `cos(α_true − θ)` read at `α = (1 + s)·α_true` is `cos(α − θ − s·α)`, of phase `θ + s·α`. A tilt that changes
//! during the record (a vehicle settling) shows here too. Warned of when φ̇ is more than
//! [`SIGMAS`] of its σ, the scale more than [`SCALE_WARN`], and the heading error it implies
//! more than [`HEADING_SHARE`] of the heading's σ.
//!
//! **Which rows.** Only those of the revolutions solved ([`Phase::slip`]'s span): a spin-up
//! before them or a part-revolution after them does not reach the answer, and must not raise a
//! warning about it. The fit's sums are kept in blocks of consecutive rows, and the blocks that
//! lie wholly in the span are summed: up to a block at each end of it is left out. The blocks
//! are [`FIRST_BLOCK`] rows long at first, and merged in pairs whenever there are
//! [`MAX_BLOCKS`] of them, so that a record of any length is held in bounded memory (the
//! blocks left out at the ends are then at most 1/256 of the record each; the sums of 512
//! blocks take 220 KB).
//!
//! **The σ.** The fit's residuals give φ̇ the σ of white noise. An accelerometer's noise near
//! the rotation frequency is not white: its bias instability (flicker) and a vehicle's sway put
//! more there than its sample-to-sample scatter shows (2.7–6.1× in σ on 16 navigation-grade
//! records, whose 8σ "slips" were that alone). So φ̇'s σ is scaled by how far the solution's
//! own σ of the accelerometer's I and Q (the noise near the rotation frequency as the record
//! shows it: [`northfinder_core::solve::Demodulation::accel_noise`]) exceeds the white σ of the
//! same I and Q: `k = max(1, σ_IQ/σ_IQ,white)`. For the paper's square-wave lock-in that σ
//! carries its references' loss too (about 11%), which makes its check that much less eager.

use northfinder_core::lockin::{LeastSquares, Solved};
use northfinder_core::solve::Noise;

/// How many of its σ a phase drift must be to be warned of.
pub const SIGMAS: f64 = 5.0;

/// The scale error below which a phase drift is not warned of: 10⁻⁵, 0.1′ of heading.
pub const SCALE_WARN: f64 = 1e-5;

/// A phase drift is warned of only when the heading error it implies ([`Slip::heading`]) is
/// more than this share of the heading's own σ: below it the answer stands within its σ
/// whatever the drift's cause, and a warning would only teach the user to ignore warnings.
/// (An accelerometer's bias instability puts more of its noise below the rotation frequency,
/// where the drift terms also listen, than the solution's σ of I and Q shows: on the
/// navigation-grade instrument the drift's z then has an rms of 1.4–1.8 instead of 1, and a
/// 5σ drift of 1.5′ of heading beside a heading σ of 6′ is that noise, not a slip.)
pub const HEADING_SHARE: f64 = 0.5;

/// Rows in a block of the fit's sums, before blocks are merged.
pub const FIRST_BLOCK: usize = 64;

/// The most blocks held: at this many, neighbours are merged in pairs.
pub const MAX_BLOCKS: usize = 512;

/// The fit's sums over consecutive rows, and the first and last row's times.
#[derive(Clone, Copy, Debug)]
struct Block {
    from: f64,
    to: f64,
    rows: usize,
    /// The gyro's fit: the accelerometer's terms and a trend of the mean last (a turning
    /// vehicle's rate). Its sums of products are the accelerometer's too (their first five
    /// terms are the same), so only the accelerometer's `Σ x·y` and `Σ y²` are its own.
    gyro: LeastSquares<6>,
    accel: ([f64; 5], f64),
}

impl Block {
    fn starting(time: f64) -> Self {
        Self {
            from: time,
            to: time,
            rows: 0,
            gyro: LeastSquares::default(),
            accel: ([0.0; 5], 0.0),
        }
    }

    fn merge(&mut self, later: &Self) {
        self.to = later.to;
        self.rows += later.rows;
        self.gyro.merge(&later.gyro);
        for (b, l) in self.accel.0.iter_mut().zip(later.accel.0) {
            *b += l;
        }
        self.accel.1 += later.accel.1;
    }

    /// The accelerometer's fit: the gyro's first five terms' sums, and its own.
    fn accel(&self) -> LeastSquares<5> {
        LeastSquares {
            a: core::array::from_fn(|r| core::array::from_fn(|c| self.gyro.a[r][c])),
            b: self.accel.0,
            squares: self.accel.1,
            count: self.gyro.count,
        }
    }
}

/// The accelerometer's fit with a phase drift (see the module docs), fed row by row.
#[derive(Clone, Debug, Default)]
pub struct Phase {
    /// The blocks completed.
    blocks: Vec<Block>,
    /// The block being filled.
    current: Option<Block>,
    /// Rows a block holds now.
    size: usize,
    origin: Option<f64>,
}

/// A phase drift's measure: the scale error it implies and its σ.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Slip {
    /// `s = φ̇/ω`: the encoder reads `1 + s` times the platform's angle.
    pub scale: f64,
    /// Its σ.
    pub sigma: f64,
}

/// The rows [`Phase::slip`] judges: those of the revolutions solved.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Span {
    /// The first row's time, s.
    pub from: f64,
    /// The last row's time, s.
    pub to: f64,
    /// How many rows the solution used (its I and Q's σ is over these).
    pub rows: usize,
}

impl Slip {
    /// The heading error the slip implies over `revolutions` solved, rad: the phase drifts by
    /// 2π·s a revolution, `π·N·|s|` from the span's middle to each end (≈ `π·|s|` over one).
    pub fn heading(&self, revolutions: u32) -> f64 {
        core::f64::consts::PI * f64::from(revolutions.max(1)) * self.scale.abs()
    }
}

impl Phase {
    /// Adds a row: its time, encoder angle, accelerometer and gyro readings.
    pub fn add(&mut self, time: f64, encoder: f64, accel: f64, gyro: f64) {
        let tau = time - *self.origin.get_or_insert(time);
        let (s, c) = encoder.sin_cos();
        let size = self.size.max(FIRST_BLOCK);
        let block = self.current.get_or_insert_with(|| Block::starting(time));
        let x = [1.0, c, s, tau * c, tau * s, tau];
        block.gyro.add(&x, gyro);
        for (b, x) in block.accel.0.iter_mut().zip(x) {
            *b += x * accel;
        }
        block.accel.1 += accel * accel;
        block.to = time;
        block.rows += 1;
        if block.rows >= size {
            self.blocks.push(*block);
            self.current = None;
            if self.blocks.len() >= MAX_BLOCKS {
                self.halve();
            }
        }
    }

    /// Merges the blocks in pairs, and doubles the rows of the blocks to come.
    fn halve(&mut self) {
        let merged = self
            .blocks
            .chunks(2)
            .map(|pair| {
                let mut b = pair[0];
                if let Some(later) = pair.get(1) {
                    b.merge(later);
                }
                b
            })
            .collect();
        self.blocks = merged;
        self.size = 2 * self.size.max(FIRST_BLOCK);
    }

    /// The blocks' sums over the rows of `span`, within `tolerance` s of its ends.
    fn within(&self, span: Span, tolerance: f64) -> (LeastSquares<5>, LeastSquares<6>) {
        let mut fits = (LeastSquares::default(), LeastSquares::default());
        let inside = |b: &&Block| b.from >= span.from - tolerance && b.to <= span.to + tolerance;
        for b in self.blocks.iter().chain(&self.current).filter(inside) {
            fits.0.merge(&b.accel());
            fits.1.merge(&b.gyro);
        }
        fits
    }

    /// The slip over the rows of `span` (within `tolerance` s of its ends), at spin `rate`
    /// (rad/s), its σ scaled by the accelerometer's `noise` on I and Q, with its signal's
    /// amplitude (see the module docs); None if those rows do not determine it.
    pub fn slip(&self, rate: f64, span: Span, tolerance: f64, noise: (Noise, f64)) -> Option<Slip> {
        if rate == 0.0 {
            return None;
        }
        let (drift, sigma) = phase_rate(&self.within(span, tolerance).0, span.rows, noise, true)?;
        Some(Slip {
            scale: drift / rate,
            sigma: sigma / rate.abs(),
        })
    }

    /// How far the gyro's once-per-revolution signal turned against the accelerometer's over
    /// the rows of `span`: the vehicle's turn, which the encoder (on the vehicle) cannot see,
    /// while an encoder's scale turns both alike ([`Turned`]). `noise` is the gyro's and the
    /// accelerometer's on I and Q as the solution measured them, each with its signal's
    /// amplitude.
    pub fn turned(
        &self,
        span: Span,
        tolerance: f64,
        noise: ((Noise, f64), (Noise, f64)),
    ) -> Option<Turned> {
        let (accel, gyro) = self.within(span, tolerance);
        let (a, sa) = phase_rate(&accel, span.rows, noise.1, true)?;
        // The gyro's σ is the solution's alone: its raw scatter is mostly a pulse counter's,
        // whose rounding does not accumulate, and far above its noise near the rotation
        // frequency.
        let (g, sg) = phase_rate(&gyro, span.rows, noise.0, false)?;
        let seconds = span.to - span.from;
        Some(Turned {
            angle: (g - a) * seconds,
            sigma: sg.hypot(sa) * seconds,
            trend: trend(&gyro, span.rows, noise.0)?,
        })
    }
}

/// What the phase fits show over the rows solved, for [`super::physics::check`].
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Phases {
    /// The accelerometer's slip against the encoder.
    pub slip: Option<Slip>,
    /// The gyro's turn against the accelerometer.
    pub turned: Option<Turned>,
}

/// How far the gyro's signal turned against the accelerometer's over the rows solved, and how
/// its mean drifted.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Turned {
    /// The turn, rad: `(φ̇_g − φ̇_a)·T`.
    pub angle: f64,
    /// Its σ.
    pub sigma: f64,
    /// The trend of the gyro's mean.
    pub trend: Trend,
}

/// A trend of the gyro's mean over the rows solved: a bias drifting, or a vehicle turning at
/// a changing rate (the encoder, on it, cannot see that either). Over N whole revolutions a
/// trend `D'·τ` leaks into the quadrature as `∫τ·sin ωτ`, `−2D'/ω`, of the signal's amplitude
/// `√(I² + Q²)`: the heading error `2|D'|/(|ω|·√(I² + Q²))` a solve without a linear drift
/// takes from it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Trend {
    /// `D'` as a share of the signal's amplitude, 1/s.
    pub slope: f64,
    /// Its σ.
    pub sigma: f64,
}

impl Trend {
    /// The heading error it makes in a solve without a linear drift, at spin `rate`, rad.
    pub fn heading(&self, rate: f64) -> f64 {
        2.0 * self.slope.abs() / rate.abs()
    }
}

/// The gyro fit's trend of the mean (its sixth term), as a share of its signal's amplitude, its
/// σ scaled as [`phase_rate`]'s (the solution's noise of I and Q over the fit's white).
fn trend(fit: &LeastSquares<6>, rows: usize, noise: (Noise, f64)) -> Option<Trend> {
    let solved = fit.solve()?;
    let t = &solved.theta;
    let amplitude = t[1].hypot(t[2]);
    let k2 = noise_scale(fit, &solved, rows, noise, false)?;
    (amplitude > 0.0).then(|| Trend {
        slope: t[5] / amplitude,
        sigma: (k2 * solved.variance * solved.inverse[5][5])
            .max(0.0)
            .sqrt()
            / amplitude,
    })
}

/// The phase's rate `φ̇ = (I·Q' − Q·I')/(I² + Q²)` (rad/s) of a fit whose first five terms are
/// `1, cos α, sin α, τ·cos α, τ·sin α`, and its σ, scaled by `noise` (the solution's σ of I
/// and Q over `rows` rows, with the amplitude √(I² + Q²) of its signal) where that is above the
/// white σ, or wherever it is when not `floor` (see the module docs); None if the fit is not
/// determined.
fn phase_rate<const N: usize>(
    fit: &LeastSquares<N>,
    rows: usize,
    noise: (Noise, f64),
    floor: bool,
) -> Option<(f64, f64)> {
    let solved = fit.solve()?;
    let t = &solved.theta;
    let (i, q, di, dq) = (t[1], t[2], t[3], t[4]);
    let power = i * i + q * q;
    if power.is_nan() || power <= 0.0 {
        return None;
    }
    // φ = atan2(Q, I) over the record: dφ/dτ = (I·Q' − Q·I')/(I² + Q²).
    let rate_of_phase = (i * dq - q * di) / power;
    // Its σ, linearised in the drift terms (I, Q are far better known than I', Q').
    let (gi, gq) = (-q / power, i / power);
    let c = &solved.inverse;
    let white = solved.variance * (gi * gi * c[3][3] + 2.0 * gi * gq * c[3][4] + gq * gq * c[4][4]);
    let k2 = noise_scale(fit, &solved, rows, noise, floor)?;
    Some((rate_of_phase, (k2 * white).max(0.0).sqrt()))
}

/// `k²`: the solution's σ² of I and Q (`noise`, over `rows` rows, with its signal's amplitude)
/// over the white σ² the fit's residuals give the same I and Q fitted without the drift terms
/// (as the solution fits them), both as a share of their signal's amplitude (the column's unit
/// need not be the solution's: a gyro's increments are rates times the interval); at least 1
/// when `floor`.
fn noise_scale<const N: usize>(
    fit: &LeastSquares<N>,
    solved: &Solved<N>,
    rows: usize,
    (noise, amplitude): (Noise, f64),
    floor: bool,
) -> Option<f64> {
    let t = &solved.theta;
    let power = t[1] * t[1] + t[2] * t[2];
    let plain = LeastSquares::<3> {
        a: core::array::from_fn(|r| core::array::from_fn(|c| fit.a[r][c])),
        b: core::array::from_fn(|r| fit.b[r]),
        squares: fit.squares,
        count: fit.count,
    }
    .solve()?;
    let share = fit.count / (rows.max(1) as f64);
    let white_iq = solved.variance * (plain.inverse[1][1] + plain.inverse[2][2]) * share / power;
    let iq = (noise.in_phase * noise.in_phase + noise.quadrature * noise.quadrature)
        / (amplitude * amplitude);
    Some(match iq / white_iq {
        k2 if k2.is_finite() && floor => k2.max(1.0),
        k2 if k2.is_finite() && k2 > 0.0 => k2,
        _ => 1.0,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    const RATE: f64 = 0.087_266_462_599_716_48; // 5 °/s
    const DT: f64 = 0.01;

    /// The noise a solution would give I and Q over `rows` rows of white noise σ, √(2/n)·σ,
    /// and the amplitude of the rows' signal, 0.2.
    fn white(rows: usize, sigma: f64) -> (Noise, f64) {
        let s = sigma * (2.0 / rows as f64).sqrt();
        let noise = Noise {
            in_phase: s,
            quadrature: s,
        };
        (noise, 0.2)
    }

    /// Row k of a platform turning at RATE, read by an encoder `1 + scale` times its angle, the
    /// accelerometer `0.2·cos(α_true − 0.7)` on 5.7 m/s², plus `noise(k)`.
    fn row(k: usize, scale: f64, noise: f64) -> (f64, f64, f64) {
        let t = k as f64 * DT;
        let truth = RATE * t;
        (
            t,
            (1.0 + scale) * truth,
            5.7 + 0.2 * (truth - 0.7).cos() + noise,
        )
    }

    fn span(rows: core::ops::Range<usize>) -> Span {
        Span {
            from: rows.start as f64 * DT,
            to: (rows.end - 1) as f64 * DT,
            rows: rows.len(),
        }
    }

    /// Hand-derived: an encoder reading 1 + s times the angle makes the signal's phase grow as
    /// s·α, which the fit gives back as the scale s (noise-free, to 10⁻⁶ of it; the σ of
    /// white noise too when the solution's σ is that of white noise).
    #[test]
    fn an_encoders_scale_is_the_slip() {
        for s in [1e-3, -3e-4] {
            let mut phase = Phase::default();
            let n = 14_400;
            for k in 0..n {
                let (t, e, a) = row(k, s, 1e-4 * ((k * 7919 % 1000) as f64 / 1000.0 - 0.5));
                phase.add(t, e, a, a);
            }
            let slip = phase.slip(RATE, span(0..n), DT, white(n, 0.0)).unwrap();
            assert!((slip.scale - s).abs() < 1e-6 * s.abs() + 1e-8, "{slip:?}");
            assert!(slip.sigma > 0.0 && slip.sigma < 1e-6, "{slip:?}");
        }
    }

    /// Rows outside the span (a spin-up, its phase wandering) do not count: the slip over the
    /// span is the one of its rows alone, to the bit when the rows before it are whole blocks.
    /// And the σ grows with the solution's noise of I and Q over the white noise's.
    #[test]
    fn only_the_span_counts_and_its_noise_scales_the_sigma() {
        let noise = |k: usize| 3e-4 * ((k * 7919 % 1000) as f64 / 1000.0 - 0.5);
        let (before, n) = (10 * FIRST_BLOCK, 14_400);
        let mut alone = Phase::default();
        let mut with = Phase::default();
        for k in 0..before + n {
            let (t, e, a) = row(k, 0.0, noise(k));
            if k < before {
                // The spin-up: a signal at another phase.
                with.add(t, e, a + 0.1 * (e + 2.0).sin(), a);
            } else {
                alone.add(t - before as f64 * DT, e, a, a);
                with.add(t, e, a, a);
            }
        }
        let sigma = 3e-4 / 12f64.sqrt();
        let s_alone = alone.slip(RATE, span(0..n), DT, white(n, sigma)).unwrap();
        let s_with = with
            .slip(RATE, span(before..before + n), DT, white(n, sigma))
            .unwrap();
        assert!(
            (s_alone.scale - s_with.scale).abs() < 1e-9,
            "{s_alone:?} {s_with:?}"
        );
        // Three times the white noise near the rotation frequency: three times the σ.
        let loud = with
            .slip(RATE, span(before..before + n), DT, white(n, 3.0 * sigma))
            .unwrap();
        let ratio = loud.sigma / s_with.sigma;
        assert!((ratio - 3.0).abs() < 0.1, "{ratio}");
        // Never below the white σ, whatever the solution says.
        let quiet = with
            .slip(RATE, span(before..before + n), DT, white(n, 0.1 * sigma))
            .unwrap();
        let floor = quiet.sigma / s_with.sigma;
        assert!((0.95..=1.0).contains(&floor), "{floor}");
    }

    /// A record of any length is held in at most MAX_BLOCKS blocks, and its slip is the one
    /// of the whole record.
    #[test]
    fn a_long_record_is_held_in_bounded_memory() {
        let n = 3 * MAX_BLOCKS * FIRST_BLOCK + 17;
        let s = 2e-5;
        let mut phase = Phase::default();
        for k in 0..n {
            let (t, e, a) = row(k, s, 0.0);
            phase.add(t, e, a, a);
        }
        assert!(phase.blocks.len() < MAX_BLOCKS, "{}", phase.blocks.len());
        let slip = phase.slip(RATE, span(0..n), DT, white(n, 0.0)).unwrap();
        assert!((slip.scale - s).abs() < 1e-3 * s, "{slip:?}");
    }
}
