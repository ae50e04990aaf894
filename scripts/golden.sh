#!/usr/bin/env bash
# Regenerates the golden traces in tests/golden/ from the host build (run it
# after an intended behaviour change, review the diff, commit the traces).
#   tick_line_{f64,f32,q31}.txt     the tick on the MCU images' built-in scenario
#   estimator_RD_6.5s_<model>.txt   PMD, PMSD, LMSD, PEN on a measured SCARA motion
set -euo pipefail
cd "$(dirname "$0")/.."
cmake --preset host >/dev/null
cmake --build --preset host --target golden_tick_f64 golden_tick_f32 golden_tick_q31 golden_estimator
bin=build/host/bin
for b in f64 f32 q31; do "$bin/golden_tick_$b" "tests/golden/tick_line_$b.txt"; done
run=tests/data/validation/RD_2D_0.3m_6.5s_720deg
for m in pmd pmsd lmsd pen; do "$bin/golden_estimator" "$m" "$run" "tests/golden/estimator_RD_6.5s_$m.txt"; done
git status --short tests/golden
