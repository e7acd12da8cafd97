"""Exact communication points seen from fmpy: with an epoch-based start time (1.7e9 s, as in
hardware-in-the-loop set-ups) fmpy's own loop (t_k = start + k h) runs both FMUs to the end,
and a doStep half a second ahead of the FMU's time is refused with a message naming the
expected and the given point (it used to be accepted: the FMU jumped 0.5 s)."""

from fmpy import extract, fmi2, read_model_description, simulate_fmu
from fmpy.fmi1 import FMICallException  # fmpy raises it for FMI 2.0 calls too
from fmpy.fmi2 import FMU2Slave
import pytest

from closed_loop_support import packaged  # noqa: F401  (fixture)

T0 = 1.7e9
H = 1e-3


@pytest.mark.parametrize("name", ["Puma560.fmu", "Aftc.fmu"])
def test_fmpy_runs_from_an_epoch_start_time(packaged, name):  # noqa: F811
    result = simulate_fmu(str(packaged[name]), start_time=T0, stop_time=T0 + 1.0,
                          step_size=H, output_interval=H)
    assert result["time"][0] == T0
    assert result["time"][-1] == pytest.approx(T0 + 1.0, abs=1e-6)
    assert len(result) == 1001


@pytest.mark.parametrize("name", ["Puma560.fmu", "Aftc.fmu"])
def test_a_point_half_a_second_ahead_is_refused(packaged, name):  # noqa: F811
    path = str(packaged[name])
    md = read_model_description(path)
    messages = []

    def logger(component_environment, instance_name, status, category, message):
        messages.append(message.decode())

    slave = FMU2Slave(guid=md.guid, unzipDirectory=extract(path),
                      modelIdentifier=md.coSimulation.modelIdentifier, instanceName="exact time")
    callbacks = fmi2.fmi2CallbackFunctions()
    callbacks.logger = fmi2.fmi2CallbackLoggerTYPE(logger)
    callbacks.allocateMemory = fmi2.defaultCallbacks.allocateMemory
    callbacks.freeMemory = fmi2.defaultCallbacks.freeMemory
    slave.instantiate(callbacks=callbacks, loggingOn=False)
    try:
        slave.setupExperiment(startTime=T0)
        slave.enterInitializationMode()
        slave.exitInitializationMode()
        slave.doStep(currentCommunicationPoint=T0, communicationStepSize=H)
        t = T0 + H
        with pytest.raises(FMICallException):
            slave.doStep(currentCommunicationPoint=t + 0.5, communicationStepSize=H)
    finally:
        slave.freeInstance()
    text = " ".join(messages)
    assert f"expected {t!r}" in text and f"given {t + 0.5!r}" in text, text
