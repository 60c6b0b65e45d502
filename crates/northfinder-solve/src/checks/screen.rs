//! The rows screened before they are solved: gaps in the time column, and readings that jump
//! out of their neighbours (a spike, a logger's glitch, a `1e300`).
//!
//! **Gaps.** The record's own sampling interval is the median of its first
//! [`WARM_UP`] − 1 intervals; a later or earlier interval longer than [`GAP_FACTOR`] times it is a
//! gap, whose length is the time it lost (the interval less one sampling interval). Gaps are
//! only counted here: the lock-in weighs samples as points, so a gap costs the information of
//! the samples it lost and nothing more (a gap so long that the encoder moves more than the
//! core's step limit is refused by the core, and named a gap by the session). In an increment
//! record the row after a gap covers the whole gap: a counter that counted through it holds
//! the gap's pulses, one that lost them one sample's. That row is judged as one interval's
//! (divided by the gap's intervals, or as it is) and released as the gap's (as it is, or
//! multiplied by them: the rate after the gap taken across it, as a rate record's samples
//! are), so that neither is a spike. The intervals' distance from whole sampling intervals
//! is summed too ([`Screened::timing_scatter`]): times stamped by another clock than the
//! sampler's.
//!
//! **Spikes.** Each reading x_k of each sensor channel is judged by its deviation from the median
//! of the five around it, `x_k − median(x_{k−2}, …, x_{k+2})`: a once-per-revolution signal, a
//! slow drift or a corner (the end of a spin-up) moves that median with it, a single bad reading
//! does not. The readings' scale comes from every reading's deviation from its neighbours'
//! mean, `e_k = x_k − (x_{k−1} + x_{k+1})/2` (its noise, √1.5 σ for white noise, and its
//! curvature), robust and with no model: `σ̂ = max(q₅₀/0.674, q₉₀/1.645)` of the |e| of every
//! reading so far (the quantiles of |z| for Gaussian e; the 90% quantile keeps σ̂ above zero
//! when a coarse quantization makes most e exactly 0; no higher quantile is taken, for a
//! spike's three e among the 64 warm-up rows are 4.7% of them, and would hide it behind a
//! scale of its own making). A reading whose
//! median deviation exceeds `SPIKE · σ̂` is an outlier: for Gaussian noise (whose median deviation
//! has about σ, against σ̂ ≈ 1.22σ) that happens with probability below 2·Φ(−12) ≈ 4·10⁻³³ a
//! reading, never in any record; for a spike it is the rule.
//!
//! **Quantized readings.** A pulse counter's increments (or a converter's codes) are whole
//! multiples of a step q, and a quiet channel can read one value to the bit for a hundred rows
//! before the first reading one step off: against a σ̂ of zero that step would be an outlier,
//! and leaving out every minority reading would bias the drift by a pulse each time. So each
//! channel keeps the step of its lattice, the greatest common divisor of its accepted readings
//! ([`common_step`], Euclid's algorithm in floating point), and a reading whose lattice (with
//! it) is fine — a step at most 1/[`FINE`] of the reading, at least [`FINE`] pulses a sample — is
//! an outlier only beyond `STEPS · q` too ([`STEPS`]): quantization alone moves a reading from
//! its neighbours' median by at most one step, noise larger than a step is in σ̂. A spike
//! is never on the lattice (1e300 shares no step with 104″) or is many steps off it; only a
//! spike that is itself a whole divisor of a channel read to the bit, at most 1/[`FINE`] of the
//! reading, can pass as a step. Unquantized readings share no step above 10⁻⁶ of themselves.
//! On a coarse lattice (fewer than [`FINE`] steps a reading: a gyro at rest or in a slow
//! spin-up reading 0 or 1 pulse a sample), a reading on the lattice one step from its
//! neighbours' median is never an outlier, whatever σ̂: that is quantization, and a σ̂ of
//! zero (most readings 0, their deviations 0) would otherwise make every pulse an outlier, "∞ ×
//! the readings' scatter". A channel's lattice is first the warm-up's readings' common step
//! (where they share one: a spike off it leaves the lattice to the readings accepted), then
//! that of the readings accepted.
//!
//! **The encoder.** A platform turns at a steady rate, so an encoder reading is judged by its
//! distance from the turn of the two rows before it (released, so judged good),
//! `a_k = (x_k − x_{k−1}) − ρ·(t_k − t_{k−1})` with `ρ = (x_{k−1} − x_{k−2})/(t_{k−1} − t_{k−2})`,
//! every difference the short way round. A reading is off the turn when `|a_k|` exceeds
//! `SPIKE · σ̂` of the encoder's `|a|` (as above: its noise and count, the sampling jitter),
//! [`STEPS`] times the least nonzero `|a|` seen (a coarse encoder's count, whose `|a|` is 0 in
//! most rows and one count where it changes), and [`FLOOR`] of the reading, **and** the turn
//! resumes within two rows: one of `x_{k+1}`, `x_{k+2}` is back on the line through `x_{k−1}` at
//! rate ρ, within the same bound. That tells a bad reading (a dropout to 0, a flipped bit, a
//! read error: the next reading back on the platform's turn) from a change of the turn itself (a
//! gap in the time column, a move of an index-and-dwell record, a column in degrees wrapping at
//! 360, whose readings never come back to the line, and which the core and the session name for
//! what they are). Such a reading is replaced by the line's, `x_{k−1} + ρ·(t_k − t_{k−1})`, in
//! rates and increments alike (the row's sensor readings are the sensors', and kept), and
//! counted ([`Screened::encoder`]). Left in, one reading of the navigation-grade record 0.01 rad
//! off tripled its σ, and one read as 0 refused the record as a 110° step.
//!
//! **Stuck readings.** A sensor that drops out often reads one value row after row (0, a
//! converter's full scale, a logger's fill value), and a run of three or more defeats the
//! median of five. A reading is stuck when it repeats to the bit the row after it (or is the
//! run's value, the run begun), lies more than the spike's bound (`SPIKE · σ̂`, [`STEPS`]
//! steps on a lattice) and more than half the channel's level (the mean |reading| of those
//! accepted) from the channel's last accepted reading, and the platform turns on as it did
//! (the encoder's step within half of the step before it): a spinning gyro reads
//! cos β·α̇ and a pendulous accelerometer cos β·g, neither anywhere near 0, while a quantized
//! channel repeating its value, a signal crossing zero and a platform stopping at the end of a
//! move (whose gyro then reads 0 pulses) are none of these. A stuck row is left out, a gap of
//! one sample, and counted ([`Screened::stuck`]); in an increment record the row after a run
//! of them is then the row after a gap (as above: its increments as one interval's, or the
//! run's). Left in, a pendulous gyro's dropout to 0 for three rows moved
//! the paper's heading 39° (σ 37°, warned of as base motion), and twenty refused the record as
//! 5.5 × the Earth rate.
//!
//! A row with an
//! outlier in any channel is left out (a gap of one sample, which costs only that sample), or,
//! in an increment record, whose next increment's interval starts where it ends, its readings
//! are replaced by their neighbours' mean; either way it is counted. The decision for row k
//! waits for row k + 2; the first [`WARM_UP`] rows wait until the scale has been seen.

use std::collections::VecDeque;

use crate::record::Row;

/// Rows held at the start before the first is judged: the sampling interval and the readings'
/// scale are taken from them.
pub const WARM_UP: usize = 64;

/// An interval longer than this many sampling intervals is a gap.
pub const GAP_FACTOR: f64 = 1.5;

/// A reading this many robust standard deviations from its neighbours' median is an outlier.
pub const SPIKE: f64 = 12.0;

/// A quantized channel's lattice counts only when its step is at most this fraction of the
/// reading judged: at least this many pulses (or codes) a sample.
pub const FINE: f64 = 8.0;

/// A reading on a fine lattice is an outlier only if it is also more than this many steps from
/// its neighbours' median.
pub const STEPS: f64 = 3.0;

/// The readings' scale is at least this fraction of their median: on a noise-free record the
/// deviations are round-off and the signal's curvature (≈ 10⁻¹², 10⁻⁸ at a sway's peak), which
/// must not be judged against a scale of zero.
pub const FLOOR: f64 = 1e-7;

/// The gaps of a record's time column.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Gaps {
    /// How many.
    pub count: usize,
    /// The longest gap's lost time, s, and the line of the row after it.
    pub longest: Option<(f64, u64)>,
    /// All the time lost, s.
    pub total: f64,
    /// The gaps after which an increment record's gyro increments held one sampling
    /// interval's pulses, not the gap's: its pulses in the gap were not logged
    /// (the screen takes the rate after the gap across it; see the module docs).
    pub held: usize,
}

/// A record whose sampling interval changed, from a row to its end: a logger switched to
/// another rate (or kept one row in k from there). Its rows are solved as they are, each at its
/// own time; the intervals from there are counted neither as gaps nor in the timing's scatter.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Resampled {
    /// The line of the first row at the new interval.
    pub line: u64,
    /// The new interval, s.
    pub interval: f64,
}

/// How far from the sampling interval an interval must be to start or join a run of
/// [`Resampled`] ones: 5%, beyond a sampler's jitter or a computer clock's stamps' usual.
const RESAMPLED_OFF: f64 = 0.05;

/// How alike the intervals of such a run are: within 1% of its first.
const RESAMPLED_ALIKE: f64 = 0.01;

/// The fewest intervals of a run, to the record's end, that make it [`Resampled`]: as many as
/// the sampling interval is settled from, and a tenth of the record's.
const RESAMPLED_ROWS: usize = WARM_UP;

/// The run of alike intervals off the sampling interval that the record's intervals end in, so
/// far: where it starts (the line of its first interval's row), its intervals' ratio to the
/// sampling interval, and what its intervals added to the timing's squares and to the gaps.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
struct Run {
    line: u64,
    ratio: f64,
    intervals: usize,
    squares: f64,
    gaps: usize,
}

