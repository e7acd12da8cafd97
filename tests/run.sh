#!/usr/bin/env bash
# The project's whole test suite: formatting, lints, the Rust tests (physics, control
# laws, the FMI layer through the C ABI of the packaged FMUs) and the importer tests
# (fmpy, fmu-manipulation-toolbox, the SSP runners) in the project's virtual environment.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"

step() { printf '\n==> %s\n' "$*"; }

if [ -f tests/setup-system.sh ]; then
  step "system packages"
  bash tests/setup-system.sh
fi
step "python environment (.venv)"
bash tests/setup-venv.sh

step "cargo fmt --check"
cargo fmt --all -- --check
step "cargo clippy"
cargo clippy --workspace --all-targets -- -D warnings

step "build and package the FMUs"
cargo run --release -p fmu-build

step "cargo test"
cargo test --workspace

step "second importer: the fmi crate (rust-fmi) drives both versions' closed loop"
cargo test --manifest-path src/fmi-crate-check/Cargo.toml

step "importer tests (pytest)"
.venv/bin/python -m pytest tests/python -q
