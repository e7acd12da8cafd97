"""Puma560.fmu as third-party importers see it: fmpy (validation, FMU2Slave, simulate_fmu)
and the FMU Manipulation Toolbox's checker, compared with the Rust reference of the physics
crate (`cargo run --release -p cosim --bin reference-plant`, see src/cosim/src/reference.rs).

The reference experiment: uncertainty on, fault scenario paper1, q0 = qd0 = 0, max_step
1 ms, communication points t_k = k h with h = 1 ms up to 12 s, the torque input evaluated at
t_k and held over the step. Inputs (N.m):

- ``sine``: tau(t) = [20 sin(2t), 30 + 10 cos(3t), 5 sin(t)];
- ``step``: [10, 40, -5] for t < 1 s, [-10, 25, 5] from t = 1 s.
"""

import math
import shutil
import zipfile

import numpy as np
import pytest
from fmpy import extract, read_model_description, simulate_fmu
from fmpy.fmi2 import FMU2Slave
from fmpy.validation import validate_fmu

from fmpy_support import fmutool_check, names, simulate_to_a_discard

H = 1e-3
STOP = 12.0
JOINTS = (1, 2, 3)
STEP_BEFORE = (10.0, 40.0, -5.0)
STEP_AFTER = (-10.0, 25.0, 5.0)
STEP_TIME = 1.0

# Tolerance of the comparisons with the reference. The FMU2Slave loop and simulate_fmu with
# a table sampled at the communication points give the FMU exactly the reference's inputs and
# step sizes: the same code then computes the same numbers (they agree to the bit today).
EXACT_TOL = 1e-9  # rad, rad/s
# simulate_fmu with the 4-row step table: fmpy interpolates linearly between equal samples,
# w0 v + (1 - w0) v, which can be 1 ulp off v; the angle reaches 1e3-1e4 rad in 12 s of this
# open-loop run, so allow 1e-9 relative to max(1, |x|) (observed: 0).
STEP_RTOL = 1e-9


def sine_tau(t):
    return (20.0 * math.sin(2.0 * t), 30.0 + 10.0 * math.cos(3.0 * t), 5.0 * math.sin(t))


def step_tau(t):
    return STEP_BEFORE if t < STEP_TIME else STEP_AFTER


@pytest.fixture(scope="session")
def md(fmu_path):
    return read_model_description(fmu_path, validate=True)


@pytest.fixture(scope="session")
def variables(md):
    return {v.name: v for v in md.modelVariables}


def enum_value(variables, name, item):
    items = {i.name: int(i.value) for i in variables[name].declaredType.items}
    return items[item]


# ---------------------------------------------------------------------------------------------
# The package
# ---------------------------------------------------------------------------------------------


def test_archive_layout(fmu_path):
    with zipfile.ZipFile(fmu_path) as z:
        entries = [i.orig_filename for i in z.infolist()]
        assert "modelDescription.xml" in entries
        assert "binaries/linux64/Puma560.so" in entries
        assert "documentation/index.html" in entries
        assert not [e for e in entries if "\\" in e or e.startswith("/")]
        assert z.testzip() is None


def test_fmpy_validation_finds_no_problem(fmu_path):
    assert validate_fmu(fmu_path) == []


def test_fmutool_check_passes(fmu_path):
    fmutool_check(fmu_path)


# ---------------------------------------------------------------------------------------------
# The interface (shared/spec/fmu-interface.md)
# ---------------------------------------------------------------------------------------------

# name -> (causality, variability, type, unit, start) as the interface page states them; a
# start of None means the page gives none (checked only to exist for parameters).
INTERFACE = {}
for i in JOINTS:
    INTERFACE[f"tau[{i}]"] = ("input", "continuous", "Real", "N.m", 0.0)
    INTERFACE[f"q[{i}]"] = ("output", "continuous", "Real", "rad", None)
    INTERFACE[f"qd[{i}]"] = ("output", "continuous", "Real", "rad/s", None)
    INTERFACE[f"qdd[{i}]"] = ("output", "continuous", "Real", "rad/s2", None)
    INTERFACE[f"tau_actual[{i}]"] = ("output", "continuous", "Real", "N.m", None)
    INTERFACE[f"q0[{i}]"] = ("parameter", "fixed", "Real", "rad", 0.0)
    INTERFACE[f"qd0[{i}]"] = ("parameter", "fixed", "Real", "rad/s", 0.0)
    # Tunable (the interface page's round 2): a master injects a fault during a run.
    INTERFACE[f"fault[{i}].kind"] = ("parameter", "tunable", "Enumeration", None, "none")
    INTERFACE[f"fault[{i}].time"] = ("parameter", "tunable", "Real", "s", None)
    # "N.m or 1": the unit depends on the kind, so none is declared.
    INTERFACE[f"fault[{i}].value"] = ("parameter", "tunable", "Real", None, None)
    INTERFACE[f"fault[{i}].rate"] = ("parameter", "tunable", "Real", "1/s", None)