/// The rows whose readings were outliers, left out or repaired.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Outliers {
    /// Rows left out or repaired.
    pub count: usize,
    /// The worst: its line, its sensor and |e|/σ̂.
    pub worst: Option<(u64, Sensor, f64)>,
    /// Whether the rows were repaired (their readings their neighbours' mean: an increment
    /// record's) rather than left out.
    pub repaired: bool,
}

/// The encoder's readings off the platform's turn, replaced by the turn's (see the module
/// docs).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct EncoderSpikes {
    /// Readings replaced.
    pub count: usize,
    /// The worst: its line, its distance from the turn (rad), and that over the encoder's
    /// scatter σ̂ (∞ when it reads no scatter).
    pub worst: Option<(u64, f64, f64)>,
}

/// The sensor readings stuck at one value, far from the channel's (see the module docs).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Stuck {
    /// Rows left out.
    pub rows: usize,
    /// Runs of them (a run: consecutive stuck rows of one value in one channel).
    pub runs: usize,
    /// The first run's first line, its sensor and its value.
    pub first: Option<(u64, Sensor, f64)>,
}

/// One of a record's sensor columns, as a message names it: `the gyro` or `the accelerometer`
/// of a pair, `gyro 2` or `accelerometer 3` of a triad.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Sensor {
    /// The channel, 0-based: the gyros first, then the accelerometers.
    pub index: usize,
    /// The gyro–accelerometer channels of the record (1 for a pair, 3 for a triad).
    pub channels: usize,
}

impl core::fmt::Display for Sensor {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        let (kind, k) = if self.index < self.channels {
            ("gyro", self.index)
        } else {
            ("accelerometer", self.index - self.channels)
        };
        if self.channels > 1 {
            write!(f, "{kind} {}", k + 1)
        } else {
            write!(f, "the {kind}")
        }
    }
}

/// What the screen saw of a record.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Screened {
    /// The record's sampling interval, s (0 before two rows).
    pub interval: f64,
    /// Its gaps.
    pub gaps: Gaps,
    /// The rows left out.
    pub outliers: Outliers,
    /// The rows seen.
    pub rows: usize,
    /// The rows whose encoder reading is the row's before, to the bit, in runs of fewer than
    /// [`REST_ROWS`] rows: an encoder whose count is coarser than the platform's turn in a
    /// sample (a platform at rest repeats its reading for longer, and is not counted).
    pub repeats: usize,
    /// The coarsest step of the gyro channels' lattices ([`common_step`]), in the gyro column's
    /// unit (rad for increments: the pulse weight); 0 when the readings are on none.
    pub gyro_step: f64,
    /// The rows left out before the screen, the platform at rest at the record's ends
    /// ([`super::rest`]).
    pub resting: super::Resting,
    /// A wrapped encoder's full turn ([`super::wrap`]); None without wraps.
    pub turn: Option<super::Turn>,
    /// The first gyro channel's first and last readings (None before a row): a column that
    /// holds the cumulative angle grows by cos β times the encoder's travel.
    pub gyro_ends: Option<(f64, f64)>,
    /// The encoder's travel, every step the short way round, rad.
    pub travel: f64,
    /// The encoder's smallest and largest readings (None before a row): a column of turns,
    /// wrapped at 1, lies within [0, 1].
    pub encoder_range: Option<(f64, f64)>,
    /// The first accelerometer channel's readings' sum (for their mean), and its lattice's
    /// step (0 on none).
    pub accel: (f64, f64),
    /// The rows left out before the screen for repeating the row before them to the bit
    /// (a logger writing a row twice).
    pub duplicates: usize,
    /// Σ (r − n)² over the intervals, r = Δt/interval and n the whole number nearest it
    /// (at least 1: a gap of lost samples is whole intervals), and their count
    /// ([`Screened::timing_scatter`]).
    pub timing: (f64, usize),
    /// The encoder's readings replaced as off the platform's turn.
    pub encoder: EncoderSpikes,
    /// The sensor readings stuck at one value.
    pub stuck: Stuck,
    /// Where the sampling interval changed, to the record's end (None if it did not).
    pub resampled: Option<Resampled>,
    /// The least nonzero departure of an encoder reading from the turn of the two rows before
    /// it, rad (0 before one): about its count, for an encoder coarser than its noise.
    pub encoder_step: f64,
}

impl Screened {
    /// The rms of the intervals' distance from whole sampling intervals, relative to one:
    /// 1.4·10⁻⁴ for a crystal-clocked sampler's 1 µs at 100 Hz; None before an interval is
    /// judged.
    pub fn timing_scatter(&self) -> Option<f64> {
        let (squares, count) = self.timing;
        (count > 0).then(|| (squares / count as f64).sqrt())
    }
}

/// A histogram of |e| on a log₂ scale, four bins an octave from 2⁻¹⁰⁰ to 2¹⁰⁰: quantiles to
/// ±9%, in bounded memory whatever the record's length. Its σ̂ is taken again every
/// [`RESCALE`] readings (a scan of the bins), not at every reading.
#[derive(Clone, Debug)]
struct Scale {
    bins: Vec<u64>,
    zeros: u64,
    count: u64,
    /// σ̂ as last taken, and the count it was taken at.
    cached: (f64, u64),
    /// The step of the accepted readings' lattice: None before the first nonzero one, 0 when
    /// they share none.
    step: Option<f64>,
}

/// Readings between two takes of a scale's σ̂.
const RESCALE: u64 = 256;

const OCTAVES: f64 = 100.0;
const PER_OCTAVE: f64 = 4.0;

impl Scale {
    /// A scale that only keeps a lattice (no bins): the warm-up's seed.
    fn new_lattice() -> Self {
        Self {
            bins: Vec::new(),
            zeros: 0,
            count: 0,
            cached: (0.0, 0),
            step: None,
        }
    }

    fn new() -> Self {
        Self {
            bins: vec![0; (2.0 * OCTAVES * PER_OCTAVE) as usize],
            zeros: 0,
            count: 0,
            cached: (0.0, 0),
            step: None,
        }
    }

    /// The lattice's step were reading `x` accepted too (0: none).
    fn step_with(&self, x: f64) -> f64 {
        match self.step {
            _ if !x.is_finite() => 0.0,
            None => x.abs(),
            Some(step) if x == 0.0 => step,
            Some(step) => on_lattice(step, x).unwrap_or_else(|| common_step(step, x)),
        }
    }

    /// Reading `x` was judged good: the lattice is its and the earlier readings'.
    fn accept(&mut self, x: f64) {
        if self.step.is_some() || (x != 0.0 && x.is_finite()) {
            self.step = Some(self.step_with(x));
        }
    }

    fn add(&mut self, e: f64) {
        self.count += 1;
        if e == 0.0 {
            self.zeros += 1;
            return;
        }
        let bin = self.bin(e);
        self.bins[bin] += 1;
    }

    /// The bin of |e| = `e`: `⌊(log₂ e + 100)·4⌋` within the bins. From the float's exponent and
    /// mantissa m ∈ [1, 2) (the quarter octave: how many of 2^¼, 2^½, 2^¾ m exceeds) where m is
    /// more than 10⁻⁹ from every quarter's edge: there the exact quarter is at least 2.9·10⁻⁹
    /// (in 4·log₂ units) from a whole number, and the formula's rounding (log₂ to an ulp, the sum
    /// to half of one: below 2·10⁻¹³) cannot move its floor, so both give the same bin. Near an
    /// edge, and for a subnormal, infinite or NaN e, from the formula itself.
    fn bin(&self, e: f64) -> usize {
        let last = self.bins.len() - 1;
        let formula = || {
            ((e.log2() + OCTAVES) * PER_OCTAVE)
                .floor()
                .clamp(0.0, last as f64) as usize
        };
        // 2^¼, 2^½, 2^¾.
        const EDGES: [f64; 3] = [
            1.189_207_115_002_721,
            core::f64::consts::SQRT_2,
            1.681_792_830_507_429,
        ];
        const NEAR: f64 = 1e-9;
        let bits = e.to_bits();
        let exponent = ((bits >> 52) & 0x7ff) as i64;
        if bits >> 63 != 0 || exponent == 0 || exponent == 0x7ff {
            return formula();
        }
        let m = f64::from_bits((bits & ((1 << 52) - 1)) | (1023 << 52));
        if m - 1.0 < NEAR || 2.0 - m < NEAR || EDGES.iter().any(|&c| (m - c).abs() < NEAR) {
            return formula();
        }
        let quarter = EDGES.iter().filter(|&&c| m > c).count() as i64;
        let bin = (exponent - 1023 + OCTAVES as i64) * PER_OCTAVE as i64 + quarter;
        match usize::try_from(bin) {
            Ok(bin) if bin <= last => bin,
            _ => formula(),
        }
    }

    /// The q-quantile of |e| (a bin's upper edge).
    fn quantile(&self, q: f64) -> f64 {
        let want = (q * self.count as f64).ceil() as u64;
        if want <= self.zeros {
            return 0.0;
        }
        let mut seen = self.zeros;
        for (i, &n) in self.bins.iter().enumerate() {
            seen += n;
            if seen >= want {
                return ((i as f64 + 1.0) / PER_OCTAVE - OCTAVES).exp2();
            }
        }
        f64::INFINITY
    }

    /// σ̂ (see the module docs), taken again when [`RESCALE`] readings have come since.
    fn sigma(&mut self) -> f64 {
        if self.cached.1 == 0 || self.count >= self.cached.1 + RESCALE {
            let sigma = (self.quantile(0.5) / 0.674).max(self.quantile(0.9) / 1.645);
            self.cached = (sigma, self.count.max(1));
        }
        self.cached.0
    }
}

