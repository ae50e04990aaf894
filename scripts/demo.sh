#!/usr/bin/env bash
# Sets up a fresh machine, builds the host preset and runs the main job on
# built-in defaults: the sloshing height of the paper's six motions with the
# PMD (N = 3) and PEN-tan estimators, as a table and PNG plots in out/demo/,
# then one run of the LCM simulation (controller node, simulated Smart-Six,
# reference liquid plant) on the tilt paper's straight line, in out/sim/.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
cmake --preset host
cmake --build --preset host
./build/host/bin/slosh demo --out-dir out/demo
./build/host/bin/slosh sim --scenario line --tilt on --pivot-at-pendulum --out-dir out/sim
