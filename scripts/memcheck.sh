#!/usr/bin/env bash
# Memory checks of the packaged FMUs with the soak binary (src/conformance/src/bin/soak.rs):
# 1. natively, the full soak: CYCLES instance lifecycles of each FMU (instantiate,
#    initialize, 100 steps, terminate, free) and a closed loop of LOOP_STEPS steps of
#    1 ms (600000: 10 minutes of simulated time); the resident set size is sampled
#    from /proc/self/statm and must not grow by more than MAX_GROWTH_KIB after warm-up;
# 2. the same under valgrind memcheck: no invalid access, no definitely, indirectly or
#    possibly lost block (exit status 1 otherwise). RSS means nothing under valgrind
#    (its own translation cache grows), so only the native run checks it;
# 3. load and unload (src/conformance/src/bin/reload.rs): RELOAD_CYCLES cycles of unzip,
#    dlopen, instantiate, 100 steps, FMU state, free, dlclose of each FMU, natively
#    (RSS growth at most MAX_GROWTH_KIB per FMU) and under valgrind
#    (VALGRIND_RELOAD_CYCLES): what the FMU allocated must be freed by the time its
#    library is unloaded, so any block left is definitely lost.
#
# Usage: scripts/memcheck.sh   (CYCLES, LOOP_STEPS, VALGRIND_LOOP_STEPS, MAX_GROWTH_KIB,
# RELOAD_CYCLES, VALGRIND_RELOAD_CYCLES override the defaults; the valgrind runs take
# about 2 minutes with them).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"

cycles=${CYCLES:-1000}
loop_steps=${LOOP_STEPS:-600000}
valgrind_loop_steps=${VALGRIND_LOOP_STEPS:-$loop_steps}
max_growth=${MAX_GROWTH_KIB:-1024}
reload_cycles=${RELOAD_CYCLES:-200}
valgrind_reload_cycles=${VALGRIND_RELOAD_CYCLES:-20}

command -v valgrind >/dev/null || { echo "memcheck: valgrind is not installed" >&2; exit 1; }

echo "==> package the FMUs (release) and build the soak binary"
cargo run --release -q -p fmu-build
cargo build -q -p conformance --bin soak --bin reload
soak="${CARGO_TARGET_DIR:-$root/target}/debug/soak"
reload="${CARGO_TARGET_DIR:-$root/target}/debug/reload"

echo "==> native: $cycles cycles per FMU, closed loop of $loop_steps steps (RSS in KiB)"
"$soak" --cycles "$cycles" --loop-steps "$loop_steps" --max-growth-kib "$max_growth"

echo "==> valgrind memcheck: $cycles cycles per FMU, closed loop of $valgrind_loop_steps steps"
valgrind --leak-check=full --errors-for-leak-kinds=definite,indirect,possible \
  --error-exitcode=1 \
  "$soak" --cycles "$cycles" --loop-steps "$valgrind_loop_steps" --max-growth-kib 100000000

echo "==> native: $reload_cycles load/unload (dlclose) cycles per FMU (RSS in KiB)"
"$reload" --cycles "$reload_cycles" --max-growth-kib "$max_growth"

echo "==> valgrind memcheck: $valgrind_reload_cycles load/unload (dlclose) cycles per FMU"
valgrind --leak-check=full --errors-for-leak-kinds=definite,indirect,possible \
  --error-exitcode=1 \
  "$reload" --cycles "$valgrind_reload_cycles" --max-growth-kib 100000000
echo "memcheck: no leak, no memory error"
