#!/usr/bin/env bash
# Installs the build tree into a temporary prefix, then configures, builds and runs a downstream project
# that finds it with find_package(pcl_superquadric).
set -euo pipefail
build="$1"
src="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
cmake --install "$build" --prefix "$work/prefix" > "$work/install.log"
# A sanitized build (scripts/sanitize.sh) installs sanitized libraries: the consumer must link the runtimes too,
# with the Eigen allocation setting of the library (see PCL_SQ_SANITIZE in CMakeLists.txt).
flags=()
if grep -q '^PCL_SQ_SANITIZE:BOOL=ON' "$build/CMakeCache.txt" 2>/dev/null; then
  flags=("-DCMAKE_CXX_FLAGS=-fsanitize=address,undefined -DEIGEN_MALLOC_ALREADY_ALIGNED=1"
         -DCMAKE_EXE_LINKER_FLAGS=-fsanitize=address,undefined)
fi
cmake -S "$src" -B "$work/build" -DCMAKE_PREFIX_PATH="$work/prefix" -DCMAKE_BUILD_TYPE=Release "${flags[@]}" \
  > "$work/configure.log" \
  || { cat "$work/configure.log"; exit 1; }
cmake --build "$work/build" > "$work/build.log" || { cat "$work/build.log"; exit 1; }
LD_LIBRARY_PATH="$work/prefix/lib:${LD_LIBRARY_PATH:-}" "$work/build/consumer"
