#!/usr/bin/env bash
# Builds and runs the benchmarks and rewrites docs/results/benchmarks.md with the tables they
# print. The dam break runs beside DualSPHysics when DUALSPHYSICS_BIN, GENCASE_BIN and
# DUALSPHYSICS_CASE name it (bench/dambreak_vs_dualsphysics.sh).
# Usage: scripts/bench.sh   (run it alone on the machine: the tables are timings)
set -euo pipefail
case "${1:-}" in -h|--help) sed -n 2,5p "$0"; exit 0 ;; esac
cd "$(dirname "$0")/.."
scripts/setup.sh
out=docs/results/benchmarks.md
mkdir -p docs/results
{
  echo "# Benchmarks"
  echo
  echo "Regenerate: \`scripts/bench.sh\` (alone on the machine). Written on $(date -u +%Y-%m-%d) at commit $(/usr/bin/python3 -c 'from validation import paths; print(paths.commit())') ($(nproc) cores, $(uname -m)); numbers from one run."
  echo "Broker and clients run as threads of one process over loopback (same kernel path as two processes)."
  echo
  build/bench/bench_step_latency 20000 2
  echo
  echo "## Codec (Google Benchmark)"
  echo
  echo '```'
  build/bench/bench_codec --benchmark_min_time=0.2 2>/dev/null
  echo '```'
  echo
  echo "## SPH dam break beside DualSPHysics"
  echo
  bench/dambreak_vs_dualsphysics.sh --t-end 0.2 --reps 3
  echo
  echo "## SPH neighbour search (20,000-particle 2D lattice, dp = 0.01 m, radius 2h, one thread)"
  echo
  echo '```'
  build/bench/bench_cell_list --benchmark_min_time=0.2 2>/dev/null
  echo '```'
  echo
  echo "## FNPF model against OceanWave3D (stream-function wave, 20 m flume, one thread)"
  echo
  build/bench/bench_fnpf all
} > "$out.tmp"
mv "$out.tmp" "$out"
cat "$out"
