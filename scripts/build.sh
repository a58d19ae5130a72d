#!/usr/bin/env bash
# Configures (once) and builds pcl_superquadric in build/ (Release), installing missing Debian packages first.
# Idempotent and quick when everything is up to date. Extra arguments go to the CMake configure step.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bash "$root/scripts/setup.sh"
build="${PCL_SQ_BUILD_DIR:-$root/build}"
jobs="${PCL_SQ_JOBS:-$(nproc)}"
if [ ! -f "$build/CMakeCache.txt" ] || [ $# -gt 0 ]; then
  cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release "$@"
fi
cmake --build "$build" -j "$jobs"
