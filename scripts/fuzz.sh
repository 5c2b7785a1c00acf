#!/usr/bin/env bash
# Builds the libFuzzer targets with clang (+ ASan + UBSan) and runs each over its committed corpus:
# frame_decoder_fuzz (every frame and payload decoder) and session_fuzz (a peer's hello and control
# JSON through a session, source building included). New inputs go to a scratch folder, not into
# the repo.
# Usage: scripts/fuzz.sh [seconds]      each target for that long (default 60; CI: 30)
#        scripts/fuzz.sh --runs N       each target for N executions (before a release: 10000000)
set -euo pipefail
case "${1:-}" in -h|--help) sed -n 2,7p "$0"; exit 0 ;; esac
cd "$(dirname "$0")/.."
limit="-max_total_time=${1:-60}"
what="${1:-60} s"
if [ "${1:-}" = "--runs" ]; then
  limit="-runs=${2:?--runs N}"
  what="$2 executions"
fi
build=build-fuzz
scripts/setup.sh --deps-only
if [ ! -f "$build/CMakeCache.txt" ] || grep -q "WAVEBROKER_PROTOCOL_ONLY:BOOL=ON" "$build/CMakeCache.txt"; then
  rm -rf "$build"
  CXX=clang++ CC=clang cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DWAVEBROKER_BUILD_TESTS=OFF -DWAVEBROKER_BUILD_BENCH=OFF -DWAVEBROKER_BUILD_FUZZ=ON \
    -DCMAKE_CXX_FLAGS="-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all" >/dev/null
fi
cmake --build "$build" -j "$(nproc)" --target frame_decoder_fuzz session_fuzz
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
for target in frame_decoder_fuzz:corpus session_fuzz:session_corpus; do
  name=${target%%:*}
  mkdir -p "$scratch/$name"
  echo "fuzz: $name for $what"
  rc=0
  "$build/tests/fuzz/$name" "$limit" -print_final_stats=1 -timeout=20 -rss_limit_mb=2048 \
    "$scratch/$name" "tests/fuzz/${target##*:}" > "$scratch/$name.log" 2>&1 || rc=$?
  if [ $rc -ne 0 ]; then
    tail -n 40 "$scratch/$name.log"
    echo "fuzz: $name found a crash or a sanitizer report (exit $rc)"
    exit 1
  fi
  grep -E "^stat::(number_of_executed_units|peak_rss_mb)" "$scratch/$name.log"
done
echo "fuzz: both targets ran $what each without a crash or sanitizer report"
