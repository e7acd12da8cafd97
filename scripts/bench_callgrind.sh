#!/usr/bin/env bash
# The FMI tax in instructions rather than seconds (for noisy machines): counts the
# instructions of one lean closed-loop run (a) run_direct_summary and (b)
# run_fmus_summary under valgrind --tool=callgrind, each for two stop times, and
# divides the differences by the number of steps between them, so that loading,
# unzipping and initialization cancel out. Prints instructions per step and (b)/(a).
#
#   bash scripts/bench_callgrind.sh [T1 T2]     (default 5 15 seconds at h = 1 ms)
source "$(dirname "$0")/callgrind_common.sh"
t1=${1:-5}
t2=${2:-15}
callgrind_setup fmi_tax
steps=$(python3 -c "print(round(($t2 - $t1) / 1e-3))")
for mode in direct fmi2; do
  per_unit "$mode" "$t1" "$t2" "$steps" "$mode"
done
echo "FMI tax in instructions (b)/(a): $(ratio fmi2 direct)"
