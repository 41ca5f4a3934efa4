#!/usr/bin/env bash
# Trains the cart-pole (examples/cartpole/cartpole.dnd): up to 100 iterations, each ending when
# the pole falls or the cart leaves the track, or after 200 s (10,000 control steps of 0.02 s)
# of balancing. Writes results/cartpole/summary.csv (iteration, duration, end reason), the
# learned weights (weights.fox), the iteration-duration curve (durations.png) and a recording of
# every iteration for the viewer (training.dysonrec: the DND plant drawn with cartpole.urdf,
# posed from x and theta; `dyson view` it). With --no-learning it runs the ablation instead
# (ablation.csv, ablation.png, ablation.dysonrec).
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
out="$root/results/cartpole"
mkdir -p "$out"
name=summary recording=training
extra=()
if [ "${1:-}" = "--no-learning" ]; then name=ablation recording=ablation; extra=(--no-learning); fi
cd "$root"
build/bin/dyson run examples/cartpole/cartpole.dnd --dt 0.02 --iterations 100 \
  --iteration-time 200 --stop-after-successes 3 --fail-when fell \
  --summary "$out/$name.csv" --summary-signals theta,x --save "$out/weights.fox" \
  --signals theta --quiet --record "$out/$recording.dysonrec" --record-signals theta,x,v,force \
  --record-model examples/cartpole/cartpole.urdf --record-joint cart=x --record-joint pole=theta \
  "${extra[@]}"
if command -v gnuplot >/dev/null; then
  gnuplot <<GNUPLOT
set terminal pngcairo size 900,500 noenhanced
set output "$out/$name.png"
set datafile separator ","
call "$root/examples/iteration_axis.gnuplot" "$out/$name.csv"
set xlabel "iteration"
set ylabel "time balanced (s)"
set yrange [0:210]
set grid
set key bottom right
set title "examples/cartpole: FOX learning to balance (goal: 200 s = 10,000 steps)"
plot "$out/$name.csv" using 1:2 with linespoints lw 2 pt 7 title "$name", 200 with lines dt 2 title "goal"
GNUPLOT
  echo "plot: $out/$name.png"
fi
echo "summary: $out/$name.csv"
echo "watch it: build/bin/dyson view $out/$recording.dysonrec"
