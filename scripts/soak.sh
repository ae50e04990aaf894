#!/usr/bin/env bash
# Soak run of the HIL harness: 3.6e6 board ticks (one hour at 1 kHz) of the
# built-in line, back and forth, under QEMU (or on a board with --port DEV),
# and the same table `slosh hil` prints (tick rate held, deadline overruns,
# worst tick, round-trip latency, frames, timeouts, limits). With --trials N
# it injects N host freezes and N link cuts, alternating 2.5 s apart (the
# ticks are raised to fit them), and prints the fault table: trials and those
# with the expected stop, resume and boot. Not run in CI.
# Usage: scripts/soak.sh [--build float|fixed] [--ticks N] [--trials N] [--port DEV [--baud B]] [--fault LIST] [--out-dir D]
set -euo pipefail
cd "$(dirname "$0")/.."
build=float ticks=3600000 out=out/soak link=(--qemu) extra=() trials=0
while [ $# -gt 0 ]; do
  case "$1" in
    --build) build="$2"; shift 2 ;;
    --ticks) ticks="$2"; shift 2 ;;
    --out-dir) out="$2"; shift 2 ;;
    --trials) trials="$2"; shift 2 ;;
    --port) link=(--port "$2"); shift 2 ;;
    *) extra+=("$1"); shift ;;
  esac
done
[ -x build/host/bin/slosh ] || { cmake --preset host >/dev/null && cmake --build --preset host; }
elf=build/arm-m4f/slosh_hil.elf
[ "$build" = fixed ] && elf=build/arm-m4f/slosh_hil_q31.elf
[ -f "$elf" ] || { cmake --preset arm-m4f >/dev/null && cmake --build --preset arm-m4f; }
[ "${link[0]}" = --qemu ] && link+=(--elf "$elf")
if [ "$trials" -gt 0 ]; then
  faults=$(for _ in $(seq "$trials"); do printf 'freeze,cut,'; done)
  extra+=(--fault "${faults%,}")
  need=$((trials * 2 * 2500 + 3000))
  [ "$ticks" -lt "$need" ] && ticks=$need
fi
cmd=(./build/host/bin/slosh hil "${link[@]}" --build "$build" --ticks "$ticks" --out-dir "$out" "${extra[@]}")
if [ "${link[0]}" = --qemu ] && [ "$(id -u)" = 0 ]; then
  # The LCM relay binds every interface: keep it in a private network namespace.
  exec scripts/netns_run.sh "${cmd[@]}"
fi
exec "${cmd[@]}"
