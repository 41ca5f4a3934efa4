#!/usr/bin/env bash
# CTest fixture of the viewer's browser tests: real recordings written by `dyson run --record`,
# each with a trace of every step, so that the tests compare the page with what the simulator
# computed. Usage: make_recordings.sh DYSON OUT_DIR CACHE_DIR (run from the source folder).
#   OUT/pendulum.{dysonrec,csv}  5 s of the example pendulum swinging
#   OUT/hopper.{dysonrec,csv}    3 training iterations of the hopper from zero weights (falls)
set -euo pipefail
dyson=$1 out=$2
export DYSON_CACHE_DIR=$3
mkdir -p "$out"
"$dyson" run examples/pendulum/pendulum.dnd --until 5 --quiet \
  --record "$out/pendulum.dysonrec" --trace "$out/pendulum.csv"
"$dyson" run examples/hopper/hopper.dnd --dt 0.001 --iterations 3 --iteration-time 6 \
  --fail-when fell --quiet --signals x,y,z,speed,laps,k1,k4,touch \
  --record "$out/hopper.dysonrec" --trace "$out/hopper.csv"