INTERFACE["uncertainty"] = ("parameter", "fixed", "Boolean", None, True)
INTERFACE["fault_scenario"] = ("parameter", "fixed", "Enumeration", None, "none")
INTERFACE["encoder_resolution"] = ("parameter", "fixed", "Real", "rad", 0.0)
INTERFACE["max_step"] = ("parameter", "fixed", "Real", "s", 1e-3)


def test_variables_follow_the_interface(md, variables):
    assert md.fmiVersion == "2.0"
    assert md.coSimulation.modelIdentifier == "Puma560"
    # The same archive declares Model Exchange (test_me2.py); same binary, same identifier.
    assert md.modelExchange.modelIdentifier == "Puma560"
    assert set(variables) == set(INTERFACE), "exactly the variables of the interface page"
    for name, (causality, variability, type_, unit, start) in INTERFACE.items():
        v = variables[name]
        assert (v.causality, v.variability, v.type) == (causality, variability, type_), name
        assert v.unit == unit, f"{name}: unit {v.unit}"
        assert v.description, f"{name} has no description"
        if causality == "output":
            assert v.initial == "calculated" and v.start is None, name
        elif type_ == "Enumeration":
            assert int(v.start) == enum_value(variables, name, start), name
        elif type_ == "Boolean":
            assert v.start.lower() == str(start).lower(), name
        elif start is not None:
            assert float(v.start) == start, f"{name}: start {v.start}"
        else:
            assert v.start is not None, f"{name} needs a start value"


def test_units_and_enumerations(md, variables):
    units = {u.name: u for u in md.unitDefinitions}
    for unit in ["rad", "rad/s", "rad/s2", "N.m", "s", "1/s"]:
        assert unit in units, unit
    assert units["rad/s2"].baseUnit.rad == 1 and units["rad/s2"].baseUnit.s == -2
    assert (units["N.m"].baseUnit.kg, units["N.m"].baseUnit.m, units["N.m"].baseUnit.s) == (1, 2, -2)
    scenario = [i.name for i in variables["fault_scenario"].declaredType.items]
    assert scenario[:4] == ["none", "paper1", "paper2", "custom"], scenario
    kinds = [i.name for i in variables["fault[1].kind"].declaredType.items]
    assert kinds == ["none", "bias", "gain"]
    for t in md.typeDefinitions:
        values = [int(i.value) for i in t.items]
        assert values == list(range(1, len(values) + 1)), t.name


def test_model_structure_and_capabilities(md, variables):
    outputs = [u.variable.name for u in md.outputs]
    assert outputs == [v.name for v in md.modelVariables if v.causality == "output"]
    tau = set(names("tau"))
    # With Model Exchange the continuous states are knowns too: every output is declared to
    # depend on all of them (a superset of the true dependencies); the inputs are exact.
    states = set(names("q")) | set(names("qd"))
    for u in md.outputs:
        assert u.dependencies is not None, f"{u.variable.name}: dependencies must be declared"
        declared = {d.name for d in u.dependencies}
        assert states <= declared, (u.variable.name, declared)
        deps = declared - states
        name = u.variable.name
        if name.startswith("qdd"):
            assert deps == tau, (name, deps)
        elif name.startswith("tau_actual"):
            # tau0_i + gamma_i delta tau_i: its own actuator's torque only.
            assert deps == {name.replace("tau_actual", "tau")}, (name, deps)
        else:
            assert deps == set(), (name, deps)
    # At initialization q, qd depend on the initial state (and the encoder) only, not on
    # tau: a closed loop has no algebraic loop through the plant.
    initial = {u.variable.name: {d.name for d in u.dependencies} for u in md.initialUnknowns}
    for i in JOINTS:
        assert initial[f"q[{i}]"] == {f"q0[{i}]", "encoder_resolution"}
        assert initial[f"qd[{i}]"] == {f"qd0[{i}]"}
        assert tau <= initial[f"qdd[{i}]"]
    cs = md.coSimulation
    assert cs.canHandleVariableCommunicationStepSize
    assert cs.canGetAndSetFMUstate and cs.canSerializeFMUstate
    assert not cs.canInterpolateInputs and not cs.providesDirectionalDerivative
    assert float(md.defaultExperiment.stepSize) == 1e-3
    assert {c.name for c in md.logCategories} >= {"logStatusError", "logCalls", "logEvents"}


