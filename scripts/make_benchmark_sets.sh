#!/usr/bin/env bash
# Regenerates the benchmark sets deterministically (isolated, complex, negatives, simple) into out/benchmark_sets
# (or $1), which git ignores. Extra arguments go to pcl_sq_make_sets (see its -h), e.g. -sets simple -seed 7.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bash "$root/scripts/build.sh" >/dev/null
out="${1:-$root/out/benchmark_sets}"
shift || true
"${PCL_SQ_BUILD_DIR:-$root/build}/tools/pcl_sq_make_sets" "$out" -models "$root/data/models" "$@"
echo "benchmark sets in $out (index.json per set)"
