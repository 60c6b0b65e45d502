//! Monte Carlo trials of white sensor noise, fused: each trial's noise is drawn and dotted with
//! the north finder's weights, and no record, nor any per-sample work of the finder, is repeated.
//!
//! When a scenario's only randomness is white noise on the readings
//! ([`Simulator::white_only`]), every trial shares one clock, one encoder record and one
//! noise-free record; trial sample k reads `x_k = s_k + σ·w_k`. The lock-in sums are linear in
//! the readings ([`northfinder_core::trace`]), so one traced run of the finder over the
//! noise-free record gives, for every revolution r and every value sum f (mean, cos, sin, trend)
//! of each channel, the weights `W_{r,f,k}` with
//!
//! ```text
//! sum_{r,f} = Σ_k W_{r,f,k}·(x_k − x_o)       (x_o the run's first reading)
//! ```
//!
//! and the squared second differences of the white-noise estimate are summed directly. A trial
//! is then 2n Gaussian draws, 8 multiply-adds per sample and one solve
//! ([`Closed::solve_with`]): the same answer as simulating its record and feeding it through the
//! finder, to round-off (tested), and the noise drawn in the unfused order from the trial's own
//! stream, so any thread count gives the same bits.

use northfinder_core::finder::Closed;
use northfinder_core::lockin::{Local, Lockin, LockinSums};
use northfinder_core::trace::{self, Revolution, Trace};
use northfinder_core::{Error, NorthFinder, Solution};
use rand::Rng;
use rand_distr::StandardNormal;

use crate::method::Method;
use crate::simulate::{rng, Simulator};

/// One revolution's weights of one channel's value sums, over samples `start..start + len`.
#[derive(Clone, Debug, Default)]
struct Weights {
    mean: Vec<f64>,
    cos: Vec<f64>,
    sin: Vec<f64>,
    trend: Vec<f64>,
}

impl Weights {
    fn of(sums: &[LockinSums]) -> Self {
        Self {
            mean: sums.iter().map(|s| s.mean).collect(),
            cos: sums.iter().map(|s| s.cos).collect(),
            sin: sums.iter().map(|s| s.sin).collect(),
            trend: sums.iter().map(|s| s.trend[0]).collect(),
        }
    }

    /// Sets the value sums of `sums` to those of the readings `x` (offset already removed),
    /// which start at this revolution's first sample.
    fn apply(&self, x: &[f64], sums: &mut LockinSums) {
        let [mean, cos, sin, trend] = dot4([&self.mean, &self.cos, &self.sin, &self.trend], x);
        sums.mean = mean;
        sums.cos = cos;
        sums.sin = sin;
        sums.trend[0] = trend;
    }
}

/// `Σ_k w_i[k]·x[k]` for four weight vectors at once, in four interleaved partial sums each (so
/// that the compiler keeps them in vector registers).
fn dot4(w: [&[f64]; 4], x: &[f64]) -> [f64; 4] {
    const LANES: usize = 4;
    let n = x.len().min(w.iter().map(|w| w.len()).min().unwrap_or(0));
    let mut acc = [[0.0; LANES]; 4];
    let whole = n - n % LANES;
    for k in (0..whole).step_by(LANES) {
        for (i, wi) in w.iter().enumerate() {
            for l in 0..LANES {
                acc[i][l] += wi[k + l] * x[k + l];
            }
        }
    }
    let mut out = acc.map(|a| (a[0] + a[2]) + (a[1] + a[3]));
    for k in whole..n {
        for (i, wi) in w.iter().enumerate() {
            out[i] += wi[k] * x[k];
        }
    }
    out
}

/// A revolution of the plan.
#[derive(Clone, Debug)]
struct Turn {
    /// The geometry's sums (their value sums replaced trial by trial).
    sums: Revolution,
    /// The first sample whose reading it weighs.
    start: usize,
    gyro: Weights,
    accel: Weights,
}

/// The plan of a fused Monte Carlo: one scenario, one method.
#[derive(Clone, Debug)]
pub struct Plan {
    gyro: Vec<f64>,
    accel: Vec<f64>,
    sigma: (f64, f64),
    closed: Closed,
    first: usize,
    turns: Vec<Turn>,
    /// The samples whose second differences the white-noise estimate sums.
    second: Vec<usize>,
}

/// A revolution as traced: the geometry's sums, the first sample weighed, and each sample's unit
/// responses (gyro, accelerometer).
type Traced = (Revolution, usize, Vec<(LockinSums, LockinSums)>);

/// What the trace of the noise-free run collects.
struct Recorder {
    lockins: (Lockin, Lockin),
    first: Option<usize>,
    turns: Vec<Traced>,
    second: Vec<(u32, usize)>,
}

impl Trace for Recorder {
    fn restart(&mut self, _index: usize) {
        self.first = None;
        self.turns.clear();
        self.second.clear();
    }

