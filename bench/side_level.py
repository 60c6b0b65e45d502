"""Why the σ overstates a narrowband sway: the sway's part of each coefficient of the gyro's fits,
exactly, from the sway's covariance (NumPy; the model and the covariance of `sway_bound.py`, case
(c) of `bench/moving.sh`: pitch 2″ rms at 0.47 Hz and roll 2″ rms at 0.73 Hz, ζ = 0.1, one
revolution of 72 s).

Each fit is a weighted least-squares fit of the gyro (weights: the rectangular window, or the
finder's taper); a coefficient's sway variance is printed over what white noise of unit
variance a sample would give it: its "white-equivalent" sway variance, ×10⁻¹² (rad/s)², the
unit in which the navigation-grade gyro's ARW is 1.68 at this script's 5 Hz. Three fits:

- `heading`: D + I·cos α + Q·sin α, as the finder's lock-ins and tapered fit solve the heading;
- `side`: the side fit of `northfinder_core::beside`, which sets the σ: D, I, Q, the trend τ and
  the harmonics 2…7, whose twelve coefficients' white-equivalent power is the level;
- `side without τ`: the same without the trend.

    python3 bench/side_level.py

Measured 2026-12-21 (the taper's rows):

| fit | I | Q | harmonics 2, 3, 4, 5, 6, 7 |
|---|---|---|---|
| heading | 1.09 | 0.58 | — |
| side | 6.38 | 22.80 | 14.2, 13.8, 13.5, 13.6, 15.6, 17.5 |
| side without τ | 6.38 | 0.62 | 4.3, 5.5, 7.2, 9.4, 12.9, 16.3 |

So the level the side fit measures (≈ 14.7) is 17 times what the heading's own fit takes of the
sway (0.84 on average over I and Q), where on white noise both are 1: the σ of a swaying record
is overstated by ≈ √(1 + 17·s)/√(1 + s), s the sway's share of the heading's variance. Two
causes: the harmonics' sway rises with k (without τ, about as `2k² + 2`: the tilt's rate, which
reaches harmonic k from (k ± 1) times the rotation frequency, rises as f² below the resonance),
and the trend, which every harmonic's sine leans on over one revolution, spreads the sway's slow
part flat over all of them (the debug build's per-harmonic powers on simulated records are flat
too: 3.2, 3.0, 2.9, 2.5, 3.4, 4.2 ·10⁻¹⁰ of sway at k = 2…7). Fitting the harmonics with I and Q
also makes I and Q themselves six times as sensitive (6.38 against 1.09), which is why the
finder's tapered heading fit holds none of them but where lines stand out.

The second table is the level `northfinder_core::spread` measures from two revolutions on: each
revolution's own fit D + I·cos α + Q·sin α in the window (the taper at both ends of the
revolution, or none), and the white-equivalent sway variance of how the revolutions' (I, Q)
spread about their weighted mean, `E[Σ (x_m − x̄)ᵀ·W_m·(x_m − x̄)]` under the sway over its value
under unit white noise (2(M − 1)), beside the heading's own (the whole record's fit in the same
window). Measured 2026-12-22:

| revolutions | window | heading I, Q | spread |
|---|---|---|---|
| 2 | taper | 0.75, 0.55 | 0.83 |
| 4 | taper | 0.63, 0.54 | 0.83 |
| 8 | taper | 0.58, 0.54 | 0.83 |
| 2 | rectangular | 9.26, 0.54 | 13.62 |
| 4 | rectangular | 4.90, 0.54 | 11.44 |
| 8 | rectangular | 2.72, 0.54 | 10.35 |

So in the taper the spread holds 1.3–1.5 times the heading's sway where the harmonics hold 17
times it; in the rectangular window, whose whole-record heading takes the tilt's change over the
record into I, the per-revolution windows' own leak makes it 2–6 times (conservative).
"""
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
import sway_bound as sb  # noqa: E402


