#!/usr/bin/env bash
# Builds pcl_superquadric (Release) in build/ and runs the tests with ctest.
#   scripts/test.sh           every test (docs/development.md#building-and-testing; .ci/run calls it)
#   scripts/test.sh --quick   the "unit" and "tool" labels only: the quick loop while developing
# Extra arguments go to ctest (e.g. -R fitting). Installs the Debian packages it needs
# (scripts/debian-packages.txt) when they are missing.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
labels=()
if [ "${1:-}" = "--quick" ]; then
  labels=(-L 'unit|tool')
  shift
fi
bash "$root/scripts/build.sh"
build="${PCL_SQ_BUILD_DIR:-$root/build}"
cd "$build"
ctest --output-on-failure -j "${PCL_SQ_JOBS:-$(nproc)}" --timeout 900 "${labels[@]}" "$@"
