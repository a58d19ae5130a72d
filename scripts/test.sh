#!/usr/bin/env bash
# Builds pcl_superquadric (Release) in build/ and runs every test with ctest.
# Installs the Debian packages it needs (scripts/debian-packages.txt) when they are missing.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bash "$root/scripts/build.sh"
build="${PCL_SQ_BUILD_DIR:-$root/build}"
cd "$build"
ctest --output-on-failure -j "${PCL_SQ_JOBS:-$(nproc)}" --timeout 900
