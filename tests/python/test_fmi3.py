"""The FMI 3.0 variants (target/fmu/fmi3/Puma560.fmu and Aftc.fmu) in fmpy: validation, the
names of the interface page's round-2 section, the closed loop with ``fmpy.fmi3.FMU3Slave``
against the same loop with ``fmpy.fmi2.FMU2Slave`` on the FMI 2.0 FMUs (the same model code:
equal to the bit), fmpy's own ``simulate_fmu`` on both versions, and refusals reaching fmpy's
logger.

Scenario of the closed loop: fault 1 of the paper, the arm starting on the reference, 30 s at
h = 1 ms, the controller's defaults (as test_closed_loop_fmpy.py).
"""

import numpy as np
import pytest
from fmpy import extract, read_model_description, simulate_fmu
from fmpy.fmi3 import FMU3Slave
from fmpy.validation import validate_fmu

from closed_loop_support import (  # noqa: F401  (fixtures)
    RMSE_BOUND,
    assert_fault_1_isolated,
    packaged,
    rmse,
)
from test_closed_loop_fmpy import fmpy_loop

H = 1e-3


@pytest.fixture(scope="module")
def fmi3(packaged):  # noqa: F811
    """Paths of the FMI 3.0 FMUs, packaged by the same command as the FMI 2.0 ones."""
    folder = packaged["Puma560.fmu"].parent / "fmi3"
    paths = {name: folder / name for name in ("Puma560.fmu", "Aftc.fmu")}
    for p in paths.values():
        assert p.is_file(), f"{p} was not built"
    return paths


@pytest.mark.parametrize("name", ["Puma560.fmu", "Aftc.fmu"])
def test_fmpy_validates_the_fmi3_fmus(fmi3, name):
    problems = validate_fmu(str(fmi3[name]))
    assert problems == [], problems
    md = read_model_description(str(fmi3[name]))
    assert md.fmiVersion == "3.0"
    assert md.coSimulation is not None and md.coSimulation.modelIdentifier == name[:-4]
    if name == "Puma560.fmu":
        # The plant also declares Model Exchange, in the same archive and binary.
        assert md.modelExchange is not None and md.modelExchange.modelIdentifier == "Puma560"
        states = [d.variable.derivative.name for d in md.derivatives]
        assert states == ["q", "qd"], states
    else:
        assert md.modelExchange is None


def test_fmi3_names_are_the_interface_arrays(fmi3):
    def arrays(path):
        md = read_model_description(str(path))
        return {v.name: (v.type, [int(d.start) for d in v.dimensions]) for v in md.modelVariables}

    plant = arrays(fmi3["Puma560.fmu"])
    for name in ["tau", "q", "qd", "qdd", "tau_actual", "q0", "qd0",
                 "fault.time", "fault.value", "fault.rate"]:
        assert plant[name] == ("Float64", [3]), name
    assert plant["fault.kind"] == ("Enumeration", [3])
    assert plant["fault_scenario"] == ("Enumeration", [])
    assert plant["uncertainty"] == ("Boolean", [])
    ctrl = arrays(fmi3["Aftc.fmu"])
    for name in ["q", "qd", "q_ref", "qd_ref", "qdd_ref", "tau", "residual", "fault_estimate",
                 "error", "sliding", "threshold", "torque_threshold"]:
        assert ctrl[name] == ("Float64", [3]), name
    assert ctrl["fault_detected"] == ("Boolean", [3])
    for name in ["controller", "surface", "reaching", "velocity_source", "reference", "detection"]:
        assert ctrl[name] == ("Enumeration", []), name
    # Enumerations keep their items.
    md = read_model_description(str(fmi3["Aftc.fmu"]))
    items = {t.name: [i.name for i in t.items] for t in md.typeDefinitions}
    assert items["Controller"] == ["CTC", "PFTC", "AFTC"]
    assert not any("[" in n for n in list(plant) + list(ctrl))


class Slave3:
    def __init__(self, path, name, log=None):
        md = read_model_description(str(path))
        self.vars = {v.name: v for v in md.modelVariables}
        self.fmu = FMU3Slave(guid=md.guid, unzipDirectory=extract(str(path)),
                             modelIdentifier=md.coSimulation.modelIdentifier, instanceName=name)
        self.fmu.instantiate(logMessage=log)

    def vr(self, name):
        return self.vars[name].valueReference

    def enum(self, name, item):
        return {i.name: int(i.value) for i in self.vars[name].declaredType.items}[item]


