#!/usr/bin/env bash
# The paper's floating box (section 5; Ren et al. 2015) in the coupled SPH domain: starts
# wavebroker on a free port, runs the SPH client on examples/floating_box_2d/case.json against it
# (scripts/run_coupled.sh), waits for both, and leaves in DIR
#   body.csv     t, x, z, theta_deg (centre of mass and pitch about +y: from +z towards +x),
#                u, w, omega_deg_s, fx, fz, my (the fluid's force and moment), every 0.01 s
#   gauges.csv   eta at WG_in, WG_out and x = 0.9, 3.0, 4.0, 5.5 m, with the broker's target
#   broker.h5    the broker's record; diagnostics.csv, run.h5, particles.pvd (docs/case_files.md)
#   the report: gauges.png, kd_along_x.png, body.png, verdict.txt (python3 -m validation report)
# Against the measured motions: python3 -m validation box DIR
# Usage: examples/floating_box_2d/run.sh [--dp DP] [--out DIR] [--t-end T] [--source SPEC.json]
#   --dp       particle spacing [m] (default 0.02; the paper's 0.01 takes about 45 min here)
#   --t-end    simulated time [s] (default the case's 12 s: the measured 7.07 s after the waves
#              have built up at the box)
#   --source   a wave-source spec file (JSON) instead of the case's Stokes 5th wave
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
case "${1:-}" in -h|--help) sed -n 2,13p "$0"; exit 0 ;; esac
# The defaults first: run_coupled.sh takes the last value of a repeated flag, so the caller's
# --dp, --out, --t-end and --source win; it also refuses unknown flags.
status=0
"$here/../../scripts/run_coupled.sh" --case "$here/case.json" --dp 0.02 \
    --out floating_box_out "$@" || status=$?
exit $status
