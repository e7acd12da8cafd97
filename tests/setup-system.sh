#!/usr/bin/env bash
# Installs the Debian packages the test suite needs beyond the Rust toolchain and Python:
# - libtbb12: the Ecos co-simulation engine (PyPI's ecospy) links its binaries against
#   Intel TBB and does not ship it.
# - libclang-dev: the second Rust importer of the tests (the `fmi` crate, in
#   src/fmi-crate-check) generates its FMI bindings with bindgen (`fmi-sys`), which
#   loads libclang at build time. Nothing that builds the FMUs needs it.
# Idempotent: installs only what is missing; runs `apt-get update` only when an install
# fails (a fresh machine's package lists may be empty or old). Needs root (CI runs as root).
set -euo pipefail

packages=(libtbb12 libclang-dev)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi

sudo=()
if [ "$(id -u)" -ne 0 ]; then
  if command -v sudo >/dev/null; then
    sudo=(sudo)
  else
    echo "setup-system: ${missing[*]} missing and not root; install them by hand" >&2
    exit 1
  fi
fi

export DEBIAN_FRONTEND=noninteractive
if ! "${sudo[@]}" apt-get install -y --no-install-recommends "${missing[@]}"; then
  "${sudo[@]}" apt-get update
  "${sudo[@]}" apt-get install -y --no-install-recommends "${missing[@]}"
fi