def sway_covariance(n, dt, alpha, start):
    """The gyro's sway part: each term's rate about the axis along the gyro's azimuth."""
    cov = np.zeros((n, n))
    for f0, zeta, rms, axis in sb.SWAY:
        r = sb.autocovariance(f0, zeta, rms)
        lag = start[:, None] - start[None, :]
        rate = (2 * r(lag) - r(lag + dt) - r(lag - dt)) / dt**2
        c = sb.SB * (np.cos(alpha) if axis == "roll" else np.sin(alpha))
        cov += rate * np.outer(c, c)
    return cov


def white_equivalent(x, w, cov):
    """Each coefficient's variance under `cov` over its variance under unit white noise."""
    h = np.linalg.solve((x * w[:, None]).T @ x, (x * w[:, None]).T)
    return np.diag(h @ cov @ h.T) / np.diag(h @ h.T)


def main(duration=72.0):
    n = int(duration * sb.FS)
    dt = 1 / sb.FS
    t = (np.arange(n) + 0.5) * dt
    alpha = 2 * np.pi * t / sb.ROT
    cov = sway_covariance(n, dt, alpha, t - dt / 2) / 1e-12
    total = 2 * np.pi * duration / sb.ROT
    model = [np.ones(n), np.cos(alpha), np.sin(alpha)]
    harmonics = [f(k * alpha) for k in range(2, 8) for f in (np.cos, np.sin)]
    fits = {
        "heading": model,
        "side": model + [t - t.mean()] + harmonics,
        "side without τ": model + harmonics,
    }
    windows = {
        "rectangular": np.ones(n),
        "taper": sb.taper(np.minimum(alpha, total - alpha)),
    }
    print("| window | fit | I | Q | harmonics 2…7 |")
    print("|---|---|---|---|---|")
    for wname, w in windows.items():
        for fname, cols in fits.items():
            eq = white_equivalent(np.stack(cols, 1), w, cov)
            pairs = (eq[-12::2] + eq[-11::2]) / 2 if len(cols) > 4 else []
            text = ", ".join(f"{p:.1f}" for p in pairs) or "—"
            print(f"| {wname} | {fname} | {eq[1]:.2f} | {eq[2]:.2f} | {text} |")


def spread_level(revolutions, tapered):
    """The heading's white-equivalent sway on I and Q over `revolutions` whole revolutions, and
    the revolutions' spread's (the module docstring's second table)."""
    n = int(sb.ROT * revolutions * sb.FS)
    dt = 1 / sb.FS
    t = (np.arange(n) + 0.5) * dt
    alpha = 2 * np.pi * t / sb.ROT
    total = 2 * np.pi * revolutions
    cov = sway_covariance(n, dt, alpha, t - dt / 2) / 1e-12
    whole = sb.taper(np.minimum(alpha, total - alpha)) if tapered else np.ones(n)
    x = np.stack([np.ones(n), np.cos(alpha), np.sin(alpha)], 1)
    heading = white_equivalent(x, whole, cov)
    estimators, weights = [], []
    for m in range(revolutions):
        own = (alpha >= 2 * np.pi * m) & (alpha < 2 * np.pi * (m + 1))
        a = alpha[own] - 2 * np.pi * m
        w = sb.taper(np.minimum(a, 2 * np.pi - a)) if tapered else np.ones(own.sum())
        xm = x[own]
        h = np.zeros((2, n))
        h[:, own] = np.linalg.solve((xm * w[:, None]).T @ xm, (xm * w[:, None]).T)[1:3]
        estimators.append(h)
        weights.append(np.linalg.inv(h @ h.T))
    total_weight = sum(weights)
    pooled = sum(w @ h for w, h in zip(weights, estimators))

    def expected(c):
        own = sum(np.trace(w @ h @ c @ h.T) for w, h in zip(weights, estimators))
        return own - np.trace(np.linalg.solve(total_weight, pooled @ c @ pooled.T))

    return heading[1], heading[2], expected(cov) / expected(np.eye(n))


if __name__ == "__main__":
    main(*(float(a) for a in sys.argv[1:]))
    print()
    print("| revolutions | window | heading I, Q | spread |")
    print("|---|---|---|---|")
    for tapered in (True, False):
        for m in (2, 4, 8):
            i, q, level = spread_level(m, tapered)
            name = "taper" if tapered else "rectangular"
            print(f"| {m} | {name} | {i:.2f}, {q:.2f} | {level:.2f} |")
