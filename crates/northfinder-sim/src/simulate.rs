//! Simulated records: the instrument's physics, then each sensor's errors.
//!
//! Sample k is nominally taken at `t_k = k / f_s` (the row's time); every channel is really
//! sampled at `τ_k = t_k + j_k`, with j_k the sampling jitter. At any instant the platform stands
//! at `α(t)` ([`crate::instrument::platform`]: spin-up, ripple), on a base with attitude `C_n^b(t)` and
//! angular rate `ω_nb^b(t)` ([`crate::instrument::base`]). Then:
//!
//! - the encoder reads `α(τ_k)` with its errors ([`crate::instrument::encoder`]);
//! - the gyro's input is `ω(t) = u_g(α)·(C_n^b·ω_ie^n + ω_nb^b + α̇·e_z)` on its *true* axis
//!   (installation errors included), and it reports through its output chain ([`crate::instrument::rlg`]) either
//!   the rate at `τ_k − d` (d its delay) or the angle increment over `(τ_{k−1} − d, τ_k − d]`;
//! - the accelerometer's input is `f(t) = u_a(α)·C_n^b·[0, 0, g] − α̇²·r·sin β_a` (the centripetal
//!   acceleration of a proof mass at radius r along the axis' own horizontal direction), and it
//!   reads `(1 + k_a)·f + b_a(t) + noise`, quantized to its LSB ([`crate::instrument::pendulous`]);
//! - both drifts are the constant plus the slowly varying processes of [`crate::instrument::drift`], stepped once
//!   a sample.
//!
//! The solver is given the *nominal* geometry (the scenario's skew and azimuth offset); the
//! installation errors are what it does not know.
//!
//! # Evaluation
//!
//! Every instant the generator evaluates lies near a point of one grid: the sample times in rate
//! mode; in increment mode the sample times and the two inner nodes of the four-point
//! Gauss–Lobatto rule that integrates each interval's rate (interval k's at `t_{k−1} + f·dt`,
//! f = (1 ∓ 1/√5)/2, plus the jitter interpolated between its ends: [`crate::instrument::rlg::lobatto`]). For a platform at speed from
//! the start, the spin's phase, the ripple's tones and the base's sway are phasors stepping along
//! that grid ([`crate::instrument::phasor`]), turned by the instant's small offset from its grid
//! point; the sensors' axes take the platform's angle as a turn (its sine and cosine), and the
//! attitude matrix its angles' turns. The readings are those of evaluating every sine at every
//! instant to rounding (a few 10⁻¹⁴ of a reading; the quantizers' counts the same), with a sine
//! only where a phasor is re-anchored (every 256 grid steps) instead of ~120 a sample for the
//! navigation-grade scenario. A spin-up, an index-and-dwell profile, or an instant whose offset
//! is too large for the series (a long delay, a jitter of ~100 µs beside fast sway) is evaluated
//! directly; [`Simulator::direct_readings`] evaluates a whole record so, the reference the
//! phasors are tested against.
//!
//! # Random streams
//!
//! Random numbers come from Xoshiro256++ ([`rng`]), a named, portable generator: a seed gives the
//! same record on every machine. Every sample draws two standard normals from the trial's stream,
//! gyro first, for the sensors' white noise, whether or not the noise is on, so that the streams of
//! one seed stay aligned as a scenario changes. Everything else random (the ripple's and the
//! base motion's phases and random terms, the drift processes, the encoder's random error and where its counts fall, the jitter) draws from a
//! second stream, the trial's stream jumped ahead by 2¹²⁸ steps: turning an error model on does not
//! change the white noise of the others.

use std::f64::consts::TAU;

use northfinder_core::angle::Turn;
use northfinder_core::model::Inputs;
use northfinder_core::units::{ARCSEC, DEG, DEG_PER_HOUR, MICRO_G};
use northfinder_core::{Attitude, Geometry, Sample, SensorAxis};
use rand::{Rng, RngCore, SeedableRng};
use rand_distr::StandardNormal;
use rand_xoshiro::{SplitMix64, Xoshiro256PlusPlus};

use crate::instrument::base::{self, Base, RandomSway, Sway, Vibration};
use crate::instrument::drift::{Drift, DriftState};
use crate::instrument::encoder::Encoder;
use crate::instrument::pendulous::Pendulous;
use crate::instrument::phasor::Lattice;
use crate::instrument::platform::{Platform, Spin, SpinBanks, Tone};
use crate::instrument::resonance::Resonances;
use crate::instrument::rlg::{lobatto, Counter, Rlg, INNER};
use crate::scenario::{Scenario, Truth};
use northfinder_solve::calibration::Calibration;
use northfinder_solve::{
    Channels, GyroOutput, Layout, Method, Pairing, Record, Row, Setup, SolveError,
};

/// The longest record [`Simulator::solve_each_into`] holds in memory for methods that take it
/// whole: 2²¹ rows, 128 MiB of a thread's (a navigation-grade record of 5.8 h at 100 Hz).
pub const HELD_ROWS: usize = 1 << 21;

/// The random stream of trial `trial` of a run seeded with `seed`.
///
/// `seed` is expanded by SplitMix64 into a base word; the trial index, multiplied by an odd
/// constant (a bijection of u64), is XORed into it, and the result seeds Xoshiro256++. Distinct
/// trials of one seed thus get distinct, well-separated streams, and a trial's stream does not
/// depend on which thread runs it. `simulate --seed S` uses trial 0 of seed S.
pub fn rng(seed: u64, trial: u64) -> Xoshiro256PlusPlus {
    const ODD: u64 = 0x9E37_79B9_7F4A_7C15;
    let base = SplitMix64::seed_from_u64(seed).next_u64();
    Xoshiro256PlusPlus::seed_from_u64(base ^ trial.wrapping_mul(ODD))
}