# ---------------------------------------------------------------------------------------------
# Simulations compared with the Rust reference
# ---------------------------------------------------------------------------------------------


class Slave:
    """An FMU2Slave on an extracted copy, initialized for the reference experiment."""

    def __init__(self, fmu_path, md, variables, name="puma", start_values=None):
        self.dir = extract(fmu_path)
        self.vr = {n: v.valueReference for n, v in variables.items()}
        self.fmu = FMU2Slave(
            guid=md.guid,
            unzipDirectory=self.dir,
            modelIdentifier=md.coSimulation.modelIdentifier,
            instanceName=name,
        )
        self.fmu.instantiate()
        self.fmu.setupExperiment(startTime=0.0)
        self.fmu.enterInitializationMode()
        self.fmu.setInteger([self.vr["fault_scenario"]], [enum_value(variables, "fault_scenario", "paper1")])
        for n, x in (start_values or {}).items():
            self.fmu.setReal([self.vr[n]], [x])
        self.fmu.exitInitializationMode()

    def vrs(self, *bases):
        return [self.vr[n] for b in bases for n in names(b)]

    def close(self):
        self.fmu.terminate()
        self.fmu.freeInstance()
        shutil.rmtree(self.dir, ignore_errors=True)


def compare(time, got, reference, atol=0.0, rtol=0.0):
    """Largest deviation of `got` (rows of time, q1..3, qd1..3) from the reference rows."""
    header, rows = reference
    assert header == ["time", "q1", "q2", "q3", "qd1", "qd2", "qd3"]
    ref = np.array(rows)
    got = np.asarray(got)
    assert got.shape == ref[:, 1:].shape, (got.shape, ref.shape)
    np.testing.assert_array_equal(np.asarray(time), ref[:, 0])
    bound = atol + rtol * np.maximum(1.0, np.abs(ref[:, 1:]))
    err = np.abs(got - ref[:, 1:])
    worst = np.unravel_index(np.argmax(err - bound), err.shape)
    assert np.all(err <= bound), (
        f"row {worst[0]} (t = {ref[worst[0], 0]}), column {worst[1] + 1}: "
        f"FMU {got[worst]!r} vs reference {ref[:, 1:][worst]!r}"
    )
    return float(err.max())


def test_fmu2slave_loop_matches_the_reference(fmu_path, md, variables, reference):
    ref = reference("sine", STOP)
    slave = Slave(fmu_path, md, variables)
    fmu, tau, states = slave.fmu, slave.vrs("tau"), slave.vrs("q", "qd")
    n = round(STOP / H)
    times, rows = [0.0], [fmu.getReal(states)]
    try:
        for k in range(n):
            t, t_next = k * H, (k + 1) * H
            fmu.setReal(tau, list(sine_tau(t)))
            fmu.doStep(currentCommunicationPoint=t, communicationStepSize=t_next - t)
            times.append(t_next)
            rows.append(fmu.getReal(states))
        # paper1: 12 N.m more on actuator 1 after 10 s; tau_actual follows tau without a step.
        fmu.setReal(tau, [1.0, 2.0, 3.0])
        assert fmu.getReal(slave.vrs("tau_actual")) == [13.0, 2.0, 3.0]
        before = fmu.getReal(slave.vrs("qdd"))
        fmu.setReal(tau, [-1.0, 2.0, 3.0])
        assert fmu.getReal(slave.vrs("qdd")) != before, "qdd depends directly on tau"
    finally:
        slave.close()
    compare(times, rows, ref, atol=EXACT_TOL)


def step_input(variables):
    dtype = [("time", np.float64)] + [(n, np.float64) for n in names("tau")]
    rows = [
        (0.0, *STEP_BEFORE),
        (STEP_TIME, *STEP_BEFORE),
        (STEP_TIME, *STEP_AFTER),  # a repeated time is a step change for fmpy
        (STOP, *STEP_AFTER),
    ]
    return np.array(rows, dtype=dtype)