/// The greatest common step of `a` and `b`, by Euclid's algorithm in floating point: a
/// remainder below 10⁻⁹ of the larger is round-off (readings written as n·q with n up to 10⁶
/// are exact to 10⁻¹⁰ of themselves). 0 when they share no step above 10⁻⁶ of the larger
/// (not on one lattice), or either is 0 or not finite.
pub fn common_step(a: f64, b: f64) -> f64 {
    let (a, b) = (a.abs(), b.abs());
    if !(a.is_finite() && b.is_finite()) || a == 0.0 || b == 0.0 {
        return 0.0;
    }
    let (mut big, mut small) = (a.max(b), a.min(b));
    let tolerance = 1e-9 * big;
    let least = 1e-6 * big;
    if small < least {
        return 0.0;
    }
    loop {
        let rest = big % small;
        // A remainder of round-off, or just short of the step it is a whole multiple of.
        if rest <= tolerance || small - rest <= tolerance {
            return small;
        }
        if rest < least {
            return 0.0;
        }
        (big, small) = (small, rest);
    }
}

/// [`common_step`]`(step, x)` without Euclid's remainders where the answer is `step` itself:
/// when `|x| ≥ step ≥ 10⁻⁶·|x|` and `|x|` lies within half the round-off tolerance of a whole
/// multiple of `step`, measured as `||x| − n·step|` with n the nearest integer (itself within
/// a few ulps of |x| of the exact remainder, far below the other half), the remainder
/// `|x| mod step` is within the tolerance of 0 or of `step`, so Euclid's first step returns
/// `step`. `None` where that is not sure: then ask [`common_step`]. (A reading of
/// 4·10⁵ LSB costs `%` some twenty steps of long division; this, one.)
fn on_lattice(step: f64, x: f64) -> Option<f64> {
    let x = x.abs();
    if !(x.is_finite() && step > 0.0 && x >= step && step >= 1e-6 * x) {
        return None;
    }
    let n = (x / step).round();
    ((x - n * step).abs() <= 0.5e-9 * x).then_some(step)
}

/// A row in the screen's window.
#[derive(Clone, Copy, Debug)]
struct Entry {
    index: usize,
    line: u64,
    /// The row, its gyro increments as one sampling interval's after a gap ([`Entry::across`]).
    row: Row,
    released: bool,
    /// An increment record's row after a gap: the gap's length in sampling intervals, which
    /// its increments are multiplied by when it is released; 1 for every other row.
    across: f64,
}

impl Entry {
    /// The row as it is released: its gyro increments over the whole interval it ends.
    fn restored(&self, channels: usize) -> Row {
        let mut row = self.row;
        for g in row.gyro.iter_mut().take(channels) {
            *g *= self.across;
        }
        row
    }
}

/// The screen's rows in order: a vector read from `head` on (the rows before it have left), its
/// first `released` rows the ones already let through. Rows leave from the front by moving
/// `head`, and the vector is compacted only every [`COMPACT`] rows, so that a column of it is a
/// slice without the ring buffer's rotation at every look.
#[derive(Clone, Debug, Default)]
struct Window {
    rows: Vec<Entry>,
    head: usize,
    released: usize,
}

/// The most sensor columns a row has: three gyros and three accelerometers.
const COLUMNS: usize = 6;

/// Rows left before a window's vector is compacted.
const COMPACT: usize = 256;

impl Window {
    fn len(&self) -> usize {
        self.rows.len() - self.head
    }

    fn as_slice(&self) -> &[Entry] {
        &self.rows[self.head..]
    }

    fn push_back(&mut self, entry: Entry) {
        self.rows.push(entry);
    }

    fn pop_front(&mut self) {
        debug_assert!(
            self.released > 0,
            "only a released row leaves from the front"
        );
        self.head += 1;
        self.released -= 1;
        if self.head >= COMPACT {
            self.rows.drain(..self.head);
            self.head = 0;
        }
    }

    /// Takes the row at position p out (a waiting row: an outlier left out).
    fn remove(&mut self, p: usize) {
        debug_assert!(p >= self.released);
        self.rows.remove(self.head + p);
    }

    /// Lets the first waiting row, at position p, through.
    fn release(&mut self, p: usize) {
        debug_assert_eq!(p, self.released, "rows are released in order");
        self.rows[self.head + p].released = true;
        self.released += 1;
    }
}

impl core::ops::Index<usize> for Window {
    type Output = Entry;

    fn index(&self, p: usize) -> &Entry {
        &self.as_slice()[p]
    }
}

impl core::ops::IndexMut<usize> for Window {
    fn index_mut(&mut self, p: usize) -> &mut Entry {
        let head = self.head;
        &mut self.rows[head + p]
    }
}

/// The screen (see the module docs): rows in, the rows to solve out, in order.
#[derive(Clone, Debug)]
pub struct Screen {
    /// The sensor channels: gyros then accelerometers, `channels` of each.
    channels: usize,
    /// Whether an outlier row is repaired (its readings its neighbours' mean: increments)
    /// rather than left out (rates).
    repair: bool,
    /// The rows around the next to judge: up to two released ones, then those waiting.
    window: Window,
    /// The |e| of each sensor channel so far.
    scales: Vec<Scale>,
    warmed: bool,
    /// The first intervals and the lines they end at, until the sampling interval is known.
    first_intervals: Vec<(u64, f64)>,
    last_time: Option<f64>,
    /// The last encoder reading, and how many rows in a row have read it.
    run: Option<(f64, usize)>,
    /// The encoder's wraps, of the rows released.
    wraps: super::Wraps,
    /// The |a| of the encoder's readings (see the module docs), and the least nonzero one.
    encoder: Scale,
    encoder_count: Option<f64>,
    /// Each channel's accepted readings, for its stuck ones.
    good: [Accepted; COLUMNS],
    /// Whether stuck rows of an increment record were left out before the next row judged,
    /// and the gyro increments of theirs that were not stuck.
    after_stuck: bool,
    carry: [f64; 3],
    /// The first [`LISTED`] outliers: time, line, channel and z.
    listed: Vec<(f64, u64, usize, f64)>,
    /// The run of alike intervals off the sampling interval the intervals end in.
    retimed: Run,
    screened: Screened,
}

/// Outliers listed with their times, so that those in the rows solved can be told
/// ([`Screen::outliers_within`]); beyond them (a record refused for its outliers long before,
/// at 1% of its rows, unless it has 400 000 rows) every outlier counts.
pub const LISTED: usize = 4096;

/// A run of this many rows or more reading the same encoder angle is a platform at rest, not a
/// coarse count ([`Screened::repeats`]): 2.56 s at 100 Hz, where an 8-bit encoder turning at
/// 5 °/s repeats 28 rows.
pub const REST_ROWS: usize = 256;

impl Screen {
    /// Channel `index`'s sensor (gyros first, then accelerometers).
    fn sensor(&self, index: usize) -> Sensor {
        Sensor {
            index,
            channels: self.channels,
        }
    }

    /// A screen for rows of `channels` gyro–accelerometer channels, whose outlier rows are
    /// repaired (`repair`: increments) or left out (rates).
    pub fn new(channels: usize, repair: bool) -> Self {
        Self {
            channels,
            repair,
            window: Window::default(),
            scales: (0..2 * channels).map(|_| Scale::new()).collect(),
            warmed: false,
            first_intervals: Vec::new(),
            last_time: None,
            run: None,
            wraps: super::Wraps::default(),
            encoder: Scale::new(),
            encoder_count: None,
            good: [Accepted::default(); COLUMNS],
            after_stuck: false,
            carry: [0.0; 3],
            listed: Vec::new(),
            retimed: Run::default(),
            screened: Screened::default(),
        }
    }

    /// The outliers among the rows from time `from` to `to` (s), the rows a solution used: a
    /// reading left out or repaired elsewhere (a slow spin-up's first pulses, which a channel
    /// read as zeros to the bit before them cannot tell from a spike) did not reach the answer,
    /// and is not warned of. Every outlier, when more than [`LISTED`] were found.
    pub fn outliers_within(&self, from: f64, to: f64) -> Outliers {
        let all = self.screened.outliers;
        if all.count > self.listed.len() {
            return all;
        }
        self.listed
            .iter()
            .filter(|&&(time, ..)| (from..=to).contains(&time))
            .fold(
                Outliers {
                    repaired: self.repair,
                    ..Outliers::default()
                },
                |mut o, &(_, line, k, z)| {
                    o.count += 1;
                    if o.worst.is_none_or(|(_, _, w)| z > w) {
                        o.worst = Some((line, self.sensor(k), z));
                    }
                    o
                },
            )
    }

    /// The record's sampling interval as settled so far (s; 0 before [`WARM_UP`] rows).
    pub fn sampling_interval(&self) -> f64 {
        self.screened.interval
    }

    /// What the screen has seen so far.
    pub fn screened(&self) -> Screened {
        let gyro_step = self.scales[..self.channels]
            .iter()
            .map(|s| s.step.unwrap_or(0.0))
            .fold(0.0, f64::max);
        let accel_step = self.scales[self.channels].step.unwrap_or(0.0);
        let mut screened = Screened {
            gyro_step,
            accel: (self.screened.accel.0, accel_step),
            turn: self.wraps.turn(),
            travel: self.wraps.travel(),
            encoder_step: self.encoder_count.unwrap_or(0.0),
            ..self.screened
        };
        let run = self.retimed;
        let (_, intervals) = screened.timing;
        if run.intervals >= RESAMPLED_ROWS && 10 * run.intervals >= intervals {
            screened.resampled = Some(Resampled {
                line: run.line,
                interval: run.ratio * screened.interval,
            });
            screened.timing = (
                (screened.timing.0 - run.squares).max(0.0),
                intervals - run.intervals,
            );
            // Gaps all of the run's are its intervals, not lost rows (unless a counter lost
            // their pulses, which the gaps' warning names).
            let g = &mut screened.gaps;
            if g.count == run.gaps && g.held == 0 {
                *g = Gaps::default();
            }
        }
        screened
    }