/// A sensor axis with its installation errors: an azimuth-offset error δ₀ (the axis sits δ₀
/// further round the platform than the solver is told), the skew error δβ in the axis' plane,
/// then a tilt t out of it towards increasing platform angle. For the nominal axis
/// `u = [−sin φ·sin β, cos φ·sin β, cos β]` the tilted one is `cos t·u + sin t·[−cos φ, −sin φ, 0]`,
/// an axis of skew β' and azimuth offset δ + ε with
///
/// `cos β' = cos t·cos β`,   `ε = atan2(sin t, cos t·sin β)`   (φ including δ₀).
pub fn installed(nominal: SensorAxis, skew_error: f64, tilt: f64, offset_error: f64) -> SensorAxis {
    if tilt == 0.0 {
        // Exactly the nominal axis when there is no error (atan2(sin β, cos β) may differ from β
        // in its last bit).
        return SensorAxis {
            skew: nominal.skew + skew_error,
            azimuth_offset: nominal.azimuth_offset + offset_error,
        };
    }
    let skew = nominal.skew + skew_error;
    let (st, ct) = tilt.sin_cos();
    let (sb, cb) = skew.sin_cos();
    let horizontal = (ct * ct * sb * sb + st * st).sqrt();
    SensorAxis {
        skew: horizontal.atan2(ct * cb),
        azimuth_offset: nominal.azimuth_offset + offset_error + st.atan2(ct * sb),
    }
}

/// A scenario turned into SI, ready to generate samples.
#[derive(Clone, Debug)]
pub struct Simulator {
    truth: Truth,
    /// The sensors' true axes, channel by channel (one, or three for a triad).
    channels: Vec<Geometry>,
    /// The solver's (nominal) geometry, channel by channel.
    nominal: Vec<Geometry>,
    /// The true axes' fixed turns, channel by channel.
    turns: Vec<Turns>,
    /// The turn of the encoder's eccentricity phase.
    eccentric: Turn,
    /// Earth rate and gravity in the body frame, for a still base.
    still: Inputs,
    /// The Earth's rate `ω_ie^n` and the reaction to gravity `[0, 0, g]` in the navigation
    /// frame, for a moving one.
    earth_rate: northfinder_core::frame::Vector<northfinder_core::frame::Nav>,
    gravity: northfinder_core::frame::Vector<northfinder_core::frame::Nav>,
    platform: Platform,
    encoder: Encoder,
    sway: Vec<Sway>,
    /// Narrowband random sway, drawn per trial.
    random_sway: Vec<RandomSway>,
    /// Broadband random vibration, drawn per trial.
    vibration: Vec<Vibration>,
    rlg: Rlg,
    output: GyroOutput,
    /// The gyro's white noise, rad/s, 1σ of a sample (a rate averaged over one interval).
    gyro_noise: f64,
    gyro_delay: f64,
    gyro_drift: Drift,
    accel: Pendulous,
    /// The accelerometer's white noise, m/s², 1σ per sample.
    accel_noise: f64,
    accel_drift: Drift,
    jitter: f64,
    sample_rate: f64,
    samples: usize,
    /// The calibration every trial is solved with ([`Simulator::with_calibration`]).
    calibration: Option<Calibration>,
    /// The window every trial is solved in ([`Scenario::window`]); None: the record's choice.
    window: Option<northfinder_core::window::Window>,
}

impl Simulator {
    /// The simulator of a (checked) scenario.
    pub fn new(scenario: &Scenario) -> Self {
        let truth = scenario.truth();
        let (g, a, p, e) = (
            &scenario.gyro,
            &scenario.accelerometer,
            &scenario.platform,
            &scenario.encoder,
        );
        let fs = scenario.sampling.rate_hz;
        let rate = p.rate_deg_s * DEG;
        // A triad's channel k is turned by 120°·k round the spin axis, its errors its own.
        let nominal = match scenario.channels() {
            1 => vec![truth.geometry],
            _ => northfinder_solve::triad::channels(truth.geometry),
        };
        let channels: Vec<Geometry> = nominal
            .iter()
            .map(|n| Geometry {
                gyro: installed(
                    n.gyro,
                    g.skew_error_arcsec * ARCSEC,
                    g.tilt_error_arcsec * ARCSEC,
                    g.azimuth_offset_error_arcsec * ARCSEC,
                ),
                accel: installed(
                    n.accel,
                    a.skew_error_arcsec * ARCSEC,
                    a.tilt_error_arcsec * ARCSEC,
                    a.azimuth_offset_error_arcsec * ARCSEC,
                ),
            })
            .collect();
        let arw = g.angle_random_walk_deg_rt_h * DEG / 60.0;
        let vrw = a.velocity_random_walk_ug_rt_hz * MICRO_G;
        let white =
            |per_sample: f64, density: f64| (per_sample.powi(2) + density.powi(2) * fs).sqrt();
        let tone = |relative: f64, harmonic: f64, phase_deg: f64| Tone {
            relative,
            frequency: harmonic * rate.abs(),
            phase: phase_deg * DEG,
        };
        Self {
            still: Inputs::at(&truth.site, &truth.attitude),
            earth_rate: truth.site.earth_rate(),
            gravity: northfinder_core::frame::Vector::enu(0.0, 0.0, truth.site.gravity()),
            turns: channels.iter().map(Turns::of).collect(),
            eccentric: Turn::of(e.eccentricity_phase_deg * DEG),
            channels,
            nominal,
            platform: Platform {
                start: p.start_deg * DEG,
                rate,
                spin_up: p.spin_up_s,
                ripple_1x: tone(p.ripple_1x, 1.0, p.ripple_1x_phase_deg),
                ripple_2x: tone(p.ripple_2x, 2.0, p.ripple_2x_phase_deg),
                random_sigma: p.ripple_random,
                random_bandwidth: p.ripple_bandwidth_hz,
                index: p
                    .index
                    .as_ref()
                    .map(|i| crate::instrument::platform::Index {
                        step: rate.signum() * std::f64::consts::TAU / f64::from(i.positions),
                        dwell: i.dwell_s,
                        time: i.move_s,
                        ringing: i.ringing_arcsec * ARCSEC,
                        tau: i.ringing_tau_s,
                        frequency: i.ringing_hz,
                    }),
            },
            encoder: Encoder {
                wrapped: e.wrapped,
                bits: e.bits,
                eccentricity: e.eccentricity_arcsec * ARCSEC,
                eccentricity_phase: e.eccentricity_phase_deg * DEG,
                noise: e.noise_arcsec * ARCSEC,
            },
            sway: scenario
                .base
                .motion
                .iter()
                .map(|m| Sway {
                    axis: m.axis,
                    amplitude: m.amplitude_arcsec * ARCSEC,
                    frequency: m.frequency_hz,
                })
                .collect(),
            random_sway: scenario
                .base
                .sway
                .iter()
                .map(|m| RandomSway {
                    axis: m.axis,
                    rms: m.rms_arcsec * ARCSEC,
                    frequency: m.frequency_hz,
                    damping: m.damping,
                })
                .collect(),
            vibration: scenario
                .base
                .vibration
                .iter()
                .map(|m| Vibration {
                    axis: m.axis,
                    rms: m.rms_arcsec * ARCSEC,
                    low: m.low_hz,
                    high: m.high_hz,
                })
                .collect(),
            rlg: Rlg {
                scale_factor: g.scale_factor_ppm * 1e-6,
                asymmetry: g.scale_factor_asymmetry_ppm * 1e-6,
                lock_in: g.lock_in_deg_s * DEG,
                pulse: g.pulse_arcsec * ARCSEC,
            },
            output: g.output,
            gyro_noise: white(g.white_noise_deg_h * DEG_PER_HOUR, arw),
            gyro_delay: g.delay_s,
            gyro_drift: Drift::gyro(g, fs),
            accel: Pendulous {
                scale_factor: a.scale_factor_ppm * 1e-6,
                lsb: a.lsb_ug * MICRO_G,
                radius: a.radius_mm * 1e-3,
            },
            accel_noise: white(a.white_noise_ug * MICRO_G, vrw),
            accel_drift: Drift::accel(a, fs),
            jitter: scenario.sampling.jitter_s,
            sample_rate: fs,
            samples: scenario.samples(),
            truth,
            calibration: scenario.calibration,
            window: scenario.window,
        }
    }

