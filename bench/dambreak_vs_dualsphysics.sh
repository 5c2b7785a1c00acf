#!/usr/bin/env bash
# The 2-D dam break (DualSPHysics' CaseDambreakVal2D, dp = 0.01 m, 21,001 particles, Verlet) timed
# over the whole simulated window [0, T]: this project's solver (bench_dambreak) and, when it is
# there, DualSPHysics 5.4 CPU on its own case, in the same run, runs alternating, on 1 thread, 2
# threads, and 2 threads beside a busy process (`yes`). Prints a markdown table: the median wall
# time over the window of N runs each, steps/s, and the ratio of the wall times side by side.
# Usage: bench/dambreak_vs_dualsphysics.sh [--t-end T=0.2] [--reps N=2] [--build DIR=build]
#   DualSPHysics (built outside this repository from its public source; see docs/results/benchmarks.md):
#   DUALSPHYSICS_BIN  the solver, e.g. .../bin/linux/DualSPHysics5.4CPU_linux64
#   GENCASE_BIN       GenCase_linux64 (not in DualSPHysics' repository: jmdalonso/DualSPHysicsPerformanceTest)
#   DUALSPHYSICS_CASE .../examples/main/01_DamBreak/CaseDambreakVal2D_Def.xml
#   Without them the DualSPHysics columns say "not run".
set -euo pipefail
t_end=0.2 reps=2 build=build
while [ $# -gt 0 ]; do
  case "$1" in
    --t-end) t_end="$2"; shift 2 ;;
    --reps) reps="$2"; shift 2 ;;
    --build) build="$2"; shift 2 ;;
    -h|--help) sed -n 2,14p "$0"; exit 0 ;;
    *) echo "dambreak_vs_dualsphysics.sh: unknown argument $1 (see --help)" >&2; exit 2 ;;
  esac
done
ours="$build/bench/bench_dambreak"
[ -x "$ours" ] || { echo "no $ours: build first (cmake --build $build)" >&2; exit 1; }
work=$(mktemp -d)
busy=""
trap '[ -n "$busy" ] && kill $busy 2>/dev/null; rm -rf "$work"' EXIT
have_dsph=0
if [ -n "${DUALSPHYSICS_BIN:-}" ] && [ -x "${DUALSPHYSICS_BIN:-}" ] && [ -x "${GENCASE_BIN:-}" ] &&
   [ -f "${DUALSPHYSICS_CASE:-}" ]; then
  have_dsph=1
  cp "$DUALSPHYSICS_CASE" "$work/case_Def.xml"
  (cd "$work" && "$GENCASE_BIN" case_Def gen/case -save:all > gencase.log 2>&1) ||
    { cat "$work/gencase.log"; exit 1; }
fi

run_ours() {  # threads -> "steps wall"
  "$ours" "$t_end" "$1" | awk '{print $2, $4}'
}
run_dsph() {  # threads -> "steps wall" (its "Steps of simulation" and "Simulation Runtime")
  rm -rf "$work/out"
  (cd "$work" && "$DUALSPHYSICS_BIN" -cpu -ompthreads:"$1" gen/case out -svres -sv:none \
      -tmax:"$t_end" > run.log 2>&1) || { tail -5 "$work/run.log" >&2; echo "nan nan"; return; }
  awk -F: '/Steps of simulation/ {gsub(/[ ,.]/, "", $2); s = $2}
           /Simulation Runtime/ {gsub(/ sec\./, "", $2); w = $2 + 0}
           END {print s, w}' "$work/run.log"
}
median() { sort -g | awk '{a[NR] = $1} END {print (NR % 2) ? a[(NR + 1) / 2] : (a[NR / 2] + a[NR / 2 + 1]) / 2}'; }

echo "| threads | this solver: steps, wall [s], steps/s | DualSPHysics 5.4: steps, wall [s], steps/s | wall time, DualSPHysics / this solver |"
echo "|---|---|---|---:|"
for mode in 1 2 2busy; do
  threads=${mode%busy}
  [ "$mode" = 2busy ] && { yes > /dev/null & busy=$!; }
  : > "$work/ours" ; : > "$work/dsph"
  for _ in $(seq "$reps"); do
    run_ours "$threads" >> "$work/ours"
    [ $have_dsph = 1 ] && run_dsph "$threads" >> "$work/dsph"
  done
  [ -n "$busy" ] && { kill $busy; wait $busy 2>/dev/null || true; busy=""; }
  o_steps=$(cut -d' ' -f1 "$work/ours" | median); o_wall=$(cut -d' ' -f2 "$work/ours" | median)
  label=$threads; [ "$mode" = 2busy ] && label="2, beside a busy process"
  o=$(awk -v s="$o_steps" -v w="$o_wall" 'BEGIN {printf "%d, %.2f, %.1f", s, w, s / w}')
  if [ $have_dsph = 1 ]; then
    d_steps=$(cut -d' ' -f1 "$work/dsph" | median); d_wall=$(cut -d' ' -f2 "$work/dsph" | median)
    d=$(awk -v s="$d_steps" -v w="$d_wall" 'BEGIN {printf "%d, %.2f, %.1f", s, w, s / w}')
    r=$(awk -v a="$d_wall" -v b="$o_wall" 'BEGIN {printf "%.2fx", a / b}')
  else
    d="not run (DUALSPHYSICS_BIN, GENCASE_BIN, DUALSPHYSICS_CASE unset)"; r="-"
  fi
  echo "| $label | $o | $d | $r |"
done
echo
echo "Window t = 0-$t_end s, median of $reps runs each, runs alternating; $(nproc) cores."