    /// Takes row `index` (read from `line` of its file); calls `release` with each row judged
    /// good, in order.
    pub fn push<E>(
        &mut self,
        index: usize,
        line: u64,
        row: Row,
        release: &mut impl FnMut(usize, Row) -> Result<(), E>,
    ) -> Result<(), E> {
        let dt = self.last_time.map(|t| row.time - t);
        self.interval(line, row.time);
        let (row, across) = self.across_gap(row, dt);
        self.screened.rows += 1;
        self.count_repeats(Some(row.encoder));
        self.screened.accel.0 += row.accel[0];
        let g = row.gyro[0];
        self.screened.gyro_ends = Some(self.screened.gyro_ends.map_or((g, g), |(f, _)| (f, g)));
        let e = row.encoder;
        self.screened.encoder_range = Some(
            self.screened
                .encoder_range
                .map_or((e, e), |(lo, hi)| (lo.min(e), hi.max(e))),
        );
        self.window.push_back(Entry {
            index,
            line,
            row,
            released: false,
            across,
        });
        if !self.warmed {
            if self.window.len() < WARM_UP {
                return Ok(());
            }
            self.warmed = true;
            // The warm-up's readings set the scale, and their lattice, before any of them is
            // judged.
            for p in 0..self.window.len() - 2 {
                self.learn(p);
            }
            self.seed_lattices();
            while self.pending() + 2 < self.window.len() {
                self.judge(self.pending(), None, release)?;
            }
            return Ok(());
        }
        // The row two back now has both neighbours each side.
        let p = self.window.len() - 3;
        if p >= self.pending() {
            let learnt = self.learn(p);
            self.judge(p, Some(learnt), release)?;
        }
        Ok(())
    }

    /// The record has ended: judges and releases the rows still waiting.
    pub fn finish<E>(
        &mut self,
        release: &mut impl FnMut(usize, Row) -> Result<(), E>,
    ) -> Result<(), E> {
        self.count_repeats(None);
        let from = if self.warmed {
            self.window.len().saturating_sub(2)
        } else {
            0
        };
        for p in from.max(self.pending())..self.window.len() {
            self.learn(p);
        }
        while self.pending() < self.window.len() {
            self.judge(self.pending(), None, release)?;
        }
        Ok(())
    }

    /// Counts the rows of a run of one encoder reading that has ended ([`Screened::repeats`]):
    /// `reading` the next row's, None at the record's end.
    fn count_repeats(&mut self, reading: Option<f64>) {
        match (self.run, reading) {
            (Some((last, rows)), Some(now)) if last == now => self.run = Some((last, rows + 1)),
            (run, _) => {
                if let Some((_, rows)) = run.filter(|&(_, rows)| rows < REST_ROWS) {
                    self.screened.repeats += rows - 1;
                }
                self.run = reading.map(|r| (r, 1));
            }
        }
    }

    /// The position of the first row waiting (the rows before it are released).
    fn pending(&self) -> usize {
        self.window.released
    }

