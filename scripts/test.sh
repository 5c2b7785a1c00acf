#!/usr/bin/env bash
# Sets up, builds and runs the whole test suite (GoogleTest through CTest, loopback only).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
cd build
ctest --output-on-failure -j "$(nproc)" --timeout 300
(cd .. && python3 -m pytest validation -q)
