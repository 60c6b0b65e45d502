"""How far any linear estimator can reject a narrowband random sway: the heading σ of the
navigation-grade gyro (ARW 0.002 °/√h) under the moving-vehicle table's case (c) — pitch 2″ rms
at 0.47 Hz and roll 2″ rms at 0.73 Hz, each the angle of a second-order resonance of damping
ζ = 0.1 driven by white noise (`bench/moving.sh`) — with the record's covariance known exactly:

- `white`: the rectangular window on the ARW alone (the still base's bound);
- `rect`, `taper`: the rectangular window and the finder's taper (`window::RAMP` = 0.1 of a
  revolution at each end, `w(u) = u − sin(2πu)/(2π)`), each a weighted least-squares fit of
  D + I·cos α + Q·sin α;
- `GLS`: generalised least squares with the true covariance, the best any linear estimator of
  the gyro can do (its Cramér–Rao bound, the noise being Gaussian);
- `joint`: GLS of the gyro and the accelerometer together (accelerometer noise 5 µg/√Hz): the
  accelerometer reads the tilt about the horizontal axis across its sensing azimuth, the gyro
  the rate about the axis along it, so it tells the gyro almost nothing.

Each sample is the gyro's increment over its interval (the angle's autocovariance R gives
`(2R(τ) − R(τ+Δt) − R(τ−Δt))/Δt²`, the tilt rate's, without aliasing: 5, 10 and 20 Hz agree to
0.1%), projected on the turning axis by sin β (β the magic skew), the heading error
`δI/(Ω cos φ sin β)` at 45°. The sway's angle has a flat spectrum below its resonance
(`8ζσ²/ω0` at 0 Hz): a slow tilt drift over the record turns the platform at the rotation
frequency exactly as the Earth does, and no window tells it apart. NumPy, a few seconds:

    python3 bench/sway_bound.py            # 1, 2, 4, 8 revolutions

Measured 2026-12-21 (σ in arcmin; "× white" each over the `white` column):

| rev | white | rect | taper | GLS | joint | GLS × white |
|---|---|---|---|---|---|---|
| 1 | 7.92 | 20.14 | 10.19 | 9.69 | 9.67 | 1.224 |
| 2 | 5.60 | 11.05 | 6.74 | 6.60 | 6.59 | 1.179 |
| 4 | 3.96 | 6.39 | 4.64 | 4.60 | 4.59 | 1.161 |
| 8 | 2.80 | 3.92 | 3.25 | 3.23 | 3.22 | 1.154 |

So the taper is within 2–5% of the best linear estimator at every length, and the sway adds, to
the still base's σ (`bench/moving.sh`: 8.82′, 6.05′, 4.11′, 2.81′, with pulses and bias
instability), what GLS adds to `white`: 1.18, 1.15, 1.15, 1.15 × the still base's σ at 1, 2, 4, 8
revolutions, the least any estimator of this gyro can leave. (`bench/moving.sh` measures 1.34,
1.36, 1.34, 1.32 with the simulator's Gaussian sway, the window chosen per record; with the
taper forced in every trial, `WINDOW=tapered`, 1.19, 1.18, 1.13, 1.15 × the tapered still σ.)
"""
import sys

import numpy as np

FS = 5.0
ARW = 0.002 * np.pi / 180 / 60          # rad/√s
VRW = 5e-6 * 9.80665                     # m/s²/√Hz, one-sided
G = 9.80665
SB = np.sqrt(2 / 3)                      # sin β, the magic skew
SIGNAL = 7.292115e-5 * np.cos(np.pi / 4)  # Ω cos φ at 45°, rad/s
ROT = 72.0                               # s a revolution (5 °/s)
SWAY = [(0.47, 0.1, 2 / 206264.806, "pitch"), (0.73, 0.1, 2 / 206264.806, "roll")]
RAMP = 0.1


def autocovariance(f0, zeta, rms):
    """R(τ) of the resonance's angle, from its PSD by an inverse FFT on a fine grid."""
    m, over = 2**20, 8
    f = np.arange(m // 2 + 1) * (FS * over / m)
    p = 1 / ((f0**2 - f**2) ** 2 + (2 * zeta * f0 * f) ** 2)
    p *= rms**2 / np.trapezoid(p, f)
    r = np.fft.irfft(p, m) * (FS * over) / 2
    lags = np.arange(m // 2) / (FS * over)
    return lambda tau: np.interp(np.abs(tau), lags, r[: m // 2])


def taper(d):
    u = np.clip(d / (RAMP * 2 * np.pi), 0, None)
    return np.where(u >= 1, 1, u - np.sin(2 * np.pi * u) / (2 * np.pi))


def bound(duration):
    n = int(duration * FS)
    dt = 1 / FS
    t = (np.arange(n) + 0.5) * dt
    alpha = 2 * np.pi * t / ROT
    start = t - dt / 2
    gyro = np.eye(n) * ARW**2 * FS
    accel = np.eye(n) * VRW**2 * FS / 2
    cross = np.zeros((n, n))
    for f0, zeta, rms, axis in SWAY:
        r = autocovariance(f0, zeta, rms)
        lag = start[:, None] - start[None, :]
        rate = (2 * r(lag) - r(lag + dt) - r(lag - dt)) / dt**2
        # The gyro reads the rate about the horizontal axis along its azimuth α, the
        # accelerometer the tilt about the one across it (roll about x, pitch about y).
        cg = SB * (np.cos(alpha) if axis == "roll" else np.sin(alpha))
        ca = G * SB * (np.sin(alpha) if axis == "roll" else -np.cos(alpha))
        gyro += rate * np.outer(cg, cg)
        accel += r(t[:, None] - t[None, :]) * np.outer(ca, ca)
        lag = start[:, None] - t[None, :]
        cross += (r(lag + dt) - r(lag)) / dt * np.outer(cg, ca)
    x = np.stack([np.ones(n), np.cos(alpha), np.sin(alpha)], 1)

    def arcmin(v):
        return np.sqrt((v[1, 1] + v[2, 2]) / 2) / (SB * SIGNAL) * 180 / np.pi * 60

    def weighted(w):
        h = np.linalg.solve((x * w[:, None]).T @ x, (x * w[:, None]).T)
        return arcmin(h @ gyro @ h.T)

    total = 2 * np.pi * duration / ROT
    white = arcmin(np.linalg.inv(x.T @ x) * ARW**2 * FS)
    gls = arcmin(np.linalg.inv(x.T @ np.linalg.solve(gyro, x)))
    both = np.block([[gyro, cross], [cross.T, accel]])
    z = np.zeros_like(x)
    xx = np.block([[x, z], [z, x]])
    joint = arcmin(np.linalg.inv(xx.T @ np.linalg.solve(both, xx)))
    return white, weighted(np.ones(n)), weighted(taper(np.minimum(alpha, total - alpha))), gls, joint


if __name__ == "__main__":
    revolutions = [int(a) for a in sys.argv[1:]] or [1, 2, 4, 8]
    print("| rev | white | rect | taper | GLS | joint | GLS × white |")
    print("|---|---|---|---|---|---|---|")
    for m in revolutions:
        white, rect, tap, gls, joint = bound(m * ROT)
        print(f"| {m} | {white:.2f} | {rect:.2f} | {tap:.2f} | {gls:.2f} | {joint:.2f} | {gls / white:.3f} |")
