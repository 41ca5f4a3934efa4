#!/usr/bin/env bash
# The main job on the default example: set up and build Dyson, then simulate the PD-held
# pendulum (examples/pendulum) for 5 s and draw its angle. Results go to ./results/pendulum/.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
"$root/scripts/setup.sh"

out="$root/results/pendulum"
mkdir -p "$out"
cd "$root"
build/compiler/dyson run examples/pendulum/pendulum.dnd --until 5 --trace "$out/pendulum.csv"

if command -v gnuplot >/dev/null; then
  gnuplot <<GNUPLOT
set terminal pngcairo size 900,500 noenhanced
set output "$out/pendulum.png"
set datafile separator ","
set key bottom right
set xlabel "time (s)"
set ylabel "rad"
set grid
set title "examples/pendulum: LLJC holding the pendulum at ref = 0.5 rad"
plot "$out/pendulum.csv" using 1:"theta" with lines lw 2 title "theta (joint angle)", \
     "" using 1:"hold.ref" with lines dt 2 title "ref (LLJC reference)"
GNUPLOT
  echo "plot: $out/pendulum.png"
fi
echo "results: $out"