def test_fmu3slave_loop_gives_the_fmi2_loop_results_to_the_bit(fmi3, packaged):  # noqa: F811
    # fmpy_loop's closed loop on the FMI 3.0 FMUs runs FMU3Slave with the FMI 3.0 arrays.
    run3 = fmpy_loop(fmi3["Puma560.fmu"], fmi3["Aftc.fmu"])
    run2 = fmpy_loop(packaged["Puma560.fmu"], packaged["Aftc.fmu"])
    assert len(run3["time"]) == 30000
    assert np.array_equal(run3["time"], run2["time"])
    assert np.array_equal(run3["q"], run2["q"]), np.abs(run3["q"] - run2["q"]).max()
    assert np.array_equal(run3["tau"], run2["tau"]), np.abs(run3["tau"] - run2["tau"]).max()
    assert np.array_equal(run3["detected"], run2["detected"])
    r = rmse(run3["time"], run3["q"])
    assert (r < RMSE_BOUND).all(), r
    assert_fault_1_isolated(run3["time"], run3["detected"])


def test_simulate_fmu_gives_the_same_plant_run_in_both_versions(fmi3, packaged):  # noqa: F811
    """fmpy's own master (fixed communication steps) on the plant with a parameter array."""
    kw = dict(stop_time=2.0, output_interval=1e-3)
    r3 = simulate_fmu(str(fmi3["Puma560.fmu"]), start_values={"q0": [0.0, 0.0, 0.3]},
                      output=["q", "qd"], **kw)
    r2 = simulate_fmu(str(packaged["Puma560.fmu"]), start_values={"q0[3]": 0.3},
                      output=[f"{n}[{i}]" for n in ("q", "qd") for i in (1, 2, 3)], **kw)
    q2 = np.column_stack([r2[f"q[{i}]"] for i in (1, 2, 3)])
    assert len(r3) == len(r2) == 2001
    assert np.array_equal(r3["q"], q2)
    # The arm falls from q3 = 0.3 under gravity: it moved.
    assert abs(r3["q"][-1, 2] - 0.3) > 0.1


def test_refusals_reach_the_fmi3_logger(fmi3):
    messages = []

    def log(env, status, category, message):
        messages.append((status, category.decode(), message.decode()))

    s = Slave3(fmi3["Puma560.fmu"], "plant", log=log)
    s.fmu.enterInitializationMode(startTime=0.0)
    s.fmu.exitInitializationMode()
    with pytest.raises(Exception):
        s.fmu.setFloat64([s.vr("tau")], [0.0, float("nan"), 0.0])
    assert any(st == 3 and c == "logStatusError" and "tau[2] = nan" in m.lower()
               for st, c, m in messages), messages
    s.fmu.freeInstance()


# Model Exchange of the plant: fmpy's CVode integrates the states q, qd (FMI 3.0 arrays).

ME_TOLERANCE = 1e-6  # rad, the bound between Model Exchange and Co-Simulation


def me_and_cs(path, start_values, stop, calls=None):
    """The plant's q from fmpy's CVode (rtol 1e-10) on Model Exchange, and from fmpy's
    fixed-step master on Co-Simulation with internal RK4 steps of 1e-4 s, both on a 1 ms grid."""
    logger = None
    if calls is not None:
        def logger(message):
            calls.append(message)
    me = simulate_fmu(str(path), fmi_type="ModelExchange", solver="CVode", relative_tolerance=1e-10,
                      stop_time=stop, output_interval=1e-3, start_values=start_values,
                      output=["q", "qd"], fmi_call_logger=logger)
    cs = simulate_fmu(str(path), fmi_type="CoSimulation", stop_time=stop, output_interval=1e-3,
                      start_values={**start_values, "max_step": 1e-4}, output=["q", "qd"])
    return me, cs


def test_model_exchange_agrees_with_co_simulation(fmi3):
    """Zero torque, uncertainty off, q0[2] = 0.3: the arm falls under gravity for 2 s."""
    me, cs = me_and_cs(fmi3["Puma560.fmu"], {"uncertainty": False, "q0": [0.0, 0.3, 0.0]}, 2.0)
    assert len(me) == len(cs) == 2001
    assert np.array_equal(me["time"], cs["time"])
    dq = np.abs(me["q"] - cs["q"]).max()
    print(f"max |q_ME - q_CS| = {dq:.3e} rad over 2 s")
    assert dq <= ME_TOLERANCE
    assert np.abs(me["q"][-1] - me["q"][0]).max() > 1.0  # it moved: the comparison is not of rest


