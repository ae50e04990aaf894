#!/usr/bin/env bash
# Builds and runs the libFuzzer target for the link frame parser (clang,
# ASan + UBSan). Usage: scripts/fuzz.sh [RUNS]   (default 10000000)
# The committed seed corpus is tests/fuzz/corpus; new inputs go to
# build/fuzz/corpus (merge them back with -merge=1 when they add coverage).
set -euo pipefail
cd "$(dirname "$0")/.."
runs="${1:-10000000}"
mkdir -p build/fuzz/corpus
clang -g -O1 -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all \
  -Ifirmware/include -DSLOSH_REAL_DOUBLE=1 \
  tests/fuzz/fuzz_link_parser.c firmware/src/slosh_link.c firmware/src/slosh_link_codec.c \
  firmware/src/slosh_link_codec_q31.c -o build/fuzz/fuzz_link_parser
./build/fuzz/fuzz_link_parser -runs="$runs" -max_len=4096 -print_final_stats=1 \
  build/fuzz/corpus tests/fuzz/corpus 2>&1 | tail -12