    /// Channel k's readings in the window.
    fn column(&self, k: usize) -> Column<'_> {
        Column {
            window: self.window.as_slice(),
            channels: self.channels,
            k,
        }
    }

    /// Adds the |e| of the row at position p to the scales (and its encoder's |a|); gives what
    /// [`Screen::judge`] takes too.
    fn learn(&mut self, p: usize) -> Learnt {
        let (window, channels) = (self.window.as_slice(), self.channels);
        let mut means = [0.0; COLUMNS];
        for (k, mean) in means.iter_mut().enumerate().take(2 * channels) {
            let (e, m) = Column {
                window,
                channels,
                k,
            }
            .deviation(p);
            self.scales[k].add(e.abs());
            *mean = m;
        }
        let turn = turn_off(window, p);
        if let Some((a, _)) = turn {
            let a = a.abs();
            self.encoder.add(a);
            if a > 0.0 && self.encoder_count.is_none_or(|q| a < q) {
                self.encoder_count = Some(a);
            }
        }
        Learnt { means, turn }
    }

    /// Whether a sensor reading of the row at position p is stuck (see the module docs); the
    /// channels' runs begun or ended.
    /// `turn` is the encoder's distance from the turn and its rate ([`turn_off`]).
    fn judge_stuck(&mut self, p: usize, turn: Option<(f64, f64)>) -> bool {
        let window = self.window.as_slice();
        // The platform turning on as it did: a stop (the end of a move) lets a gyro read 0.
        let turning = || {
            turn.is_some_and(|(a, rate)| {
                let step = rate * (window[p].row.time - window[p - 1].row.time);
                step != 0.0 && a.abs() < 0.5 * step.abs()
            })
        };
        let mut stuck = false;
        for k in 0..2 * self.channels {
            let column = Column {
                window,
                channels: self.channels,
                k,
            };
            let good = self.good[k];
            let (x, Some(last)) = (column.at(p), good.last) else {
                continue;
            };
            // The cheap tests first: more than half the channel's level (its mean |reading|)
            // from its last reading (a NaN is not), then repeated.
            let far = (x - last).abs();
            if far.is_nan() || far * good.count as f64 <= 0.5 * good.sum {
                continue;
            }
            let here = x.to_bits();
            let repeats = good.run == Some(here)
                || (p + 1 < window.len() && column.at(p + 1).to_bits() == here);
            if !repeats {
                continue;
            }
            let scale = &mut self.scales[k];
            // One step of a lattice it shares with the readings accepted is quantization (a
            // slow spin-up's gyro reading 1 pulse in a few rows among zeros).
            let bound = (SPIKE * scale.sigma()).max(STEPS * scale.step_with(x));
            if far > bound && turning() {
                if good.run != Some(here) {
                    let sensor = self.sensor(k);
                    let s = &mut self.screened.stuck;
                    s.runs += 1;
                    if s.first.is_none() {
                        s.first = Some((window[p].line, sensor, x));
                    }
                }
                self.good[k].run = Some(here);
                stuck = true;
            }
        }
        stuck
    }

    /// A stuck row at position p: left out, as a gap of one sample. (An increment record's
    /// next row, whose interval then starts at the row before the stuck ones, is taken as the
    /// row after a gap: [`Screen::across_stuck`]. Filled instead, the run would carry its
    /// fill's error into the angle: 200 rows of the navigation-grade gyro's increments filled
    /// with their recent mean put 9″ into the platform's turn, 0.6° into the heading.)
    #[cold]
    fn leave_stuck(&mut self, p: usize) {
        self.screened.stuck.rows += 1;
        if self.repair {
            // The gyro's increments of a row left out for another channel's reading are the
            // platform's turn: the next row takes them (as a counter that counted through).
            let entry = self.window[p];
            for (j, carry) in self.carry.iter_mut().enumerate().take(self.channels) {
                let g = entry.row.gyro[j];
                if self.good[j].run != Some(g.to_bits()) {
                    *carry += g * entry.across;
                }
            }
            self.after_stuck = true;
        }
        self.window.remove(p);
    }

    /// An increment record's row at position p after stuck rows left out: taken as the row
    /// after a gap of as many intervals ([`Screen::across_gap`]), its increments as one
    /// interval's, multiplied back when it is released.
    #[cold]
    fn across_stuck(&mut self, p: usize) {
        let interval = self.screened.interval;
        if p == 0 || interval <= 0.0 {
            return;
        }
        let before = self.window[p - 1].row;
        let entry = &mut self.window[p];
        let f = (entry.row.time - before.time) / interval;
        let carry = core::mem::take(&mut self.carry);
        if f > GAP_FACTOR {
            let mut row = entry.row;
            for (g, carry) in row.gyro.iter_mut().zip(carry) {
                *g = *g * entry.across + carry;
            }
            one_interval(&mut row, &before, f, self.channels);
            (entry.row, entry.across) = (row, f);
        }
    }

    /// Judges the encoder's reading at position p (a row to be released) against the
    /// platform's turn, and replaces it by the turn's if it is off it (see the module docs).
    /// `turn` is its distance from the turn and the turn's rate ([`turn_off`]); they are
    /// given back as they stand after the judgement (0 from the turn if it was replaced).
    fn judge_encoder(&mut self, p: usize, turn: Option<(f64, f64)>) -> Option<(f64, f64)> {
        let window = self.window.as_slice();
        let (a, rate) = turn?;
        let here = window[p].row;
        let sigma = self.encoder.sigma();
        let bound = (SPIKE * sigma)
            .max(STEPS * self.encoder_count.unwrap_or(0.0))
            .max(FLOOR * here.encoder.abs());
        // A NaN is not off (the core refuses it by name).
        if a.is_nan() || a.abs() <= bound {
            return turn;
        }
        let before = window[p - 1].row;
        let line = |q: usize| {
            let r = window[q].row;
            northfinder_core::angle::short(r.encoder - before.encoder)
                - rate * (r.time - before.time)
        };
        let resumes = (p + 1..window.len().min(p + 3)).any(|q| line(q).abs() <= bound);
        if !resumes {
            return turn;
        }
        self.window[p].row.encoder = before.encoder + rate * (here.time - before.time);
        let spikes = &mut self.screened.encoder;
        spikes.count += 1;
        let z = if sigma > 0.0 {
            a.abs() / sigma
        } else {
            f64::INFINITY
        };
        if spikes.worst.is_none_or(|(_, size, _)| a.abs() > size) {
            spikes.worst = Some((self.window[p].line, a.abs(), z));
        }
        Some((0.0, rate))
    }

    /// Each channel's lattice from the warm-up's readings, where they share a step (a spike
    /// off it leaves the channel's lattice to the readings accepted, as without the seed).
    fn seed_lattices(&mut self) {
        for k in 0..2 * self.channels {
            let column = self.column(k);
            let mut seed = Scale::new_lattice();
            for p in 0..self.window.len() {
                seed.accept(column.at(p));
            }
            if let Some(step) = seed.step.filter(|&q| q > 0.0) {
                self.scales[k].step = Some(step);
            }
        }
    }

    /// Judges the row at position p (the first waiting): an outlier leaves the window, a good
    /// row is released; then the window keeps at most two released rows.
    /// `learnt` is what [`Screen::learn`] gave of the row (None: taken here; the warm-up's
    /// rows are learnt before any is judged).
    fn judge<E>(
        &mut self,
        p: usize,
        learnt: Option<Learnt>,
        release: &mut impl FnMut(usize, Row) -> Result<(), E>,
    ) -> Result<(), E> {
        let turn = match learnt {
            Some(l) => l.turn,
            None => turn_off(self.window.as_slice(), p),
        };
        let turn = self.judge_encoder(p, turn);
        if self.judge_stuck(p, turn) {
            self.leave_stuck(p);
            return Ok(());
        }
        if core::mem::take(&mut self.after_stuck) {
            self.across_stuck(p);
        }
        let mut worst: Option<(usize, f64)> = None;
        let window = self.window.as_slice();
        for k in 0..2 * self.channels {
            let column = Column {
                window,
                channels: self.channels,
                k,
            };
            let mean = match learnt {
                Some(l) => l.means[k],
                None => column.deviation(p).1,
            };
            // A noise-free record's deviations are round-off and curvature: the scale is kept
            // above 10⁻⁷ of the readings themselves.
            let sigma = self.scales[k].sigma().max(FLOOR * mean.abs());
            // Within SPIKE·σ̂ of each of its four neighbours, a reading is within it of their
            // median (one of them): no outlier, whatever its lattice. The same verdict as
            // below, for four differences instead of a median and a lattice's step.
            if column.near_all(p, SPIKE * sigma) {
                continue;
            }
            let e = column.median_deviation(p).abs();
            let step = self.scales[k].step_with(column.at(p));
            let steps = if step > 0.0 && FINE * step <= mean.abs() {
                STEPS * step
            } else if step > 0.0 && self.scales[k].step == Some(step) {
                // On the channel's coarse lattice: one step from the neighbours' median is
                // quantization (a quiet gyro's pulse among zeros), never a spike.
                step * (1.0 + 1e-9)
            } else {
                0.0
            };
            if e > (SPIKE * sigma).max(steps) && e > 0.0 {
                let z = if sigma > 0.0 {
                    e / sigma
                } else {
                    f64::INFINITY
                };
                if worst.is_none_or(|(_, w)| z > w) {
                    worst = Some((k, z));
                }
            }
        }
        let entry = self.window[p];
        if let Some((k, z)) = worst {
            let sensor = self.sensor(k);
            let o = &mut self.screened.outliers;
            o.count += 1;
            o.repaired = self.repair;
            if o.worst.is_none_or(|(_, _, w)| z > w) {
                o.worst = Some((entry.line, sensor, z));
            }
            if self.listed.len() < LISTED {
                self.listed.push((entry.row.time, entry.line, k, z));
            }
            if !self.repair {
                self.window.remove(p);
                return Ok(());
            }
            // An increment cannot be left out (the next one's interval starts where it ends):
            // its readings become their neighbours' mean, which carries no information of its
            // own.
            for k in 0..2 * self.channels {
                let (_, mean) = self.column(k).deviation(p);
                let row = &mut self.window[p].row;
                if k < self.channels {
                    row.gyro[k] = mean;
                } else {
                    row.accel[k - self.channels] = mean;
                }
            }
        } else {
            for k in 0..2 * self.channels {
                let here = reading(&self.window[p].row, self.channels, k);
                self.scales[k].accept(here);
                self.good[k].accept(here);
            }
        }
        self.release_at(p, release)
    }

    /// Lets the row at position p (the first waiting) through, counting its encoder's wraps;
    /// then the window keeps at most two released rows.
    fn release_at<E>(
        &mut self,
        p: usize,
        release: &mut impl FnMut(usize, Row) -> Result<(), E>,
    ) -> Result<(), E> {
        let entry = self.window[p];
        self.wraps.push(entry.row.time, entry.row.encoder);
        self.window.release(p);
        while self.pending() > 2 {
            self.window.pop_front();
        }
        release(entry.index, entry.restored(self.channels))
    }

    /// An increment record's row after a gap of `dt` s, as the window holds it: each gyro
    /// increment as one sampling interval's, and the gap's length in intervals, `f = dt/Δt`,
    /// which its release multiplies them by (see the module docs). A pulse counter that counted
    /// through the gap holds `f` intervals' pulses, ≈ `f` times its predecessor's (then the
    /// window holds it over `f`, and it is released as it was: the midpoint's rate is the
    /// gap's mean); one whose pulses in the gap were lost holds one interval's (then it is
    /// released `f` times larger: the rate after the gap taken across it, as a rate record's
    /// samples are, counted in [`Gaps::held`]). Judged as it was, either would be a spike
    /// (repaired to its neighbours' mean, it then put its interval's rate `f` times too low:
    /// a 2-s gap moved the navigation-grade heading 7.7° and its σ to 509′).
    #[inline]
    fn across_gap(&mut self, row: Row, dt: Option<f64>) -> (Row, f64) {
        let interval = self.screened.interval;
        match dt {
            Some(dt) if self.repair && interval > 0.0 && dt > GAP_FACTOR * interval => {
                self.across(row, dt / interval)
            }
            _ => (row, 1.0),
        }
    }

    /// [`Screen::across_gap`]'s row after a gap of `f` intervals.
    #[cold]
    fn across(&mut self, mut row: Row, f: f64) -> (Row, f64) {
        let Some(before) = self.window.as_slice().last() else {
            return (row, 1.0);
        };
        if one_interval(&mut row, &before.row, f, self.channels) {
            self.screened.gaps.held += 1;
        }
        (row, f)
    }

    /// Counts the interval before the row of `line`.
    fn interval(&mut self, line: u64, time: f64) {
        let Some(last) = self.last_time.replace(time) else {
            return;
        };
        let dt = time - last;
        if self.screened.interval == 0.0 {
            self.first_intervals.push((line, dt));
            if self.first_intervals.len() < WARM_UP - 1 {
                return;
            }
            self.settle_interval();
            return;
        }
        self.gap(line, dt);
    }

    /// The sampling interval from the first intervals (their median), then their gaps.
    fn settle_interval(&mut self) {
        let mut sorted: Vec<f64> = self.first_intervals.iter().map(|&(_, dt)| dt).collect();
        sorted.sort_by(f64::total_cmp);
        self.screened.interval = sorted[sorted.len() / 2];
        for (line, dt) in std::mem::take(&mut self.first_intervals) {
            self.gap(line, dt);
        }
    }

    /// Counts an interval of `dt` before the row of `line` if it is a gap.
    fn gap(&mut self, line: u64, dt: f64) {
        let interval = self.screened.interval;
        // Against the nearest whole number of intervals (at least one): a gap of lost samples
        // is one. Below 1.5 that is 1, without a rounding call.
        let r = dt / interval;
        let whole = if r < 1.5 { 1.0 } else { r.round() };
        let square = (r - whole).powi(2);
        let t = &mut self.screened.timing;
        t.0 += square;
        t.1 += 1;
        let gap = dt > GAP_FACTOR * interval;
        let lost = dt - interval;
        if gap {
            let g = &mut self.screened.gaps;
            g.count += 1;
            g.total += lost;
            if g.longest.is_none_or(|(l, _)| lost > l) {
                g.longest = Some((lost, line));
            }
        }
        let run = &mut self.retimed;
        if (r - 1.0).abs() <= RESAMPLED_OFF {
            *run = Run::default();
            return;
        }
        if run.intervals == 0 || (r / run.ratio - 1.0).abs() > RESAMPLED_ALIKE {
            *run = Run {
                line,
                ratio: r,
                ..Run::default()
            };
        }
        run.intervals += 1;
        run.squares += square;
        run.gaps += usize::from(gap);
    }

    /// The record has ended before its sampling interval was settled: settle it on what there
    /// is.
    pub fn settle(&mut self) {
        if self.screened.interval == 0.0 && !self.first_intervals.is_empty() {
            self.settle_interval();
        }
    }
}

/// An increment record's row after `f` sampling intervals without a row (a gap, or stuck rows
/// left out), its gyro increments as one interval's: each divided by `f` where it is nearer `f`
/// times the row before's than that row's (a counter that counted through), else as it is
/// (one whose pulses there were lost: true is returned).
fn one_interval(row: &mut Row, before: &Row, f: f64, channels: usize) -> bool {
    let mut held = false;
    for (g, &previous) in row.gyro.iter_mut().zip(&before.gyro).take(channels) {
        if (*g - previous * f).abs() <= (*g - previous).abs() {
            *g /= f;
        } else {
            held = true;
        }
    }
    held
}

/// Channel k's reading of a row of `channels` channels: gyros first, then accelerometers.
fn reading(row: &Row, channels: usize, k: usize) -> f64 {
    if k < channels {
        row.gyro[k]
    } else {
        row.accel[k - channels]
    }
}

