#!/usr/bin/env bash
# The main job: set up and build, start wavebroker on port 50007, run the SPH client on the
# default scene against it, stop the broker, and judge the run: the paper's empty flume
# (examples/flume_2d: d = 0.4 m, the broker's Stokes-5 wave H = 0.1 m, T = 1.2 s, a 4 m SPH domain
# between an inlet and an outlet with active absorption), dp = 0.02 m, 10 periods (12 s; about 4
# minutes on 2 cores). Leaves run/flume/ (gauges.csv, diagnostics.csv, run.h5, client.log,
# particles.pvd for ParaView; the report's PNGs and verdict.txt) and run/broker.h5, broker.log.
# Environment: WAVEBROKER_PORT (default 50007), DP (default 0.02), PERIODS (default 10).
set -euo pipefail
case "${1:-}" in -h|--help) sed -n 2,8p "$0"; exit 0 ;; esac
cd "$(dirname "$0")/.."
scripts/setup.sh

port=${WAVEBROKER_PORT:-50007}
dp=${DP:-0.02}
periods=${PERIODS:-10}
mkdir -p run
rm -f run/port
build/server/wavebroker --port "$port" --port-file run/port --record run/broker.h5 \
    > run/broker.log 2>&1 &
broker=$!
trap 'kill "$broker" 2>/dev/null || true' EXIT
for _ in $(seq 200); do
  [ -f run/port ] && break
  kill -0 "$broker" 2>/dev/null || { cat run/broker.log >&2; echo "wavebroker did not start (port $port in use? set WAVEBROKER_PORT)" >&2; exit 1; }
  sleep 0.05
done
[ -f run/port ] || { echo "wavebroker did not report its port within 10 s" >&2; exit 1; }

t_end=$(awk -v n="$periods" 'BEGIN { print n * 1.2 }')
status=0
build/sph_client/sph_client --case examples/flume_2d/case.json --case-dp "$dp" --t-end "$t_end" \
    --out run/flume --port "$port" || status=$?
kill -TERM "$broker"
wait "$broker" || true
trap - EXIT
cp run/broker.log run/flume/broker.log
[ "$status" -eq 0 ] || { echo "sph_client failed (exit $status): run/flume/client.log; the broker's record is run/broker.h5" >&2; exit "$status"; }
echo
/usr/bin/python3 -m validation report run/flume || true   # the verdict is the run's, not the job's
echo
echo "Output: run/flume/ (gauges.csv, diagnostics.csv, run.h5, particles.pvd for ParaView, gauges.png,"
echo "kd_along_x.png, fluid.png, verdict.txt, client.log); the broker's record: run/broker.h5."
