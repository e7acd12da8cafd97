"""FMI 2.0 Model Exchange of the plant (target/fmu/Puma560.fmu, the same archive and binary as
its Co-Simulation) in fmpy: validation of the archive declaring both interfaces, fmpy's CVode
on Model Exchange against the FMU's own RK4 on Co-Simulation, fault onsets as time events, the
encoder refused, and ``fmpy.fmi2.FMU2Model`` by hand (modes, states, derivatives, FMU state,
calls out of sequence). The FMI 3.0 counterparts are in test_fmi3.py.
"""

import ctypes

import numpy as np
import pytest
from fmpy import extract, read_model_description, simulate_fmu
from fmpy import fmi2
from fmpy.fmi2 import FMU2Model, FMU2Slave, fmi2EventInfo
from fmpy.validation import validate_fmu

from fmpy_support import names
from closed_loop_support import packaged  # noqa: F401  (fixture)

ME_TOLERANCE = 1e-6  # rad, the bound between Model Exchange and Co-Simulation


@pytest.fixture(scope="module")
def plant(packaged):  # noqa: F811
    return str(packaged["Puma560.fmu"])


def test_fmpy_validates_the_archive_with_both_interfaces(plant, packaged):  # noqa: F811
    assert validate_fmu(plant) == []
    md = read_model_description(plant)
    assert md.fmiVersion == "2.0"
    assert md.modelExchange is not None and md.coSimulation is not None
    assert md.modelExchange.modelIdentifier == md.coSimulation.modelIdentifier == "Puma560"
    assert md.numberOfEventIndicators == 0
    # The state vector in the order of ModelStructure/Derivatives: q, then qd.
    states = [d.variable.derivative.name for d in md.derivatives]
    assert states == names("q") + names("qd"), states
    assert [d.variable.name for d in md.derivatives] == names("qd") + names("qdd")
    # The controller stays Co-Simulation only (and its binary exports no Model Exchange symbol).
    aftc = read_model_description(str(packaged["Aftc.fmu"]))
    assert aftc.modelExchange is None


def me_and_cs(path, start_values, stop, output_interval, calls=None):
    """q from fmpy's CVode (rtol 1e-10) on Model Exchange, and from fmpy's fixed-step master on
    Co-Simulation with internal RK4 steps of 1e-4 s, on the same output grid."""
    logger = None
    if calls is not None:
        def logger(message):
            calls.append(message)
    outputs = names("q") + names("qd")
    me = simulate_fmu(path, fmi_type="ModelExchange", solver="CVode", relative_tolerance=1e-10,
                      stop_time=stop, output_interval=output_interval, start_values=start_values,
                      output=outputs, fmi_call_logger=logger)
    cs = simulate_fmu(path, fmi_type="CoSimulation", stop_time=stop, output_interval=output_interval,
                      start_values={**start_values, "max_step": 1e-4}, output=outputs)
    return me, cs


def q_of(result):
    return np.column_stack([result[n] for n in names("q")])


@pytest.mark.parametrize("output_interval", [1e-3, 1e-4])
def test_model_exchange_agrees_with_co_simulation(plant, output_interval):
    """Zero torque, uncertainty off, q0[2] = 0.3: the arm falls under gravity for 2 s."""
    me, cs = me_and_cs(plant, {"uncertainty": False, "q0[2]": 0.3}, 2.0, output_interval)
    n = round(2.0 / output_interval) + 1
    assert len(me) == len(cs) == n
    assert np.array_equal(me["time"], cs["time"])
    dq = np.abs(q_of(me) - q_of(cs)).max()
    print(f"output every {output_interval} s: max |q_ME - q_CS| = {dq:.3e} rad over 2 s")
    assert dq <= ME_TOLERANCE
    assert np.abs(q_of(me)[-1] - q_of(me)[0]).max() > 1.0  # it moved: not a comparison of rest


def test_fault_onsets_are_time_events(plant):
    """Two abrupt bias faults (custom, at 0.5 s and 1.2 s) with the uncertainty on: the solver
    stops at each onset (fmi2NewDiscreteStates announces it as nextEventTime) and integrates
    across the torque jumps; Co-Simulation's RK4 straddles a jump in one substep, an error of
    order max_step that falls tenfold with it."""
    start = {"fault_scenario": 4, "fault[1].kind": 2, "fault[2].kind": 2,
             "fault[1].value": 8.0, "fault[2].value": -15.0,
             "fault[1].time": 0.5, "fault[2].time": 1.2, "q0[2]": 0.3}
    calls = []
    me, _ = me_and_cs(plant, start, 2.0, 1e-3, calls=calls)
    events = [c for c in calls if c.startswith("fmi2EnterEventMode")]
    print(f"{len(events)} events")
    assert len(events) == 2, events
    times, first = np.unique(me["time"], return_index=True)
    assert len(me) - len(times) == 2  # fmpy records each event time twice (before and after)
    q_me = q_of(me)[first]
    differences = []
    for max_step in (1e-4, 1e-5, 1e-6):
        cs = simulate_fmu(plant, fmi_type="CoSimulation", stop_time=2.0, output_interval=1e-3,
                          start_values={**start, "max_step": max_step}, output=names("q"))
        assert np.array_equal(times, cs["time"])
        differences.append(float(np.abs(q_me - q_of(cs)).max()))
    print("max |q_ME - q_CS| for max_step 1e-4, 1e-5, 1e-6:", differences)
    assert differences[1] < differences[0] / 5 and differences[2] < differences[1] / 5
    assert differences[2] <= ME_TOLERANCE