/// What [`Screen::learn`] takes of a row that [`Screen::judge`] takes too: each channel's mean
/// of the row's neighbours, and the encoder's distance from the turn with the turn's rate
/// ([`turn_off`]).
#[derive(Clone, Copy, Debug)]
struct Learnt {
    means: [f64; COLUMNS],
    turn: Option<(f64, f64)>,
}

/// A channel's accepted readings, as its stuck ones are judged and repaired by (see the module
/// docs).
#[derive(Clone, Copy, Debug, Default)]
struct Accepted {
    /// The last.
    last: Option<f64>,
    /// Σ|reading| and their count.
    sum: f64,
    count: u64,
    /// The bits of the value of the stuck run the channel is in (None: in none).
    run: Option<u64>,
}

impl Accepted {
    fn accept(&mut self, x: f64) {
        self.last = Some(x);
        self.sum += x.abs();
        self.count += 1;
        self.run = None;
    }
}

/// The encoder's reading at window position p against the turn of the two rows before it,
/// `a = (x_p − x_{p−1}) − ρ·(t_p − t_{p−1})`, and that turn's rate
/// `ρ = (x_{p−1} − x_{p−2})/(t_{p−1} − t_{p−2})` (rad/s), every difference the short way round;
/// None for the first two rows, or where an interval is not positive.
fn turn_off(window: &[Entry], p: usize) -> Option<(f64, f64)> {
    use northfinder_core::angle::short;
    if p < 2 || p >= window.len() {
        return None;
    }
    let [x0, x1, x2] = [p - 2, p - 1, p].map(|q| window[q].row);
    let (dt1, dt2) = (x1.time - x0.time, x2.time - x1.time);
    if !(dt1 > 0.0 && dt2 > 0.0) {
        return None;
    }
    let rate = short(x1.encoder - x0.encoder) / dt1;
    Some((short(x2.encoder - x1.encoder) - rate * dt2, rate))
}

/// One sensor channel's readings in the screen's window, by window position.
#[derive(Clone, Copy)]
struct Column<'a> {
    window: &'a [Entry],
    channels: usize,
    /// The channel: gyros first, then accelerometers.
    k: usize,
}

impl Column<'_> {
    /// The reading at window position p.
    fn at(&self, p: usize) -> f64 {
        reading(&self.window[p].row, self.channels, self.k)
    }

    /// e at window position p: the reading less the mean of its neighbours,
    /// `e_k = x_k − (x_{k−1} + x_{k+1})/2`, and that mean; e = 0 for the record's first and last
    /// rows. The readings' scale is learnt from these (every reading's curvature and noise).
    fn deviation(&self, p: usize) -> (f64, f64) {
        let here = self.at(p);
        if p == 0 || p + 1 >= self.window.len() {
            return (0.0, here);
        }
        let mean = 0.5 * (self.at(p - 1) + self.at(p + 1));
        (here - mean, mean)
    }

    /// The reading at window position p less the median of the five around it (0 for the
    /// record's first and last two rows): what a reading is judged by. A spike moves it by its
    /// whole size, its neighbours not at all; a smooth signal, a slow drift, even a corner (a
    /// spin-up's end) next to nothing.
    fn median_deviation(&self, p: usize) -> f64 {
        if p < 2 || p + 3 > self.window.len() {
            return 0.0;
        }
        let x: [f64; 5] = core::array::from_fn(|i| self.at(p - 2 + i));
        x[2] - median5(x)
    }

    /// Whether the reading at p is within `bound` of each of the four around it (true for the
    /// record's first and last two rows, whose median deviation is 0). Then
    /// |[`Column::median_deviation`]| ≤ `bound`, exactly: the median is one of the five, and
    /// its difference from the reading one of these (a NaN compares false: not near).
    fn near_all(&self, p: usize, bound: f64) -> bool {
        if p < 2 || p + 3 > self.window.len() {
            return true;
        }
        let here = self.at(p);
        [p - 2, p - 1, p + 1, p + 2]
            .iter()
            .all(|&q| (here - self.at(q)).abs() <= bound)
    }
}

/// The rows of an iterator of (row, its file line) that the screen lets through, in order; when
/// the iterator is exhausted, what the screen saw goes to `report`. Bounded memory: the screen's
/// window of [`WARM_UP`] rows at most.
pub struct Screening<'a, I> {
    rows: I,
    screen: Screen,
    ready: VecDeque<Row>,
    index: usize,
    finished: bool,
    report: &'a core::cell::Cell<Screened>,
}

impl<'a, I: Iterator<Item = (Row, u64)>> Screening<'a, I> {
    /// The screened rows of `rows`, for `channels` channels (repaired rather than left out when
    /// `repair`).
    pub fn new(
        rows: I,
        channels: usize,
        repair: bool,
        report: &'a core::cell::Cell<Screened>,
    ) -> Self {
        Self {
            rows,
            screen: Screen::new(channels, repair),
            ready: VecDeque::new(),
            index: 0,
            finished: false,
            report,
        }
    }
}

impl<I: Iterator<Item = (Row, u64)>> Iterator for Screening<'_, I> {
    type Item = Row;

    fn next(&mut self) -> Option<Row> {
        loop {
            if let Some(row) = self.ready.pop_front() {
                return Some(row);
            }
            if self.finished {
                return None;
            }
            let ready = &mut self.ready;
            let mut keep = |_: usize, r: Row| -> Result<(), core::convert::Infallible> {
                ready.push_back(r);
                Ok(())
            };
            match self.rows.next() {
                Some((row, line)) => {
                    let Ok(()) = self.screen.push(self.index, line, row, &mut keep);
                    self.index += 1;
                }
                None => {
                    self.screen.settle();
                    let Ok(()) = self.screen.finish(&mut keep);
                    self.finished = true;
                    self.report.set(self.screen.screened());
                }
            }
        }
    }
}

/// The median of five numbers by six comparisons (the pairs ordered, then the least of four
/// dropped twice): the same value as sorting them, for any order of the five.
fn median5([a, b, c, d, e]: [f64; 5]) -> f64 {
    let order = |x: f64, y: f64| if y < x { (y, x) } else { (x, y) };
    let ((a, b), (c, d)) = (order(a, b), order(c, d));
    // The least of a < b and c < d is below three others: not the median.
    let (b, c, d) = if c < a { (d, a, b) } else { (b, c, d) };
    let (a, b) = order(e, b);
    // Again, of a < b and c < d, the least is out; the median is the lesser of the two left.
    if c < a {
        d.min(a)
    } else {
        b.min(c)
    }
}

#[cfg(test)]
mod tests {

    /// The six-comparison median is the sorted middle, for every order of five values with
    /// ties, and for random ones.
    #[test]
    fn median_of_five_is_the_sorted_middle() {
        fn sorted(mut x: [f64; 5]) -> f64 {
            x.sort_by(f64::total_cmp);
            x[2]
        }
        // Every assignment of the values 0…4 (ties included) to five places: 5⁵ of them.
        for n in 0..3125 {
            let x: [f64; 5] = core::array::from_fn(|i| ((n / 5usize.pow(i as u32)) % 5) as f64);
            assert_eq!(super::median5(x), sorted(x), "{x:?}");
        }
        let mut state = 0x9e37_79b9_7f4a_7c15_u64;
        for _ in 0..10_000 {
            let x: [f64; 5] = core::array::from_fn(|_| {
                state ^= state << 13;
                state ^= state >> 7;
                state ^= state << 17;
                (state >> 11) as f64 / (1u64 << 53) as f64 - 0.5
            });
            assert_eq!(super::median5(x), sorted(x), "{x:?}");
        }
    }
    use super::*;

    /// A sensor is named as the record's columns are: the pair's gyro and accelerometer, a
    /// triad's by number from 1.
    #[test]
    fn a_sensor_is_named_by_its_column() {
        let name = |index, channels| Sensor { index, channels }.to_string();
        assert_eq!(name(0, 1), "the gyro");
        assert_eq!(name(1, 1), "the accelerometer");
        assert_eq!(name(1, 3), "gyro 2");
        assert_eq!(name(5, 3), "accelerometer 3");
    }

    /// The bin from the float's bits is the formula's, for values at and beside every quarter
    /// octave's edge (±1 and ±4 ulps, ±10⁻⁹), at powers of two, across the bins' range and past
    /// it, for subnormals, infinity and NaN, and for 10⁵ values spread over 400 octaves.
    #[test]
    fn a_bin_from_the_bits_is_the_formulas() {
        let scale = Scale::new();
        let last = scale.bins.len() - 1;
        let formula = |e: f64| {
            ((e.log2() + OCTAVES) * PER_OCTAVE)
                .floor()
                .clamp(0.0, last as f64) as usize
        };
        let mut values = vec![
            f64::MIN_POSITIVE,
            5e-324,
            1e-310,
            f64::MAX,
            f64::INFINITY,
            f64::NAN,
        ];
        for octave in -110..110 {
            for quarter in 0..4 {
                let edge = (f64::from(octave) + f64::from(quarter) / 4.0).exp2();
                values.push(edge);
                for ulps in [1u64, 4] {
                    values.push(f64::from_bits(edge.to_bits() + ulps));
                    values.push(f64::from_bits(edge.to_bits() - ulps));
                }
                values.push(edge * (1.0 + 1e-9));
                values.push(edge * (1.0 - 1e-9));
                values.push(edge * (1.0 + 1.1e-9));
                values.push(edge * (1.0 - 1.1e-9));
            }
        }
        let mut state = 0x2545_f491_4f6c_dd1d_u64;
        for _ in 0..100_000 {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            values.push(((state >> 11) as f64 / (1u64 << 53) as f64 * 400.0 - 200.0).exp2());
        }
        for e in values {
            assert_eq!(scale.bin(e), formula(e), "{e:e}");
        }
    }

