#!/usr/bin/env bash
# Installs the client library from BUILD_DIR into a fresh prefix, builds examples/c_client (C API)
# and tests/install/cpp_consumer (C++ API) against the installed package only, and runs both
# against a broker started here on a free port. Exit 0 when both succeed.
# Usage: tests/install/check_installed_client.sh BUILD_DIR
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
build="$(cd "$1" && pwd)"
work="$(mktemp -d)"
broker=""
cleanup() { [ -n "$broker" ] && kill "$broker" 2>/dev/null; rm -rf "$work"; }
trap cleanup EXIT
cmake --install "$build" --prefix "$work/prefix" --component Unspecified > "$work/install.log" 2>&1 ||
  { cat "$work/install.log"; exit 1; }
for p in "$root/examples/c_client:c_client" "$root/tests/install/cpp_consumer:cpp_consumer"; do
  src="${p%%:*}" name="${p##*:}"
  cmake -S "$src" -B "$work/$name" -DCMAKE_PREFIX_PATH="$work/prefix" > "$work/$name.log" 2>&1 ||
    { cat "$work/$name.log"; exit 1; }
  cmake --build "$work/$name" >> "$work/$name.log" 2>&1 || { cat "$work/$name.log"; exit 1; }
done
"$build/server/wavebroker" --port 0 --port-file "$work/port" > "$work/broker.log" 2>&1 &
broker=$!
for _ in $(seq 400); do [ -s "$work/port" ] && break; sleep 0.05; done
[ -s "$work/port" ] || { echo "the broker did not report its port within 20 s:"; cat "$work/broker.log"; exit 1; }
port=$(cat "$work/port")
"$work/c_client/c_client" --port "$port" --steps 50
"$work/cpp_consumer/cpp_consumer" "$port"
# The programs link the installed library, not the build tree's.
ldd "$work/c_client/c_client" | grep -q "$work/prefix" || { echo "c_client does not link the installed library"; ldd "$work/c_client/c_client"; exit 1; }
