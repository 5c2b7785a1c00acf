#!/usr/bin/env bash
# Dam-break validation (issue: SPH core): runs examples/dambreak_2d/case.json at the given dp
# values (default 0.02 and 0.01 m) to t = 2 s (T = t sqrt(2g/a) = 8.9), then plots the surge front against
# Koshizuka & Oka / Martin & Moyce and the downstream-wall pressure:
#   docs/validation/dambreak.png, docs/validation/dambreak_table.md
# Usage: scripts/validate_dambreak.sh [DP ...]      (dp = 0.01 m takes minutes on 2 cores)
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh --deps-only >/dev/null
/usr/bin/python3 -c "import matplotlib" 2>/dev/null || apt-get install -y python3-matplotlib >/dev/null
cmake --build build -j2 --target sph_client >/dev/null
dps=("$@")
[ ${#dps[@]} -eq 0 ] && dps=(0.02 0.01)
runs=()
mkdir -p build/validation
for dp in "${dps[@]}"; do
  out="build/validation/dambreak_dp${dp}"
  rm -rf "$out"
  start=$(date +%s.%N)
  ./build/sph_client/sph_client --case examples/dambreak_2d/case.json --case-dp "$dp" \
      --out "$out" > "$out.log" 2>&1 || { tail -5 "$out.log"; exit 1; }
  grep -E "case |done:" "$out.log" || true
  end=$(date +%s.%N)
  steps=$(tail -1 "$out/diagnostics.csv" | cut -d, -f2 | cut -d. -f1)
  particles=$(grep -o "[0-9]* fluid + [0-9]* wall" "$out.log" | awk '{print $1 + $4}')
  wall=$(awk -v s="$start" -v e="$end" 'BEGIN { printf "%.0f", e - s }')
  printf 'dp = %s\nsteps = %s\nparticles = %s\nwall = %s\n' "$dp" "$steps" "$particles" "$wall" \
      > "$out/meta.txt"
  runs+=("$out:dp = $dp m")
done
mkdir -p docs/validation
/usr/bin/python3 scripts/plot_dambreak.py docs/validation/dambreak_table.md \
    docs/validation/dambreak.png "${runs[@]}"
