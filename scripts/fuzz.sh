#!/usr/bin/env bash
# Builds the frame-decoder fuzz target with clang (libFuzzer + ASan + UBSan) and runs it for a
# bounded time over the committed corpus. New inputs go to a scratch folder, not into the repo.
# Usage: scripts/fuzz.sh [seconds]   (default 60)
set -euo pipefail
case "${1:-}" in -h|--help) sed -n 2,4p "$0"; exit 0 ;; esac
cd "$(dirname "$0")/.."
seconds=${1:-60}
build=build-fuzz
scripts/setup.sh --deps-only
if [ ! -f "$build/CMakeCache.txt" ]; then
  CXX=clang++ CC=clang cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DWAVEBROKER_PROTOCOL_ONLY=ON -DWAVEBROKER_BUILD_FUZZ=ON \
    -DCMAKE_CXX_FLAGS="-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all" >/dev/null
fi
cmake --build "$build" -j "$(nproc)" --target frame_decoder_fuzz
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
"$build/tests/fuzz/frame_decoder_fuzz" -max_total_time="$seconds" -print_final_stats=1 \
  -timeout=5 -rss_limit_mb=2048 "$scratch" tests/fuzz/corpus 2>&1 | tail -n 15
echo "fuzz: ${seconds} s without a crash or sanitizer report"
