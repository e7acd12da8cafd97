#!/usr/bin/env bash
# The project's main job: the paper's section V study through the packaged FMUs.
# Makes the Python environment for the figures (.venv), then builds and packages
# Puma560.fmu and Aftc.fmu, runs every scenario, prints Tables I and II and the
# paper's claims, and writes tables, claims, time series and figures into
# target/study/ (or --out DIR). Options: --out DIR, --omega X, --loss, --jobs N,
# --quick, --params FILE (see `./run-study.sh --help`).
set -euo pipefail
cd "$(dirname "$0")"
bash tests/setup-venv.sh && cargo run --release -p study --bin study -- "$@"
