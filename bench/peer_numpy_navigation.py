#!/usr/bin/env python3
"""The navigation-grade scenario's Monte Carlo as a user would write it in NumPy: the peer that
`northfinder montecarlo --scenario scenarios/navigation-grade.toml --method sine` is measured
against (issue 16).

    python3 -m venv /tmp/venv && /tmp/venv/bin/pip install numpy scipy
    /tmp/venv/bin/python bench/peer_numpy_navigation.py --trials 200
    time target/release/northfinder montecarlo --scenario scenarios/navigation-grade.toml \\
        --trials 200 --method sine --json

The same physics as `scenarios/navigation-grade.toml` (written here from DESIGN.md and
scenarios/README.md, not from the Rust code): 45° N, 100 m; azimuth 135°, pitch 0.8°, roll -1.2°
plus five tones of base sway (random phases); 5 °/s for 144 s at 100 Hz with 1 µs sampling
jitter; the platform's rate ripple (1e-6 at 1× and 2× the rotation frequency, and random ripple
of 1e-5 up to 10 Hz as 16 tones of random frequency and phase); a 22-bit encoder with 1" of
eccentricity and 0.1" of noise; a ring laser gyro at skew 54.7356° (3" of skew and 2" of tilt
error) with 0.002 °/√h of angle random walk, 0.005 °/h of drift and 0.003 °/h of bias
instability, 5 ppm (±0.5 ppm) of scale factor, a lock-in of 0.07 °/s, counting 1.6" pulses from a
random start; a pendulous accelerometer with 5 µg/√Hz, 50 µg of bias and 7 µg of bias
instability, 50 ppm of scale factor, 1 µg steps, its proof mass 30 mm off the axis.

Vectorised the NumPy way: a batch of trials at once, each quantity an array of trials × samples;
the gyro's angle increments by the four-point Gauss-Lobatto rule (as the Rust tool), the bias instability
as a sum of first-order Gauss-Markov processes (scipy.signal.lfilter along the samples) whose
variances are fitted to a flat Allan deviation (the recipe of the Rust tool's documentation:
two components a decade from 0.1 s to 3162 s, weights by non-negative least squares of the
Allan variance over 1-1000 s). Solved with the sine lock-in over the two whole revolutions: the
mean removed, each sensor's in-phase and quadrature parts against the encoder's angle, pitch and
roll from the accelerometer, the heading from the gyro. It prints the azimuth error statistics
(arcmin) and the wall time; its σ should match the Rust tool's within sampling error.
"""

import argparse
import math
import time

import numpy as np
from scipy.optimize import nnls
from scipy.signal import lfilter

# The peers share their constants and normal gravity (the script's folder is on sys.path).
from peer_numpy import DEG, DEG_H, EARTH_RATE, UG, normal_gravity

ARCSEC = DEG / 3600.0


def gm_avar(tc, tau):
    """Allan variance of a unit-variance Gauss-Markov rate of correlation time tc."""
    u = tau / tc
    return 2 / u * (1 - (3 - 4 * np.exp(-u) + np.exp(-2 * u)) / (2 * u))


def bias_instability(floor):
    """(σ_i, τ_i) of the Gauss-Markov sum whose Allan deviation is `floor` over 1-1000 s."""
    times = 0.1 * (3162.2776601683795 / 0.1) ** (np.arange(10) / 9)
    grid = 10 ** np.linspace(0, 3, 61)
    a = gm_avar(times[None, :], grid[:, None])
    w, _ = nnls(a, np.ones(len(grid)))
    return floor * np.sqrt(w), times


def installed(skew, skew_error, tilt):
    """Skew and azimuth offset of an axis turned `tilt` out of its plane (DESIGN.md §2)."""
    b = skew + skew_error
    st, ct = math.sin(tilt), math.cos(tilt)
    return (math.atan2(math.hypot(ct * math.sin(b), st), ct * math.cos(b)),
            math.atan2(st, ct * math.sin(b)))


