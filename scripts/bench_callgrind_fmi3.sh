#!/usr/bin/env bash
# The FMI 2.0 and FMI 3.0 taxes in instructions rather than seconds (for noisy machines):
# counts the instructions of one lean closed-loop run (a) run_direct_summary, (b)
# run_fmus_summary (FMI 2.0) and (c) run_fmus3_summary (FMI 3.0) under valgrind
# --tool=callgrind, each for two stop times, and divides the differences by the number of
# steps between them, so that loading, unzipping and initialization cancel out.
#
#   bash scripts/bench_callgrind_fmi3.sh [T1 T2 [DIR]]   (default 5 15 seconds at h = 1 ms)
#
# With DIR (a copy of target/fmu made before a change: the FMI 2.0 FMUs, and the FMI 3.0
# ones in DIR/fmi3), both loops are also counted on the FMUs of DIR, so a change reads
# as instructions per step before -> after, for both versions side by side.
source "$(dirname "$0")/callgrind_common.sh"
t1=${1:-5}
t2=${2:-15}
against=${3:-}
callgrind_setup fmi3_tax
steps=$(python3 -c "print(round(($t2 - $t1) / 1e-3))")
for mode in direct fmi2 fmi3; do
  per_unit "$mode" "$t1" "$t2" "$steps" "$mode"
done
echo "in instructions: FMI 2.0 (b)/(a) $(ratio fmi2 direct), FMI 3.0 (c)/(a) $(ratio fmi3 direct), (c)/(b) $(ratio fmi3 fmi2)"
if [ -n "$against" ]; then
  for mode in fmi2 fmi3; do
    per_unit "$mode@DIR" "$t1" "$t2" "$steps" "$mode" "$against"
  done
  for v in fmi2 fmi3; do
    echo "$v on $against -> this build: $(python3 -c "print('%.0f -> %.0f instructions per step, tax %.3f -> %.3f' % (${per[$v@DIR]}, ${per[$v]}, ${per[$v@DIR]} / ${per[direct]}, ${per[$v]} / ${per[direct]}))")"
  done
fi
