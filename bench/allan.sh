#!/usr/bin/env bash
# `northfinder allan` on simulated static logs of the navigation-grade instrument: N logs of
# DURATION seconds (the platform held still: one index position for the whole record), each
# with a fresh seed; each fitted term against the scenario's value, and how often its 95%
# interval holds it. Usage: bench/allan.sh [logs] [duration_s] (50, 36000 = 10 h).
#
#     cargo build --release -p northfinder-cli && bash bench/allan.sh 50 36000
set -euo pipefail
cd "$(dirname "$0")/.."
logs=${1:-50}
duration=${2:-36000}
bin=$(realpath "${NORTHFINDER:-target/release/northfinder}")
scenario=scenarios/navigation-grade.toml
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
one() { # seed
    local csv="$out/log-$1.csv"
    "$bin" simulate --scenario "$scenario" --seed "$1" --set "sampling.duration_s=$duration" \
        --set 'platform.index={positions=2,dwell_s=1e6,move_s=1}' --out "$csv" 2>/dev/null
    "$bin" allan "$csv" --json >"$out/log-$1.json" 2>"$out/log-$1.err" || {
        echo "log $1: allan failed: $(cat "$out/log-$1.err")" >&2
        rm -f "$out/log-$1.json"
    }
    rm -f "$csv"
}
export -f one
export bin scenario duration out
seq 1 "$logs" | xargs -P 2 -I{} bash -c 'one {}'
python3 - "$out" "$scenario" <<'PY'
import glob, json, sys, tomllib
out, scenario = sys.argv[1], sys.argv[2]
sc = tomllib.load(open(scenario, "rb"))
truth = {
    "gyro_dtheta_rad": {
        "pulse_arcsec": sc["gyro"]["pulse_arcsec"],
        "angle_random_walk_deg_rt_h": sc["gyro"]["angle_random_walk_deg_rt_h"],
        "bias_instability_deg_h": sc["gyro"]["bias_instability_deg_h"],
        "rate_random_walk_deg_h_rt_h": sc["gyro"].get("rate_random_walk_deg_h_rt_h", 0.0),
    },
    "accel_m_s2": {
        "velocity_random_walk_ug_rt_hz": sc["accelerometer"]["velocity_random_walk_ug_rt_hz"],
        "bias_instability_ug": sc["accelerometer"]["bias_instability_ug"],
    },
}
runs = [json.load(open(f)) for f in sorted(glob.glob(f"{out}/log-*.json"))]
n = len(runs)
print(f"{n} logs of {runs[0]['rows']} samples at dt = {runs[0]['dt_s']} s")
print("| column | term | truth | mean fitted | mean 95% interval | seen | interval holds truth |")
print("|---|---|---|---|---|---|---|")
for column, terms in truth.items():
    for key, value in terms.items():
        got = [t for r in runs for c in r["columns"] if c["column"] == column
               for t in [c["terms"][key]] if t is not None]
        seen = len(got)
        if seen == 0:
            print(f"| {column} | {key} | {value} | — | — | 0/{n} | — |")
            continue
        # (an exact reading, lo = hi, compared to 1e-9)
        held = sum(1 for t in got if t["lo"] * (1 - 1e-9) <= value <= t["hi"] * (1 + 1e-9))
        mean = sum(t["value"] for t in got) / seen
        lo = sum(t["lo"] for t in got) / seen
        hi = sum(t["hi"] for t in got) / seen
        print(f"| {column} | {key} | {value} | {mean:.4g} | {lo:.4g} … {hi:.4g} | "
              f"{seen}/{n} | {held}/{seen} |")
PY
