#!/usr/bin/env bash
# Runs a test command once more when, and only when, it failed because LeakSanitizer's own tracer crashed at
# exit ("Tracer caught signal 11 ... LeakSanitizer has encountered a fatal error"): an intermittent fault of the
# sanitizer runtime while it stops the process's threads (google/sanitizers#1353), not a finding. A leak report
# ("detected memory leaks"), any other sanitizer report or a failing test fails at once.
#   retry_lsan_tracer_crash.sh command [args...]
set -u
log="$(mktemp)"
trap 'rm -f "$log"' EXIT
for attempt in 1 2; do
  "$@" > "$log" 2>&1
  status=$?
  cat "$log"
  if [ "$status" -eq 0 ]; then exit 0; fi
  if ! grep -q "LeakSanitizer has encountered a fatal error" "$log" || grep -q "detected memory leaks" "$log" ||
     grep -q "\[  FAILED  \]" "$log"; then
    exit "$status"
  fi
  echo "[retry_lsan_tracer_crash] attempt $attempt: LeakSanitizer's tracer crashed at exit (not a leak report)"
done
exit "$status"
