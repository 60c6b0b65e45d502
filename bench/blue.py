"""Why the σ's noise level is the harmonics' average, not their trend extrapolated to the rotation
frequency: what each estimator of the level at harmonic 1 gives, from the powers at harmonics 2…K.

Each harmonic m's white-equivalent power q_m (its two coefficients' (c² + s²)/2 over their white
variance) is an exponential draw (χ²₂/2) of mean S(m), the noise's spectrum there; the heading
needs S(1). Three estimators of it:

- flat: the mean of q_2 … q_K (what `northfinder_core::beside` does, with K = 7: 12 degrees of
  freedom), right where the spectrum is flat near the rotation frequency;
- ols: a + b·m² fitted to q_m by least squares, at m = 1;
- mle: the same line fitted by maximum likelihood (exponential q_m, identity link; iteratively
  reweighted, a, b ≥ 0).

The spectra, relative to the white noise's level:

- white: S = 1;
- pulses: S = 1 + 0.0064·m², the blue rise of a 1.6″ RLG pulse counter's pattern on the
  navigation-grade instrument (its harmonics 2…15 measured on 8 noise-bare records of 576 s:
  +0.31 of the white level at m = 7);
- sway: S = 1 + 0.0715·(2m² + 2), the gyro's share of 2″ of narrowband pitch sway at 0.47 Hz
  (ζ = 0.1) on the same instrument: a tilt's rate, whose low-frequency spectrum rises as f², seen
  at harmonic m from the base's (m − 1)·ω and (m + 1)·ω.

Printed for each: the mean estimate over S(1), the estimate's degrees of freedom
(2·mean²/variance), the mean σ̂ over the true σ with the 12-dof coverage factor 1.1157
(`beside::COVERAGE`), and the fraction of normal errors within ±2σ̂. Pure Python, fixed seed,
a minute and a half:

    python3 bench/blue.py

Measured 2026-12-21 (its output; 40 000 draws each, the fractions ±0.1–0.15%):

| spectrum | K | estimator | mean/S(1) | dof | mean σ̂/σ | within 2σ̂ |
|---|---|---|---|---|---|---|
| white | 7 | flat | 1.00 | 11.9 | 1.09 | 95.4% |
| white | 7 | ols | 1.01 | 4.3 | 1.05 | 89.9% |
| white | 7 | mle | 0.78 | 5.4 | 0.93 | 87.5% |
| white | 15 | flat | 1.00 | 27.9 | 1.11 | 96.7% |
| white | 15 | ols | 1.00 | 10.9 | 1.09 | 94.8% |
| white | 15 | mle | 0.86 | 14.8 | 1.02 | 93.7% |
| pulses | 7 | flat | 1.14 | 11.9 | 1.17 | 96.5% |
| pulses | 7 | ols | 1.02 | 3.9 | 1.05 | 89.0% |
| pulses | 7 | mle | 0.81 | 4.7 | 0.94 | 87.0% |
| pulses | 15 | flat | 1.56 | 25.8 | 1.38 | 99.0% |
| pulses | 15 | ols | 1.01 | 7.1 | 1.08 | 92.6% |
| pulses | 15 | mle | 0.97 | 8.3 | 1.06 | 93.1% |
| sway | 7 | flat | 3.47 | 9.7 | 2.03 | 99.8% |
| sway | 7 | ols | 1.43 | 2.3 | 1.18 | 88.5% |
| sway | 7 | mle | 1.20 | 2.3 | 1.10 | 88.6% |
| sway | 15 | flat | 10.75 | 18.1 | 3.61 | 100.0% |
| sway | 15 | ols | 2.20 | 2.5 | 1.50 | 95.9% |
| sway | 15 | mle | 1.24 | 2.2 | 1.14 | 91.8% |

So: extrapolating the rise down to the rotation frequency leaves 2–5 degrees of freedom with
the harmonics 2…7 (the side fit's), whose σ̂ is too often small (87–90% within 2σ̂), whatever the
fit; fifteen harmonics help where the rise is gentle (pulses: 93%) but not where it dominates
(sway: 2 degrees of freedom still), and cost the side fit twice the terms. The flat average keeps
12, and errs on the safe side where the noise rises with frequency (pulses 1.17×, a swaying
base's gyro 2×; the heading's σ on the navigation-grade instrument, where the resonance's own
leakage through the window adds to the error and to the level alike, is 1.11–1.23× on a still
base and 1.5× under that sway, with 95–98.5% within 2σ: `bash bench/moving.sh`, cases still
and c).
"""
import math
import random

COVERAGE = 1.115674
DRAWS = 40_000


def estimates(q, ms):
    """flat, ols and mle estimates of S(1) from the powers q at harmonics ms."""
    n = len(ms)
    x = [m * m for m in ms]
    flat = sum(q) / n
    xm = sum(x) / n
    sxx = sum((xi - xm) ** 2 for xi in x)
    b = sum((xi - xm) * qi for xi, qi in zip(x, q)) / sxx
    ols = max(flat - b * xm + b, 0.05 * flat)
    a, b = flat, 0.0
    for _ in range(20):
        w = [1.0 / max(a + b * xi, 1e-3 * flat) ** 2 for xi in x]
        sw = sum(w)
        swx = sum(wi * xi for wi, xi in zip(w, x))
        swxx = sum(wi * xi * xi for wi, xi in zip(w, x))
        swy = sum(wi * qi for wi, qi in zip(w, q))
        swxy = sum(wi * xi * qi for wi, xi, qi in zip(w, x, q))
        det = sw * swxx - swx * swx
        a, b = (swxx * swy - swx * swxy) / det, (sw * swxy - swx * swy) / det
        if b < 0.0:
            a, b = flat, 0.0
        a = max(a, 0.02 * flat)
    return flat, ols, a + b


def main():
    rng = random.Random(1)
    spectra = {
        "white": lambda m: 1.0,
        "pulses": lambda m: 1.0 + 0.0064 * m * m,
        "sway": lambda m: 1.0 + 0.0715 * (2 * m * m + 2),
    }
    print("| spectrum | K | estimator | mean/S(1) | dof | mean σ̂/σ | within 2σ̂ |")
    print("|---|---|---|---|---|---|---|")
    for name, spectrum in spectra.items():
        for top in (7, 15):
            ms = list(range(2, top + 1))
            s1 = spectrum(1)
            ratios = ([], [], [])
            for _ in range(DRAWS):
                q = [spectrum(m) * rng.expovariate(1.0) for m in ms]
                for r, e in zip(ratios, estimates(q, ms)):
                    r.append(e / s1)
            for label, r in zip(("flat", "ols", "mle"), ratios):
                mean = sum(r) / len(r)
                var = sum((v - mean) ** 2 for v in r) / (len(r) - 1)
                sigma = sum(COVERAGE * math.sqrt(v) for v in r) / len(r)
                inside = sum(abs(rng.gauss(0.0, 1.0)) < 2 * COVERAGE * math.sqrt(v) for v in r)
                print(f"| {name} | {top} | {label} | {mean:.2f} | {2 * mean * mean / var:.1f} | "
                      f"{sigma:.2f} | {100 * inside / len(r):.1f}% |")


if __name__ == "__main__":
    main()
