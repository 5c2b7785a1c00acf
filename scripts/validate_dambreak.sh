#!/usr/bin/env bash
# Dam-break validation: runs examples/dambreak_2d/case.json at dp = 0.02 and 0.01 m
# (validation/scenarios/dambreak.json) and writes docs/results/dambreak.md and dambreak.png:
# the surge front against Koshizuka & Oka / Martin & Moyce and the downstream-wall pressure.
# Usage: scripts/validate_dambreak.sh [--report-only] [--quick] [--runs DIR]   (about 22 min on 1 core)
# Any option is passed to `python3 -m validation regenerate dambreak` (python3 -m validation --help).
set -euo pipefail
case "${1:-}" in -h|--help) sed -n 2,6p "$0"; exit 0 ;; esac
cd "$(dirname "$0")/.."
scripts/setup.sh
/usr/bin/python3 -m validation regenerate dambreak "$@"
