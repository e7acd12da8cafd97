"""Exact communication points seen from fmpy: with an epoch-based start time (1.7e9 s, as in
hardware-in-the-loop set-ups) fmpy's points (t_k = start + k h) step both FMUs,
and a doStep half a second ahead of the FMU's time is refused with a message naming the
expected and the given point (it used to be accepted: the FMU jumped 0.5 s)."""

from contextlib import contextmanager

from fmpy import extract, fmi2, read_model_description, simulate_fmu
from fmpy.fmi1 import FMICallException  # fmpy raises it for FMI 2.0 calls too
from fmpy.fmi2 import FMU2Slave
import pytest

from closed_loop_support import packaged  # noqa: F401  (fixture)

T0 = 1.7e9
H = 1e-3


def slave(path, messages):
    md = read_model_description(path)

    def logger(component_environment, instance_name, status, category, message):
        messages.append(message.decode())

    s = FMU2Slave(guid=md.guid, unzipDirectory=extract(path),
                  modelIdentifier=md.coSimulation.modelIdentifier, instanceName="exact time")
    callbacks = fmi2.fmi2CallbackFunctions()
    callbacks.logger = fmi2.fmi2CallbackLoggerTYPE(logger)
    callbacks.allocateMemory = fmi2.defaultCallbacks.allocateMemory
    callbacks.freeMemory = fmi2.defaultCallbacks.freeMemory
    s.instantiate(callbacks=callbacks, loggingOn=False)
    return s


@contextmanager
def stepping_from_epoch(path, messages):
    """A slave of ``path`` initialized at ``T0``, in step mode; freed on exit."""
    s = slave(str(path), messages)
    try:
        s.setupExperiment(startTime=T0)
        s.enterInitializationMode()
        s.exitInitializationMode()
        yield s
    finally:
        s.freeInstance()


@pytest.mark.parametrize("name", ["Puma560.fmu", "Aftc.fmu"])
def test_fmpy_steps_from_an_epoch_start_time(packaged, name):  # noqa: F811
    # fmpy's simulate_fmu cannot run there: it stops when math.isclose(time, stop_time),
    # a relative 1e-9, i.e. 1.7 s early at 1.7e9. Its loop's points, t_k = start + k h,
    # through FMU2Slave instead.
    messages = []
    with stepping_from_epoch(packaged[name], messages) as s:
        for k in range(10_000):
            s.doStep(currentCommunicationPoint=T0 + k * H, communicationStepSize=H)
    assert not messages, messages


@pytest.mark.parametrize("name", ["Puma560.fmu", "Aftc.fmu"])
def test_simulate_fmu_runs_from_1e3(packaged, name):  # noqa: F811
    result = simulate_fmu(str(packaged[name]), start_time=1e3, stop_time=1e3 + 2.0,
                          step_size=H, output_interval=H)
    assert result["time"][0] == 1e3
    assert result["time"][-1] == pytest.approx(1e3 + 2.0, abs=1e-9)
    assert len(result) == 2001


@pytest.mark.parametrize("name", ["Puma560.fmu", "Aftc.fmu"])
def test_a_point_half_a_second_ahead_is_refused(packaged, name):  # noqa: F811
    messages = []
    with stepping_from_epoch(packaged[name], messages) as fmu:
        fmu.doStep(currentCommunicationPoint=T0, communicationStepSize=H)
        t = T0 + H
        with pytest.raises(FMICallException):
            fmu.doStep(currentCommunicationPoint=t + 0.5, communicationStepSize=H)
    text = " ".join(messages)
    assert f"expected {t!r}" in text and f"given {t + 0.5!r}" in text, text
