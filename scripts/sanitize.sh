#!/usr/bin/env bash
# Sanitizer build: configures build-asan/ with -DPCL_SQ_SANITIZE=ON (AddressSanitizer + UndefinedBehavior-
# Sanitizer, RelWithDebInfo at -O1, no benchmarks) and runs the whole ctest suite there with leak checking, but
# for people_end_to_end (ten minutes of the code the other tests run, which under the sanitizers would take most of
# CI's time).
# Any ASan/UBSan/LSan report fails the test that produced it: the sanitizers exit with status 86 (not 1, which
# the bad-input tests expect), UBSan does not recover. Leaks are checked in every test program (no test turns
# detect_leaks off; test_render's in-process renders are clean since the visualization library keeps Mesa's DRI
# driver loaded, see docs/development.md#rendering-and-the-x-display). scripts/sanitizers/lsan.supp names third-party libraries only, never
# the project's own code (it is empty). Extra arguments go to ctest (e.g. -R tools_).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bash "$root/scripts/setup.sh"
build="${PCL_SQ_ASAN_BUILD_DIR:-$root/build-asan}"
jobs="${PCL_SQ_JOBS:-$(nproc)}"
supp="$root/scripts/sanitizers"
export ASAN_OPTIONS="detect_leaks=1:exitcode=86:halt_on_error=1:abort_on_error=0:strict_string_checks=1:check_initialization_order=1:detect_odr_violation=2${PCL_SQ_ASAN_OPTIONS:+:$PCL_SQ_ASAN_OPTIONS}"
export LSAN_OPTIONS="exitcode=86:suppressions=$supp/lsan.supp:print_suppressions=0"
export UBSAN_OPTIONS="exitcode=86:halt_on_error=1:print_stacktrace=1"
# Tests and tool scripts that are too slow under the sanitizers shorten themselves when this is set.
export PCL_SQ_SANITIZED=1
start=$(date +%s)
if [ ! -f "$build/CMakeCache.txt" ]; then
  cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g" \
    -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O1 -g" -DPCL_SQ_SANITIZE=ON -DPCL_SQ_BUILD_BENCHMARKS=OFF
fi
# gtest_discover_tests runs the (sanitized) test programs at build time: the options above apply there too.
cmake --build "$build" -j "$jobs"
built=$(date +%s)
cd "$build"
status=0
ctest --output-on-failure -j "$jobs" --timeout 1800 -E "^people_end_to_end\$" "$@" || status=$?
end=$(date +%s)
echo "[sanitize] build $((built - start)) s, ctest $((end - built)) s, total $((end - start)) s, status $status"
exit $status
