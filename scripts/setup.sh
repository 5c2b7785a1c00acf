#!/usr/bin/env bash
# Installs the Debian packages wavebroker builds with, then configures and builds it.
# Quick when everything is present: apt is only called for packages that are missing.
# Usage: scripts/setup.sh [--deps-only] [build-dir]   (default build dir: build)
set -euo pipefail
cd "$(dirname "$0")/.."
case "${1:-}" in -h|--help) sed -n 2,4p "$0"; exit 0 ;; esac
deps_only=0
if [ "${1:-}" = "--deps-only" ]; then deps_only=1; shift; fi
build_dir=${1:-build}

packages=(
  g++ cmake make pkg-config          # tool chain
  libboost-dev                       # Boost.Asio (header-only in Boost 1.74)
  libeigen3-dev                      # small dense/sparse linear algebra
  nlohmann-json3-dev                 # handshake/control payloads, case files
  libspdlog-dev                      # logging (brings libfmt-dev)
  libhdf5-dev                        # records (HDF5 C++ API)
  libcli11-dev                       # command lines
  libgtest-dev libgmock-dev          # tests
  libbenchmark-dev                   # bench/
  clang libclang-rt-14-dev           # libFuzzer target for the frame decoder
  python3                            # examples/python_client.py (standard library only)
  hdf5-tools                         # h5ls/h5dump to look into records
  python3-numpy python3-scipy python3-matplotlib python3-h5py python3-pytest  # validation/ (pages, run reports, its tests)
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}"
  sudo_cmd=""
  [ "$(id -u)" -eq 0 ] || sudo_cmd="sudo"
  export DEBIAN_FRONTEND=noninteractive
  $sudo_cmd apt-get update -qq
  $sudo_cmd apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

[ "$deps_only" -eq 1 ] && exit 0

cmake -S . -B "$build_dir" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$build_dir" -j "$(nproc)"
