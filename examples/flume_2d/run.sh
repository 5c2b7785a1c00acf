#!/usr/bin/env bash
# The coupled empty flume (paper section 4): starts wavebroker on a free port, runs the SPH client
# on examples/flume_2d/case.json against it (scripts/run_coupled.sh), waits for both, and leaves
# in DIR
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
    -h|--help) sed -n 2,11p "$0"; exit 0 ;;
    *) echo "run.sh: unknown argument $1 (see --help)" >&2; exit 2 ;;
  esac
done
t_end=$(awk -v n="$periods" 'BEGIN { print n * 1.2 }')
args=(--case "$here/case.json" --dp "$dp" --t-end "$t_end" --out "$out")
[ -n "$source" ] && args+=(--source "$source")
status=0
"$root/scripts/run_coupled.sh" "${args[@]}" || status=$?
exit $status
