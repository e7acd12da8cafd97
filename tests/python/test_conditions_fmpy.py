"""The host-condition matrix of the fault diagnosis (issue: any step size, variable steps,
quantized angles, any master) through fmpy on the packaged FMUs, as a new user would run
it: ``fmpy.fmi2.FMU2Slave`` on target/fmu/Puma560.fmu and Aftc.fmu wired in the interface
page's order (``fmpy_support.closed_loop``), or as a Jacobi master (both FMUs stepped on
the previous outputs), the controller's default parameters except, with the encoder,
the plant's ``encoder_resolution`` and the controller's ``q_resolution`` = 2π/2^16.

The eight conditions: fixed steps of 0.5, 1, 2 and 5 ms; steps alternating 1.0 / 1.1 ms
and 1 / 3 ms; the Jacobi master at 1 ms; the 16-bit encoder at 1 ms. In each:

- no fault flag at all in the fault-free 30 s runs from rest and on the reference;
- paper1 (on the reference) flagged on joint 1 only, within 50 ms of the onset at 10 s
  (100 ms at 5 ms), the flag staying up, nothing before; the same for the 12 N.m bias on
  joint 1 from t = 0.1 s from rest (no blanket inhibition of the start) and for two of
  the Rust matrix's custom faults (``conditions::CUSTOM_FAULTS``, onsets off every
  step grid; each fault runs under two or three conditions);
- paper1's tracking RMSE over the 30 s <= 1e-3 rad per link (5e-3 at 5 ms, 5e-4 with the
  encoder), 1/3 ms steps included;
- every run gives the Rust master's numbers (``cargo run --release -p conditions --bin
  conditions -- --json``, the same runs through the C ABI): the same number of samples,
  of flagged samples, first-detection times per joint identical to the bit, the same RMSE.

The FMI 3.0 FMUs (target/fmu/fmi3, ``FMU3Slave``, the arrays of the interface page's
round-2 section) run the 1/3 ms and 5 ms conditions' paper1 and a custom fault: the same
flags, sample by sample, as FMI 2.0.

Runtime: every run at full length (the 30 s fault-free and paper1 runs, as the issue
says; about 770 000 communication steps in all). Measured on a 2-core machine shared with
other jobs: 5 min 46 s of wall time, but 54 s of CPU time for the whole module, the Rust
master's JSON included (6 s of it), so about a minute where the machine is not shared.
That is well within this module's budget of about 4 min, past which the long fault-free
runs would be shortened where the Rust matrix already covers them: nothing is shortened. What keeps it there: each
exchange goes through fmpy's bound FMI functions with value references and buffers made
once (``fmpy_support.Port``), not FMU2Slave.getReal's new arrays per call.
"""

import json
import math
import subprocess
from dataclasses import dataclass

import numpy as np
import pytest

from build_support import cargo, target_dir
from closed_loop_support import FAULT_TIME, packaged  # noqa: F401  (fixture)
from fmpy_support import ON_REFERENCE, closed_loop
from test_fmi3 import fmi3  # noqa: F401  (fixture)

ENCODER_16_BIT = 2 * math.pi / 65536  # rad
STOP = 30.0  # s, the fault-free and paper1 runs
STARTUP_FAULT_TIME = 0.1  # s, the 12 N.m bias on joint 1 from rest
CUSTOM_FAULT_RUN = 1.5  # s after the onset, as the Rust matrix
FAULTS_PER_CONDITION = 2


@dataclass(frozen=True)
class Condition:
    """How the host runs the loop (``conditions::Condition``)."""
    name: str
    step: float
    pattern: tuple = ()
    jacobi: bool = False
    encoder: float = 0.0

    def max_step(self):
        return max((self.step, *self.pattern))

    def window(self):
        """The detection delay the issue allows: 50 ms, 100 ms at 5 ms."""
        return 0.1 if self.max_step() >= 5e-3 else 0.05

    def rmse_bound(self):
        """paper1's tracking RMSE bound (rad, every link)."""
        if self.encoder:
            return 5e-4
        return 5e-3 if self.max_step() >= 5e-3 else 1e-3

    def loop(self, fmus, stop, plant=(), controller=()):
        if self.encoder:
            plant = (*plant, ("encoder_resolution", self.encoder))
            controller = (*controller, ("q_resolution", self.encoder))
        return closed_loop(fmus["Puma560.fmu"], fmus["Aftc.fmu"], stop, step=self.step,
                           pattern=self.pattern, jacobi=self.jacobi, plant=plant,
                           controller=controller)


