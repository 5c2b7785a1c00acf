#!/usr/bin/env bash
# Every example, run from the current commit through the entry point its README gives, and (in
# full) every results page regenerated. Fails at the first example that does not run to its end.
# Usage: scripts/release_check.sh [--short] [--out DIR]
#   --short  every example on a coarse dp for a short simulated time (about 2 minutes; CI runs it):
#            each must exit 0 and write its outputs; the coupled ones get their report.
#   (full)   every example at its own defaults, each judged by its report, then
#            python3 -m validation regenerate (every page of docs/results; hours on 2 cores).
#   --out    where the runs go (default build/release_check)
set -euo pipefail
short=0 out=build/release_check
while [ $# -gt 0 ]; do
  case "$1" in
    --short) short=1; shift ;;
    --out) out="$2"; shift 2 ;;
    -h|--help) sed -n 2,10p "$0"; exit 0 ;;
    *) echo "release_check.sh: unknown argument $1 (see --help)" >&2; exit 2 ;;
  esac
done
cd "$(dirname "$0")/.."
root=$(pwd)
[ -x build/sph_client/sph_client ] || scripts/setup.sh
rm -rf "$out"
mkdir -p "$out"
step() { echo; echo "== $1"; }
need() {  # the files a run must have written
  local d=$1; shift
  for f in "$@"; do [ -s "$d/$f" ] || { echo "release_check: $d/$f missing" >&2; exit 1; }; done
}
data="$root/../shared/data/ciemito_wavemaker2d/EXP_CaseWavemaker2D_CIEMito.txt"

if [ $short = 1 ]; then
  step "dambreak_2d (dp 0.04 m, 0.2 s)"
  build/sph_client/sph_client --case examples/dambreak_2d/case.json --case-dp 0.04 --t-end 0.2 \
      --out "$out/dambreak" > "$out/dambreak.out" 2>&1 || { tail -5 "$out/dambreak.out"; exit 1; }
  need "$out/dambreak" gauges.csv diagnostics.csv run.h5 case.json client.log
  step "full_flume_2d (dp 0.04 m, 0.5 s)"
  build/sph_client/sph_client --case examples/full_flume_2d/case.json --case-dp 0.04 --t-end 0.5 \
      --out "$out/full_flume" > "$out/full_flume.out" 2>&1 || { tail -5 "$out/full_flume.out"; exit 1; }
  need "$out/full_flume" gauges.csv body.csv run.h5
  step "flume_2d (run.sh, dp 0.04 m, 1 period)"
  examples/flume_2d/run.sh --dp 0.04 --periods 1 --out "$out/flume"
  need "$out/flume" gauges.csv broker.h5 verdict.txt gauges.png
  step "floating_box_2d (run.sh, dp 0.04 m, 0.5 s)"
  examples/floating_box_2d/run.sh --dp 0.04 --t-end 0.5 --out "$out/box"
  need "$out/box" body.csv gauges.csv broker.h5 verdict.txt
  step "fnpf_flume (wavebroker sample, 0.24 s)"
  build/server/wavebroker sample --spec examples/fnpf_flume/fnpf.json --depth 0.4 --x 9 \
      --t 0:0.24:0.012 --z=-0.3,0 > "$out/fnpf.csv"
  need "$out" fnpf.csv
else
  step "dambreak_2d"
  build/sph_client/sph_client --case examples/dambreak_2d/case.json --out "$out/dambreak"
  step "flume_2d"
  examples/flume_2d/run.sh --out "$out/flume"
  step "floating_box_2d"
  examples/floating_box_2d/run.sh --out "$out/box"
  /usr/bin/python3 -m validation box "$out/box"
  step "full_flume_2d"
  build/sph_client/sph_client --case examples/full_flume_2d/case.json --out "$out/full_flume"
  step "fnpf_flume (30 periods at x = 9 m)"
  build/server/wavebroker sample --spec examples/fnpf_flume/fnpf.json --depth 0.4 --x 9 \
      --t 0:36:0.012 --z=-0.3,-0.1,0 > "$out/fnpf.csv"
fi
if [ -f "$data" ]; then
  step "replay_ciemito (wavebroker sample at gauge 2)"
  build/server/wavebroker sample --spec examples/replay_ciemito/gauge1.json --x 2.83 \
      --t 0:10:0.025 > "$out/replay.csv"
  need "$out" replay.csv
else
  step "replay_ciemito: skipped (no $data)"
fi
step "python_client.py and the SPH client's stand-in against one broker"
rm -f "$out/port"
build/server/wavebroker --port 0 --port-file "$out/port" --log-level warn &
broker=$!
trap 'kill $broker 2>/dev/null || true' EXIT
for _ in $(seq 200); do [ -s "$out/port" ] && break; sleep 0.05; done
port=$(cat "$out/port")
/usr/bin/python3 examples/python_client.py --port "$port" --steps 100
build/sph_client/sph_client --port "$port" --steps 100 --log-level warn
kill -TERM $broker
wait $broker
trap - EXIT
step "c_client (examples/c_client against the installed package)"
bash tests/install/check_installed_client.sh build
if [ $short = 0 ]; then
  step "every results page (python3 -m validation regenerate)"
  /usr/bin/python3 -m validation regenerate
fi
echo
echo "release_check: every example ran at $(git rev-parse --short HEAD)$([ -n "$(git status --porcelain)" ] && echo ' + uncommitted changes')"