    fn piece(&mut self, p: &trace::Traced) {
        self.first.get_or_insert(p.sample);
        let r = p.revolution as usize;
        if self.turns.len() <= r {
            self.turns
                .push((Revolution::default(), p.fit[0], Vec::new()));
        }
        let (_, start, unit) = &mut self.turns[r];
        let (g, a) = self.lockins;
        // Reading j's weight in each sum: the sum's response to a unit reading at j alone.
        for (j, &index) in p.fit.iter().enumerate() {
            let local = Local {
                value: if index == p.sample { 1.0 } else { 0.0 },
                slope: p.stencil.slope[j],
                curvature: p.stencil.curvature[j],
            };
            let i = index - *start;
            if unit.len() <= i {
                unit.resize(i + 1, Default::default());
            }
            g.accumulate_moments(&mut unit[i].0, &p.gyro, &local, p.tau);
            a.accumulate_moments(&mut unit[i].1, &p.accel, &local, p.tau);
        }
        if p.second_difference {
            self.second.push((p.revolution, p.sample));
        }
    }

    fn revolution(&mut self, index: u32, sums: &Revolution) {
        self.turns[index as usize].0 = *sums;
    }
}

/// Per-thread room for a trial's readings.
#[derive(Clone, Debug, Default)]
pub struct Scratch {
    gyro: Vec<f64>,
    accel: Vec<f64>,
    turns: Vec<Revolution>,
}

impl Plan {
    /// The plan for `method` on `sim`, or None when the trials cannot be fused: the scenario has
    /// randomness other than white noise ([`Simulator::white_only`]), or the method is not one
    /// of the north finder's lock-ins (the band-pass and the static methods run unfused), or the
    /// noise-free record cannot be solved (the unfused trials then report why).
    pub fn new(sim: &Simulator, method: Method) -> Option<Self> {
        if !sim.white_only() || !Method::DYNAMIC.contains(&method) {
            return None;
        }
        let truth = sim.truth();
        let config = method.config(truth.site, truth.geometry).ok()?;
        let clean = sim.noise_free();
        let mut recorder = Recorder {
            lockins: config.lockins(),
            first: None,
            turns: Vec::new(),
            second: Vec::new(),
        };
        let mut finder = NorthFinder::new(config);
        let (mut gyro, mut accel) = (Vec::new(), Vec::new());
        for sample in clean.samples(rng(0, 0)) {
            gyro.push(sample.gyro);
            accel.push(sample.accel);
            finder.push_traced(sample, &mut recorder).ok()?;
        }
        let closed = finder.close(&mut recorder);
        closed.solve().ok()?;
        let whole = recorder.turns.len().min(closed_revolutions(&recorder));
        let turns = recorder
            .turns
            .into_iter()
            .take(whole)
            .map(|(sums, start, unit)| {
                let (g, a): (Vec<_>, Vec<_>) = unit.into_iter().unzip();
                Turn {
                    sums,
                    start,
                    gyro: Weights::of(&g),
                    accel: Weights::of(&a),
                }
            })
            .collect();
        Some(Self {
            gyro,
            accel,
            sigma: (sim.gyro_noise(), sim.accel_noise()),
            closed,
            first: recorder.first?,
            turns,
            second: recorder
                .second
                .into_iter()
                .filter(|&(r, _)| (r as usize) < whole)
                .map(|(_, k)| k)
                .collect(),
        })
    }

    /// One trial, drawing its noise from `rng` as the unfused simulator does.
    pub fn trial<R: Rng>(&self, rng: &mut R, scratch: &mut Scratch) -> Result<Solution, Error> {
        let (sg, sa) = self.sigma;
        let Scratch { gyro, accel, turns } = scratch;
        gyro.clear();
        accel.clear();
        for (g, a) in self.gyro.iter().zip(&self.accel) {
            let wg: f64 = rng.sample(StandardNormal);
            let wa: f64 = rng.sample(StandardNormal);
            gyro.push(g + sg * wg);
            accel.push(a + sa * wa);
        }
        let first = (gyro[self.first], accel[self.first]);
        let d2 = |x: &[f64]| {
            self.second
                .iter()
                .map(|&k| {
                    let d = x[k + 1] - 2.0 * x[k] + x[k - 1];
                    d * d
                })
                .sum::<f64>()
        };
        let second = (d2(gyro), d2(accel));
        for (x, o) in [(&mut *gyro, first.0), (&mut *accel, first.1)] {
            for v in x.iter_mut() {
                *v -= o;
            }
        }
        turns.clear();
        for t in &self.turns {
            let mut sums = t.sums;
            t.gyro.apply(&gyro[t.start..], &mut sums.gyro);
            t.accel.apply(&accel[t.start..], &mut sums.accel);
            turns.push(sums);
        }
        self.closed.solve_with(turns, first, second)
    }
}

/// The revolutions the closed run completed (every traced revolution but a trailing partial).
fn closed_revolutions(recorder: &Recorder) -> usize {
    // A revolution's sums arrive when it completes; a partial one keeps its default.
    recorder
        .turns
        .iter()
        .take_while(|(sums, _, _)| sums.gyro.weight > 0.0)
        .count()
}
