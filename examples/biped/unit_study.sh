#!/usr/bin/env bash
# Trains each of the biped's FOX units alone (the other units' learning rates 0) for 60
# iterations at MULT times table 7.5's rate (default 1), and prints the mean iteration duration
# of the first 10 and of the last 10 iterations: which units lengthen the iterations, which
# shorten them, which do nothing (docs/biped.md, "Not built yet"). Further arguments go to
# `dyson run` (e.g. --set seed=2).
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
cd "$root"
mult=${1:-1}
shift || true
out=$(mktemp -d)
declare -A rate=([f1]=0.0005 [f2]=0.005 [f3]=0.005 [f4]=0.0002 [f5]=0.00005 [f6]=0.0005
                 [f7]=0.05 [f8]=0.0005 [G1]=0.001 [G2]=0.01)
scaled() { awk -v r="$1" -v m="$mult" 'BEGIN { printf "%.10g", r * m }'; }
for unit in f1 f2 f3 f4 f5 f6 f7 f8 G1 G2; do
  args=()
  for u in "${!rate[@]}"; do
    r=0
    [ "$u" = "$unit" ] && r=$(scaled "${rate[$u]}")
    args+=(--set "rate_$u=$r")
  done
  build/bin/dyson run examples/biped/biped.dnd --dt 0.0005 --iterations 60 \
    --iteration-time 300 --fail-when fell --summary "$out/$unit.csv" --quiet "${args[@]}" "$@" ||
    echo "$unit: the run stopped early (its summary holds the iterations before)"
  awk -F, -v unit="$unit" -v mult="$mult" '
    NR > 1 { d[NR - 1] = $2; n = NR - 1 }
    END {
      for (i = 1; i <= 10 && i <= n; ++i) a += d[i]
      for (i = (n > 10 ? n - 9 : 1); i <= n; ++i) b += d[i]
      printf "%s x%s: %d iterations, first 10 %.2f s, last 10 %.2f s\n", unit, mult, n,
             a / (n < 10 ? n : 10), b / (n < 10 ? n : 10)
    }' "$out/$unit.csv"
done
rm -rf "$out"
