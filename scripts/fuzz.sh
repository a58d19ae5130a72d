#!/usr/bin/env bash
# Builds the libFuzzer targets (fuzz/, clang, ASan + UBSan) in build-fuzz/ and runs each for N seconds
# (default 60; .ci/run uses 30), one after the other, starting from the seed corpus in fuzz/corpus/<target>/.
# New inputs go to build-fuzz/corpus/<target>/ (kept between runs), crashes to build-fuzz/artifacts/<target>/.
#   scripts/fuzz.sh [seconds] [target ...]
# Prints one line per target: seconds run, executions, and a non-zero exit status when a target crashed.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bash "$root/scripts/setup.sh"
seconds="${1:-60}"
shift || true
build="${PCL_SQ_FUZZ_BUILD_DIR:-$root/build-fuzz}"
jobs="${PCL_SQ_JOBS:-$(nproc)}"
all=(fuzz_object_model fuzz_scene_description fuzz_superquadric_pcd fuzz_pcd_cloud fuzz_label_options)
targets=("$@")
if [ $# -eq 0 ]; then targets=("${all[@]}"); fi

if [ ! -f "$build/CMakeCache.txt" ]; then
  CC=clang CXX=clang++ cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DPCL_SQ_BUILD_FUZZERS=ON \
    -DBUILD_SHARED_LIBS=OFF -DPCL_SQ_BUILD_TOOLS=OFF -DPCL_SQ_BUILD_TESTS=OFF -DPCL_SQ_BUILD_BENCHMARKS=OFF \
    -DPCL_SQ_BUILD_EXAMPLES=OFF -DPCL_SQ_BUILD_VISUALIZATION=OFF
fi
cmake --build "$build" -j "$jobs" --target "${targets[@]}"

# Leaks are checked (libFuzzer's -detect_leaks, on by default with ASan); UBSan stops at the first report.
export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1:strict_string_checks=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-halt_on_error=1:print_stacktrace=1}"
status=0
for t in "${targets[@]}"; do
  corpus="$build/corpus/$t"; artifacts="$build/artifacts/$t/"; log="$build/logs/$t.log"
  mkdir -p "$corpus" "$artifacts" "$(dirname "$log")"
  start=$(date +%s)
  if "$build/fuzz/$t" -max_total_time="$seconds" -timeout=20 -rss_limit_mb=2048 -max_len=65536 -print_final_stats=1 \
       -artifact_prefix="$artifacts" "$corpus" "$root/fuzz/corpus/$t" > "$log" 2>&1; then
    result=ok
  else
    result="CRASH (see $log and $artifacts)"; status=1
  fi
  runs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' | tail -1)
  echo "[fuzz] $t: $result, $(( $(date +%s) - start )) s, ${runs:-?} executions, corpus $(ls "$corpus" | wc -l) files"
done
exit $status