    /// The same simulator, its trials solved with `calibration` applied (as `--calibration`).
    pub fn with_calibration(mut self, calibration: Option<Calibration>) -> Self {
        self.calibration = calibration;
        self
    }

    /// The calibration its trials are solved with, if any.
    pub fn calibration(&self) -> Option<&Calibration> {
        self.calibration.as_ref()
    }

    /// The truth the samples are made from (with the nominal geometry the solver is given).
    pub fn truth(&self) -> &Truth {
        &self.truth
    }

    /// The sensors' true axes, installation errors included (channel 1's).
    pub fn true_axes(&self) -> &Geometry {
        &self.channels[0]
    }

    /// The solver's geometry of each channel: one, or three for a triad (sensor k turned by
    /// 120°·(k − 1)).
    pub fn nominal_channels(&self) -> &[Geometry] {
        &self.nominal
    }

    /// A trial's readings of every channel, in order, drawing from `rng` (the same numbers as
    /// [`Simulator::samples`] for channel 1).
    pub fn readings<R: Rng + Clone + Jump>(&self, rng: R) -> Readings<'_, R> {
        Readings(Stream::new(self, rng))
    }

    /// [`Simulator::readings`] with every instant evaluated by its own sines, not by the
    /// phasors of [`crate::instrument::phasor`]: the same random numbers and the same physics,
    /// the readings the same to rounding, slower. The reference the phasors are tested against.
    pub fn direct_readings<R: Rng + Clone + Jump>(&self, rng: R) -> Readings<'_, R> {
        Readings(Stream::new(self, rng).direct())
    }

    /// What the gyro column holds.
    pub fn output(&self) -> GyroOutput {
        self.output
    }

    /// The number of samples in a record.
    pub fn len(&self) -> usize {
        self.samples
    }

    /// Whether a record would be empty.
    pub fn is_empty(&self) -> bool {
        self.samples == 0
    }

    /// The gyro's white noise, rad/s, 1σ per sample (the per-sample white drift and the angle
    /// random walk N·√f_s combined).
    pub fn gyro_noise(&self) -> f64 {
        self.gyro_noise
    }

    /// A trial's samples, in order, drawing from `rng`.
    pub fn samples<R: Rng + Clone + Jump>(&self, rng: R) -> Stream<'_, R> {
        Stream::new(self, rng)
    }

    /// A whole record from trial 0 of `seed`.
    pub fn record(&self, seed: u64) -> Record {
        Record::new(self.layout(), self.readings(rng(seed, 0)).collect())
    }

    /// What the records' columns hold: one pair or a triad, rates or increments.
    pub fn layout(&self) -> Layout {
        Layout {
            channels: if self.channels.len() > 1 {
                Channels::Triad
            } else {
                Channels::Pair
            },
            gyro: self.output,
        }
    }

    /// What the solver is told: the site and the nominal geometry (channel 1's), checked.
    pub fn setup(&self) -> Result<Setup, northfinder_core::Error> {
        let mut setup = Setup::new(self.truth.site, self.truth.geometry)?;
        setup.calibration = self.calibration;
        setup.window = self.window;
        Ok(setup)
    }

    /// A trial's readings, drawn from `rng`, solved by `method` as a user would solve its
    /// record: every channel, with the default options.
    pub fn solve<R: Rng + Clone + Jump>(
        &self,
        method: Method,
        rng: R,
    ) -> Result<northfinder_core::Solution, SolveError> {
        northfinder_solve::solve_rows(
            &self.setup()?,
            method,
            self.layout(),
            Pairing::All,
            self.readings(rng),
        )
        .map(|assessed| assessed.solution)
    }

    /// A trial's readings, drawn once from `rng`, solved by each of `methods` (in their order):
    /// what [`Simulator::solve`] gives for each, for the cost of one record.
    pub fn solve_each<R: Rng + Clone + Jump>(
        &self,
        methods: &[Method],
        rng: R,
    ) -> Vec<Result<northfinder_core::Solution, SolveError>> {
        self.solve_each_into(methods, rng, &mut Vec::new())
    }

    /// A trial's readings, drawn once from `rng`, solved by each of the streaming `methods`
    /// (in their order) over its first `ends[j]` samples, for each j (`ends` ascending):
    /// `answers[j][m]`, what [`Simulator::solve_each`] of a simulator this one
    /// [extends](Simulator::extends) by its length gives, for the cost of this one's record
    /// ([`northfinder_solve::session::solve_each_prefixes`]). A method that cannot stream is
    /// refused by name.
    pub fn solve_each_prefixes<R: Rng + Clone + Jump>(
        &self,
        methods: &[Method],
        rng: R,
        ends: &[usize],
    ) -> Vec<Vec<Result<northfinder_core::Solution, SolveError>>> {
        let setup = match self.setup() {
            Ok(setup) => setup,
            Err(e) => {
                let refused: Vec<_> = methods.iter().map(|_| Err(e.into())).collect();
                return ends.iter().map(|_| refused.clone()).collect();
            }
        };
        let (layout, all) = (self.layout(), Pairing::All);
        let rows = self.readings(rng);
        northfinder_solve::session::solve_each_prefixes(&setup, methods, layout, all, rows, ends)
            .into_iter()
            .map(|each| {
                each.into_iter()
                    .map(|assessed| assessed.map(|a| a.solution))
                    .collect()
            })
            .collect()
    }

    /// Whether `shorter` is this simulator but for a record no longer: every trial's record of
    /// it is the first [`Simulator::len`] samples of this one's, bit for bit (a trial draws its
    /// stream sample by sample, and nothing of a simulator but its length depends on the
    /// record's duration: `tests/prefixes.rs`).
    pub fn extends(&self, shorter: &Simulator) -> bool {
        if shorter.samples > self.samples {
            return false;
        }
        let mut same = shorter.clone();
        same.samples = self.samples;
        // Every field, floats to the bit (Debug prints each float's shortest round trip).
        format!("{same:?}") == format!("{self:?}")
    }

    /// [`Simulator::solve_each`], with `rows` to hold the record where one must be held (cleared
    /// first; a caller solving many trials keeps one buffer and allocates once).
    ///
    /// Streaming methods alone take the samples as they are made, all at once
    /// ([`northfinder_solve::session::solve_each`]): no record is held. With a method that
    /// takes the record whole (the band-pass, the static baseline), a record of up to
    /// [`HELD_ROWS`] rows is made once and held; a longer one is made again for each method, as
    /// each alone would, rather than held in memory.
    pub fn solve_each_into<R: Rng + Clone + Jump>(
        &self,
        methods: &[Method],
        rng: R,
        rows: &mut Vec<northfinder_solve::Row>,
    ) -> Vec<Result<northfinder_core::Solution, SolveError>> {
        self.solve_each_held(methods, rng, rows, HELD_ROWS)
    }

    /// [`Simulator::solve_each_into`], holding records of up to `held` rows.
    fn solve_each_held<R: Rng + Clone + Jump>(
        &self,
        methods: &[Method],
        rng: R,
        rows: &mut Vec<northfinder_solve::Row>,
        held: usize,
    ) -> Vec<Result<northfinder_core::Solution, SolveError>> {
        let setup = match self.setup() {
            Ok(setup) => setup,
            Err(e) => return methods.iter().map(|_| Err(e.into())).collect(),
        };
        let (layout, all) = (self.layout(), Pairing::All);
        let answers = if methods.iter().all(|m| m.streams()) {
            northfinder_solve::session::solve_each(&setup, methods, layout, all, self.readings(rng))
        } else if self.len() > held {
            return methods
                .iter()
                .map(|&m| self.solve(m, rng.clone()))
                .collect();
        } else {
            rows.clear();
            rows.extend(self.readings(rng));
            northfinder_solve::solve_rows_each(&setup, methods, layout, all, rows.iter().copied())
        };
        answers
            .into_iter()
            .map(|assessed| assessed.map(|a| a.solution))
            .collect()
    }

    /// Whether a trial's readings are a fixed record plus white noise and nothing else random:
    /// one channel, a rate output, no quantization of the accelerometer or the encoder (whose
    /// counts fall differently each record), the clock, the encoder and the platform
    /// deterministic, a still base and constant drifts. Then every trial shares
    /// its clock, encoder and noise-free readings ([`Simulator::noise_free`]), and its sample k
    /// reads `gyro_k + σ_g·w_g,k`, `accel_k + σ_a·w_a,k`, the w drawn from the trial's stream in
    /// the order gyro, accelerometer, sample by sample ([`crate::study::fused`]).
    pub fn white_only(&self) -> bool {
        self.channels.len() == 1
            && self.output == GyroOutput::Rate
            && self.accel.lsb == 0.0
            && self.jitter == 0.0
            && self.encoder.noise == 0.0
            && self.encoder.bits == 0
            && self.platform.random_sigma == 0.0
            && self.sway.is_empty()
            && self.random_sway.is_empty()
            && self.vibration.is_empty()
            && self.gyro_drift.is_none()
            && self.accel_drift.is_none()
    }

    /// The same simulator without white noise: its records are the noise-free part of every
    /// trial's (exactly, when [`Simulator::white_only`]).
    pub fn noise_free(&self) -> Self {
        Self {
            gyro_noise: 0.0,
            accel_noise: 0.0,
            ..self.clone()
        }
    }

    /// The accelerometer's white noise, m/s², 1σ per sample.
    pub fn accel_noise(&self) -> f64 {
        self.accel_noise
    }

    /// The time the whole revolutions of the steady part of a record span, s.
    pub fn whole_revolution_time(&self) -> f64 {
        let w = self.platform.rate.abs();
        let steady = self.samples as f64 / self.sample_rate - self.platform.spin_up;
        let revolutions = (steady * w / TAU + 1e-9).floor();
        revolutions * TAU / w
    }
}

