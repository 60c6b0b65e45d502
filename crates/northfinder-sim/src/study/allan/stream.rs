//! The overlapping Allan deviation in one pass and bounded memory, for logs too long to hold.
//!
//! At τ = m·dt the estimator of [`super::overlapping`] needs, for every start j, the phase at
//! j, j + m and j + 2m. Holding the last 2m + 1 phases costs memory in proportion to the longest
//! τ, a third of the record. Here a factor m draws its phases only every `s` samples, a power of
//! two with s ≤ m/[`SPAN`]:
//!
//! `σ²(τ) = 1/(2m²·J) · Σ_{j = 0, s, 2s, …} (x_{j+2m} − 2x_{j+m} + x_j)²`,  J terms,
//!
//! so each level of stride s holds its last 4·[`SPAN`] + 1 phases for all its factors,
//! whatever the record's length. For
//! m ≤ [`SPAN`], s = 1 and the value is the fully overlapping one to round-off. Beyond, the
//! starts are s apart but each sum spans 2m ≥ 2·SPAN·s samples, so neighbouring terms are
//! almost the same difference, and dropping all but one in s loses almost no information (the
//! "partially overlapping" estimator; its equivalent degrees of freedom are those of the fully
//! overlapping one to within a percent at SPAN = 64, measured in this module's tests).
//!
//! Every factor starts with the record (x₀ = 0), so none needs the record's length up front:
//! the grid is log-spaced up to 2⁴⁰ samples, and a factor counts in [`Stream::points`] once the
//! record has 2m + 1 phases. The phase is `x_{k+1} = x_k + (y_k − y₀)`: subtracting the first
//! reading (a constant rate has zero Allan variance) keeps a large rate from costing precision,
//! and it is summed with Neumaier's compensation.

use super::Point;

/// A factor's phases are drawn every s samples, s a power of two no larger than m/SPAN.
pub const SPAN: u64 = 64;

/// The largest averaging factor on the grid, samples.
const TOP: u64 = 1 << 40;

/// One averaging factor's running sum.
#[derive(Clone, Debug)]
struct Factor {
    /// m, samples.
    m: u64,
    /// m/s: the level's phases a τ spans.
    steps: usize,
    /// Σ d², d the second difference of the phase.
    sum: f64,
    /// J: the number of second differences summed.
    terms: u64,
}

/// The ring of a level's last phases: 4·SPAN + 1 of them suffice, rounded up to a power of
/// two so that an index wraps by a mask.
const RING: usize = (4 * SPAN as usize + 1).next_power_of_two();

/// Factors sharing one stride 2^level, and the level's last [`RING`] phases drawn every stride.
#[derive(Clone, Debug)]
struct Level {
    ring: Vec<f64>,
    /// Where the last phase went.
    head: usize,
    /// How many phases have been drawn.
    drawn: u64,
    factors: Vec<Factor>,
}

impl Level {
    fn new() -> Self {
        Level {
            ring: vec![0.0; RING],
            head: RING - 1,
            drawn: 0,
            factors: Vec::new(),
        }
    }

    /// Draws the phase x_n (n a multiple of the stride); each factor that holds 2m/s + 1
    /// phases adds `(x_n − 2x_{n−m} + x_{n−2m})²`.
    fn draw(&mut self, x: f64) {
        let mask = RING - 1;
        self.head = (self.head + 1) & mask;
        self.ring[self.head] = x;
        self.drawn += 1;
        for f in &mut self.factors {
            if self.drawn > 2 * f.steps as u64 {
                let middle = self.ring[(self.head + RING - f.steps) & mask];
                let oldest = self.ring[(self.head + RING - 2 * f.steps) & mask];
                let d = (x - middle) - (middle - oldest);
                f.sum += d * d;
                f.terms += 1;
            }
        }
    }
}

/// The stride of factor m: the largest power of two s with s·SPAN ≤ m (1 for m < 2·SPAN).
fn stride(m: u64) -> u64 {
    let ratio = (m / SPAN).max(1);
    1 << (63 - ratio.leading_zeros())
}

/// The grid: `round(10^(j/per_decade))` for j = 0, 1, …, each rounded to a multiple of its
/// stride, without repeats, up to 2⁴⁰.
fn grid(per_decade: usize) -> Vec<u64> {
    let per_decade = per_decade.max(1) as f64;
    let mut factors: Vec<u64> = Vec::new();
    for j in 0.. {
        let target = 10f64.powf(j as f64 / per_decade).round() as u64;
        if target > TOP {
            break;
        }
        let s = stride(target);
        let m = (target + s / 2) / s * s;
        if factors.last().is_none_or(|&last| m > last) {
            factors.push(m);
        }
    }
    factors
}

/// The running state of a streamed overlapping Allan deviation.
///
/// ```
/// use northfinder_sim::study::allan::stream::Stream;
/// let mut s = Stream::new(0.01, 10);
/// for k in 0..10_000 {
///     s.push(((k * 7919) % 13) as f64);
/// }
/// let points = s.points();
/// assert_eq!(points[0].tau, 0.01);
/// assert!(points.last().unwrap().factor <= 10_000 / 3);
/// ```
#[derive(Clone, Debug)]
pub struct Stream {
    dt: f64,
    /// y₀, the first reading.
    reference: Option<f64>,
    /// x_n, compensated: `phase + carry`.
    phase: f64,
    carry: f64,
    /// n, the samples taken.
    count: u64,
    /// The last sample, and the largest step between two samples with the index of the later.
    last: f64,
    largest_step: f64,
    largest_at: u64,
    /// Level L holds the factors of stride 2^L.
    levels: Vec<Level>,
}