def sampled_sine_input():
    """The sine sampled at every communication point: fmpy's linear interpolation then
    returns exactly the sample at each point, i.e. the reference's zero-order hold."""
    t = np.arange(round(STOP / H) + 1) * H
    dtype = [("time", np.float64)] + [(n, np.float64) for n in names("tau")]
    return np.array([(x, *sine_tau(x)) for x in t], dtype=dtype)


@pytest.mark.parametrize("signal", ["step", "sine"])
def test_simulate_fmu_matches_the_reference(fmu_path, variables, reference, signal):
    ref = reference(signal, STOP)
    signals = step_input(variables) if signal == "step" else sampled_sine_input()
    result = simulate_fmu(
        fmu_path,
        start_time=0.0,
        stop_time=STOP,
        output_interval=H,
        start_values={"fault_scenario": enum_value(variables, "fault_scenario", "paper1")},
        input=signals,
        output=names("q") + names("qd") + names("tau_actual"),
    )
    got = np.column_stack([result[n] for n in names("q") + names("qd")])
    if signal == "step":
        compare(result["time"], got, ref, rtol=STEP_RTOL)
    else:
        compare(result["time"], got, ref, atol=EXACT_TOL)
    # The inputs fmpy applied, seen through tau_actual (+12 N.m on joint 1 from 10 s). fmpy
    # samples the outputs right after each step, before it applies the next input: the row
    # of t_k shows the input held over [t_k-1, t_k] with the fault term at t_k.
    tau_fn = step_tau if signal == "step" else sine_tau
    for k in [0, 1, 1000, 1001, 10000, 10001, 12000]:
        t = result["time"][k]
        applied = result["time"][max(k - 1, 0)]
        expected = np.array(tau_fn(applied)) + np.array([12.0 if t >= 10.0 else 0.0, 0.0, 0.0])
        np.testing.assert_allclose(
            [result[n][k] for n in names("tau_actual")], expected, rtol=1e-12, err_msg=f"t = {t}"
        )


def test_serialized_state_continues_in_another_instance(fmu_path, md, variables):
    a = Slave(fmu_path, md, variables, name="a", start_values={"q0[2]": 0.3})
    b = Slave(fmu_path, md, variables, name="b")
    try:
        tau, states = a.vrs("tau"), a.vrs("q", "qd")

        def run(slave, k0, n):
            out = []
            for k in range(k0, k0 + n):
                slave.fmu.setReal(tau, list(sine_tau(k * H)))
                slave.fmu.doStep(currentCommunicationPoint=k * H, communicationStepSize=H)
                out.append(slave.fmu.getReal(states))
            return out

        run(a, 0, 200)
        state = a.fmu.getFMUstate()
        data = a.fmu.serializeFMUstate(state)
        a.fmu.freeFMUstate(state)
        first = run(a, 200, 300)
        copy = b.fmu.deSerializeFMUstate(data)
        b.fmu.setFMUstate(copy)
        b.fmu.freeFMUstate(copy)
        assert run(b, 200, 300) == first
    finally:
        a.close()
        b.close()


def test_simulate_fmu_shortens_the_last_step(fmu_path):
    # 12.5 ms with an interval of 1 ms: fmpy's last step is 0.5 ms.
    result = simulate_fmu(fmu_path, stop_time=0.0125, output_interval=H, output=names("q"))
    assert result["time"][-1] == pytest.approx(0.0125, abs=1e-15)
    assert len(result) == 14
    assert np.all(np.isfinite([result[n] for n in names("q")]))


def test_simulate_fmu_stops_at_a_discarded_step(fmu_path):
    # A torque that makes the state overflow in the first step: fmi2DoStep returns
    # fmi2Discard, fmpy asks fmi2GetBooleanStatus(fmi2Terminated) (true) and
    # fmi2GetRealStatus(fmi2LastSuccessfulTime) (0) and ends the simulation there.
    result, messages = simulate_to_a_discard(
        fmu_path,
        start_values={n: 1e300 for n in names("tau")},
        output=names("q"),
    )
    assert list(result["time"]) == [0.0, 0.0]
    assert any(b"non-finite" in m for m in messages), messages
