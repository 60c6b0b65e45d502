#!/usr/bin/env bash
# The navigation-grade studies users wait for, timed whole: the report, a 7 × 2 × 100 sweep,
# the budget and a 200-trial Monte Carlo. With a second binary (an older build), each is run
# with both, one after the other, and the report's page and the sweep's JSON are compared
# (they must be the same bytes: a speed-up must not move a result).
#
#     cargo build --release -p northfinder-cli && bash bench/studies.sh [OLD_BINARY]
#
# Needs `hyperfine` (Debian: `apt-get install -y hyperfine`) for the budget and the Monte Carlo.
set -euo pipefail
cd "$(dirname "$0")/.."
new=${NORTHFINDER:-${CARGO_TARGET_DIR:-target}/release/northfinder}
old=${1:-}
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
sc=scenarios/navigation-grade.toml
bins=("$new")
[ -n "$old" ] && bins=("$old" "$new")

wall() { # LABEL COMMAND…: the command's wall time, s
    local label=$1
    shift
    /usr/bin/time -f "$label %e s" "$@" > /dev/null 2> "$dir/err" || { cat "$dir/err"; exit 1; }
    tail -1 "$dir/err"
}

for run in 1 2; do
    for b in "${bins[@]}"; do
        tag=$([ "$b" = "$new" ] && echo new || echo old)
        wall "$tag report" "$b" report --scenario $sc --out "$dir/report-$tag.html"
        wall "$tag sweep" "$b" sweep --scenario $sc --param sampling.duration_s \
            --values 72,108,144,180,216,252,288 --trials 100 --method paper,optimal --json
        "$b" sweep --scenario $sc --param sampling.duration_s --values 72,144 --trials 20 \
            --method paper,optimal --json 2> /dev/null | grep -v wall_s > "$dir/sweep-$tag.json"
    done
done
if [ -n "$old" ]; then
    cmp "$dir/report-old.html" "$dir/report-new.html" && echo "report pages: the same bytes"
    cmp "$dir/sweep-old.json" "$dir/sweep-new.json" && echo "sweep JSON (wall times aside): the same"
fi
commands=()
for b in "${bins[@]}"; do commands+=("$b budget --scenario $sc"); done
hyperfine -N -w 1 -r 5 "${commands[@]}"
commands=()
for b in "${bins[@]}"; do
    commands+=("$b montecarlo --scenario $sc --trials 200 --method optimal")
done
hyperfine -N -r 3 "${commands[@]}"
