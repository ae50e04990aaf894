#!/usr/bin/env bash
# Processor-in-the-loop run: the Cortex-M4F controller image under QEMU in
# lockstep with the host bridge, compared with the host build.
# Usage: scripts/pil.sh [--build float|fixed] [--scenario line|stop] [more `slosh pil` options]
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
if [ "$build" != "float" ]; then
  echo "pil.sh: --build $build: only the float build exists so far (the fixed-point twin is not written yet)" >&2
  exit 2
fi
[ -x build/host/bin/slosh ] || { cmake --preset host >/dev/null && cmake --build --preset host; }
[ -f build/arm-m4f/slosh_pil.elf ] || { cmake --preset arm-m4f >/dev/null && cmake --build --preset arm-m4f; }
exec ./build/host/bin/slosh pil --elf build/arm-m4f/slosh_pil.elf "${args[@]}"