def attitude_matrix(az, pitch, roll):
    """C_n^b = R_y(roll) R_x(pitch) R_z(-az) element by element, each an array."""
    cy, sy = np.cos(-az), np.sin(-az)
    cp, sp = np.cos(pitch), np.sin(pitch)
    cr, sr = np.cos(roll), np.sin(roll)
    return np.array([
        [cr * cy - sr * sp * sy, cr * sy + sr * sp * cy, -sr * cp],
        [-cp * sy, cp * cy, sp],
        [sr * cy + cr * sp * sy, sr * sy - cr * sp * cy, cr * cp],
    ])


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--trials", type=int, default=200)
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--batch", type=int, default=10)
    p.add_argument("--still", action="store_true",
                   help="no base motion (the Rust tool's --set 'base.motion=[]')")
    args = p.parse_args()

    lat, h = 45 * DEG, 100.0
    az0, pitch0, roll0 = 135 * DEG, 0.8 * DEG, -1.2 * DEG
    fs, n = 100.0, 14400
    dt = 1 / fs
    w = 5 * DEG
    g = normal_gravity(lat, h)
    beta = 54.7356 * DEG
    g_skew, g_off = installed(beta, 3 * ARCSEC, 2 * ARCSEC)
    a_skew, a_off = installed(beta, 3 * ARCSEC, 2 * ARCSEC)
    sway = [("pitch", 2.0, 0.47), ("roll", 2.0, 0.73), ("yaw", 1.0, 0.29),
            ("pitch", 0.2, 24.3), ("roll", 0.2, 31.7)]
    if args.still:
        sway = []
    gyro_noise = 0.002 * DEG / 60 * math.sqrt(fs)
    accel_noise = 5 * UG * math.sqrt(fs)
    g_bi = bias_instability(0.003 * DEG_H)
    a_bi = bias_instability(7 * UG)
    pulse, lsb, count = 1.6 * ARCSEC, 1 * UG, 2 * math.pi / 2**22
    ecc, ecc_phase, enc_noise = 1 * ARCSEC, 40 * DEG, 0.1 * ARCSEC
    lock_in = 0.07 * DEG
    earth_n = np.array([0.0, EARTH_RATE * math.cos(lat), EARTH_RATE * math.sin(lat)])

    rng = np.random.default_rng(args.seed)
    t = np.arange(n) * dt
    errors = []
    start = time.perf_counter()
    done = 0
    while done < args.trials:
        b = min(args.batch, args.trials - done)
        jitter = 1e-6 * rng.standard_normal((b, n))
        # The gyro's intervals (τ_{k-1}, τ_k] and their inner Lobatto nodes, (1 ∓ 1/√5)/2.
        edges = np.concatenate([(t[0] - dt + jitter[:, :1]), t + jitter], axis=1)
        frac = np.array([0.0, (1 - 5**-0.5) / 2, (1 + 5**-0.5) / 2])
        nodes = (edges[:, :-1, None] + frac * np.diff(edges, axis=1)[:, :, None]).reshape(b, -1)
        nodes = np.concatenate([nodes, edges[:, -1:]], axis=1)  # b × (3n + 1)

        # The platform: nominal spin and ripple tones (harmonic, then 16 random).
        ra = np.concatenate([np.full((b, 2), 1e-6),
                             np.full((b, 16), 1e-5 * math.sqrt(2 / 16))], axis=1)
        rn = np.concatenate([np.tile([w, 2 * w], (b, 1)),
                             2 * math.pi * 10 * (1 - rng.random((b, 16)))], axis=1)
        rp = np.concatenate([np.tile([30 * DEG, 75 * DEG], (b, 1)),
                             2 * math.pi * rng.random((b, 16))], axis=1)
        ph = rn[:, None, :] * nodes[:, :, None] + rp[:, None, :]
        alpha = w * nodes + w * (ra[:, None, :] * (np.cos(rp)[:, None, :] - np.cos(ph))
                                 / rn[:, None, :]).sum(axis=2)
        rate = w + w * (ra[:, None, :] * np.sin(ph)).sum(axis=2)
        del ph

        # The base: Euler angles with sway, their rates, the attitude and body rate.
        angle = {"yaw": np.full_like(nodes, az0), "pitch": np.full_like(nodes, pitch0),
                 "roll": np.full_like(nodes, roll0)}
        dot = {k: np.zeros_like(nodes) for k in angle}
        for axis, amp, f in sway:
            phase = 2 * math.pi * rng.random((b, 1))
            x = 2 * math.pi * f * nodes + phase
            angle[axis] = angle[axis] + amp * ARCSEC * np.sin(x)
            dot[axis] = dot[axis] + amp * ARCSEC * 2 * math.pi * f * np.cos(x)
        c = attitude_matrix(angle["yaw"], angle["pitch"], angle["roll"])
        cr, sr = np.cos(angle["roll"]), np.sin(angle["roll"])
        cp, sp = np.cos(angle["pitch"]), np.sin(angle["pitch"])
        # ω_nb^b = [0, γ̇, 0] + R_y(γ)[θ̇, 0, 0] + R_y(γ) R_x(θ) [0, 0, -Ȧ]
        body = np.array([cr * dot["pitch"] + sr * cp * dot["yaw"],
                         dot["roll"] - sp * dot["yaw"],
                         sr * dot["pitch"] - cr * cp * dot["yaw"]])
        rate_b = np.einsum("ij...,j->i...", c, earth_n) + body
        force_b = c[:, 2] * g

        # The gyro's drift: constant plus the bias instability, held over each interval.
        def gm_sum(sigmas, taus):
            total = np.zeros((b, n))
            for s, tc in zip(sigmas, taus):
                phi = math.exp(-dt / tc)
                drive = s * math.sqrt(1 - phi * phi) * rng.standard_normal((b, n))
                drive[:, 0] = s * rng.standard_normal(b)
                total += lfilter([1.0], [1.0, -phi], drive, axis=1)
            return total

        drift = 0.005 * DEG_H + gm_sum(*g_bi)
        bias = 50 * UG + gm_sum(*a_bi)

        # The gyro: u_g(α)·(W + ω_nb + α̇ e_z), scale factor, lock-in, then Lobatto increments.
        ga = alpha + g_off
        omega = (-np.sin(ga) * math.sin(g_skew) * rate_b[0]
                 + np.cos(ga) * math.sin(g_skew) * rate_b[1]
                 + math.cos(g_skew) * (rate_b[2] + rate))
        omega = omega * (1 + 5e-6 + np.where(omega >= 0, 0.5e-6, -0.5e-6))
        # Interval k's start node holds the drift of sample k-1 (it is the end of interval
        # k-1), its inner nodes and its end that of sample k.
        held = np.concatenate([drift[:, :1], np.repeat(drift, 3, axis=1)], axis=1)
        beat = omega + held
        beat = np.sign(beat) * np.sqrt(np.maximum(beat * beat - lock_in**2, 0.0))
        f3 = beat[:, :-1].reshape(b, n, 3)
        ends = beat[:, 3::3]
        hh = np.diff(edges, axis=1)
        inc = hh / 12 * (f3[:, :, 0] + ends + 5 * (f3[:, :, 1] + f3[:, :, 2]))
        inc = inc + gyro_noise * hh * rng.standard_normal((b, n))
        theta = np.cumsum(inc, axis=1)
        counter = rng.random((b, 1))
        pulses = np.floor(theta / pulse + counter)
        gyro = np.diff(np.concatenate([np.floor(counter) * np.ones((b, 1)), pulses], axis=1),
                       axis=1) * pulse / dt

        # The accelerometer and the encoder at the sample instants.
        at = slice(3, None, 3)
        aa = alpha[:, at] + a_off
        f = (-np.sin(aa) * math.sin(a_skew) * force_b[0][:, at]
             + np.cos(aa) * math.sin(a_skew) * force_b[1][:, at]
             + math.cos(a_skew) * force_b[2][:, at]) - rate[:, at] ** 2 * 0.03 * math.sin(a_skew)
        accel = (1 + 50e-6) * f + bias + accel_noise * rng.standard_normal((b, n))
        accel = lsb * np.round(accel / lsb)
        grid = count * rng.random((b, 1))
        reading = alpha[:, at] + ecc * np.sin(alpha[:, at] + ecc_phase) \
            + enc_noise * rng.standard_normal((b, n))
        encoder = count * np.round((reading + grid) / count) - grid

        # The sine lock-in over the whole revolutions: the gyro's increments against the
        # middle of their arcs, the accelerometer against its instants.
        unwrapped = encoder
        mid = np.concatenate([unwrapped[:, :1] - w * dt, unwrapped], axis=1)
        mid = 0.5 * (mid[:, 1:] + mid[:, :-1])

        def lockin(y, a):
            y = y - y.mean(axis=1, keepdims=True)
            return 2 * (y * np.cos(a)).mean(axis=1), 2 * (y * np.sin(a)).mean(axis=1)

        ia, qa = lockin(accel, unwrapped)
        ig, qg = lockin(gyro, mid)
        amp = g * math.sin(beta)
        th = np.arcsin(ia / amp)
        gm = np.arcsin(qa / (amp * np.cos(th)))
        wy, wx = ig / math.sin(beta), -qg / math.sin(beta)
        vert, horiz = EARTH_RATE * math.sin(lat), EARTH_RATE * math.cos(lat)
        cpsi = (wy - vert * np.sin(th)) / (horiz * np.cos(th))
        spsi = ((wx + vert * np.sin(gm) * np.cos(th)) / horiz
                - np.sin(gm) * np.sin(th) * cpsi) / np.cos(gm)
        azimuth = np.mod(-np.arctan2(spsi, cpsi), 2 * math.pi)
        errors.append(np.angle(np.exp(1j * (azimuth - az0))))
        done += b
    wall = time.perf_counter() - start
    e = np.concatenate(errors) / (DEG / 60)
    se = e.std(ddof=1) / math.sqrt(2 * (len(e) - 1))
    base = "a still base" if args.still else "its swaying base"
    print(f"numpy peer: {args.trials} trials of the navigation-grade scenario on {base}, "
          "sine lock-in")
    print(f"  azimuth error (arcmin): mean {e.mean():.3f}  std {e.std(ddof=1):.3f} "
          f"(± {se:.3f})  rms {np.sqrt((e**2).mean()):.3f}  max {np.abs(e).max():.3f}")
    print(f"  wall time {wall:.3f} s (trials only; NumPy {np.__version__})")


if __name__ == "__main__":
    main()