def test_fault_onsets_are_time_events(fmi3):
    """Two abrupt bias faults (custom, at 0.5 s and 1.2 s) with the uncertainty on: the solver
    stops at each onset (fmi3UpdateDiscreteStates announces it as nextEventTime), so Model
    Exchange integrates across the torque jumps accurately. Co-Simulation's RK4 straddles a
    jump in one substep (its last stage sees the fault one substep early), an error of order
    max_step: the difference falls tenfold with max_step and is within the bound at 1e-6 s."""
    start = {"fault_scenario": 4, "fault.kind": [2, 2, 1], "fault.value": [8.0, -15.0, 0.0],
             "fault.time": [0.5, 1.2, 10.0], "q0": [0.0, 0.3, 0.0]}
    calls = []
    me, _ = me_and_cs(fmi3["Puma560.fmu"], start, 2.0, calls=calls)
    events = [c for c in calls if c.startswith("fmi3EnterEventMode")]
    print(f"{len(events)} events")
    assert len(events) == 2, events
    announced = [c for c in calls if c.startswith("fmi3UpdateDiscreteStates")]
    assert any("nextEventTime=0.5" in c for c in announced), announced[:3]
    assert any("nextEventTime=1.2" in c for c in announced), announced[:6]
    # fmpy records a second row at each event time (before and after it).
    times, first = np.unique(me["time"], return_index=True)
    assert len(me) - len(times) == 2
    q_me = me["q"][first]
    differences = []
    for max_step in (1e-4, 1e-5, 1e-6):
        cs = simulate_fmu(str(fmi3["Puma560.fmu"]), fmi_type="CoSimulation", stop_time=2.0,
                          output_interval=1e-3, start_values={**start, "max_step": max_step},
                          output=["q"])
        assert np.array_equal(times, cs["time"])
        differences.append(float(np.abs(q_me - cs["q"]).max()))
    print("max |q_ME - q_CS| for max_step 1e-4, 1e-5, 1e-6:", differences)
    assert differences[1] < differences[0] / 5 and differences[2] < differences[1] / 5
    assert differences[2] <= ME_TOLERANCE


def test_model_exchange_refuses_the_encoder(fmi3):
    """The encoder quantization is Co-Simulation only: q is the continuous state in Model Exchange."""
    messages = []

    def logger(environment, status, category, message):  # an fmi3LogMessageCallback
        messages.append(message.decode())

    with pytest.raises(Exception):
        simulate_fmu(str(fmi3["Puma560.fmu"]), fmi_type="ModelExchange", stop_time=0.1,
                     start_values={"encoder_resolution": 1e-3}, logger=logger)
    assert any("encoder_resolution = 0.001" in m and "Co-Simulation only" in m for m in messages), messages


def test_model_exchange_calls_and_fmu_state(fmi3):
    """fmpy's FMU3Model by hand: the Model Exchange modes, states and derivatives, the FMU
    state of a Model Exchange instance (restored in place; refused by a Co-Simulation
    instance), and Model Exchange calls out of sequence refused with fmi3Error."""
    import ctypes
    from fmpy.fmi3 import FMU3Model

    path = fmi3["Puma560.fmu"]
    md = read_model_description(str(path))
    folder = extract(str(path))
    messages = []

    def log(env, status, category, message):
        messages.append(message.decode())

    m = FMU3Model(guid=md.guid, unzipDirectory=folder, modelIdentifier="Puma560", instanceName="me")
    m.instantiate(logMessage=log)
    vr = {v.name: v.valueReference for v in md.modelVariables}
    m.setFloat64([vr["q0"]], [0.0, 0.3, 0.0])
    m.setBoolean([vr["uncertainty"]], [False])
    m.enterInitializationMode(startTime=0.0)
    m.exitInitializationMode()
    need, terminate, _, _, defined, _ = m.updateDiscreteStates()
    assert not need and not terminate and not defined  # no fault: no time event
    m.enterContinuousTimeMode()
    x, dx = (ctypes.c_double * 6)(), (ctypes.c_double * 6)()
    m.getContinuousStates(x, 6)
    assert list(x) == [0.0, 0.3, 0.0, 0.0, 0.0, 0.0]
    m.getContinuousStateDerivatives(dx, 6)
    assert list(dx[:3]) == [0.0, 0.0, 0.0]  # der(q) = qd = 0 at rest
    qdd = m.getFloat64([vr["qdd"]], nValues=3)
    assert list(dx[3:]) == qdd and qdd[1] != 0.0  # der(qd) = qdd: gravity pulls joint 2
    state = m.getFMUState()
    moved = (ctypes.c_double * 6)(0.1, 0.2, 0.3, 1.0, 2.0, 3.0)
    m.setTime(0.5)
    m.setContinuousStates(moved, 6)
    assert m.getFloat64([vr["qd"]], nValues=3) == [1.0, 2.0, 3.0]
    m.setFMUState(state)
    m.getContinuousStates(x, 6)
    assert list(x) == [0.0, 0.3, 0.0, 0.0, 0.0, 0.0]
    assert m.getFloat64([0]) == [0.0]  # time restored too
    data = m.serializeFMUState(state)
    cs = FMU3Slave(guid=md.guid, unzipDirectory=folder, modelIdentifier="Puma560", instanceName="cs")
    cs.instantiate(logMessage=log)
    with pytest.raises(Exception):
        cs.deserializeFMUState(data)
    assert any("Model Exchange" in msg and "Co-Simulation" in msg for msg in messages), messages
    cs.freeInstance()
    # A wrong number of states, then a Model Exchange call in the wrong mode.
    with pytest.raises(Exception):
        m.setContinuousStates(moved, 5)
    assert any("nContinuousStates = 5, the model has 6" in msg for msg in messages), messages
    m.reset()
    with pytest.raises(Exception):
        m.enterContinuousTimeMode()
    assert any("fmi3EnterContinuousTimeMode: not allowed in state 'Instantiated'" in msg
               for msg in messages), messages
    m.freeInstance()


