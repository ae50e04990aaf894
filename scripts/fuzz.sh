#!/usr/bin/env bash
# Builds and runs the libFuzzer targets (clang, ASan + UBSan):
#   link        the link frame parser and both payload codecs (fuzz_link_parser.c)
#   motion_csv  the motion-CSV parser and the estimate pipeline (fuzz_motion_csv.cpp)
#   lcm         decode + validate of every LCM message type of the simulation (fuzz_lcm_messages.c)
# Usage: scripts/fuzz.sh [RUNS] [TARGET]   (RUNS default 10000000, TARGET link,
# motion_csv, lcm or all, default all). Extra libFuzzer flags: FUZZ_FLAGS="...".
# The committed seed corpora are tests/fuzz/corpus (link) and
# tests/fuzz/corpus_motion_csv; new inputs go to build/fuzz/corpus_<target>
# (merge them back with -merge=1 when they add coverage).
set -euo pipefail
cd "$(dirname "$0")/.."
runs="${1:-10000000}"
target="${2:-all}"
case "$target" in link|motion_csv|lcm|all) ;; *) echo "unknown target '$target' (link, motion_csv, lcm, all)" >&2; exit 2;; esac
flags=(-g -O1 -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all)
mkdir -p build/fuzz

build_link() {
  clang "${flags[@]}" -Ifirmware/include -DSLOSH_REAL_DOUBLE=1 \
    tests/fuzz/fuzz_link_parser.c firmware/src/slosh_link.c firmware/src/slosh_link_codec.c \
    firmware/src/slosh_link_codec_q31.c -o build/fuzz/fuzz_link_parser
}

build_motion_csv() {
  # The double firmware (float sources, the fixed-point twin and its designer)
  # and the host library's parser, differentiation and estimate runs
  # (objects in build/fuzz/obj_motion_csv).
  local obj=build/fuzz/obj_motion_csv objs=() f
  local cflags=("${flags[@]/-fsanitize=fuzzer,/-fsanitize=fuzzer-no-link,}")
  local inc=(-Ifirmware/include -Ifirmware/design/include -DSLOSH_REAL_DOUBLE=1)
  mkdir -p "$obj"
  for f in firmware/src/*.c firmware/design/slosh_qdesign.c firmware/generated/slosh_fx_tables.c; do
    clang "${cflags[@]}" -std=c11 "${inc[@]}" -ffp-contract=off -c "$f" -o "$obj/$(basename "$f" .c).o"
    objs+=("$obj/$(basename "$f" .c).o")
  done
  for f in motion motion_csv differentiate estimate_run; do
    clang++ "${cflags[@]}" -std=c++17 "${inc[@]}" -Ihost_tools/lib -I/usr/include/eigen3 \
      -c "host_tools/lib/$f.cpp" -o "$obj/$f.o"
    objs+=("$obj/$f.o")
  done
  clang++ "${flags[@]}" -std=c++17 "${inc[@]}" -Ihost_tools/lib -I/usr/include/eigen3 \
    tests/fuzz/fuzz_motion_csv.cpp "${objs[@]}" -lm -o build/fuzz/fuzz_motion_csv
}

build_lcm() {
  # The message types' C code from lcm-gen (as the CMake build generates it).
  local gen=build/fuzz/lcm_gen
  mkdir -p "$gen/lcmtypes"
  lcm-gen -c --c-cpath "$gen" --c-hpath "$gen/lcmtypes" --cinclude lcmtypes lcm_types/*.lcm
  clang "${flags[@]}" -std=c11 -I"$gen" -Isim/nodes -Ifirmware/include tests/fuzz/fuzz_lcm_messages.c sim/nodes/msg_check.c \
    "$gen"/slosh_*.c -llcm -lm -o build/fuzz/fuzz_lcm_messages
}

# run NAME MAX_LEN SEED_CORPUS
run() {
  mkdir -p "build/fuzz/corpus_$1"
  # shellcheck disable=SC2086
  "./build/fuzz/fuzz_$2" -runs="$runs" -max_len="$3" -print_final_stats=1 ${FUZZ_FLAGS:-} \
    "build/fuzz/corpus_$1" "$4" 2>&1 | tail -12
}

if [ "$target" = link ] || [ "$target" = all ]; then
  echo "=== fuzz_link_parser, $runs runs"
  build_link
  run link link_parser 4096 tests/fuzz/corpus
fi
if [ "$target" = motion_csv ] || [ "$target" = all ]; then
  echo "=== fuzz_motion_csv, $runs runs"
  build_motion_csv
  run motion_csv motion_csv 4096 tests/fuzz/corpus_motion_csv
fi
if [ "$target" = lcm ] || [ "$target" = all ]; then
  echo "=== fuzz_lcm_messages, $runs runs"
  build_lcm
  run lcm lcm_messages 50000 tests/fuzz/corpus_lcm
fi
