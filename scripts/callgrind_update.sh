#!/usr/bin/env bash
# The control update's cost in instructions rather than seconds (for noisy machines):
# counts the instructions of N1 and N2 updates of each configuration of the
# controller_update bench (paper-literal, default, quantized, adaptive) under valgrind
# --tool=callgrind and divides the difference by N2 - N1, so that the set-up cancels
# out. Prints instructions per update and the ratios to the paper-literal update.
#
#   bash scripts/callgrind_update.sh [N1 N2]     (default 1000 5000 updates)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
n1=${1:-1000}
n2=${2:-5000}
source scripts/callgrind_common.sh
callgrind_setup controller_update
declare -A per_update
for config in paper default quantized adaptive; do
  a=$(count "$config" "$n1")
  b=$(count "$config" "$n2")
  per_update[$config]=$(python3 -c "print(($b - $a) / ($n2 - $n1))")
  printf '%-9s %s updates: %s instructions, %s: %s, per update %.0f, / paper %.3f\n' \
    "$config" "$n1" "$a" "$n2" "$b" "${per_update[$config]}" \
    "$(python3 -c "print(${per_update[$config]} / ${per_update[paper]})")"
done
