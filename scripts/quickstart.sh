#!/usr/bin/env bash
# The main job on the default example: set up and build Dyson, then train the hopping monoped
# of thesis section 7.5 (examples/hopper) until it hops three laps of its square course over the
# ramp (about 20 s on 2 cores). Results (iteration summary, trace, learned weights, pictures) go
# to ./results/hopper/; docs/hopper.md explains them.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
"$root/scripts/setup.sh"
"$root/examples/hopper/train.sh"
echo "results: $root/results/hopper"