CONDITIONS = [
    Condition("h = 0.5 ms", 5e-4),
    Condition("h = 1 ms", 1e-3),
    Condition("h = 2 ms", 2e-3),
    Condition("h = 5 ms", 5e-3),
    Condition("steps 1.0 / 1.1 ms", 1e-3, pattern=(1.0e-3, 1.1e-3)),
    Condition("steps 1 / 3 ms", 1e-3, pattern=(1e-3, 3e-3)),
    Condition("Jacobi, h = 1 ms", 1e-3, jacobi=True),
    Condition("16-bit encoder, h = 1 ms", 1e-3, encoder=ENCODER_16_BIT),
]
BY_NAME = {c.name: c for c in CONDITIONS}
NAMES = list(BY_NAME)


@pytest.fixture(scope="module")
def rust_matrix(packaged):  # noqa: F811
    """The Rust master's measures of every run of the matrix (the conditions binary's
    ``--json``), on the same packaged FMUs."""
    cargo("build", "--release", "-q", "-p", "conditions", "--bin", "conditions")
    result = subprocess.run([str(target_dir() / "release" / "conditions"), "--json"],
                            capture_output=True, text=True, timeout=1200)
    assert result.returncode == 0, result.stderr
    matrix = json.loads(result.stdout)
    assert [c["name"] for c in matrix["conditions"]] == NAMES
    for c in matrix["conditions"]:
        mine = BY_NAME[c["name"]]
        assert (c["step"], tuple(c["pattern"]), c["jacobi"], c["encoder"]) == \
            (mine.step, mine.pattern, mine.jacobi, mine.encoder), c["name"]
    return matrix


def custom_faults(rust_matrix, name):
    """The custom faults run under condition ``name``: two of the Rust matrix's, in turn
    over the conditions, so that each runs under two or three of them."""
    faults = rust_matrix["custom_faults"]
    k = NAMES.index(name) * FAULTS_PER_CONDITION
    return [faults[(k + i) % len(faults)] for i in range(FAULTS_PER_CONDITION)]


def custom_fault_plant(fault):
    j = fault["joint"]
    return (*ON_REFERENCE, ("fault_scenario", "custom"), (f"fault[{j}].kind", fault["kind"]),
            (f"fault[{j}].time", fault["time"]), (f"fault[{j}].value", fault["value"]))


# The runs of a condition: label -> (plant parameters, stop time). Labels are the Rust
# matrix's.
FIXED_RUNS = {
    "fault-free from rest": ((), STOP),
    "fault-free on the reference": (ON_REFERENCE, STOP),
    "paper1": ((*ON_REFERENCE, ("fault_scenario", "paper1")), STOP),
    "startup bias": ((("fault_scenario", "custom"), ("fault[1].kind", "bias"),
                      ("fault[1].time", STARTUP_FAULT_TIME), ("fault[1].value", 12.0)), 1.0),
}


@pytest.fixture(scope="module")
def run(packaged, rust_matrix):  # noqa: F811
    """``run(condition, label)``: the fmpy run of that label under that condition (FMI 2.0),
    cached for the module."""
    cache = {}

    def get(name, label):
        if (name, label) not in cache:
            if label in FIXED_RUNS:
                plant, stop = FIXED_RUNS[label]
            else:
                fault = next(f for f in rust_matrix["custom_faults"] if f["label"] == label)
                plant, stop = custom_fault_plant(fault), fault["time"] + CUSTOM_FAULT_RUN
            cache[(name, label)] = BY_NAME[name].loop(packaged, stop, plant=plant)
        return cache[(name, label)]

    return get


def first_detections(r):
    """The first time each joint's flag is up, or None."""
    return [float(r["time"][k[0]]) if k.size else None
            for k in (np.flatnonzero(r["detected"][:, i]) for i in range(3))]


def rmse(r):
    """RMSE per link of the controller's tracking error, summed in order as the Rust
    master's ``Trace::rmse``."""
    return np.sqrt(np.cumsum(r["error"] ** 2, axis=0)[-1] / len(r["time"]))


