//! Summary statistics of a set of errors, shared by the Monte Carlo, the sweeps and the reports.

use serde::Serialize;

/// Mean, standard deviation (with n − 1), root mean square, largest magnitude and the 95th
/// percentile of the magnitudes.
///
/// Serialized as `{mean, std, rms, max_abs}` (the `montecarlo --json` objects); `p95_abs` is left
/// out of that form, and written by name where an output has it (`sweep`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct Stats {
    /// Arithmetic mean: for errors, the bias.
    pub mean: f64,
    /// Sample standard deviation, √(Σ(x − mean)²/(n − 1)); 0 for a single value.
    pub std: f64,
    /// Root mean square √(Σx²/n).
    pub rms: f64,
    /// max |x|.
    pub max_abs: f64,
    /// The 95th percentile of |x| ([`quantile`], linear interpolation).
    #[serde(skip)]
    pub p95_abs: f64,
}

impl Stats {
    /// The statistics of `values`, summed in order (so the result does not depend on how they
    /// were computed). `None` when there are no values.
    pub fn of(values: impl IntoIterator<Item = f64> + Clone) -> Option<Self> {
        let (mut n, mut sum, mut sum_sq, mut max_abs) = (0usize, 0.0, 0.0, 0.0f64);
        for x in values.clone() {
            n += 1;
            sum += x;
            sum_sq += x * x;
            max_abs = max_abs.max(x.abs());
        }
        if n == 0 {
            return None;
        }
        let mean = sum / n as f64;
        let dev: f64 = values
            .clone()
            .into_iter()
            .map(|x| (x - mean) * (x - mean))
            .sum();
        Some(Self {
            mean,
            std: if n > 1 {
                (dev / (n - 1) as f64).sqrt()
            } else {
                0.0
            },
            rms: (sum_sq / n as f64).sqrt(),
            max_abs,
            p95_abs: quantile(values.into_iter().map(f64::abs), 0.95)?,
        })
    }

    /// The same statistics in another unit: every figure divided by `unit`.
    pub fn in_unit(&self, unit: f64) -> Self {
        Self {
            mean: self.mean / unit,
            std: self.std / unit,
            rms: self.rms / unit,
            max_abs: self.max_abs / unit,
            p95_abs: self.p95_abs / unit,
        }
    }
}

/// The `p`-quantile (0 ≤ p ≤ 1) of `values`, interpolated linearly between order statistics
/// (Hyndman and Fan's type 7, numpy's and R's default): with the n values sorted `x₀ ≤ … ≤ xₙ₋₁`
/// and `h = (n − 1)·p`, `x_⌊h⌋ + (h − ⌊h⌋)·(x_⌊h⌋₊₁ − x_⌊h⌋)`. `None` when there are no values
/// or `p` is outside [0, 1]; values are ordered by `f64::total_cmp`.
pub fn quantile(values: impl IntoIterator<Item = f64>, p: f64) -> Option<f64> {
    let mut sorted: Vec<f64> = values.into_iter().collect();
    if sorted.is_empty() || !(0.0..=1.0).contains(&p) {
        return None;
    }
    sorted.sort_by(f64::total_cmp);
    let h = (sorted.len() - 1) as f64 * p;
    let lo = h.floor() as usize;
    let hi = (lo + 1).min(sorted.len() - 1);
    Some(sorted[lo] + (h - lo as f64) * (sorted[hi] - sorted[lo]))
}

#[cfg(test)]
mod tests {
    use super::{quantile, Stats};

    #[test]
    fn quantile_interpolates_between_order_statistics() {
        let v = [3.0, 1.0, 4.0, 2.0, 5.0];
        assert_eq!(quantile(v, 0.0), Some(1.0));
        assert_eq!(quantile(v, 1.0), Some(5.0));
        assert_eq!(quantile(v, 0.5), Some(3.0));
        // h = 4·0.95 = 3.8: 4 + 0.8·(5 − 4).
        assert!((quantile(v, 0.95).unwrap() - 4.8).abs() < 1e-12);
        assert_eq!(quantile([7.0], 0.95), Some(7.0));
        assert_eq!(quantile([], 0.5), None);
        assert_eq!(quantile(v, 1.5), None);
    }

    #[test]
    fn stats_of_errors() {
        let v = [-3.0, 1.0, -4.0, 2.0, 5.0];
        let s = Stats::of(v).unwrap();
        assert_eq!(s.mean, 0.2);
        assert_eq!(s.max_abs, 5.0);
        assert_eq!(s.p95_abs, quantile(v.map(f64::abs), 0.95).unwrap());
        assert!((s.rms - 11f64.sqrt()).abs() < 1e-12);
        assert!((s.std - (54.8f64 / 4.0).sqrt()).abs() < 1e-12);
        let half = s.in_unit(2.0);
        assert_eq!((half.mean, half.p95_abs), (0.1, s.p95_abs / 2.0));
        assert_eq!(Stats::of([7.0]).unwrap().std, 0.0);
        assert_eq!(Stats::of([]), None);
        // The serialized form is the Monte Carlo JSON's: no p95.
        let json = serde_json::to_value(s).unwrap();
        let mut keys: Vec<&String> = json.as_object().unwrap().keys().collect();
        keys.sort();
        assert_eq!(keys, ["max_abs", "mean", "rms", "std"]);
    }
}