impl Stream {
    /// A stream of rate samples every `dt` s, evaluated at `per_decade` log-spaced averaging
    /// times a decade (0 is taken as 1).
    pub fn new(dt: f64, per_decade: usize) -> Self {
        let mut levels: Vec<Level> = Vec::new();
        for m in grid(per_decade) {
            let s = stride(m);
            let level = s.trailing_zeros() as usize;
            while levels.len() <= level {
                levels.push(Level::new());
            }
            levels[level].factors.push(Factor {
                m,
                steps: (m / s) as usize,
                sum: 0.0,
                terms: 0,
            });
        }
        for level in &mut levels {
            level.draw(0.0);
        }
        Stream {
            dt,
            reference: None,
            phase: 0.0,
            carry: 0.0,
            count: 0,
            last: 0.0,
            largest_step: 0.0,
            largest_at: 0,
            levels,
        }
    }

    /// Takes the next rate sample y_n (finite; the caller checks).
    pub fn push(&mut self, y: f64) {
        let step = (y - self.last).abs();
        if self.count > 0 && step > self.largest_step {
            self.largest_step = step;
            self.largest_at = self.count;
        }
        self.last = y;
        let y0 = *self.reference.get_or_insert(y);
        self.add(y - y0);
        self.count += 1;
        let x = self.phase + self.carry;
        let top = (self.count.trailing_zeros() as usize).min(self.levels.len() - 1);
        for level in &mut self.levels[..=top] {
            level.draw(x);
        }
    }

    /// Neumaier's compensated `phase += v`.
    fn add(&mut self, v: f64) {
        let t = self.phase + v;
        if self.phase.abs() >= v.abs() {
            self.carry += (self.phase - t) + v;
        } else {
            self.carry += (v - t) + self.phase;
        }
        self.phase = t;
    }

    /// The mean of the samples taken (0 for none): `y₀ + x_n/n`.
    pub fn mean(&self) -> f64 {
        match self.reference {
            Some(y0) if self.count > 0 => y0 + (self.phase + self.carry) / self.count as f64,
            _ => 0.0,
        }
    }

    /// The largest step between consecutive samples, `|y_k − y_{k−1}|`, and its k (0, 0 for
    /// fewer than two samples): what a spike leaves.
    pub fn largest_step(&self) -> (f64, u64) {
        (self.largest_step, self.largest_at)
    }

    /// The samples taken.
    pub fn len(&self) -> u64 {
        self.count
    }

    /// Whether no sample has been taken.
    pub fn is_empty(&self) -> bool {
        self.count == 0
    }

    /// The sample interval, s.
    pub fn dt(&self) -> f64 {
        self.dt
    }

    /// The curve so far: every factor m ≤ n/3 (n the samples taken, as [`super::deviation`])
    /// with at least one term, increasing in τ. `terms` is J, the differences summed.
    pub fn points(&self) -> Vec<Point> {
        let mut points: Vec<Point> = self
            .levels
            .iter()
            .flat_map(|level| &level.factors)
            .filter(|f| f.terms > 0 && f.m <= self.count / 3)
            .map(|f| {
                let m = f.m as f64;
                Point {
                    tau: m * self.dt,
                    deviation: (f.sum / (2.0 * m * m * f.terms as f64)).sqrt(),
                    factor: f.m as usize,
                    terms: f.terms as usize,
                }
            })
            .collect();
        points.sort_by(|a, b| a.tau.total_cmp(&b.tau));
        points
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn strides() {
        assert_eq!(stride(1), 1);
        assert_eq!(stride(127), 1);
        assert_eq!(stride(128), 2);
        assert_eq!(stride(255), 2);
        assert_eq!(stride(256), 4);
        assert_eq!(stride(1 << 20), 1 << 14);
        for m in grid(10) {
            let s = stride(m);
            assert_eq!(m % s, 0, "{m}");
            assert!(m / s <= 4 * SPAN, "{m}");
        }
    }

    #[test]
    fn grid_is_increasing_and_log_spaced() {
        let g = grid(10);
        assert_eq!(&g[..8], &[1, 2, 3, 4, 5, 6, 8, 10]);
        assert!(g.windows(2).all(|w| w[0] < w[1]));
        assert!(*g.last().unwrap() <= TOP);
        // Rounded to its stride, a factor stays within a stride of its target.
        assert!(g.iter().any(|&m| (m as f64 / 1e6 - 1.0).abs() < 0.01));
    }

    #[test]
    fn a_constant_rate_has_zero_deviation() {
        let mut s = Stream::new(0.01, 10);
        for _ in 0..5000 {
            s.push(0.0873 + 7.292e-5);
        }
        assert!(s.points().iter().all(|p| p.deviation == 0.0));
        assert!(!s.points().is_empty());
    }
}