def assert_isolated(r, joint, onset, window):
    """Joint ``joint`` (1-based) flagged within ``window`` of ``onset`` and from then on, no
    flag before the onset, no other joint ever: the delay (s)."""
    time, d = r["time"], r["detected"]
    before = time < onset
    assert not d[before].any(), f"flagged before the onset at {time[before][d[before].any(axis=1)][0]} s"
    others = [i for i in range(3) if i != joint - 1]
    assert not d[:, others].any(), f"other joints flagged: first at {first_detections(r)}"
    k = np.flatnonzero(d[~before, joint - 1])
    assert k.size, f"joint {joint} never flagged"
    delay = time[~before][k[0]] - onset
    assert delay <= window, f"joint {joint} flagged {delay * 1e3:.1f} ms after the onset"
    assert d[~before][k[0]:, joint - 1].all(), f"the flag of joint {joint} drops"
    return delay


def assert_rust_numbers(r, rust_run, label):
    assert len(r["time"]) == rust_run["samples"], label
    assert int(r["detected"].any(axis=1).sum()) == rust_run["flagged_samples"], label
    assert first_detections(r) == rust_run["first_detection"], label
    np.testing.assert_allclose(rmse(r), rust_run["rmse"], rtol=1e-12, atol=0, err_msg=label)


def rust_runs(rust_matrix, name):
    return next(c for c in rust_matrix["conditions"] if c["name"] == name)["runs"]


@pytest.mark.parametrize("name", NAMES)
def test_fault_free_runs_raise_no_flag(name, run):
    for label in ("fault-free from rest", "fault-free on the reference"):
        r = run(name, label)
        assert r["time"][-1] > STOP - 0.01
        flagged = r["detected"].any(axis=1)
        assert not flagged.any(), \
            f"{name}, {label}: {flagged.sum()} samples flagged, first at {first_detections(r)}"


@pytest.mark.parametrize("name", NAMES)
def test_paper1_is_isolated_on_joint_1(name, run):
    c = BY_NAME[name]
    delay = assert_isolated(run(name, "paper1"), 1, FAULT_TIME, c.window())
    print(f"{name}: paper1 flagged on joint 1 {delay * 1e3:.1f} ms after the onset")


@pytest.mark.parametrize("name", NAMES)
def test_paper1_tracking_rmse(name, run):
    r = rmse(run(name, "paper1"))
    print(f"{name}: paper1 RMSE {r} rad")
    assert (r <= BY_NAME[name].rmse_bound()).all(), r


@pytest.mark.parametrize("name", NAMES)
def test_startup_bias_and_custom_faults_are_isolated(name, run, rust_matrix):
    c = BY_NAME[name]
    # The 12 N.m bias from t = 0.1 s from rest: the start is not inhibited.
    assert_isolated(run(name, "startup bias"), 1, STARTUP_FAULT_TIME, 0.05)
    for fault in custom_faults(rust_matrix, name):
        delay = assert_isolated(run(name, fault["label"]), fault["joint"], fault["time"], c.window())
        print(f"{name}: {fault['label']} at {fault['time']} s flagged after {delay * 1e3:.1f} ms")


@pytest.mark.parametrize("name", NAMES)
def test_fmpy_gives_the_rust_masters_numbers(name, run, rust_matrix):
    """Every run of the condition, fault-free, paper1, start-up and custom faults."""
    runs = rust_runs(rust_matrix, name)
    labels = [*FIXED_RUNS, *(f["label"] for f in custom_faults(rust_matrix, name))]
    for label in labels:
        assert_rust_numbers(run(name, label), runs[label], f"{name}, {label}")


@pytest.mark.parametrize("name", ["steps 1 / 3 ms", "h = 5 ms"])
def test_fmi3_fmus_raise_the_same_flags(name, run, fmi3, rust_matrix):  # noqa: F811
    """FMU3Slave on the FMI 3.0 FMUs (arrays q, qd, tau, error, fault_detected, fault.kind,
    ...): paper1 and a custom fault give the FMI 2.0 run's flags, sample by sample."""
    c = BY_NAME[name]
    fault = custom_faults(rust_matrix, name)[0]
    cases = [("paper1", *FIXED_RUNS["paper1"]),
             (fault["label"], custom_fault_plant(fault), fault["time"] + CUSTOM_FAULT_RUN)]
    for label, plant, stop in cases:
        r3 = c.loop(fmi3, stop, plant=plant)
        r2 = run(name, label)
        assert np.array_equal(r3["time"], r2["time"]), label
        assert np.array_equal(r3["detected"], r2["detected"]), label
        assert np.array_equal(r3["q"], r2["q"]), (label, np.abs(r3["q"] - r2["q"]).max())
    assert first_detections(r3)[fault["joint"] - 1] is not None
