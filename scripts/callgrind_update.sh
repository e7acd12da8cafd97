#!/usr/bin/env bash
# The control update's cost in instructions rather than seconds (for noisy machines):
# counts the instructions of N1 and N2 updates of each configuration of the
# controller_update bench (paper-literal, default, quantized, adaptive) under valgrind
# --tool=callgrind and divides the difference by N2 - N1, so that the set-up cancels
# out. Prints instructions per update and the ratios to the paper-literal update.
#
#   bash scripts/callgrind_update.sh [N1 N2]     (default 1000 5000 updates)
source "$(dirname "$0")/callgrind_common.sh"
n1=${1:-1000}
n2=${2:-5000}
callgrind_setup controller_update
unit=update
for config in paper default quantized adaptive; do
  per_unit "$config" "$n1" "$n2" "$((n2 - n1))" "$config"
  echo "          / paper $(ratio "$config" paper)"
done
