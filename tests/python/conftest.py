"""Fixtures of the Python importer tests: the packaged FMU and the Rust reference runs.

Run with ``.venv/bin/python -m pytest tests/python`` (``bash tests/setup-venv.sh`` makes the
venv). The FMU is expected in ``target/fmu`` (or ``$CARGO_TARGET_DIR/fmu``); it is (re)built
once per session with ``cargo run --release -p fmu-build`` when it is missing or older than the
sources it is built from. Set ``PUMA560_FMU`` to test another copy without building.
"""

import os
from pathlib import Path

import pytest

import build_support
from build_support import cargo, target_dir

ROOT = build_support.ROOT

# What Puma560.fmu is built from: a newer file here means the archive is stale.
SOURCES = [
    "Cargo.toml",
    "Cargo.lock",
    "src/puma560",
    "src/fmi2-export",
    "src/fmu-models",
    "src/puma560-fmu",
    "fmu-build/src",
    "fmu-build/Cargo.toml",
]


def newest_source_mtime() -> float:
    return build_support.newest_source_mtime(SOURCES)



@pytest.fixture(scope="session")
def fmu_path() -> str:
    override = os.environ.get("PUMA560_FMU")
    if override:
        return override
    path = target_dir() / "fmu" / "Puma560.fmu"
    if not path.is_file() or path.stat().st_mtime < newest_source_mtime():
        cargo("run", "--release", "-p", "fmu-build", "--bin", "fmu-build")
    assert path.is_file(), f"{path} was not built"
    return str(path)


def read_csv(path: Path):
    """Rows of floats and the header of a CSV written by `reference-plant`."""
    lines = path.read_text().splitlines()
    header = lines[0].split(",")
    rows = [[float(x) for x in line.split(",")] for line in lines[1:] if line]
    return header, rows


@pytest.fixture(scope="session")
def reference(tmp_path_factory):
    """`reference(signal, stop)`: the Rust reference run of the physics crate (no FMI) for
    the documented experiment with that input, as (header, rows); cached per session."""
    cache = {}
    folder = tmp_path_factory.mktemp("reference")

    def run(signal: str = "sine", stop: float = 12.0):
        key = (signal, stop)
        if key not in cache:
            out = folder / f"{signal}-{stop}.csv"
            cargo(
                "run", "--release", "-q", "-p", "cosim", "--bin", "reference-plant", "--",
                str(out), "--signal", signal, "--stop", repr(stop),
            )
            cache[key] = read_csv(out)
        return cache[key]

    return run
