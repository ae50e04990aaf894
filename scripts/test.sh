#!/usr/bin/env bash
# Sets up, builds and runs the whole test suite: the host preset (Release),
# the host-asan preset (AddressSanitizer + UndefinedBehaviorSanitizer), and
# the arm-m4f cross build (float and fixed-point images: image checks, QEMU
# smoke runs, instruction counts, processor-in-the-loop runs of both builds),
# and a short fuzz pass of the three fuzz targets (link frame parser, motion CSV
# and estimate pipeline, LCM message decode + validate). The multi-process
# simulation tests need `unshare -n` (root) and skip themselves without it.
# Set SLOSH_SKIP_ASAN=1 to skip the sanitizer build.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
jobs=$(nproc 2>/dev/null || echo 2)
presets=(host)
if [ "${SLOSH_SKIP_ASAN:-0}" != "1" ]; then presets+=(host-asan); fi
presets+=(arm-m4f)
for p in "${presets[@]}"; do
  echo "=== preset $p: configure and build"
  cmake --preset "$p"
  cmake --build --preset "$p" -j "$jobs"
  echo "=== preset $p: tests"
  ctest --preset "$p" -j "$jobs"
done
echo "=== short fuzz pass of the fuzz targets (scripts/fuzz.sh for the long one)"
bash scripts/fuzz.sh 200000 link
bash scripts/fuzz.sh 20000 motion_csv
bash scripts/fuzz.sh 200000 lcm
echo "=== benchmark (figures only, not a test)"
bash scripts/bench.sh --repeat 10
