# What the callgrind scripts share (sourced, not run): strict mode and the repository
# root as working folder, the check for valgrind, the packaged FMUs, the benchmark
# executable and the instruction counts of runs.
#
#   callgrind_setup BENCH     packages the FMUs and sets $bench to the executable of
#                             `cargo bench -p study --bench BENCH`
#   count MODE STOP [...]     the instructions of `$bench --instructions MODE STOP ...`
#   per_unit NAME N1 N2 UNITS MODE [...]
#                             counts MODE at N1 and N2, prints both, and sets
#                             ${per[NAME]} to the difference divided by UNITS (so that
#                             loading and set-up cancel out); $unit names the unit
#                             (default step)
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
declare -A per

callgrind_setup() {
  command -v valgrind >/dev/null || { echo "valgrind is not installed (apt-get install valgrind)" >&2; exit 1; }
  cargo run --release -q -p fmu-build
  bench=$(cargo bench -p study --bench "$1" --no-run --message-format=json 2>/dev/null |
    python3 -c 'import json,sys
for l in sys.stdin:
    m = json.loads(l)
    if m.get("reason") == "compiler-artifact" and m["target"]["name"] == sys.argv[1] and m.get("executable"):
        print(m["executable"])' "$1")
}

count() {
  valgrind --tool=callgrind --callgrind-out-file=/dev/null "$bench" --instructions "$@" 2>&1 |
    sed -n 's/.*Collected : \([0-9]*\).*/\1/p'
}

per_unit() {
  local name=$1 n1=$2 n2=$3 units=$4 mode=$5
  shift 5
  local a b unit=${unit:-step}
  a=$(count "$mode" "$n1" "$@")
  b=$(count "$mode" "$n2" "$@")
  per[$name]=$(python3 -c "print(($b - $a) / $units)")
  printf "%-9s %s: %s instructions, %s: %s, per %s %.0f\n" "$name" "$n1" "$a" "$n2" "$b" "$unit" "${per[$name]}"
}

# The ratio ${per[$1]} / ${per[$2]} with three decimals.
ratio() {
  python3 -c "print('%.3f' % (${per[$1]} / ${per[$2]}))"
}