def test_model_exchange_refuses_the_encoder(plant):
    """The encoder quantization is Co-Simulation only: q is the continuous state in Model Exchange."""
    messages = []

    def logger(component, instance_name, status, category, message):
        messages.append(message.decode())

    with pytest.raises(Exception):
        simulate_fmu(plant, fmi_type="ModelExchange", stop_time=0.1,
                     start_values={"encoder_resolution": 1e-3}, logger=logger)
    assert any("encoder_resolution = 0.001" in m and "Co-Simulation only" in m for m in messages), messages


def restart_in_continuous_time_mode(m):
    m.reset()
    m.setupExperiment(startTime=0.0)
    m.enterInitializationMode()
    m.exitInitializationMode()
    m.enterContinuousTimeMode()


def test_model_exchange_calls_and_fmu_state(plant):
    """fmpy's FMU2Model by hand: the modes, states and derivatives, the FMU state of a Model
    Exchange instance (restored; refused by a Co-Simulation instance), and calls out of sequence
    or with wrong sizes refused with fmi2Error and a message naming what was wrong."""
    md = read_model_description(plant)
    folder = extract(plant)
    messages = []

    def log(component, instance_name, status, category, message):
        messages.append(message.decode())

    callbacks = fmi2.fmi2CallbackFunctions()
    callbacks.logger = fmi2.fmi2CallbackLoggerTYPE(log)
    callbacks.allocateMemory = fmi2.defaultCallbacks.allocateMemory
    callbacks.freeMemory = fmi2.defaultCallbacks.freeMemory
    vr = {v.name: v.valueReference for v in md.modelVariables}
    m = FMU2Model(guid=md.guid, unzipDirectory=folder, modelIdentifier="Puma560", instanceName="me")
    m.instantiate(callbacks=callbacks)
    m.setupExperiment(startTime=0.0)
    m.setReal([vr["q0[2]"]], [0.3])
    m.setBoolean([vr["uncertainty"]], [False])
    m.enterInitializationMode()
    x, dx = (ctypes.c_double * 6)(), (ctypes.c_double * 6)()
    m.fmi2GetContinuousStates(m.component, x, 6)
    assert list(x) == [0.0, 0.3, 0.0, 0.0, 0.0, 0.0]  # the states follow q0 in initialization
    m.exitInitializationMode()
    info = fmi2EventInfo()
    m.fmi2NewDiscreteStates(m.component, ctypes.byref(info))
    assert not info.newDiscreteStatesNeeded and not info.terminateSimulation
    assert not info.nextEventTimeDefined  # no fault: no time event
    m.enterContinuousTimeMode()
    m.getDerivatives(dx, 6)
    assert list(dx[:3]) == [0.0, 0.0, 0.0]  # der(q) = qd = 0 at rest
    qdd = m.getReal([vr[n] for n in names("qdd")])
    assert list(dx[3:]) == qdd and qdd[1] != 0.0  # der(qd) = qdd: gravity pulls joint 2
    state = m.getFMUstate()
    m.setTime(0.5)
    m.setContinuousStates((ctypes.c_double * 6)(0.1, 0.2, 0.3, 1.0, 2.0, 3.0), 6)
    assert m.getReal([vr[n] for n in names("qd")]) == [1.0, 2.0, 3.0]
    m.setFMUstate(state)
    m.getContinuousStates(x, 6)
    assert list(x) == [0.0, 0.3, 0.0, 0.0, 0.0, 0.0]
    data = m.serializeFMUstate(state)
    cs = FMU2Slave(guid=md.guid, unzipDirectory=folder, modelIdentifier="Puma560", instanceName="cs")
    cs.instantiate(callbacks=callbacks)
    with pytest.raises(Exception):
        cs.deSerializeFMUstate(data)
    assert any("taken from a Model Exchange instance; this instance runs Co-Simulation" in msg
               for msg in messages), messages[-3:]
    cs.freeInstance()
    # Wrong sizes, a non-finite state, then a Model Exchange call in the wrong mode.
    for call, text in [
        (lambda: m.setContinuousStates((ctypes.c_double * 6)(), 5), "nx = 5, the model has 6"),
        (lambda: m.getEventIndicators((ctypes.c_double * 1)(), 1), "ni = 1, the model has 0"),
    ]:
        restart_in_continuous_time_mode(m)
        with pytest.raises(Exception):
            call()
        assert any(text in msg for msg in messages), (text, messages[-3:])
    restart_in_continuous_time_mode(m)
    with pytest.raises(Exception):
        m.setContinuousStates((ctypes.c_double * 6)(0.0, float("nan"), 0.0, 0.0, 0.0, 0.0), 6)
    assert any("continuous state 2 = NaN" in msg or "continuous state 2 = nan" in msg.lower()
               for msg in messages), messages[-3:]
    m.reset()
    with pytest.raises(Exception):
        m.enterContinuousTimeMode()
    assert any("fmi2EnterContinuousTimeMode: not allowed in state 'instantiated'" in msg
               for msg in messages), messages[-3:]
    m.freeInstance()