/// A generator whose stream can be jumped far ahead, to split off an independent stream.
pub trait Jump {
    /// Advances the stream by a fixed, very large number of steps.
    fn jump(&mut self);
}

impl Jump for Xoshiro256PlusPlus {
    fn jump(&mut self) {
        Xoshiro256PlusPlus::jump(self);
    }
}

/// The physics at one instant.
#[derive(Clone, Copy, Debug)]
struct At {
    alpha: f64,
    rate: f64,
    /// The turn of α, when the phasors gave it (else each sensor takes the sine of its phase).
    turn: Option<Turn>,
    inputs: Inputs,
}

/// A channel's fixed turns, for the phasors' path: its sensors' azimuth offsets and skews.
#[derive(Clone, Copy, Debug)]
struct Turns {
    gyro_offset: Turn,
    gyro_skew: Turn,
    accel_offset: Turn,
    accel_skew: Turn,
    /// sin β_a, as the centripetal term takes it.
    accel_skew_sin: f64,
}

impl Turns {
    fn of(g: &Geometry) -> Self {
        Self {
            gyro_offset: Turn::of(g.gyro.azimuth_offset),
            gyro_skew: Turn::of(g.gyro.skew),
            accel_offset: Turn::of(g.accel.azimuth_offset),
            accel_skew: Turn::of(g.accel.skew),
            accel_skew_sin: g.accel.skew.sin(),
        }
    }
}

