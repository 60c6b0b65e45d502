#!/bin/bash
# The base-motion check on N records of a scenario: each `northfinder simulate --seed s` record
# solved with `--json`; prints the spread of `beside_ratio` (the gyro's σ, the noise beside the
# rotation frequency, over what its white noise alone would give) and how many were warned of base
# motion.
#
#   cargo build --release -p northfinder-cli
#   bench/beside.sh scenarios/paper.toml 72 30 optimal
#   bench/beside.sh scenarios/paper.toml 72 20 optimal 'base.sway=[{axis="roll",rms_arcsec=5.0,frequency_hz=0.6,damping=0.1}]'
#
# usage: beside.sh SCENARIO DURATION_S N METHOD [--set values…]
B=${NORTHFINDER:-$(dirname "$0")/../target/release/northfinder}
sc=$1; d=$2; n=$3; m=$4; shift 4
tmp=$(mktemp --suffix=.csv); trap 'rm -f "$tmp"' EXIT
sets=(); for x in "$@"; do sets+=(--set "$x"); done
for s in $(seq 1 $n); do
  $B simulate --scenario $sc --seed $s --set sampling.duration_s=$d "${sets[@]}" --out "$tmp" 2>/dev/null
  lat=$(grep latitude_deg $sc | head -1 | awk '{print $3}'); h=$(grep height_m $sc | head -1 | awk '{print $3}')
  $B solve "$tmp" --latitude-deg $lat --height-m $h --skew-deg 54.7356 --method $m --json 2>/dev/null | python3 -c "
import json,sys; d=json.load(sys.stdin); print(d['beside_ratio'], any('base motion' in w for w in d['warnings']))"
done | python3 -c "
import sys
r=[l.split() for l in sys.stdin]
v=sorted(float(a) for a,b in r if a!='None'); w=sum(1 for a,b in r if b=='True')
print('$sc $d s $m $*: n %d, beside ratio min %.2f median %.2f max %.2f, warned %d' % (len(r), v[0], v[len(v)//2], v[-1], w))"
