#!/usr/bin/env bash
# Prints the benchmark figures: estimator throughput and controller tick time
# on the host, instructions per tick on the Cortex-M4F (QEMU, -icount) for the
# float build, the fixed-point build and the float build with emulated float
# (an FPU-less core), and the controller image sizes. Builds what is missing.
set -euo pipefail
cd "$(dirname "$0")/.."
[ -x build/host/bin/slosh ] || { cmake --preset host && cmake --build --preset host; }
[ -f build/arm-m4f/slosh_bench_q31.elf ] || { cmake --preset arm-m4f && cmake --build --preset arm-m4f; }
./build/host/bin/slosh bench "$@"
echo
./build/host/bin/slosh bench --planner
for image in slosh_bench slosh_bench_q31 slosh_bench_softfloat; do
  echo
  qemu-system-arm -M mps2-an386 -nographic -monitor none -semihosting-config enable=on,target=native \
    -icount shift=0,sleep=off -kernel "build/arm-m4f/$image.elf"
done
echo
arm-none-eabi-size build/arm-m4f/slosh_controller.elf build/arm-m4f/slosh_controller_q31.elf
bash scripts/check_image.sh build/arm-m4f/slosh_controller.elf
bash scripts/check_image.sh --no-float build/arm-m4f/slosh_controller_q31.elf