/// A trial's tones as phasors on a grid ([`crate::instrument::phasor::Lattice`]): the sample
/// times in rate mode; in increment mode each sample's time and the two inner Lobatto nodes of
/// the interval after it ([`INNER`]), so that every node and every sample instant is a grid
/// point offset by the jitter and the delay.
#[derive(Clone, Debug)]
struct Grid {
    spin: SpinBanks,
    base: base::Banks,
    lattice: Lattice,
    /// The current point's period and place in it ([`Lattice::position`]).
    position: (i64, usize),
}

impl Grid {
    fn advance(&mut self) {
        self.spin.advance();
        self.base.advance();
        self.position = self.lattice.next(self.position);
    }
}

/// One trial of a simulator: an iterator over its samples.
#[derive(Clone, Debug)]
pub struct Stream<'a, R> {
    sim: &'a Simulator,
    white: R,
    other: R,
    spin: Spin,
    /// Where the record's start falls between the encoder's counts ([`Encoder::grid`]).
    grid: f64,
    base: Base,
    /// The random sway, stepped on the grid whether or not the phasors are on.
    sway: Resonances<R>,
    channels: Vec<Channel<R>>,
    /// The start of the next gyro interval (increment mode).
    edge: Option<f64>,
    /// The phasors, for a platform at speed ([`Spin::banks`]); `None`: every instant evaluated
    /// directly.
    phasors: Option<Grid>,
    k: usize,
}

/// One channel's own state in a trial: its drifts, its pulse counter, its gyro's rate at the
/// start of the next interval, and (beyond the first channel, which draws from the trial's
/// streams as a single channel does) its own noise streams.
#[derive(Clone, Debug)]
struct Channel<R> {
    gyro_drift: DriftState,
    accel_drift: DriftState,
    counter: Counter,
    edge_rate: f64,
    /// White-noise and drift streams of channels 2 and 3.
    own: Option<(R, R)>,
}

/// The readings of every channel, one instant at a time.
#[derive(Clone, Debug)]
pub struct Readings<'a, R>(Stream<'a, R>);

impl<R: Rng + Clone + Jump> Iterator for Readings<'_, R> {
    type Item = Row;

    fn next(&mut self) -> Option<Row> {
        (self.0.k < self.0.sim.samples).then(|| self.0.next_reading())
    }
}

impl<'a, R: Rng + Clone + Jump> Stream<'a, R> {
    fn new(sim: &'a Simulator, rng: R) -> Self {
        let mut other = rng.clone();
        other.jump();
        let spin = sim.platform.spin(&mut other);
        let base = Base::with_random(sim.truth.attitude, &sim.sway, &sim.vibration, &mut other);
        let first = Channel {
            gyro_drift: sim.gyro_drift.start(&mut other),
            accel_drift: sim.accel_drift.start(&mut other),
            counter: Counter::default(),
            edge_rate: 0.0,
            own: None,
        };
        let mut channels = vec![first];
        // Channels 2 and 3: streams of their own, further jumps ahead of the trial's.
        let mut next = other.clone();
        for _ in 1..sim.channels.len() {
            let mut white = next.clone();
            white.jump();
            let mut noise = white.clone();
            noise.jump();
            next = noise.clone();
            channels.push(Channel {
                gyro_drift: sim.gyro_drift.start(&mut noise),
                accel_drift: sim.accel_drift.start(&mut noise),
                counter: Counter::default(),
                edge_rate: 0.0,
                own: Some((white, noise)),
            });
        }
        // Drawn last, so that a quantizing encoder or gyro leaves the other draws as they were.
        let grid = sim.encoder.grid(&mut other);
        for ch in &mut channels {
            ch.counter = Counter::starting_at(Counter::phase(sim.rlg.pulse, &mut other));
        }
        // Increment mode's first interval starts one sample before t = 0, at grid point −3.
        let dt = 1.0 / sim.sample_rate;
        let (lattice, first) = match sim.output {
            GyroOutput::Increment => (
                Lattice::periodic(dt, &[0.0, INNER[0] * dt, INNER[1] * dt]),
                -3,
            ),
            GyroOutput::Rate => (Lattice::uniform(dt), 0),
        };
        let phasors = spin.banks(lattice, first).map(|spin| Grid {
            spin,
            base: base.banks(lattice, first),
            lattice,
            position: lattice.position(first),
        });
        // The random sway's own stream, a jump beyond the last channel's.
        let mut sway_rng = next;
        sway_rng.jump();
        let sway = Resonances::new(&sim.random_sway, lattice, first, sway_rng);
        Self {
            sim,
            sway,
            white: rng,
            other,
            spin,
            grid,
            base,
            channels,
            edge: None,
            phasors,
            k: 0,
        }
    }

    /// The same trial with every instant evaluated directly, not by phasors: the reference the
    /// phasors are tested against.
    fn direct(mut self) -> Self {
        self.phasors = None;
        self
    }

    /// Earth rate plus the base's rate, and the specific force, in the body frame at time `t`.
    fn inputs(&self, t: f64) -> Inputs {
        if self.still() {
            return self.sim.still;
        }
        self.inputs_of(self.base.state_with(t, self.swaying(t)))
    }

    /// Whether the base stands still: no tone, vibration or sway.
    fn still(&self) -> bool {
        self.base.is_still() && self.sway.is_empty()
    }

    /// The random sway's angles and rates at `t`, if there is any.
    fn swaying(&self, t: f64) -> Option<(Attitude, Attitude)> {
        (!self.sway.is_empty()).then(|| self.sway.euler(t))
    }

    /// The body-frame inputs of the base in `state`.
    fn inputs_of(&self, state: base::State) -> Inputs {
        let at = Inputs {
            earth_rate: state.nav_to_body.apply(self.sim.earth_rate),
            specific_force: state.nav_to_body.apply(self.sim.gravity),
        };
        Inputs {
            earth_rate: at.earth_rate + state.rate,
            ..at
        }
    }

