#!/usr/bin/env bash
# Processor-in-the-loop run: the Cortex-M4F controller image under QEMU in
# lockstep with the host bridge, compared with the host build: the float image
# with the double build (within tolerances), the fixed-point image with the
# host fixed-point build (bit-identical).
# Usage: scripts/pil.sh [--build float|fixed] [--scenario line|stop|law] [more `slosh pil` options]
# Builds what is missing; exits 0 only on a match.
set -euo pipefail
cd "$(dirname "$0")/.."
build=float
args=()
while [ $# -gt 0 ]; do
  case "$1" in
    --build) build="$2"; shift 2 ;;
    *) args+=("$1"); shift ;;
  esac
done
case "$build" in
  float) elf=build/arm-m4f/slosh_pil.elf ;;
  fixed) elf=build/arm-m4f/slosh_pil_q31.elf ;;
  *) echo "pil.sh: --build: float or fixed" >&2; exit 2 ;;
esac
[ -x build/host/bin/slosh ] || { cmake --preset host >/dev/null && cmake --build --preset host; }
[ -f "$elf" ] || { cmake --preset arm-m4f >/dev/null && cmake --build --preset arm-m4f; }
exec ./build/host/bin/slosh pil --build "$build" --elf "$elf" "${args[@]}"
