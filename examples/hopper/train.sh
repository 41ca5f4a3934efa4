#!/usr/bin/env bash
# Trains the hopping monoped (examples/hopper/hopper.dnd, thesis section 7.5): up to 20
# iterations, each ending when the hopper falls or after three laps of the square course over
# the ramp; stops at the first iteration that does the three laps. Writes to results/hopper/:
#   summary.csv    one row per iteration: duration, end (failed/succeeded), laps, final k1 and k4
#   trace.csv      every iteration at 20 Hz: position, speeds, hop-by-hop speeds, gains
#   weights.fox    the learned weights (checkpoint; --load it to continue)
#   training.dysonrec  every iteration recorded at 60 Hz for the viewer (docs/viewer.md):
#                  `dyson view` it, or `dyson movie` it
#   last.png       the last iteration's path over the course at its end (`dyson movie --png`)
#   durations.png  the iteration-duration curve (as figure 7.12 draws the biped's)
#   path.png       the last iteration's path seen from above, against the square
#   speed.png      the last iteration's hop-by-hop speed against the desired speed
# With --no-learning it runs the ablation instead (ablation.csv, ablation_trace.csv and
# ablation_*.png): the same
# controller whose FOX units keep their zero weights. Any further arguments go to `dyson run`
# (e.g. --set learn.seed=3).
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
out="$root/results/hopper"
mkdir -p "$out"
name=summary trace=trace recording=training iterations=20 pictures=""
extra=()
if [ "${1:-}" = "--no-learning" ]; then
  name=ablation trace=ablation_trace recording=ablation iterations=1 pictures=ablation_
  extra=(--no-learning)
  shift
fi
cd "$root"
build/bin/dyson run examples/hopper/hopper.dnd --dt 0.001 --iterations "$iterations" \
  --iteration-time 300 --stop-after-successes 1 --fail-when fell --succeed-when done \
  --summary "$out/$name.csv" --summary-signals laps,x,y,k1,k4 --save "$out/weights.fox" \
  --trace "$out/$trace.csv" --trace-every 50 \
  --signals x,y,z,speed,desired_speed,hop_speed,hop_desired,laps,k1,k4,touch \
  --record "$out/$recording.dysonrec" \
  "${extra[@]}" "$@"
echo "summary: $out/$name.csv"
# A still of the last iteration at its end: its whole path over the course, from high up.
last_duration=$(tail -n 1 "$out/$name.csv" | cut -d, -f2)
if build/bin/dyson movie "$out/$recording.dysonrec" -o "$out/${pictures}last.png" \
     --png "$last_duration" --camera course --size 1280x720 > /dev/null; then
  echo "still: $out/${pictures}last.png"
else
  echo "no still: dyson movie failed (is Debian's chromium installed?)"
fi
echo "watch it: build/bin/dyson view $out/$recording.dysonrec"
command -v gnuplot >/dev/null || { echo "gnuplot not found: no pictures"; exit 0; }
# The last iteration's rows (the trace's first column is the iteration).
last=$(tail -n 1 "$out/$name.csv" | cut -d, -f1)
awk -F, -v it="$last" 'NR == 1 || $1 == it' "$out/$trace.csv" > "$out/last_iteration.csv"
column() {  # the 1-based index of a trace column, by name
  head -n 1 "$out/$trace.csv" | tr ',' '\n' | grep -nx "$1" | cut -d: -f1
}
cx=$(column x) cy=$(column y) ct=$(column time) cv=$(column hop_speed) cd=$(column hop_desired)
gnuplot <<GNUPLOT
set terminal pngcairo size 900,500 noenhanced
set datafile separator ","
set grid
set output "$out/${pictures}durations.png"
call "$root/examples/iteration_axis.gnuplot" "$out/$name.csv"
set xlabel "iteration"
set ylabel "iteration duration (s)"
set title "examples/hopper: FOX learning k1 and k4 (an iteration ends at a fall or after 3 laps)"
plot "$out/$name.csv" using 1:2 with linespoints lw 2 pt 7 title "duration", \
     "" using 1:(\$4 * 20) with impulses lw 4 title "laps x 20"
set output "$out/${pictures}path.png"
set autoscale x
set xtics autofreq
set size ratio -1
set xlabel "x (m)"
set ylabel "y (m)"
set title "hopper, iteration $last, from above (grey: the ramp; up 1.5-2.7 m, down 3.5-4.7 m)"
set object 1 rect from 1.5,-1.2 to 4.7,1.2 fc rgb "#dddddd" behind
set key outside right
plot "$out/last_iteration.csv" using $cx:$cy with lines lw 2 title "body", \
     "-" using 1:2 with lines dt 2 lw 2 title "desired square"
0,0
5,0
5,5
0,5
0,0
e
set size noratio
unset object 1
set key inside top right
set output "$out/${pictures}speed.png"
set xlabel "time (s)"
set ylabel "speed (m/s)"
set title "examples/hopper: hop-by-hop speed of iteration $last against the desired speed"
plot "$out/last_iteration.csv" using $ct:$cv with steps lw 2 title "speed at lift-off", \
     "" using $ct:$cd with steps dt 2 lw 2 title "desired speed at lift-off"
GNUPLOT
echo "plots: $out/${pictures}durations.png, ${pictures}path.png, ${pictures}speed.png"
