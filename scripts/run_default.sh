#!/usr/bin/env bash
# The main job: set up and build, start wavebroker on port 50007, run the SPH client on the
# default scene against it, stop the broker with SIGTERM, and show what was recorded.
#
# Default scene: the paper's empty flume, coarse (examples/flume_2d/case.json at dp = 0.025 m):
# d = 0.4 m, a 4 m SPH domain (two wavelengths) between an inlet and an outlet of 8 buffer
# layers, fed by the broker's Stokes-5 wave H = 0.1 m, T = 1.2 s (2-period ramp) with active
# absorption, coupling step 0.01 s, 6 periods (7.2 s, a few minutes on 2 cores). The gauges
# (WG_in, WG_out, x = 1, 2, 3 m) against the target wave are in run/flume/gauges.csv; the broker
# logs its live accuracy checks once per period.
#
# Environment: WAVEBROKER_PORT (default 50007), DP (default 0.025), PERIODS (default 6).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh

port=${WAVEBROKER_PORT:-50007}
dp=${DP:-0.025}
periods=${PERIODS:-6}
mkdir -p run
rm -f run/port
build/server/wavebroker --port "$port" --port-file run/port --record run/default.h5 &
broker=$!
trap 'kill "$broker" 2>/dev/null || true' EXIT
for _ in $(seq 100); do
  [ -f run/port ] && break
  kill -0 "$broker" 2>/dev/null || { echo "wavebroker did not start (port $port in use? set WAVEBROKER_PORT)" >&2; exit 1; }
  sleep 0.05
done
[ -f run/port ] || { echo "wavebroker did not report its port within 5 s" >&2; exit 1; }

t_end=$(awk -v n="$periods" 'BEGIN { print n * 1.2 }')
status=0
build/sph_client/sph_client --case examples/flume_2d/case.json --case-dp "$dp" --t-end "$t_end" \
    --out run/flume --port "$port" || status=$?
kill -TERM "$broker"
wait "$broker" || true
trap - EXIT
[ "$status" -eq 0 ] || { echo "sph_client failed (exit $status); the broker's record is run/default.h5" >&2; exit "$status"; }

echo
echo "SPH output in run/flume/ (gauges.csv, diagnostics.csv, run.h5, particles.pvd for ParaView)."
echo "Recorded by the broker to run/default.h5:"
h5ls -r run/default.h5 | sed 's/^/  /'
