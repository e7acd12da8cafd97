#!/usr/bin/env bash
# Fault-injection campaign through the packaged FMUs:
#
#   bash run-campaign.sh FILE [--out DIR] [--jobs N] [--ray ADDRESS] [--resume]
#
# Builds and packages Puma560.fmu and Aftc.fmu and the campaign runner, runs every
# scenario of the campaign file FILE (TOML, see campaigns/example.toml) on all local
# cores (--jobs N: on N threads) or, with --ray HOST:PORT, in batches on that running
# Ray cluster, and writes DIR (default target/campaign/NAME): scenarios.csv,
# summary.json and the figures (PNG). --resume continues an interrupted campaign from
# what DIR holds; Ctrl-C leaves DIR consistent.
set -euo pipefail
cd "$(dirname "$0")"

usage() { sed -n '2,12p' "$0" | sed 's/^# \{0,1\}//'; }
file="" out="" jobs="" ray="" resume=""
while [ $# -gt 0 ]; do
  case "$1" in
    --out) out="${2:?--out needs a folder}"; shift 2 ;;
    --jobs) jobs="${2:?--jobs needs a number}"; shift 2 ;;
    --ray) ray="${2:?--ray needs the address of a running cluster}"; shift 2 ;;
    --resume) resume="--resume"; shift ;;
    -h|--help) usage; exit 0 ;;
    -*) echo "run-campaign.sh: unknown option $1" >&2; usage >&2; exit 2 ;;
    *) [ -z "$file" ] || { echo "run-campaign.sh: one campaign file only" >&2; exit 2; }
       file="$1"; shift ;;
  esac
done
[ -n "$file" ] || { usage >&2; exit 2; }
[ -z "$ray" ] || [ -z "$jobs" ] || { echo "run-campaign.sh: --jobs is for local runs (Ray schedules by the cluster's CPUs)" >&2; exit 2; }

bash tests/setup-venv.sh
cargo run --release -p fmu-build >&2
cargo build --release -p campaign >&2
# Cargo's target folder: ./target unless CARGO_TARGET_DIR says otherwise.
build="${CARGO_TARGET_DIR:-$PWD/target}"
bin="$build/release/campaign"
# Refuses a wrong file or parameter table before anything runs; names the campaign.
name=$("$bin" check "$file" | sed -n 's/^\(.*\): [0-9]* scenarios of .*/\1/p' | tr -c 'A-Za-z0-9._\n-' '_')
# The campaign's folder (the runner's default when --out is not given).
out="${out:-target/campaign/$name}"
if [ -n "$ray" ]; then
  .venv/bin/python scripts/campaign_ray.py "$file" --address "$ray" --out "$out" \
    --binary "$bin" --fmus "$build/fmu" $resume
else
  "$bin" run "$file" --out "$out" ${jobs:+--jobs "$jobs"} $resume
fi
.venv/bin/python scripts/plot_campaign.py "$out"
