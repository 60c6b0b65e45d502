#!/usr/bin/env bash
# The moving-vehicle table: the navigation-grade scenario with (a) its own sway, (b) 10″ of
# sway, (c) narrowband random sway (the scenario's own, as resonances of ζ = 0.1), (d) broadband
# vibration, (e) a slow rocking near twice the rotation frequency (2″ rms of pitch, flat from
# 0.02 to 0.04 Hz), and on a still base, at 1, 2, 4
# and 8 revolutions: Monte Carlo σ against the still base's, mean reported σ over the Monte Carlo
# σ, the fraction within ±2σ, and the budget's σ against the Monte Carlo's, each with its
# standard error. Usage: bench/moving.sh [trials] [method] (200, optimal); CASES='still c' runs
# only those cases (the still base always, as the reference); WINDOW=tapered or rectangular
# forces the lock-ins' window in every trial of every case (`montecarlo --window`; auto by
# default).
#
#     cargo build --release -p northfinder-cli && bash bench/moving.sh 200 optimal
set -euo pipefail
cd "$(dirname "$0")/.."
trials=${1:-200}
method=${2:-optimal}
window=${WINDOW:-auto}
bin=${NORTHFINDER:-target/release/northfinder}
declare -A case=(
    [still]='base.motion=[]'
    [a]=''
    [b]='base.motion=[{axis="pitch",amplitude_arcsec=10.0,frequency_hz=0.47},{axis="roll",amplitude_arcsec=10.0,frequency_hz=0.73},{axis="yaw",amplitude_arcsec=1.0,frequency_hz=0.29},{axis="pitch",amplitude_arcsec=0.2,frequency_hz=24.3},{axis="roll",amplitude_arcsec=0.2,frequency_hz=31.7}]'
    [c]='base.motion=[];base.sway=[{axis="pitch",rms_arcsec=2.0,frequency_hz=0.47,damping=0.1},{axis="roll",rms_arcsec=2.0,frequency_hz=0.73,damping=0.1}]'
    [d]='base.motion=[];base.vibration=[{axis="pitch",rms_arcsec=1.0,low_hz=5.0,high_hz=45.0},{axis="roll",rms_arcsec=1.0,low_hz=5.0,high_hz=45.0}]'
    [e]='base.motion=[];base.vibration=[{axis="pitch",rms_arcsec=2.0,low_hz=0.02,high_hz=0.04}]'
)
run() { # case duration -> json
    local sets=() IFS=';'
    for s in ${case[$1]}; do sets+=(--set "$s"); done
    "$bin" montecarlo --scenario scenarios/navigation-grade.toml --method "$method" --window "$window" \
        --trials "$trials" --set "sampling.duration_s=$2" "${sets[@]}" --json 2>/dev/null
}
cases=${CASES:-still a b c d e}
[[ " $cases " == *" still "* ]] || cases="still $cases"
out=$(mktemp -d)
for d in 72 144 288 576; do
    for c in $cases; do run "$c" "$d" >"$out/$c-$d.json"; done
done
python3 - "$out" "$trials" $cases <<'PY'
import json, math, sys
out, n, cases = sys.argv[1], int(sys.argv[2]), sys.argv[3:]
print(f"| case | rev | MC σ ′ | still σ ′ | MC/still | reported/MC | within 2σ | budget/MC |")
print("|---|---|---|---|---|---|---|---|")
for d in (72, 144, 288, 576):
    still = json.load(open(f"{out}/still-{d}.json"))
    s0 = still["azimuth_error_arcmin"]["std"]
    for c in cases:
        j = json.load(open(f"{out}/{c}-{d}.json"))
        s = j["azimuth_error_arcmin"]["std"]
        rep = j["azimuth_reported_sigma_arcmin"] / s
        f = j["azimuth_within_2sigma_fraction"]
        bud = j["azimuth_budget_sigma_arcmin"] / s
        se_s = 1 / math.sqrt(2 * (n - 1))           # relative SE of a σ from n trials
        se_rep = math.sqrt(se_s**2 + (0.225 / 1.093) ** 2 / n)  # and of the mean σ̂ (12 dof)
        ratio = s / s0
        print(f"| {c} | {d // 72} | {s:.2f} ± {s * se_s:.2f} | {s0:.2f} | "
              f"{ratio:.2f} ± {ratio * se_s * math.sqrt(2):.2f} | {rep:.2f} ± {rep * se_rep:.2f} | "
              f"{100 * f:.1f}% ± {100 * math.sqrt(f * (1 - f) / n):.1f} | {bud:.2f} ± {bud * se_s:.2f} |")
PY
rm -r "$out"