    /// The physics at time `t`: the platform's angle and rate, and the body-frame inputs.
    fn at(&self, t: f64) -> At {
        let (alpha, rate) = self.spin.state(t);
        At {
            alpha,
            rate,
            turn: None,
            inputs: self.inputs(t),
        }
    }

    /// [`Stream::at`] at `t` near the phasors' current grid point, from the phasors when they
    /// are on and the offset is small enough for their series (the same to rounding), else
    /// directly.
    fn near(&self, t: f64) -> At {
        let Some(grid) = &self.phasors else {
            return self.at(t);
        };
        let delta = t - grid.lattice.time_at(grid.position.0, grid.position.1);
        let Some((alpha, rate, turn)) = grid.spin.state(t, delta) else {
            return self.at(t);
        };
        let inputs = if self.still() {
            self.sim.still
        } else {
            match grid.base.state(delta, self.swaying(t)) {
                Some(state) => self.inputs_of(state),
                None => return self.at(t),
            }
        };
        At {
            alpha,
            rate,
            turn: Some(turn),
            inputs,
        }
    }

    /// Steps the phasors to their next grid point.
    fn advance(&mut self) {
        if let Some(grid) = &mut self.phasors {
            grid.advance();
        }
        if !self.sway.is_empty() {
            self.sway.advance();
        }
    }

    /// Channel `c`'s gyro output rate (no white noise) at an instant, with drift `drift`.
    fn gyro_rate(&self, c: usize, at: &At, drift: f64) -> f64 {
        let axis = &self.sim.channels[c].gyro;
        let omega = match at.turn {
            Some(turn) => {
                let t = &self.sim.turns[c];
                let u = SensorAxis::direction_by(turn.plus(t.gyro_offset), t.gyro_skew);
                at.inputs.gyro_along(u, at.rate)
            }
            None => at.inputs.gyro(axis, at.alpha, at.rate),
        };
        self.sim.rlg.rate(omega, drift)
    }

    /// Channel `c`'s accelerometer input at an instant.
    fn accel_input(&self, c: usize, at: &At) -> f64 {
        let axis = &self.sim.channels[c].accel;
        let t = &self.sim.turns[c];
        let f = match at.turn {
            Some(turn) => at.inputs.accel_along(SensorAxis::direction_by(
                turn.plus(t.accel_offset),
                t.accel_skew,
            )),
            None => at.inputs.accel(axis, at.alpha),
        };
        f - at.rate * at.rate * self.sim.accel.radius * t.accel_skew_sin
    }

    /// The encoder's reading at an instant.
    fn encoder(&mut self, at: &At) -> f64 {
        let e = &self.sim.encoder;
        match at.turn {
            Some(turn) if e.eccentricity != 0.0 => {
                let eccentric = turn.plus(self.sim.eccentric).sin;
                e.read_by(at.alpha, eccentric, self.grid, &mut self.other)
            }
            _ => e.read(at.alpha, self.grid, &mut self.other),
        }
    }

    fn next_sample(&mut self) -> Sample {
        let r = self.next_reading();
        Sample {
            time: r.time,
            encoder: r.encoder,
            gyro: r.gyro[0],
            accel: r.accel[0],
        }
    }

    fn next_reading(&mut self) -> Row {
        let sim = self.sim;
        let dt = 1.0 / sim.sample_rate;
        let time = self.k as f64 / sim.sample_rate;
        let gyro_white: f64 = self.white.sample(StandardNormal);
        let accel_white: f64 = self.white.sample(StandardNormal);
        let instant = if sim.jitter > 0.0 {
            let j: f64 = self.other.sample(StandardNormal);
            time + sim.jitter * j
        } else {
            time
        };
        let end = instant - sim.gyro_delay;
        // The increment's interval and its inner Lobatto nodes, shared by the channels: on the
        // phasors' grid, its start (first sample only) and the nodes are the points before the
        // sample's.
        let interval = if sim.output == GyroOutput::Increment {
            let start = self.edge.unwrap_or(end - dt);
            let h = end - start;
            let first = self.edge.is_none().then(|| self.near(start));
            let nodes = INNER.map(|f| {
                self.advance();
                self.near(start + f * h)
            });
            self.advance();
            Some((start, h, nodes, first))
        } else {
            None
        };
        // Everything the channels sampled at the instant share (the gyro too when undelayed).
        let now = self.near(instant);
        let encoder = self.encoder(&now);
        let end_at = if sim.gyro_delay == 0.0 {
            now
        } else {
            self.near(end)
        };
        if interval.is_none() {
            self.advance();
        }
        let mut reading = Row {
            time,
            encoder,
            gyro: [0.0; 3],
            accel: [0.0; 3],
        };
        for c in 0..self.channels.len() {
            let (white_g, white_a, gyro_drift, accel_bias) = {
                let ch = &mut self.channels[c];
                let (wg, wa, noise) = match &mut ch.own {
                    None => (gyro_white, accel_white, &mut self.other),
                    Some((white, noise)) => {
                        let wg: f64 = white.sample(StandardNormal);
                        let wa: f64 = white.sample(StandardNormal);
                        (wg, wa, noise)
                    }
                };
                let gd = sim.truth.gyro_drift + ch.gyro_drift.step(noise);
                let ab = sim.truth.accel_bias + ch.accel_drift.step(noise);
                (wg, wa, gd, ab)
            };
            let at_end = self.gyro_rate(c, &end_at, gyro_drift);
            reading.gyro[c] = match interval {
                None => at_end + sim.gyro_noise * white_g,
                Some((start, h, nodes, first)) => {
                    let at_start = match &first {
                        None => self.channels[c].edge_rate,
                        Some(at) => self.gyro_rate(c, at, gyro_drift),
                    };
                    let inner = nodes.map(|n| self.gyro_rate(c, &n, gyro_drift));
                    let angle = lobatto([at_start, inner[0], inner[1], at_end], start, end)
                        + sim.gyro_noise * h * white_g;
                    let ch = &mut self.channels[c];
                    ch.edge_rate = at_end;
                    ch.counter.count(angle, sim.rlg.pulse)
                }
            };
            reading.accel[c] = sim.accel.read(
                self.accel_input(c, &now),
                accel_bias,
                sim.accel_noise * white_a,
            );
        }
        if interval.is_some() {
            self.edge = Some(end);
        }
        self.k += 1;
        reading
    }
}