    /// The judge's shortcut is exact: wherever a reading is within a bound of its four
    /// neighbours, its deviation from their median is within that bound too. Checked on every
    /// assignment of five values from a set with ties, a NaN, infinities and a 1e300 spike, at
    /// bounds below, at and above the differences; at the window's ends the shortcut holds and
    /// the median deviation is 0.
    #[test]
    fn near_all_neighbours_bounds_the_median_deviation() {
        let values = [0.0, 1.0, 1.0 + 1e-15, -2.5, 1e300, f64::INFINITY, f64::NAN];
        let n = values.len();
        let entry = |x: f64| Entry {
            index: 0,
            line: 2,
            row: Row::pair(0.0, 0.0, x, -x),
            released: false,
            across: 1.0,
        };
        for code in 0..n.pow(5) {
            let window: [Entry; 5] =
                core::array::from_fn(|i| entry(values[(code / n.pow(i as u32)) % n]));
            for k in 0..2 {
                let column = Column {
                    window: &window,
                    channels: 1,
                    k,
                };
                for bound in [0.0, 1e-15, 1.0, 3.5, 1e301, f64::INFINITY] {
                    if column.near_all(2, bound) {
                        let e = column.median_deviation(2).abs();
                        assert!(e <= bound, "{:?} channel {k}, bound {bound}: e {e}", code);
                    }
                }
                for p in [0, 1, 3, 4] {
                    assert!(column.near_all(p, 0.0));
                    assert_eq!(column.median_deviation(p), 0.0);
                }
            }
        }
    }

    /// 300 rows at rest, then a coarse count: 100 counts of exactly 28 rows each. The rest is
    /// not counted (a run of 300 ≥ [`REST_ROWS`]); each count's run repeats 27 times.
    #[test]
    fn repeats_count_a_coarse_count_not_a_rest() {
        let q = core::f64::consts::TAU / 256.0;
        let encoder = (0..300)
            .map(|_| -q)
            .chain((0..2800).map(|j| (j / 28) as f64 * q));
        let mut screen = Screen::new(1, false);
        let mut release = |_: usize, _: Row| Ok::<(), ()>(());
        for (k, e) in encoder.enumerate() {
            let row = Row::pair(k as f64 * 0.01, e, 0.05, 5.0);
            screen.push(k, k as u64 + 2, row, &mut release).unwrap();
        }
        screen.finish(&mut release).unwrap();
        let s = screen.screened();
        assert_eq!((s.rows, s.repeats), (3100, 100 * 27));
    }

    /// Euclid's algorithm by hand: 106 and 104 pulses share 2 pulses; 1e300 shares no step with
    /// 104″ above 10⁻⁶ of itself; unquantized readings share none; zero has none.
    #[test]
    fn common_step_by_hand() {
        let q = 2.0 / 206_264.806;
        assert!((common_step(53.0 * q, 52.0 * q) / q - 1.0).abs() < 1e-9);
        assert!((common_step(104.0 * q, 106.0 * q) / (2.0 * q) - 1.0).abs() < 1e-9);
        assert_eq!(common_step(1e300, 52.0 * q), 0.0);
        assert_eq!(common_step(0.000504, 0.000504 * (1.0 + 1e-5 * 0.37)), 0.0);
        assert_eq!(common_step(0.0, q), 0.0);
    }

    /// The shortcut gives Euclid's answer wherever it answers: readings on lattices of 1 µg,
    /// 1.6″ and 0.31″ steps (n up to 4·10⁵, exactly and off by round-off), off them by 10⁻⁹ to
    /// 10⁻³ of a step, and negative; and it does answer on the lattice.
    #[test]
    fn the_lattice_shortcut_is_euclids_answer() {
        let mut answered = 0;
        for step in [
            9.80665e-6,
            1.6 / 206_264.806,
            2.0 * std::f64::consts::PI / 4_194_304.0,
        ] {
            for n in (1..400_000u64).step_by(997) {
                for off in [0.0, 1e-15, -3e-13, 1e-9, 4e-7, 1e-3, 0.5] {
                    for sign in [1.0, -1.0] {
                        let x = sign * (n as f64 + off) * step;
                        if let Some(s) = on_lattice(step, x) {
                            answered += 1;
                            assert_eq!(s, common_step(step, x), "step {step}, x {x}");
                        }
                    }
                }
            }
        }
        assert!(answered > 3 * 401 * 2 * 2, "answered {answered}");
    }

    /// The rows' times from `times`, screened: what the screen saw.
    fn screened_times(times: &[f64]) -> Screened {
        let mut screen = Screen::new(1, false);
        let mut release = |_: usize, _: Row| Ok::<(), ()>(());
        for (k, &t) in times.iter().enumerate() {
            let row = Row::pair(t, t * 0.0873, 1e-4 * (k % 7) as f64, 5.86);
            screen.push(k, k as u64 + 2, row, &mut release).unwrap();
        }
        screen.settle();
        screen.finish(&mut release).unwrap();
        screen.screened()
    }

    /// A logger that goes from 100 Hz to 50 Hz at row 2000 of 4000 (line 2002): resampled from
    /// there, its intervals neither gaps nor timing scatter; the other way round too. One that
    /// loses one row in ten has gaps, and its intervals end in no run; a run too short (40 rows)
    /// or too small a share of the record (the last 300 of 4000) is gaps as before.
    #[test]
    fn a_change_of_the_sampling_interval_is_named_where_it_starts() {
        let rates = |n: usize, at: usize, first: f64, then: f64| -> Vec<f64> {
            let mut t = vec![0.0];
            for k in 1..n {
                let dt = if k < at { first } else { then };
                t.push(t[k - 1] + dt);
            }
            t
        };
        let s = screened_times(&rates(4000, 2000, 0.01, 0.02));
        let r = s.resampled.expect("resampled");
        assert_eq!(r.line, 2002);
        assert!((r.interval - 0.02).abs() < 1e-12, "{r:?}");
        assert_eq!(s.gaps, Gaps::default());
        assert!(s.timing_scatter().unwrap() < 1e-9, "{:?}", s.timing);
        let s = screened_times(&rates(4000, 2000, 0.02, 0.01));
        let r = s.resampled.expect("resampled");
        assert_eq!((r.line, s.gaps.count), (2002, 0));
        assert!((r.interval - 0.01).abs() < 1e-12, "{r:?}");
        assert!(s.timing_scatter().unwrap() < 1e-9, "{:?}", s.timing);
        // One row in ten lost: gaps, every one.
        let lossy: Vec<f64> = (0..4000)
            .filter(|k| k % 10 != 9)
            .map(|k| k as f64 * 0.01)
            .collect();
        let s = screened_times(&lossy);
        assert_eq!((s.resampled, s.gaps.count), (None, 399));
        // Too few, or too small a share of the record.
        for at in [3960, 3700] {
            let s = screened_times(&rates(4000, at, 0.01, 0.02));
            assert_eq!((s.resampled, s.gaps.count), (None, 4000 - at), "{at}");
        }
    }

    /// A quiet gyro's increments (a platform at rest, or the start of a slow spin-up): 0 pulses
    /// a sample but one row in 41 of 1 pulse of 1.6″, from the first row. Fewer than 10% of
    /// the deviations are then nonzero, σ̂ is zero, and every pulse was an outlier, "∞ × the
    /// readings' scatter" (83 rows of a 60-s navigation-grade spin-up); on the lattice one step
    /// from the median, none is. A 1e300 and a 20-pulse reading are each still the one
    /// outlier.
    #[test]
    fn a_quiet_gyros_pulses_are_not_outliers() {
        let q = 1.6 / 206_264.806;
        let outliers = |spike: Option<(usize, f64)>| {
            let mut screen = Screen::new(1, true);
            let mut release = |_: usize, _: Row| Ok::<(), ()>(());
            for k in 0..3000 {
                let mut g = if k % 41 == 3 { q } else { 0.0 };
                if let Some((_, value)) = spike.filter(|&(at, _)| at == k) {
                    g = value;
                }
                let row = Row::pair(k as f64 * 0.01, k as f64 * 1e-4, g, 5.86);
                screen.push(k, k as u64 + 2, row, &mut release).unwrap();
            }
            screen.finish(&mut release).unwrap();
            screen.screened().outliers
        };
        assert_eq!(outliers(None).count, 0, "{:?}", outliers(None));
        let o = outliers(Some((1500, 1e300)));
        assert_eq!((o.count, o.worst.map(|w| w.0)), (1, Some(1502)));
        let o = outliers(Some((1501, 20.0 * q)));
        assert_eq!((o.count, o.worst.map(|w| w.0)), (1, Some(1503)));
    }

    /// Increments of a 2″ pulse counter, 52 pulses a sample to the bit for 76 rows, then one
    /// row in 25 of 53 pulses (no noise): no outlier. The same with one 1e300, and with one
    /// reading tripled while the channel still reads one value: each is the one outlier.
    #[test]
    fn pulse_steps_are_not_outliers_spikes_are() {
        let q = 2.0 / 206_264.806;
        let gyro = |k: usize| if k > 76 && k % 25 == 3 { 53.0 } else { 52.0 } * q;
        let outliers = |spike: Option<(usize, f64)>| {
            let mut screen = Screen::new(1, true);
            let mut release = |_: usize, _: Row| Ok::<(), ()>(());
            for k in 0..3000 {
                let mut g = gyro(k);
                if let Some((at, value)) = spike.filter(|&(at, _)| at == k) {
                    g = if value == 0.0 { 3.0 * g } else { value };
                    let _ = at;
                }
                let row = Row::pair(k as f64 * 0.01, k as f64 * 8.7e-4, g, 5.86);
                screen.push(k, k as u64 + 2, row, &mut release).unwrap();
            }
            screen.finish(&mut release).unwrap();
            screen.screened().outliers
        };
        assert_eq!(outliers(None).count, 0);
        let mut screen = Screen::new(1, true);
        let mut release = |_: usize, _: Row| Ok::<(), ()>(());
        for k in 0..3000 {
            let row = Row::pair(k as f64 * 0.01, k as f64 * 8.7e-4, gyro(k), 5.86);
            screen.push(k, k as u64 + 2, row, &mut release).unwrap();
        }
        screen.finish(&mut release).unwrap();
        assert!((screen.screened().gyro_step / q - 1.0).abs() < 1e-9);
        let o = outliers(Some((1500, 1e300)));
        assert_eq!((o.count, o.worst.map(|w| w.0)), (1, Some(1502)));
        let o = outliers(Some((40, 0.0)));
        assert_eq!((o.count, o.worst.map(|w| w.0)), (1, Some(42)));
    }

