#!/usr/bin/env bash
# scripts/coaxial_part_groups.py: ground-truth parts that join into one straight tube of one cross-section are
# grouped for pcl_sq_evaluate_segmentation -merge; bent, side-by-side, thinner or distant parts are not; unreadable
# input exits non-zero with a message.
set -u
root="$1"
script="$root/scripts/coaxial_part_groups.py"
command -v python3 > /dev/null || { echo "no python3: skipped"; exit 77; }
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
failures=0; pass=0
check() { # description, expected, file
  local out; out=$(python3 "$script" "$3" 2>&1)
  if [ "$out" = "$2" ]; then pass=$((pass + 1)); else echo "FAIL: $1: got '$out', want '$2'"; failures=$((failures + 1)); fi
}
part() { # label a1 a2 a3 e1 t_x t_y t_z [theta_deg]
  printf '{"label": %s, "a": [%s, %s, %s], "e": [%s, 1.0], "t": [%s, %s, %s], "euler_zyz_deg": [0, %s, 0]}' \
    "$1" "$2" "$3" "$4" "$5" "$6" "$7" "$8" "${9:-0}"
}
truth() { # parts JSON of one object
  printf '{"objects": [{"model_name": "figurine", "parts": [%s]}]}' "$1" > "$work/gt.json"
}
# An upper arm (5, 5, 13) and a forearm (5, 5, 10) on one vertical line, overlapping by 4: one tube.
truth "$(part 3 5 5 13 0.1 0 0 78),$(part 7 5 5 10 0.1 0 0 56)"
check "straight arm" "3+7" "$work/gt.json"
# The same forearm bent by 10 degrees about the elbow.
truth "$(part 3 5 5 13 0.1 0 0 78),$(part 7 5 5 10 0.1 1.74 0 59.2 10)"
check "bent arm" "none" "$work/gt.json"
# Side by side (parallel, 10 mm apart), a thinner one (6 vs 7), one far along the line, other exponents.
truth "$(part 3 5 5 13 0.1 0 0 78),$(part 7 5 5 10 0.1 10 0 56)"
check "side by side" "none" "$work/gt.json"
truth "$(part 4 7 7 17 0.3 0 0 48),$(part 9 6 6 17 0.3 0 0 17)"
check "thinner shank" "none" "$work/gt.json"
truth "$(part 3 5 5 13 0.1 0 0 78),$(part 7 5 5 10 0.1 0 0 40)"
check "a gap along the line" "none" "$work/gt.json"
truth "$(part 3 5 5 13 0.1 0 0 78),$(part 7 5 5 10 0.5 0 0 56)"
check "other exponent" "none" "$work/gt.json"
# Three in a row chain into one group; two objects give two groups.
truth "$(part 3 5 5 13 0.1 0 0 78),$(part 7 5 5 10 0.1 0 0 56),$(part 11 5 5 10 0.1 0 0 37)"
check "a chain of three" "3+7+11" "$work/gt.json"
printf '{"objects": [{"parts": [%s]}, {"parts": [%s]}]}' "$(part 3 5 5 13 0.1 0 0 78),$(part 7 5 5 10 0.1 0 0 56)" \
  "$(part 103 5 5 13 0.1 50 0 78),$(part 107 5 5 10 0.1 50 0 56)" > "$work/gt.json"
check "two objects" "3+7,103+107" "$work/gt.json"
# Bad input.
printf 'not json' > "$work/bad.json"
for f in "$work/bad.json" "$work/missing.json"; do
  out=$(python3 "$script" "$f" 2>&1); rc=$?
  if [ "$rc" -ne 0 ] && echo "$out" | grep -q "cannot read"; then pass=$((pass + 1))
  else echo "FAIL: '$f': exit $rc, '$out'"; failures=$((failures + 1)); fi
done
echo "coaxial_part_groups: $pass passed, $failures failed"
[ "$failures" -eq 0 ]
