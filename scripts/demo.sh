#!/usr/bin/env bash
# The main job on bundled data: fit a superquadric to a bundled one-sided range-scan-like cloud and write a
# PNG snapshot of the cloud with its fitted superquadric. Outputs go to out/demo/ (or $1).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bash "$root/scripts/build.sh" >/dev/null
bin="${PCL_SQ_BUILD_DIR:-$root/build}/tools"
out="${1:-$root/out/demo}"
mkdir -p "$out"
cloud="$root/data/clouds/superellipsoid_one_sided.pcd"
echo "== fitting a superquadric to $cloud"
"$bin/pcl_sq_fit" "$cloud" "$out/fitted_sq.pcd" -robust -surface "$out/fitted_surface.pcd"
echo "== rendering $out/demo.png"
"$bin/pcl_sq_render" "$cloud" "$out/fitted_sq.pcd" "$out/demo.png"
echo "demo outputs in $out: fitted_sq.pcd fitted_surface.pcd demo.png"