    /// The rows released and the stuck readings, for 3000 rows at 100 Hz of a platform turning
    /// `turn(k)` rad, a gyro reading `gyro(k)` and an accelerometer `accel(k)` (an increment
    /// record's screen when `repair`).
    fn stuck_screen(
        turn: impl Fn(usize) -> f64,
        gyro: impl Fn(usize) -> f64,
        accel: impl Fn(usize) -> f64,
        repair: bool,
    ) -> (Vec<(usize, Row)>, Stuck) {
        let mut screen = Screen::new(1, repair);
        let mut out = Vec::new();
        let mut release = |k: usize, r: Row| {
            out.push((k, r));
            Ok::<(), ()>(())
        };
        for k in 0..3000 {
            let row = Row::pair(k as f64 * 0.01, turn(k), gyro(k), accel(k));
            screen.push(k, k as u64 + 2, row, &mut release).unwrap();
        }
        screen.finish(&mut release).unwrap();
        (out, screen.screened().stuck)
    }

    /// Hand-derived: a spinning gyro and a pendulous accelerometer, each with a noise of its
    /// own (a hash of the row), reading 0 or a logger's fill value for runs of 3, 20 and 200
    /// rows: each run is left out and counted, and in an increment record the row after it
    /// carries the run's pulses (counted through) or is taken across it (lost); nothing else
    /// is stuck: a quantized channel repeating its value, a signal crossing zero, a move's end
    /// (the platform stopping, its gyro then reading 0 pulses).
    #[test]
    fn a_stuck_sensor_is_left_out_and_nothing_else_is() {
        let noise = |k: usize| {
            let mut z = (k as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15);
            z = (z ^ (z >> 31)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
            (z >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        let turn = |k: usize| 8.7e-4 * k as f64;
        let gyro = |k: usize| (0.05 + 1e-5 * noise(k)) * 0.01;
        let accel = |k: usize| 5.86 + 1e-4 * noise(k + 7777);
        let runs = |k: usize| {
            (500..503).contains(&k) || (1000..1020).contains(&k) || (2000..2200).contains(&k)
        };
        for repair in [false, true] {
            for (fill, channel) in [(0.0, 0), (-9999.0, 1), (0.0, 1)] {
                let g = |k: usize| {
                    if channel == 0 && runs(k) {
                        fill
                    } else {
                        gyro(k)
                    }
                };
                let a = |k: usize| {
                    if channel == 1 && runs(k) {
                        fill
                    } else {
                        accel(k)
                    }
                };
                let (out, stuck) = stuck_screen(turn, g, a, repair);
                assert_eq!(
                    (stuck.rows, stuck.runs),
                    (223, 3),
                    "{fill} {channel} {repair}"
                );
                let sensor = Sensor {
                    index: channel,
                    channels: 1,
                };
                assert_eq!(stuck.first, Some((502, sensor, fill)));
                assert_eq!(out.len(), 3000 - 223);
                for (k, row) in out {
                    assert!(!runs(k), "row {k} released");
                    // The rows after the runs in an increment record: the run's pulses lost
                    // (the gyro read 0), taken at the rate after it; or counted (the
                    // accelerometer's dropout): its rows' increments and the row's own.
                    let start = [500, 1000, 2000];
                    let after = [503, 1020, 2200].iter().position(|&r| r == k);
                    let want = match (after, repair, channel) {
                        (Some(i), true, 0) => gyro(k) * (k - start[i] + 1) as f64,
                        (Some(i), true, _) => (start[i]..=k).map(gyro).sum(),
                        _ => gyro(k),
                    };
                    assert!((row.gyro[0] / want - 1.0).abs() < 1e-12, "row {k}: {row:?}");
                }
            }
            // None stuck: an increment gyro of whole pulses repeating 52 or 53 of them; a
            // sine crossing zero read by a 1-µg converter; a gyro reading 0 pulses once the
            // platform has stopped at row 1500.
            let q = 1e-5;
            let pulses = |k: usize| if k % 7 == 3 { 53.0 } else { 52.0 } * q;
            let crossing = |k: usize| 1e-5 * (0.17 * (k as f64 * 8.7e-4).sin() / 1e-5).round();
            let stops = |k: usize| 8.7e-4 * k.min(1500) as f64;
            let after_stop = |k: usize| if k <= 1500 { gyro(k) } else { 0.0 };
            for (what, stuck) in [
                ("pulses", stuck_screen(turn, pulses, accel, repair).1),
                ("crossing", stuck_screen(turn, gyro, crossing, repair).1),
                ("stop", stuck_screen(stops, after_stop, accel, repair).1),
            ] {
                assert_eq!(stuck.rows, 0, "{what}: {stuck:?}");
            }
        }
    }

    /// The encoder's released readings and its spikes, for rows `k` in `rows` at 100 Hz whose
    /// reading `angle(k)` is wrapped to [0, 2π) and counted by an encoder of `bits` (an
    /// increment record's screen when `repair`).
    fn encoder_screen(
        rows: impl Iterator<Item = usize>,
        angle: impl Fn(usize) -> f64,
        bits: u32,
        repair: bool,
    ) -> (Vec<(usize, f64)>, EncoderSpikes) {
        let q = core::f64::consts::TAU / f64::from(1u32 << bits);
        let mut screen = Screen::new(1, repair);
        let mut out = Vec::new();
        let mut release = |k: usize, r: Row| {
            out.push((k, r.encoder));
            Ok::<(), ()>(())
        };
        for k in rows {
            let read = q * (angle(k).rem_euclid(core::f64::consts::TAU) / q).floor();
            let row = Row::pair(k as f64 * 0.01, read, 0.05, 5.86);
            screen.push(k, k as u64 + 2, row, &mut release).unwrap();
        }
        screen.finish(&mut release).unwrap();
        (out, screen.screened().encoder)
    }

    /// Hand-derived: a platform turning at ±5 °/s read by a 22-bit encoder; a reading replaced
    /// is put back on the turn within two counts, and only a reading (or two) off the turn and
    /// back on it is one: a gap, a change of rate, a coarse count changing or flickering at
    /// rest, a column of degrees wrapping at 360 are not.
    #[test]
    fn an_encoders_glitch_is_put_back_on_the_turn_and_nothing_else_is() {
        let q = core::f64::consts::TAU / 4_194_304.0;
        for (sign, repair) in [(1.0, true), (-1.0, false)] {
            let turn = |k: usize| sign * 5f64.to_radians() * k as f64 * 0.01 + 0.3;
            let (clean, none) = encoder_screen(0..3000, turn, 22, repair);
            assert_eq!((none.count, clean.len()), (0, 3000));
            let glitch = |k: usize| match k {
                1500 | 2000 | 2001 => 0.0,
                2500 => turn(k) + 1e-3,
                _ => turn(k),
            };
            let (out, spikes) = encoder_screen(0..3000, glitch, 22, repair);
            assert_eq!(spikes.count, 4, "{spikes:?}");
            // The worst is one of the zeros (lines 1502, 2002, 2003), over a radian off.
            let (line, size, _) = spikes.worst.unwrap();
            assert!(
                [1502, 2002, 2003].contains(&line) && size > 1.0,
                "{spikes:?}"
            );
            for (k, read) in out {
                let off = northfinder_core::angle::short(read - turn(k));
                assert!(off.abs() <= 2.0 * q, "row {k}: {off:e} rad off");
            }
            // A gap of three seconds; the spin doubling in a row; a slower spin read by a
            // 13-bit encoder (1.14 counts a row); at rest, a 16-bit count flickering up one
            // count for a row every 50 rows.
            let gap = encoder_screen((0..1000).chain(1300..3000), turn, 22, repair).1;
            let faster = |k: usize| turn(k) + if k > 1500 { turn(k) - turn(1500) } else { 0.0 };
            let change = encoder_screen(0..3000, faster, 22, repair).1;
            let coarse = encoder_screen(0..3000, turn, 13, repair).1;
            let c = core::f64::consts::TAU / 65_536.0;
            let flicker = |k: usize| 0.3 + if k % 50 == 7 { 1.5 * c } else { 0.5 * c };
            let rest = encoder_screen(0..3000, flicker, 16, repair).1;
            for (what, s) in [
                ("gap", gap),
                ("rate", change),
                ("13-bit", coarse),
                ("rest", rest),
            ] {
                assert_eq!(s.count, 0, "{what}: {s:?}");
            }
        }
        // Degrees wrapping at 360 (read with no count): the fall at each wrap stays in.
        let mut screen = Screen::new(1, true);
        let mut release = |_: usize, _: Row| Ok::<(), ()>(());
        for k in 0..20_000 {
            let degrees = (0.05 * k as f64).rem_euclid(360.0);
            let row = Row::pair(k as f64 * 0.01, degrees, 0.05, 5.86);
            screen.push(k, k as u64 + 2, row, &mut release).unwrap();
        }
        screen.finish(&mut release).unwrap();
        assert_eq!(screen.screened().encoder.count, 0);
    }
}
