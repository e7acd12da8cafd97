"""The closed loop of Puma560.fmu and Aftc.fmu with fmpy as the master: a hand-written
``fmpy.fmi2.FMU2Slave`` loop in the order of the interface page (read q, qd from the plant;
set them on the controller; read tau; set it on the plant; doStep both), compared with the
Rust master of the project on the same FMUs (``closed_loop::run_fmus`` through the
``closed-loop`` CLI), and the copy-paste example examples/fmpy_closed_loop.py.

Scenario: fault 1 of the paper (fault_scenario = paper1), the arm starting on the reference
(plant qd0[2] = -pi/5), 30 s at h = 1 ms, the controller's default parameters.
"""

import subprocess
import sys

import numpy as np
import pytest

from fmpy_support import ON_REFERENCE, closed_loop
from closed_loop_support import (  # noqa: F401  (fixtures)
    RMSE_BOUND,
    ROOT,
    assert_fault_1_isolated,
    packaged,
    read_trajectory,
    rmse,
    rust_run,
)

STOP = 30.0
H = 1e-3
# Both masters make the same calls with the same arguments on the same binaries: the
# trajectories agree to the bit today (observed 0). The bound leaves room for a libm or
# compiler difference between the two processes, far below what a wrong wiring would give.
TOL = 1e-9  # rad



def fmpy_loop(plant_path, controller_path, stop=STOP, h=H, pattern=None):
    """The loop (``fmpy_support.closed_loop``) on fault 1 of the paper, the arm starting
    on the reference, at fixed steps h (t_k = k h), or, with ``pattern``, at those step
    sizes in turn (t_(k+1) = t_k + pattern[k mod n], the last step ending on ``stop``)."""
    return closed_loop(plant_path, controller_path, stop, step=h, pattern=pattern or (),
                       plant=(*ON_REFERENCE, ("fault_scenario", "paper1")))


@pytest.fixture(scope="module")
def fmpy_run(packaged):  # noqa: F811
    return fmpy_loop(packaged["Puma560.fmu"], packaged["Aftc.fmu"])


def test_fmpy_master_reproduces_the_rust_master(fmpy_run, rust_run):  # noqa: F811
    rust = rust_run()
    assert len(fmpy_run["time"]) == len(rust["time"]) == 30000
    assert np.array_equal(fmpy_run["time"], rust["time"])
    dq = np.abs(fmpy_run["q"] - rust["q"]).max()
    print(f"max |q_fmpy - q_rust| = {dq:.3e} rad")
    assert dq <= TOL
    assert np.abs(fmpy_run["tau"] - rust["tau"]).max() <= 1e-6  # N.m
    assert np.array_equal(fmpy_run["detected"], rust["detected"])


def test_fmpy_master_tracks_and_isolates_fault_1(fmpy_run):
    r = rmse(fmpy_run["time"], fmpy_run["q"])
    print(f"RMSE (rad) {r}")
    assert (r < RMSE_BOUND).all(), r
    t1 = assert_fault_1_isolated(fmpy_run["time"], fmpy_run["detected"])
    print(f"fault on actuator 1 detected at {t1:.3f} s")


VARIABLE_STEPS = [1.0e-3, 1.1e-3]


def test_fmpy_master_with_variable_steps(packaged, rust_run):  # noqa: F811
    """Steps alternating 1.0 / 1.1 ms (the FMUs declare canHandleVariableCommunicationStepSize):
    fmpy's loop equals the Rust master's, fault 1 is isolated on joint 1 within 50 ms and
    the tracking RMSE stays below 1e-3 rad (it was 6.2e-3 before the differentiator re-stepped
    its correction over the true interval). 12 s: past the fault."""
    stop = 12.0
    run = fmpy_loop(packaged["Puma560.fmu"], packaged["Aftc.fmu"], stop=stop, pattern=VARIABLE_STEPS)
    rust = rust_run("--steps", ",".join(repr(h) for h in VARIABLE_STEPS), stop=stop)
    assert len(run["time"]) == len(rust["time"])
    assert np.abs(run["time"] - rust["time"]).max() <= 1e-12
    assert np.abs(run["q"] - rust["q"]).max() <= TOL
    assert np.array_equal(run["detected"], rust["detected"])
    r = rmse(run["time"], run["q"])
    print(f"variable steps: RMSE (rad) {r}")
    assert (r < RMSE_BOUND).all(), r
    t1 = assert_fault_1_isolated(run["time"], run["detected"])
    print(f"variable steps: fault on actuator 1 detected at {t1:.4f} s")


def test_example_script(packaged, rust_run, tmp_path):  # noqa: F811
    """examples/fmpy_closed_loop.py as a user runs it, shortened to 10.5 s (past the fault)."""
    out = tmp_path / "example.csv"
    result = subprocess.run(
        [sys.executable, str(ROOT / "examples" / "fmpy_closed_loop.py"), "--stop", "10.5",
         "--fmu-dir", str(packaged["Puma560.fmu"].parent), "--out", str(out)],
        capture_output=True, text=True, timeout=120,
    )
    assert result.returncode == 0, result.stderr
    print(result.stdout)
    assert "fault_detected[1]: first at 10.0" in result.stdout
    assert "fault_detected[2]: first at never" in result.stdout
    assert "fault_detected[3]: first at never" in result.stdout
    example = read_trajectory(out)
    rust = rust_run()
    n = len(example["time"])
    assert n == 10500
    assert np.abs(example["q"] - rust["q"][:n]).max() <= TOL
    assert np.array_equal(example["detected"], rust["detected"][:n])
