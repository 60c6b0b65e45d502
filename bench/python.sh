#!/usr/bin/env bash
# The Python package against the CLI, on this machine: a Monte Carlo of 10 000 trials, and the
# solve of a 7200-sample record (the paper's 72 s at 100 Hz).
#
#   bash bench/python.sh [PYTHON]
#
# PYTHON is an interpreter with the package installed (`pip install ./python`; default
# `python3`). The CLI is built here (release). Whole processes are timed with hyperfine where it
# is installed (Debian's `hyperfine`), and the calls inside one process by Python's clock either
# way: the Monte Carlo's own `wall_s` from both sides, and `solve` per call from arrays against
# the CLI's solve of the same record as a file.
set -euo pipefail
cd "$(dirname "$0")/.."
PYTHON="${1:-python3}"
cargo build --release --quiet --bin northfinder
BIN="${CARGO_TARGET_DIR:-target}/release/northfinder"
WORK="$(mktemp -d)"
trap 'rm -rf "$WORK"' EXIT
TRIALS=10000

echo "== machine: $(nproc) cores, $(uname -m); $("$PYTHON" --version)"

echo "== Monte Carlo, scenarios/paper.toml, $TRIALS trials, optimal and paper methods"
for method in optimal paper; do
    cli_wall=$("$BIN" montecarlo --scenario scenarios/paper.toml --trials $TRIALS \
        --method $method --json | "$PYTHON" -c 'import json,sys; print(json.load(sys.stdin)["wall_s"])')
    py_wall=$("$PYTHON" -c "
import northfinder as nf
print(nf.montecarlo('scenarios/paper.toml', trials=$TRIALS, method='$method').wall_s)")
    echo "  $method: trials' wall time, CLI ${cli_wall} s, Python ${py_wall} s"
done
if command -v hyperfine > /dev/null; then
    hyperfine --warmup 1 --runs 10 -N \
        -n "CLI montecarlo $TRIALS" \
        "$BIN montecarlo --scenario scenarios/paper.toml --trials $TRIALS --json" \
        -n "Python montecarlo $TRIALS" \
        "$PYTHON -c \"import northfinder as nf; nf.montecarlo('scenarios/paper.toml', trials=$TRIALS)\"" \
        -n "Python import alone" \
        "$PYTHON -c \"import northfinder\""
fi

echo "== solve of a 7200-sample record (optimal method)"
"$BIN" simulate --scenario scenarios/paper.toml --seed 7 --out "$WORK/rec.csv"
"$PYTHON" - "$WORK/rec.csv" <<'EOF'
import sys, timeit
import northfinder as nf

path = sys.argv[1]
record = nf.read_record(path)
arrays = nf.Record.from_arrays(**record.to_dict())
for label, rec in (("from arrays", arrays), ("read from the file", record)):
    n, t = timeit.Timer(lambda: nf.solve(rec, latitude_deg=30.0, height_m=50.0)).autorange()
    best = min(timeit.repeat(lambda: nf.solve(rec, latitude_deg=30.0, height_m=50.0),
                             number=n, repeat=5)) / n
    print(f"  Python solve, {label}: {best * 1e3:.3f} ms per call ({len(rec)} rows)")
n, t = timeit.Timer(lambda: nf.read_record(path)).autorange()
print(f"  Python read_record of the CSV: {t / n * 1e3:.3f} ms")
EOF
if command -v hyperfine > /dev/null; then
    hyperfine --warmup 3 --runs 30 -N \
        -n "CLI solve (whole process: start, read the CSV, solve, print)" \
        "$BIN solve $WORK/rec.csv --latitude-deg 30 --height-m 50 --json"
fi
