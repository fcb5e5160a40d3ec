#!/usr/bin/env bash
# Installs dependencies, checks formatting, builds everything and runs the whole test suite.
# Usage: deploy/test.sh [extra ctest arguments, e.g. -L unit]
# Environment: KVP_BUILD_DIR (default build/), KVP_JOBS (default: number of cores).
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${KVP_BUILD_DIR:-$root/build}
jobs=${KVP_JOBS:-$(nproc)}

"$root/deploy/install-deps.sh"
"$root/deploy/check-format.sh"
cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
cmake --build "$build" -j "$jobs"
# Benchmarks print tables (tests/bench/README.md); ctest runs only their smoke tests.
ctest --test-dir "$build" --output-on-failure -j "$jobs" --timeout 900 "$@"
