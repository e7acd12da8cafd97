# What the callgrind scripts share (sourced, not run): the check for valgrind, the
# packaged FMUs, the benchmark executable and the instruction count of one run.
#
#   callgrind_setup BENCH     packages the FMUs and sets $bench to the executable of
#                             `cargo bench -p study --bench BENCH`
#   count MODE STOP [...]     the instructions of `$bench --instructions MODE STOP ...`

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
