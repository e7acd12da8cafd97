"""Aftc.fmu seen by importers: validators, the interface page, refusals of bad parameters."""

import pytest
from fmpy import extract, read_model_description
from fmpy import fmi2
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import FMU2Slave
from fmpy.validation import validate_fmu

from fmpy_support import fmutool_check
from closed_loop_support import packaged  # noqa: F401  (fixture)


@pytest.fixture(scope="module")
def aftc(packaged):  # noqa: F811
    return str(packaged["Aftc.fmu"])


def test_fmpy_validate_finds_no_problem(aftc):
    assert validate_fmu(aftc) == []


def test_fmutool_check_passes(aftc):
    fmutool_check(aftc)


def test_interface_page(aftc):
    md = read_model_description(aftc, validate=True)
    assert md.coSimulation.modelIdentifier == "Aftc"
    v = {x.name: x for x in md.modelVariables}
    for base, causality, unit in [("q", "input", "rad"), ("qd", "input", "rad/s"), ("q_ref", "input", "rad"),
                                  ("qd_ref", "input", "rad/s"), ("qdd_ref", "input", "rad/s2"),
                                  ("tau", "output", "N.m"), ("residual", "output", "rad/s2"),
                                  ("fault_estimate", "output", "N.m"), ("error", "output", "rad")]:
        for i in (1, 2, 3):
            x = v[f"{base}[{i}]"]
            assert x.causality == causality and x.unit == unit, (x.name, x.causality, x.unit)
            if causality == "input":
                assert float(x.start) == 0.0
    for i in (1, 2, 3):
        d = v[f"fault_detected[{i}]"]
        assert (d.type, d.causality, d.variability) == ("Boolean", "output", "discrete")
        assert v[f"sliding[{i}]"].causality == "output"
    starts = {"controller": "AFTC", "surface": "NFTSM", "reaching": "superTwisting",
              "velocity_source": "SOED", "reference": "paper", "detection": "torque"}
    for name, item in starts.items():
        x = v[name]
        assert (x.type, x.causality, x.variability) == ("Enumeration", "parameter", "fixed")
        items = {i.name: i.value for i in x.declaredType.items}
        assert int(x.start) == int(items[item]), name
    assert abs(float(v["omega"].start) - 0.6283185307179586) < 1e-15
    for gain, start in {"l": 9, "p": 7, "phi": 1.5, "sigma1": 0.8, "sigma2": 1, "k1": 7, "k2": 7,
                        "K1": 5, "K2": 6, "b": 1000, "Kp": 15, "Kv": 10}.items():
        assert float(v[gain].start) == start, gain
    # tau depends directly on the inputs: the ModelStructure says so.
    tau1 = next(u for u in md.outputs if u.variable.name == "tau[1]")
    assert {d.name for d in tau1.dependencies} >= {"q[1]", "q[2]", "q[3]"}
    # Tunable: the gains and thresholds (interface page, round 2); fixed: the structure.
    for name in ["K1", "K2", "k1", "k2", "Kp", "Kv", "sigmoid_gain", "pftc_gain", "eta",
                 "epsilon_bar", "lambda1", "b", "nu", "sigma1", "sigma2", "threshold[1]",
                 "torque_threshold[3]", "detection_hysteresis", "filter_time"]:
        assert v[name].variability == "tunable", name
    for name in ["controller", "surface", "reaching", "velocity_source", "reference", "detection",
                 "l", "p", "phi", "ntsm_a", "ftsm_a1", "ftsm_a2", "omega"]:
        assert v[name].variability == "fixed", name
    # Every initial unknown declares its dependencies (no "depends on everything").
    assert md.initialUnknowns and all(u.dependencies is not None for u in md.initialUnknowns)


@pytest.mark.parametrize("name,value,culprit", [
    ("l", 8.0, "l"),        # even
    ("p", 9.0, "l"),        # l/p = 1 outside (1, 2)
    ("phi", 1.2, "phi"),    # phi <= l/p
    ("K1", -1.0, "K1"),     # negative gain
    ("lambda1", 0.0, "lambda1"),
    ("filter_time", -0.01, "filter_time"),
    ("detection_hysteresis", 1.0, "detection_hysteresis"),  # must lie in [0, 1)
])
def test_invalid_parameters_are_refused_naming_the_parameter(aftc, name, value, culprit):
    md = read_model_description(aftc)
    vr = {x.name: x.valueReference for x in md.modelVariables}
    messages = []

    def logger(component_environment, instance_name, status, category, message):
        messages.append(message.decode())

    slave = FMU2Slave(guid=md.guid, unzipDirectory=extract(aftc), modelIdentifier="Aftc",
                      instanceName="refusal")
    callbacks = fmi2.fmi2CallbackFunctions()
    callbacks.logger = fmi2.fmi2CallbackLoggerTYPE(logger)
    callbacks.allocateMemory = fmi2.defaultCallbacks.allocateMemory
    callbacks.freeMemory = fmi2.defaultCallbacks.freeMemory
    slave.instantiate(callbacks=callbacks, loggingOn=False)
    try:
        slave.setupExperiment(startTime=0.0)
        slave.setReal([vr[name]], [value])
        slave.enterInitializationMode()
        with pytest.raises(FMICallException):
            slave.exitInitializationMode()
    finally:
        slave.freeInstance()
    text = " ".join(messages)
    assert "fmi2ExitInitializationMode" in text and f"parameter {culprit}" in text, text
