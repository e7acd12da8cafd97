"""Shared pieces of the closed-loop importer tests (test_closed_loop_fmpy.py, test_ssp.py):
the packaged files, the Rust master's reference runs and the comparisons.

The reference runs come from the Rust master of the project driving the same packaged FMUs
through their C ABI: ``cargo run --release -p cosim --bin closed-loop`` (see
src/cosim/src/bin/closed-loop.rs), Gauss-Seidel in the interface page's order by default,
or with ``--jacobi --as fmpy-ssp|ecos|libcosim`` the Jacobi loop of an SSP runner, with that
runner's first exchange and clock reproduced to the bit.
"""

import io
import math
import re
import subprocess
import zipfile
from pathlib import Path

import numpy as np
import pytest

import build_support
from build_support import cargo, target_dir

ROOT = build_support.ROOT
OMEGA = math.pi / 5
# The scenario of the SSP's parameter set "paper1" and of the tests: fault 1 of the paper,
# the arm starting on the reference.
PAPER1 = ["fault_scenario=paper1", f"qd0[2]={-OMEGA!r}"]
FAULT_TIME = 10.0
DETECTION_WINDOW = 0.05  # s: the fault on actuator 1 must be flagged within 50 ms
RMSE_BOUND = 1e-3  # rad, every joint

# What the packaged files are built from: a newer file here means they are stale.
SOURCES = [
    "Cargo.toml",
    "Cargo.lock",
    "src",
    "fmu-build/src",
    "fmu-build/Cargo.toml",
    "ssp/SystemStructure.ssd",
]
PACKAGED = ["Puma560.fmu", "Aftc.fmu", "ClosedLoop.ssp"]


def newest_source_mtime() -> float:
    return build_support.newest_source_mtime(SOURCES)



@pytest.fixture(scope="session")
def packaged() -> dict:
    """Paths of Puma560.fmu, Aftc.fmu and ClosedLoop.ssp, (re)built once per session with
    ``cargo run --release -p fmu-build`` when one is missing or older than its sources."""
    folder = target_dir() / "fmu"
    paths = {name: folder / name for name in PACKAGED}
    oldest = min((p.stat().st_mtime for p in paths.values() if p.is_file()), default=None)
    if oldest is None or len([p for p in paths.values() if p.is_file()]) < len(paths) \
            or oldest < newest_source_mtime():
        cargo("run", "--release", "-p", "fmu-build")
    for p in paths.values():
        assert p.is_file(), f"{p} was not built"
    return paths


def read_trajectory(path):
    """The CSV of the closed-loop CLI (or of examples/fmpy_closed_loop.py) as arrays."""
    data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    return {
        "time": data[:, 0],
        "q": data[:, 1:4],
        "tau": data[:, 4:7],
        "detected": data[:, 7:10] != 0,
    }


@pytest.fixture(scope="session")
def rust_run(packaged, tmp_path_factory):
    """``rust_run(*args)``: the Rust master's trajectory for the CLI arguments ``args``
    (e.g. ``"--jacobi", "--as", "ecos"``) on the packaged FMUs, fault 1 and the arm on the
    reference unless ``plant=`` says otherwise; cached per session."""
    cache = {}
    folder = tmp_path_factory.mktemp("rust")
    cargo("build", "--release", "-q", "-p", "cosim", "--bin", "closed-loop")
    binary = target_dir() / "release" / "closed-loop"

    def run(*args, plant=tuple(PAPER1), stop=30.0):
        key = (args, tuple(plant), stop)
        if key not in cache:
            out = folder / f"run{len(cache)}.csv"
            cli = ["--out", str(out), "--stop", repr(stop), "--fmu-dir", str(packaged["Puma560.fmu"].parent)]
            for p in plant:
                cli += ["--plant", p]
            result = subprocess.run([str(binary), *cli, *args], capture_output=True, text=True)
            assert result.returncode == 0, f"closed-loop {' '.join(cli + list(args))}: {result.stderr}"
            cache[key] = read_trajectory(out)
        return cache[key]

    return run


def paper_reference(t):
    """The controller's default reference q_ref(t), n x 3 (ftc::paper_reference)."""
    c, s = np.cos(OMEGA * t), np.sin(OMEGA * t)
    return np.column_stack([c - 1.0, -s, c - 1.0])


def rmse(time, q):
    """RMSE per joint of the tracking error q(t_k) - q_ref(t_k)."""
    return np.sqrt(np.mean((q - paper_reference(time)) ** 2, axis=0))


def first_detections(time, detected):
    """The first time each joint's flag is up, or None."""
    out = []
    for i in range(3):
        k = np.flatnonzero(detected[:, i])
        out.append(float(time[k[0]]) if k.size else None)
    return out


def assert_fault_1_isolated(time, detected):
    """Actuator 1 flagged within 50 ms after the fault and from then on; 2 and 3 never;
    no flag before the fault."""
    after = time >= FAULT_TIME - 1e-9
    k = np.flatnonzero(detected[after, 0])
    assert k.size, "the fault on actuator 1 is never detected"
    t1 = time[after][k[0]]
    assert FAULT_TIME <= t1 <= FAULT_TIME + DETECTION_WINDOW, f"actuator 1 detected at {t1} s"
    assert detected[after][k[0]:, 0].all(), "the flag of actuator 1 drops after the detection"
    before = first_detections(time[~after], detected[~after])
    assert before[0] is None, f"actuator 1 flagged at {before[0]} s before the fault"
    assert not detected[:, 1].any(), "actuator 2 wrongly flagged"
    assert not detected[:, 2].any(), "actuator 3 wrongly flagged"
    return t1


def integer_enumerations(fmu_bytes: bytes) -> bytes:
    """A copy of an FMU whose modelDescription declares its Enumeration variables as Integer
    (same value references and start values). The binary is unchanged: FMI 2 sets
    enumerations through fmi2SetInteger. Ecos and libcosim skip FMI 2 Enumeration variables,
    so an SSP parameter binding cannot reach them otherwise."""
    out = io.BytesIO()
    with zipfile.ZipFile(io.BytesIO(fmu_bytes)) as src, zipfile.ZipFile(out, "w", zipfile.ZIP_DEFLATED) as dst:
        for info in src.infolist():
            data = src.read(info.filename)
            if info.filename == "modelDescription.xml":
                text, count = re.subn(r'<Enumeration declaredType="[^"]*"', "<Integer", data.decode())
                assert count > 0, "no Enumeration variable to rewrite"
                data = text.encode()
            dst.writestr(info, data)
    return out.getvalue()


def ssp_with_integer_enumerations(ssp: Path, out: Path) -> Path:
    """A copy of ClosedLoop.ssp whose plant FMU declares its enumerations as Integer."""
    with zipfile.ZipFile(ssp) as src, zipfile.ZipFile(out, "w") as dst:
        for info in src.infolist():
            data = src.read(info.filename)
            if info.filename == "resources/Puma560.fmu":
                data = integer_enumerations(data)
            dst.writestr(info, data)
    return out
