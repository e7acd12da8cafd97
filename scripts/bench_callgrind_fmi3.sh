#!/usr/bin/env bash
# The FMI 2.0 and FMI 3.0 taxes in instructions rather than seconds (for noisy machines):
# counts the instructions of one lean closed-loop run (a) run_direct_summary, (b)
# run_fmus_summary (FMI 2.0) and (c) run_fmus3_summary (FMI 3.0) under valgrind
# --tool=callgrind, each for two stop times, and divides the differences by the number of
# steps between them, so that loading, unzipping and initialization cancel out.
#
#   bash scripts/bench_callgrind_fmi3.sh [T1 T2 [DIR]]   (default 5 15 seconds at h = 1 ms)
#
# With DIR (a copy of target/fmu/fmi3 made before a change), the FMI 3.0 loop is also
# counted on the FMUs of DIR, so a change reads as instructions per step before -> after.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
t1=${1:-5}
t2=${2:-15}
against=${3:-}
source scripts/callgrind_common.sh
callgrind_setup fmi3_tax
steps=$(python3 -c "print(round(($t2 - $t1) / 1e-3))")
declare -A per_step
modes=(direct fmi2 fmi3)
[ -n "$against" ] && modes+=(against)
for mode in "${modes[@]}"; do
  if [ "$mode" = against ]; then
    a=$(count fmi3 "$t1" "$against")
    b=$(count fmi3 "$t2" "$against")
  else
    a=$(count "$mode" "$t1")
    b=$(count "$mode" "$t2")
  fi
  per_step[$mode]=$(python3 -c "print(($b - $a) / $steps)")
  printf '%-7s %s s: %s instructions, %s s: %s, per step %.0f\n' "$mode" "$t1" "$a" "$t2" "$b" "${per_step[$mode]}"
done
python3 -c "print('in instructions: FMI 2.0 (b)/(a) %.3f, FMI 3.0 (c)/(a) %.3f, (c)/(b) %.3f' % (${per_step[fmi2]} / ${per_step[direct]}, ${per_step[fmi3]} / ${per_step[direct]}, ${per_step[fmi3]} / ${per_step[fmi2]}))"
if [ -n "$against" ]; then
  python3 -c "print('FMI 3.0 on %s: (d)/(a) %.3f; FMI 3.0 per step beyond the direct loop: %.0f -> %.0f instructions' % ('$against', ${per_step[against]} / ${per_step[direct]}, ${per_step[against]} - ${per_step[direct]}, ${per_step[fmi3]} - ${per_step[direct]}))"
fi
