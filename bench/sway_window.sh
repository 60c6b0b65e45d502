#!/usr/bin/env bash
# The sway's own part of the heading in each window: navigation-grade records with every noise
# and random error off but the base's motion (by default the moving-vehicle table's case (c),
# narrowband random sway: 2″ rms of pitch at 0.47 Hz and of roll at 0.73 Hz, ζ = 0.1), solved by
# `--method optimal` with `--window rectangular` and `--window tapered`; prints each window's
# mean and standard deviation of the azimuth error over the records (arcmin; the mean holds the
# fixed errors left on, the encoder's eccentricity among them). Usage:
#
#     cargo build --release -p northfinder-cli && bash bench/sway_window.sh [seconds] [records] [--set …]
#
# (72 s, 100 records). Measured 2026-12-21, 72 s, 100 records: rectangular 18.91′, tapered
# 6.00′, kurtosis 3.0 and 2.3 (with the sway as 32 random tones, before the resonance was
# simulated as its Gaussian process: 18.80′ and 5.50′, the tapered error's kurtosis 11).
set -euo pipefail
cd "$(dirname "$0")/.."
bin=${NORTHFINDER:-target/release/northfinder}
duration=${1:-72}
records=${2:-100}
shift $(($# < 2 ? $# : 2))
sets=(--set 'base.motion=[]' --set "sampling.duration_s=$duration"
    --set gyro.angle_random_walk_deg_rt_h=0 --set gyro.pulse_arcsec=0
    --set gyro.bias_instability_deg_h=0 --set platform.ripple_random=0
    --set accelerometer.velocity_random_walk_ug_rt_hz=0 --set accelerometer.bias_instability_ug=0
    --set encoder.noise_arcsec=0 --set sampling.jitter_s=0)
if [ $# -eq 0 ]; then
    sets+=(--set 'base.sway=[{axis="pitch",rms_arcsec=2.0,frequency_hz=0.47,damping=0.1},{axis="roll",rms_arcsec=2.0,frequency_hz=0.73,damping=0.1}]')
fi
sets+=("$@")
record=$(mktemp --suffix=.csv)
trap 'rm -f "$record"' EXIT
for seed in $(seq 1 "$records"); do
    "$bin" simulate --scenario scenarios/navigation-grade.toml --seed "$seed" "${sets[@]}" \
        --out "$record" 2>/dev/null
    for window in rectangular tapered; do
        printf '%s ' "$window"
        "$bin" solve "$record" --latitude-deg 45 --height-m 100 --method optimal \
            --window "$window" --json 2>/dev/null |
            python3 -c 'import json, sys; print(json.load(sys.stdin)["azimuth_deg"])'
    done
done | python3 -c '
import statistics, sys
errors = {}
for line in sys.stdin:
    window, azimuth = line.split()
    errors.setdefault(window, []).append((float(azimuth) - 135.0) * 60.0)
for window, e in errors.items():
    m, sd = statistics.mean(e), statistics.pstdev(e)
    kurtosis = sum((x - m) ** 4 for x in e) / len(e) / sd**4
    print(f"{window:12} mean {m:+8.3f}′  sd {sd:8.3f}′  kurtosis {kurtosis:5.1f}  ({len(e)} records)")
'
