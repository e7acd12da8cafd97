#!/usr/bin/env bash
# The FMI tax in instructions rather than seconds (for noisy machines): counts the
# instructions of one lean closed-loop run (a) run_direct_summary and (b)
# run_fmus_summary under valgrind --tool=callgrind, each for two stop times, and
# divides the differences by the number of steps between them, so that loading,
# unzipping and initialization cancel out. Prints instructions per step and (b)/(a).
#
#   bash scripts/bench_callgrind.sh [T1 T2]     (default 5 15 seconds at h = 1 ms)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
t1=${1:-5}
t2=${2:-15}
source scripts/callgrind_common.sh
callgrind_setup fmi_tax
steps=$(python3 -c "print(round(($t2 - $t1) / 1e-3))")
declare -A per_step
for mode in direct fmus; do
  a=$(count "$mode" "$t1")
  b=$(count "$mode" "$t2")
  per_step[$mode]=$(python3 -c "print(($b - $a) / $steps)")
  printf '%-7s %s s: %s instructions, %s s: %s, per step %.0f\n' "$mode" "$t1" "$a" "$t2" "$b" "${per_step[$mode]}"
done
python3 -c "print('FMI tax in instructions (b)/(a): %.3f' % (${per_step[fmus]} / ${per_step[direct]}))"
