#!/usr/bin/env bash
# Sets up, builds and runs the whole test suite: GoogleTest through CTest (loopback only, ports the
# system picks), the physics runs labelled "long" after the others, and the validation package's
# pytest. Under 10 minutes on 2 cores, also with another busy process.
# Usage: scripts/test.sh [--no-long]     (--no-long: skip the tests labelled "long")
set -euo pipefail
case "${1:-}" in
  -h|--help) sed -n 2,5p "$0"; exit 0 ;;
  --no-long|"") ;;
  *) echo "test.sh: unknown argument $1 (see --help)" >&2; exit 2 ;;
esac
cd "$(dirname "$0")/.."
scripts/setup.sh
(cd build && ctest --output-on-failure -j "$(nproc)" -LE long)
[ "${1:-}" = "--no-long" ] || (cd build && ctest --output-on-failure -j "$(nproc)" -L long)
/usr/bin/python3 -m pytest validation -q
