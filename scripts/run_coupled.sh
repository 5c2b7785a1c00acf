#!/usr/bin/env bash
# A coupled SPH run: starts wavebroker on a free port, runs sph_client on a case file against it,
# waits for both and leaves in DIR the client's output (gauges.csv, diagnostics.csv, run.h5,
# particles.pvd, body.csv when the case has a body, case.json, client.log; see
# docs/case_files.md) and the broker's record broker.h5 and log broker.log, then judges the run
# (python3 -m validation report DIR: PNGs and verdict.txt). The examples' run.sh scripts call it.
# Usage: scripts/run_coupled.sh --case CASE.json --out DIR [--dp DP] [--t-end T] [--source SPEC.json]
#   --dp       particle spacing [m] (the case's by default)
#   --t-end    simulated time [s] (the case's by default)
#   --source   a wave-source spec file (JSON) instead of the case's or the broker's default
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
case_file="" out="" dp="" t_end="" source=""
while [ $# -gt 0 ]; do
  case "$1" in
    --case) case_file="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    --dp) dp="$2"; shift 2 ;;
    --t-end) t_end="$2"; shift 2 ;;
    --source) source="$2"; shift 2 ;;
    -h|--help) sed -n 2,9p "$0"; exit 0 ;;
    *) echo "run_coupled.sh: unknown argument $1 (see --help)" >&2; exit 2 ;;
  esac
done
[ -n "$case_file" ] && [ -n "$out" ] || { echo "run_coupled.sh: --case and --out are required" >&2; exit 2; }
[ -f "$case_file" ] || { echo "run_coupled.sh: no case file $case_file" >&2; exit 2; }
[ -z "$source" ] || [ -f "$source" ] || { echo "run_coupled.sh: no source file $source" >&2; exit 2; }
build="${WAVEBROKER_BUILD:-$root/build}"
for exe in "$build/server/wavebroker" "$build/sph_client/sph_client"; do
  [ -x "$exe" ] || { echo "run_coupled.sh: $exe not built (run scripts/setup.sh and cmake --build build)" >&2; exit 1; }
done
mkdir -p "$out"
rm -f "$out/port"
"$build/server/wavebroker" --port 0 --port-file "$out/port" --record "$out/broker.h5" \
    --log-level info > "$out/broker.log" 2>&1 &
broker=$!
trap 'kill $broker 2>/dev/null || true' EXIT
for _ in $(seq 100); do [ -s "$out/port" ] && break; sleep 0.1; done
[ -s "$out/port" ] || { echo "run_coupled.sh: the broker did not start (see $out/broker.log)" >&2; exit 1; }
args=(--case "$case_file" --out "$out" --port "$(cat "$out/port")")
[ -n "$dp" ] && args+=(--case-dp "$dp")
[ -n "$t_end" ] && args+=(--t-end "$t_end")
[ -n "$source" ] && args+=(--source "$source")
status=0
"$build/sph_client/sph_client" "${args[@]}" || status=$?
kill -TERM $broker 2>/dev/null || true
wait $broker 2>/dev/null || true
trap - EXIT
if [ "$status" -ne 0 ]; then
  echo "run_coupled.sh: sph_client failed (exit $status): see $out/client.log and $out/broker.log" >&2
  exit $status
fi
(cd "$root" && /usr/bin/python3 -m validation report "$out") || true  # the verdict is the run's
echo "run_coupled.sh: output in $out"