impl<R: Rng + Clone + Jump> Iterator for Stream<'_, R> {
    type Item = Sample;

    fn next(&mut self) -> Option<Sample> {
        (self.k < self.sim.samples).then(|| self.next_sample())
    }

    fn size_hint(&self) -> (usize, Option<usize>) {
        let left = self.sim.samples - self.k;
        (left, Some(left))
    }
}

impl<R: Rng + Clone + Jump> ExactSizeIterator for Stream<'_, R> {}

#[cfg(test)]
mod tests {
    use super::*;

    fn navigation(overrides: &[&str]) -> Simulator {
        let path = concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../scenarios/navigation-grade.toml"
        );
        let overrides: Vec<String> = overrides.iter().map(|s| s.to_string()).collect();
        Simulator::new(&Scenario::read_path_with(path.as_ref(), &overrides).unwrap())
    }

    /// The navigation-grade scenario with `overrides` and the quantizers off, so that readings
    /// compare as numbers, not as counts.
    fn unquantized(overrides: &[&str]) -> Simulator {
        let mut all = vec![
            "encoder.bits=0",
            "gyro.pulse_arcsec=0.0",
            "accelerometer.lsb_ug=0.0",
        ];
        all.extend(overrides);
        navigation(&all)
    }

    /// A trial's rows by phasors and directly.
    fn both(sim: &Simulator, seed: u64) -> (Vec<Row>, Vec<Row>) {
        let fast: Vec<Row> = Readings(Stream::new(sim, rng(seed, 0))).collect();
        let direct: Vec<Row> = sim.direct_readings(rng(seed, 0)).collect();
        (fast, direct)
    }

    /// The largest difference of each column (encoder, gyro, accelerometer) over every row and
    /// channel, relative to the column's largest magnitude.
    fn worst(fast: &[Row], direct: &[Row]) -> [f64; 3] {
        assert_eq!(fast.len(), direct.len());
        let mut diff = [0.0f64; 3];
        let mut scale = [0.0f64; 3];
        for (a, b) in fast.iter().zip(direct) {
            assert_eq!(a.time, b.time);
            let columns = |r: &Row| [[r.encoder, r.encoder, r.encoder], r.gyro, r.accel];
            for (i, (x, y)) in columns(a).iter().zip(columns(b)).enumerate() {
                for (u, v) in x.iter().zip(y) {
                    diff[i] = diff[i].max((u - v).abs());
                    scale[i] = scale[i].max(v.abs());
                }
            }
        }
        [0, 1, 2].map(|i| {
            if scale[i] > 0.0 {
                diff[i] / scale[i]
            } else {
                diff[i]
            }
        })
    }

    /// The phasors give the direct evaluation's record to rounding. Both round the phase of
    /// every tone, `ν·t + p`, to an ulp of |ν·t| ≤ 199 rad/s × 144 s ≈ 3·10⁴, i.e. 3.6·10⁻¹²
    /// rad; the tones are perturbations of at most 10⁻⁴ of a reading (sway of 2″ = 10⁻⁵ rad,
    /// ripple of 10⁻⁵), so a reading may move by ~10⁻¹⁵ of its scale. 10⁻¹² leaves room and is
    /// still 10⁸ times below the white noise (the gyro's ≈ 10⁻⁴ of its reading per sample).
    const ROUNDING: f64 = 1e-12;

    fn assert_same(sim: &Simulator, what: &str) {
        let (fast, direct) = both(sim, 7);
        let w = worst(&fast, &direct);
        assert!(w.iter().all(|&d| d < ROUNDING), "{what}: {w:?}");
    }

    #[test]
    fn phasors_give_the_direct_record_in_increment_mode() {
        assert_same(&unquantized(&[]), "navigation-grade");
    }

    #[test]
    fn phasors_give_the_direct_record_in_rate_mode() {
        assert_same(&unquantized(&["gyro.output=\"rate\""]), "rate output");
    }

    /// A delay of 2 ms turns the 31.7-Hz sway by 0.4 rad from the grid, beyond the series: the
    /// gyro's instants are then evaluated directly, the encoder's and accelerometer's not.
    #[test]
    fn phasors_fall_back_where_the_offset_is_large() {
        assert_same(&unquantized(&["gyro.delay_s=0.002"]), "delayed gyro");
        assert_same(&unquantized(&["sampling.jitter_s=1e-4"]), "100 µs jitter");
        // 3° of sway: the attitude's turn is beyond the series.
        let sway = unquantized(&["base.motion.0.amplitude_arcsec=10800.0"]);
        assert_same(&sway, "3° of sway");
    }

    /// The random sway's resonances are stepped on the grid in both paths, the vibration's tones
    /// are phasors: the same records to rounding, in both output modes, delayed, and with a
    /// triad (whose channels draw beside the sway's stream, not from it).
    #[test]
    fn phasors_give_the_direct_record_of_random_motion() {
        let random = "base.sway=[{axis=\"pitch\",rms_arcsec=2.0,frequency_hz=0.47,damping=0.1},\
                      {axis=\"yaw\",rms_arcsec=1.0,frequency_hz=1.3,damping=1.0}]";
        let band = "base.vibration=[{axis=\"roll\",rms_arcsec=0.5,low_hz=5.0,high_hz=45.0}]";
        for (extra, what) in [
            (None, "increments"),
            (Some("gyro.output=\"rate\""), "rate output"),
            (Some("gyro.delay_s=0.002"), "delayed gyro"),
            (Some("triad.enabled=true"), "triad"),
        ] {
            let mut sets = vec![random, band];
            sets.extend(extra);
            let sim = unquantized(&sets);
            assert_eq!(sim.random_sway.len(), 2);
            assert_same(&sim, what);
        }
    }

    /// The sway draws from its own stream: what it adds to a noisy record is what it adds to the
    /// noise-free one (to rounding), so the white noises and drifts are the trial's as without
    /// it; and the encoder, which reads the platform, not the base, is the same to the bit.
    #[test]
    fn random_sway_draws_from_its_own_stream() {
        let sway = "base.sway=[{axis=\"roll\",rms_arcsec=2.0,frequency_hz=0.6,damping=0.1}]";
        let still = unquantized(&["base.motion=[]"]);
        let swaying = unquantized(&["base.motion=[]", sway]);
        let rows =
            |sim: &Simulator| -> Vec<Row> { sim.direct_readings(rng(4, 0)).take(3000).collect() };
        let (a, b) = (rows(&still), rows(&swaying));
        let (a0, b0) = (rows(&still.noise_free()), rows(&swaying.noise_free()));
        let mut moved: f64 = 0.0;
        for k in 0..a.len() {
            assert_eq!(a[k].encoder, b[k].encoder, "row {k}");
            let (noisy, clean) = (
                b[k].accel[0] - a[k].accel[0],
                b0[k].accel[0] - a0[k].accel[0],
            );
            assert!(
                (noisy - clean).abs() < 1e-12,
                "row {k}: {noisy:e} against {clean:e}"
            );
            let (noisy, clean) = (b[k].gyro[0] - a[k].gyro[0], b0[k].gyro[0] - a0[k].gyro[0]);
            assert!(
                (noisy - clean).abs() < 1e-15,
                "row {k}: {noisy:e} against {clean:e}"
            );
            moved = moved.max(clean.abs());
        }
        // 2″ of roll at 0.6 Hz: a rate of ~4·10⁻⁵ rad/s, ~4·10⁻⁷ rad a 10-ms increment.
        assert!(moved > 1e-8, "{moved}");
    }

    #[test]
    fn phasors_give_the_direct_record_of_a_triad_still_and_reversed() {
        let sim = unquantized(&["triad.enabled=true"]);
        assert_eq!(sim.channels.len(), 3);
        assert_same(&sim, "triad");
        let still = [
            "base.motion=[]",
            "platform.rate_deg_s=-7.0",
            "vehicle.azimuth_deg=300.0",
        ];
        assert_same(&unquantized(&still), "still base, reversed spin");
    }

    /// A spin-up is evaluated directly throughout: the records are the same to the bit.
    #[test]
    fn a_spin_up_is_evaluated_directly() {
        let sim = navigation(&["platform.spin_up_s=5.0"]);
        let (fast, direct) = both(&sim, 3);
        assert_eq!(fast, direct);
    }

    /// With the quantizers on, a reading is a count: the phasors' rounding-level difference may
    /// move a value across a count's edge, which happens with probability ~10⁻¹²/10⁻⁶ a row
    /// (a difference of 10⁻¹² of a reading against a count of ~10⁻⁶ of it). Over 14 400 rows
    /// and three columns the expected number of such rows is ~0.04: every row is the same.
    /// Methods solved together give each method's own answer however the record is had: held
    /// once, made again for each (too long to hold), or streamed (lock-ins alone).
    #[test]
    fn methods_together_held_or_not() {
        let sim = navigation(&["sampling.duration_s=72"]);
        let all = Method::ALL;
        let alone: Vec<_> = all.iter().map(|&m| sim.solve(m, rng(5, 1))).collect();
        for held in [0, usize::MAX] {
            assert_eq!(
                sim.solve_each_held(&all, rng(5, 1), &mut Vec::new(), held),
                alone
            );
        }
        let lockins = Method::DYNAMIC;
        let streamed: Vec<_> = lockins.iter().map(|&m| sim.solve(m, rng(5, 1))).collect();
        assert_eq!(sim.solve_each(&lockins, rng(5, 1)), streamed);
    }

    /// Each increment is its interval's integral of the gyro's rate: on the navigation-grade
    /// scenario without noise, drift processes, jitter or quantizers, the first 2000 increments
    /// against a composite Simpson rule of 64 panels over the direct rate (its error for the
    /// fastest tone, 31.7 Hz, a relative (ωΔt/64)⁴/180 ≈ 10⁻¹²). The four-point Lobatto rule's
    /// error is set by the engine's sway: 0.2″ at 31.7 Hz and at 24.3 Hz, rates of 40″/s and
    /// 31″/s, increments of ≈ 0.33″ and 0.25″ a sample (their sensitive-axis parts less), by
    /// the rule's relative 4.7·10⁻⁵ and 9·10⁻⁶ ([`crate::instrument::rlg::lobatto`]): at most
    /// 1.8·10⁻⁵″, 8.7·10⁻¹¹ rad. The bound, 1.5·10⁻¹⁰ rad, is below the four-panel Simpson
    /// rule's error of the same tones (1.2·10⁻⁴″, 6·10⁻¹⁰ rad).
    #[test]
    fn an_increment_is_its_intervals_integral() {
        let sim = unquantized(&[
            "gyro.angle_random_walk_deg_rt_h=0.0",
            "gyro.bias_instability_deg_h=0.0",
            "accelerometer.velocity_random_walk_ug_rt_hz=0.0",
            "accelerometer.bias_instability_ug=0.0",
            "sampling.jitter_s=0.0",
            "encoder.noise_arcsec=0.0",
        ]);
        let stream = Stream::new(&sim, rng(2, 0));
        let dt = 1.0 / sim.sample_rate;
        let drift = sim.truth.gyro_drift;
        let rate = |t: f64| stream.gyro_rate(0, &stream.at(t), drift);
        let mut worst: f64 = 0.0;
        for (k, row) in Readings(Stream::new(&sim, rng(2, 0)))
            .take(2000)
            .enumerate()
        {
            let (a, b) = ((k as f64 - 1.0) * dt, k as f64 * dt);
            let n = 64;
            let h = (b - a) / n as f64;
            let reference = h / 3.0
                * (0..=n)
                    .map(|i| {
                        let w = if i == 0 || i == n {
                            1.0
                        } else if i % 2 == 1 {
                            4.0
                        } else {
                            2.0
                        };
                        w * rate(a + i as f64 * h)
                    })
                    .sum::<f64>();
            worst = worst.max((row.gyro[0] - reference).abs());
        }
        assert!(worst < 1.5e-10, "worst {worst:e} rad");
    }

    #[test]
    fn quantized_records_are_the_same_counts() {
        let sim = navigation(&[]);
        let (fast, direct) = both(&sim, 11);
        let differing = fast.iter().zip(&direct).filter(|(a, b)| a != b).count();
        assert_eq!(differing, 0);
    }
}
