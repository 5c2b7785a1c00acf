#!/usr/bin/env bash
# The coupled empty flume (paper section 4): starts wavebroker on a free port, runs the SPH client
# on examples/flume_2d/case.json against it, waits for both, and leaves in DIR
#   gauges.csv   eta at WG_in, WG_out and x = 1, 2, 3 m, with the broker's target at each
#   broker.h5    the broker's record (boundary values, absorption corrections, live checks)
#   diagnostics.csv, run.h5, particles.pvd (see docs/case_files.md)
# Usage: examples/flume_2d/run.sh [--dp DP] [--periods N] [--out DIR] [--source SPEC.json]
#   --dp       particle spacing [m] (default 0.02; 0.4 m and 4.8 m must be whole multiples)
#   --periods  simulated time in periods of T = 1.2 s (default 10)
#   --source   a wave-source spec file (JSON) instead of the broker's default Stokes 5th wave
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
dp=0.02 periods=10 out=flume_out source=""
while [ $# -gt 0 ]; do
  case "$1" in
    --dp) dp="$2"; shift 2 ;;
    --periods) periods="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    --source) source="$2"; shift 2 ;;
    -h|--help) sed -n 2,10p "$0"; exit 0 ;;
    *) echo "run.sh: unknown argument $1 (see --help)" >&2; exit 2 ;;
  esac
done
build="${WAVEBROKER_BUILD:-$root/build}"
for exe in "$build/server/wavebroker" "$build/sph_client/sph_client"; do
  [ -x "$exe" ] || { echo "run.sh: $exe not built (run scripts/setup.sh and cmake --build build)" >&2; exit 1; }
done
mkdir -p "$out"
rm -f "$out/port"
"$build/server/wavebroker" --port 0 --port-file "$out/port" --record "$out/broker.h5" \
    --log-level info > "$out/broker.log" 2>&1 &
broker=$!
trap 'kill $broker 2>/dev/null || true' EXIT
for _ in $(seq 100); do [ -s "$out/port" ] && break; sleep 0.1; done
[ -s "$out/port" ] || { echo "run.sh: the broker did not start (see $out/broker.log)" >&2; exit 1; }
t_end=$(awk -v n="$periods" 'BEGIN { print n * 1.2 }')
args=(--case "$here/case.json" --case-dp "$dp" --t-end "$t_end" --out "$out" --port "$(cat "$out/port")")
[ -n "$source" ] && args+=(--source "$(cat "$source")")
status=0
"$build/sph_client/sph_client" "${args[@]}" || status=$?
kill -TERM $broker 2>/dev/null || true
wait $broker 2>/dev/null || true
trap - EXIT
grep "\[checks\]" "$out/broker.log" | tail -1 || true
echo "run.sh: output in $out (gauges.csv, broker.h5, diagnostics.csv, particles.pvd)"
exit $status
