#!/usr/bin/env bash
# The walking biped's ablations (thesis figures 7.13-7.16) and the circle task (figure 7.19),
# with world-frame balance (docs/biped.md, "Ablations" and "The circle task"). Each run walks
# with frozen weights (--no-learning) for up to UNTIL s (default 300) and is traced at 20 Hz; its
# figures come from examples/biped/path_stats.py: how long it walks, how far it strays from the
# path, and how much its head sways sideways over 20-60 s.
# Usage: bash examples/biped/ablations.sh WEIGHTS... [-- dyson run options]
#   Each WEIGHTS is `SEED:FILE`, a checkpoint trained with that FOX seed (`dyson sweep --keep`
#   leaves one in each cell's folder); `none` runs the untrained controller (learning off).
#   VARIANTS (default: the full controller, each module switched off and the circle; a variant
#   is `full`, `circle` or parameter settings joined by `+`, e.g. `hip_side=0+placement=0`),
#   UNTIL and RADIUS (the circle's radius, default 3) are environment variables.
#   Writes results/biped/ablations/: SEED-VARIANT.csv (the traces; SEED is seedN or untrained),
#   SEED-trails.png (the head's trail from above over the first 60 s, every straight variant:
#   figures 7.14, 7.16) and SEED-circle.png (round the marker, figure 7.19); prints one line
#   per run.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
out="$root/results/biped/ablations"
mkdir -p "$out"
cd "$root"
weights=()
while [[ $# -gt 0 && "$1" != "--" ]]; do
  weights+=("$1")
  shift
done
[[ "${1:-}" == "--" ]] && shift
until=${UNTIL:-300}
radius=${RADIUS:-3}
window=${WINDOW:-"20 60"}  # the sway's window (s)
variants=${VARIANTS:-"full hip_side=0 placement=0 side_drift=0 circle"}
for w in "${weights[@]}"; do
  if [[ "$w" == none ]]; then
    seed=1 load=() name=untrained
  else
    seed=${w%%:*} load=(--load "${w#*:}") name=seed$seed
  fi
  for variant in $variants; do
    set_variant=() stats=()
    case "$variant" in
      full) ;;
      circle) set_variant=(--set "circle_radius=$radius") stats=(--circle "$radius") ;;
      *) for v in ${variant//+/ }; do set_variant+=(--set "$v"); done ;;
    esac
    trace="$out/$name-${variant//[=+]/}.csv"
    build/bin/dyson run examples/biped/biped.dnd --dt 0.0005 --until "$until" --no-learning \
      --fail-when fell --quiet --set world_frame=1 --set ramp=5 --set "seed=$seed" "${load[@]}" \
      "${set_variant[@]}" --trace "$trace" --trace-every 100 \
      --signals x,y,phi,theta,psi,offset,s3,marker_dx,marker_dy "$@"
    echo "$name $variant $(python3 examples/biped/path_stats.py "$trace" $window "${stats[@]}")"
  done
done
# Pictures (figures 7.14, 7.16, 7.19): the head's trail seen from above, one picture per weights,
# the straight variants over their first 60 s and the circle round its marker.
command -v gnuplot >/dev/null || { echo "gnuplot not found: no pictures"; exit 0; }
# The head, 0.72 m above the pelvis: x, then y, of the body's rotated z axis (Z-Y-X angles).
head_x='($2 + 0.72 * (cos($6) * cos($4) * sin($5) + sin($6) * sin($4)))'
head_y='($3 + 0.72 * (sin($6) * cos($4) * sin($5) - cos($6) * sin($4)))'
for w in "${weights[@]}"; do
  name=untrained
  [[ "$w" == none ]] || name=seed${w%%:*}
  straight="" circle=""
  for variant in $variants; do
    trace="$out/$name-${variant//[=+]/}.csv"
    if [[ "$variant" == circle ]]; then
      circle="\"$trace\" using $head_x:$head_y with lines lw 1 title \"head, circle_radius=$radius\""
    else
      straight+="${straight:+, }\"$trace\" every ::1 using (\$1 <= 60 ? $head_y : 1/0):$head_x"
      straight+=" with lines lw 1 title \"$variant\""
    fi
  done
  {
    echo 'set terminal pngcairo size 1000,500 noenhanced'
    echo 'set datafile separator ","'
    echo 'set grid'
    if [[ -n "$straight" ]]; then
      echo "set output \"$out/$name-trails.png\""
      echo "set title \"$name: the head's trail over the first 60 s, from above\""
      echo 'set xlabel "along the path, y (m)"'
      echo 'set ylabel "sideways, x (m, right positive)"'
      echo "plot $straight"
    fi
    if [[ -n "$circle" ]]; then
      echo 'set terminal pngcairo size 700,700 noenhanced'
      echo "set output \"$out/$name-circle.png\""
      echo "set title \"$name: the head's trail round the marker (+)\""
      echo 'set size ratio -1'
      echo 'set xlabel "x (m)"'
      echo 'set ylabel "y (m)"'
      echo 'set parametric'
      echo 'set trange [0:2*pi]'
      echo "plot $circle, $radius + abs($radius) * cos(t), abs($radius) * sin(t) with lines dt 2 title \"the circle\", \"+\" using ($radius):(0) with points pt 1 ps 3 title \"marker\""
    fi
  } | gnuplot
done
echo "pictures: $out/*-trails.png, $out/*-circle.png"
