#!/usr/bin/env bash
# Trains the walking biped (examples/biped/biped.dnd, thesis section 7.7) with world-frame
# balance (docs/biped.md): up to ITERATIONS iterations (default 60), each ending when the biped
# falls or after 300 s of walking, stopping at the first that walks the 300 s; the weights carry
# across iterations. fG1, fG2 and f7 do not learn (their rates are 0): with them learning, the
# iterations shrink; f5 learns at 10 times table 7.5's rate (docs/biped.md). It walks slowly
# (about 0.14 m/s, not the thesis' 0.3).
# Writes to results/biped/:
#   summary.csv        one row per iteration: duration, end, final x, y, heading
#   trace.csv          every iteration at 20 Hz: the body, the left leg's joints, the feet, and
#                      the learned outputs f3, f4 (left leg) and fG1
#   weights.fox        the learned weights (checkpoint; --load it to continue, or with
#                      --no-learning to watch them walk; examples/biped/trained_weights.fox.gz
#                      is this file from seed 1, gzipped)
#   training.dysonrec  every iteration at 30 Hz for the viewer: `dyson view` or `dyson movie` it
#   outtakes.mp4       the last 3 s of (up to eight of) the falls, in a row (`dyson movie --outtakes`)
#   durations.png      the iteration durations (figure 7.12)
#   joints_first.png, joints_last.png
#                      the left hip, knee and ankle over three stepping cycles after the start
#                      ramp, in the first and the last iteration (figures 7.24, 7.25)
#   learned.png        f3, f4 and fG1 with the left foot's contact over those cycles of the last
#                      iteration (figure 7.26)
# Usage: bash examples/biped/train.sh [ITERATIONS] [dyson run options, e.g. --set seed=2]
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
out="$root/results/biped"
mkdir -p "$out"
iterations=60
if [[ "${1:-}" =~ ^[0-9]+$ ]]; then
  iterations=$1
  shift
fi
cd "$root"
build/bin/dyson run examples/biped/biped.dnd --dt 0.0005 --iterations "$iterations" \
  --iteration-time 300 --stop-after-successes 1 --fail-when fell --set world_frame=1 --set ramp=5 \
  --set rate_G1=0 --set rate_G2=0 --set rate_f7=0 --set rate_f5=0.0005 \
  --summary "$out/summary.csv" --summary-signals x,y,psi --save "$out/weights.fox" \
  --trace "$out/trace.csv" --trace-every 100 \
  --signals x,y,z,phi,theta,psi,s3,left_touch,right_touch,left_leg.hip_main_pos,left_leg.knee_pos,left_leg.ankle_pos,left.f3.y,left.f4.y,fG1.y \
  --record "$out/training.dysonrec" --record-rate 30 \
  "$@"
echo "summary: $out/summary.csv"
echo "watch it: build/bin/dyson view $out/training.dysonrec"
# The out-takes of training (as the thesis' movies show them): the last 3 s of every fall, up to
# eight of them spread over the training, in a row.
falls=$(awk -F, 'NR > 1 && $3 == "failed" {print $1}' "$out/summary.csv")
if [ -n "$falls" ]; then
  picked=$(echo "$falls" | awk '{f[NR] = $1} END {n = NR < 8 ? NR : 8;
    for (i = 0; i < n; ++i) printf "%s%s", (i ? "," : ""), f[1 + int(i * (NR - 1) / (n > 1 ? n - 1 : 1))]}')
  if build/bin/dyson movie "$out/training.dysonrec" --outtakes "$picked" --quality fast \
      --size 960x540 -o "$out/outtakes.mp4"; then
    echo "out-takes (iterations $picked): $out/outtakes.mp4"
  else
    echo "no out-takes movie (dyson movie needs Chromium and ffmpeg: docs/viewer.md)"
  fi
fi
command -v gnuplot >/dev/null || { echo "gnuplot not found: no pictures"; exit 0; }
last=$(tail -n 1 "$out/summary.csv" | cut -d, -f1)
# Three stepping cycles (0.75 Hz: 4 s) from the end of the 5 s start ramp, of one iteration.
cycles() {
  awk -F, -v it="$1" 'NR == 1 || ($1 == it && $2 >= 5 && $2 <= 9)' "$out/trace.csv" > "$2"
}
cycles 1 "$out/first_cycles.csv"
cycles "$last" "$out/last_cycles.csv"
column() {  # the 1-based index of a trace column, by name
  head -n 1 "$out/trace.csv" | tr ',' '\n' | grep -nx "$1" | cut -d: -f1
}
ct=$(column time) ch=$(column left_leg.hip_main_pos) ck=$(column left_leg.knee_pos)
ca=$(column left_leg.ankle_pos) c3=$(column left.f3.y) c4=$(column left.f4.y)
cg=$(column fG1.y) cl=$(column left_touch)
joints() {  # joints FILE PNG TITLE
  cat <<GNUPLOT
set output "$2"
set title "$3"
plot "$1" using $ct:$ch with lines lw 2 title "hip (main)", \
     "" using $ct:$ck with lines lw 2 title "knee", \
     "" using $ct:$ca with lines lw 2 title "ankle"
GNUPLOT
}
gnuplot <<GNUPLOT
set terminal pngcairo size 900,500 noenhanced
set datafile separator ","
set grid
set output "$out/durations.png"
call "$root/examples/iteration_axis.gnuplot" "$out/summary.csv"
set xlabel "iteration"
set ylabel "iteration duration (s)"
set title "examples/biped: iteration durations (an iteration ends at a fall or after 300 s)"
plot "$out/summary.csv" using 1:2 with linespoints lw 2 pt 7 title "duration"
set autoscale x
set xtics autofreq
set xlabel "time (s)"
set ylabel "joint angle (rad)"
$(joints "$out/first_cycles.csv" "$out/joints_first.png" "left leg, iteration 1, three cycles after the ramp")
$(joints "$out/last_cycles.csv" "$out/joints_last.png" "left leg, iteration $last, three cycles after the ramp")
set output "$out/learned.png"
set ylabel "learned output (rad)"
set title "iteration $last: learned outputs with the left foot's contact (x 0.1)"
plot "$out/last_cycles.csv" using $ct:$c3 with lines lw 2 title "f3 (left hip twist)", \
     "" using $ct:$c4 with lines lw 2 title "f4 (left leg placement)", \
     "" using $ct:$cg with lines lw 2 title "fG1 (twist compensator)", \
     "" using $ct:(\$$cl * 0.1) with steps lw 1 dt 2 title "left foot down"
GNUPLOT
echo "plots: $out/durations.png, joints_first.png, joints_last.png, learned.png"