# The FMI 2.0 layer's guarantees through fmpy's FMU3Slave (the same core drives both layers).

def test_fmi3_tuning_final_values_and_exact_time_in_fmpy(fmi3):
    messages = []

    def log(env, status, category, message):
        messages.append((status, message.decode()))

    # A bias injected in Step Mode acts from that point on; the run's final values are
    # read after terminate.
    p = Slave3(fmi3["Puma560.fmu"], "plant", log=log)
    p.fmu.setInt64([p.vr("fault_scenario")], [p.enum("fault_scenario", "custom")])
    p.fmu.setBoolean([p.vr("uncertainty")], [False])
    p.fmu.enterInitializationMode(startTime=0.0)
    p.fmu.exitInitializationMode()
    p.fmu.setFloat64([p.vr("tau")], [1.0, 2.0, 3.0])
    for k in range(10):
        p.fmu.doStep(k * H, H)
    assert p.fmu.getFloat64([p.vr("tau_actual")], nValues=3) == [1.0, 2.0, 3.0]
    p.fmu.setFloat64([p.vr("fault.time"), p.vr("fault.value")], [0.0] * 3 + [7.0] * 3)
    p.fmu.setInt64([p.vr("fault.kind")], [p.enum("fault.kind", "bias"), 1, 1])
    assert p.fmu.getFloat64([p.vr("tau_actual")], nValues=3) == [8.0, 2.0, 3.0]
    for k in range(10, 100):
        p.fmu.doStep(k * H, H)
    before = p.fmu.getFloat64([p.vr("q"), p.vr("qd"), p.vr("qdd")], nValues=9)
    p.fmu.terminate()
    after = p.fmu.getFloat64([p.vr("q"), p.vr("qd"), p.vr("qdd")], nValues=9)
    assert after == before and after[0] > 1e-4
    p.fmu.freeInstance()

    # An invalid tuning is refused, the previous value stays, the run goes on.
    c = Slave3(fmi3["Aftc.fmu"], "controller", log=log)
    c.fmu.enterInitializationMode(startTime=1.7e9)
    c.fmu.exitInitializationMode()
    eta = c.fmu.getFloat64([c.vr("eta")])
    messages.clear()
    with pytest.raises(Exception):
        c.fmu.setFloat64([c.vr("eta")], [-1.0])
    assert any(st == 3 and "eta" in m and "previous values stay in force" in m
               for st, m in messages), messages
    assert c.fmu.getFloat64([c.vr("eta")]) == eta
    # At 1.7e9 s fmpy's t0 + k h is accepted; a point 10 µs off is refused, naming it.
    for k in range(100):
        c.fmu.doStep(1.7e9 + k * H, H)
    messages.clear()
    with pytest.raises(Exception):
        c.fmu.doStep(1.7e9 + 100 * H + 1e-5, H)
    assert any("does not match" in m for _, m in messages), messages
    c.fmu.freeInstance()
