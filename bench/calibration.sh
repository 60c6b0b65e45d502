#!/usr/bin/env bash
# The navigation-grade instrument's azimuth bias and σ on a still base at 72, 144 and 288 s, for
# the optimal and the paper methods, before and after a calibration.
#
# The calibration is made from the lab scenario's 16-position campaign, and the same positions at
# 10 °/s, simulated without noise
# (every fixed error on, every random one off, the pulses unrounded): what calibrating removes
# when the campaign is good enough. How good a real campaign must be is the coverage study's
# (`cargo test --release -p northfinder-sim --test calibration_coverage -- --ignored`).
#
#     cargo build --release -p northfinder-cli && bash bench/calibration.sh [TRIALS] [after]
#
# With `after`, only the calibrated points are run (the "before" column shows —).
set -euo pipefail
cd "$(dirname "$0")/.."
trials=${1:-2000}
only=${2:-both}
nf=${NORTHFINDER:-${CARGO_TARGET_DIR:-target}/release/northfinder}
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
quiet=(--set gyro.angle_random_walk_deg_rt_h=0 --set gyro.bias_instability_deg_h=0
       --set gyro.pulse_arcsec=0 --set platform.ripple_random=0
       --set accelerometer.velocity_random_walk_ug_rt_hz=0 --set accelerometer.bias_instability_ug=0
       --set accelerometer.lsb_ug=0 --set encoder.noise_arcsec=0 --set encoder.bits=0
       --set sampling.jitter_s=0)
# The lab's campaign and the same 16 positions at 10 °/s: two rates separate the lock-in and the
# scale's asymmetry from the drift.
{
  cat scenarios/navigation-grade-lab.toml
  for h in 0 45 90 135 180 225 270 315; do
    for r in 10 -10; do
      printf '\n[[campaign.position]]\nheading_deg = %s\nrate_deg_s = %s\nduration_s = 72.0\n' "$h" "$r"
    done
  done
} > "$dir/lab.toml"
"$nf" simulate --scenario "$dir/lab.toml" "${quiet[@]}" --campaign "$dir/campaign"
"$nf" calibrate "$dir/campaign/manifest.toml" --latitude-deg 45 --height-m 100 \
    --skew-deg 54.7356 --method optimal --method paper -o "$dir/calibration.toml" > /dev/null
echo "navigation-grade, still base, $trials trials a point"
echo "(azimuth error, arcmin: mean ± SE, σ ± SE; then the gyro drift's mean error, °/h)"
printf '%-8s %6s %38s %38s\n' method length before after
for method in optimal paper; do
  for d in 72 144 288; do
    row=()
    for cal in "" "--calibration $dir/calibration.toml"; do
      if [ "$only" = after ] && [ -z "$cal" ]; then
        row+=("—")
        continue
      fi
      # shellcheck disable=SC2086
      row+=("$("$nf" montecarlo --scenario scenarios/navigation-grade.toml --set 'base.motion=[]' \
          --set sampling.duration_s=$d --method $method --trials "$trials" $cal --json |
        python3 -c "import json,sys,math; d=json.load(sys.stdin); a=d['azimuth_error_arcmin']; n=d['trials']
g=d['gyro_bias_error_deg_h']
print(f\"{a['mean']:+7.3f} ± {a['std']/math.sqrt(n):.3f}, {a['std']:6.3f} ± {a['std']/math.sqrt(2*(n-1)):.3f}, {g['mean']:+8.4f}\")")")
    done
    printf '%-8s %5ss %38s %38s\n' "$method" "$d" "${row[0]}" "${row[1]}"
  done
done
