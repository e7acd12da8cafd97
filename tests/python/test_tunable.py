"""Tunable parameters from fmpy: the closed loop of the two packaged FMUs driven with fmpy's
FMU2Slave, retuned mid-run as a system-level user would (interface page, round 2).

- a fault injected into the plant at t = 4 s through fault[2].* is flagged on joint 2;
- raising torque_threshold[2] on the controller at t = 4.5 s drops that flag (0 ... a
  threshold the residual never reaches), and an invalid value is refused with an exception
  (fmi2Error) while the run goes on with the old one.
"""

import math
import shutil

import numpy as np
import pytest
from fmpy import extract, read_model_description
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import (FMU2Slave, fmi2CallbackAllocateMemoryTYPE, fmi2CallbackFreeMemoryTYPE,
                       fmi2CallbackFunctions, fmi2CallbackLoggerTYPE)
from fmpy import calloc, free

from closed_loop_support import packaged  # noqa: F401  (fixture)

OMEGA = math.pi / 5
H = 1e-3


class Slave:
    def __init__(self, path, name):
        self.md = read_model_description(path)
        self.v = {x.name: x for x in self.md.modelVariables}
        self.dir = extract(path)
        self.fmu = FMU2Slave(guid=self.md.guid, unzipDirectory=self.dir,
                             modelIdentifier=self.md.coSimulation.modelIdentifier,
                             instanceName=name)
        # A logger of our own that records the messages. (fmpy's default logger goes
        # through its printf proxy, which keeps one process-wide logger: after a
        # simulate_fmu(logger=...) elsewhere in the process that one may be gone.)
        self.messages = []
        self.callbacks = fmi2CallbackFunctions()
        self.callbacks.logger = fmi2CallbackLoggerTYPE(
            lambda env, name, status, category, message: self.messages.append(message.decode()))
        self.callbacks.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
        self.callbacks.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
        self.fmu.instantiate(callbacks=self.callbacks)

    def vrs(self, base):
        return [self.v[f"{base}[{i}]"].valueReference for i in (1, 2, 3)]

    def set(self, name, value):
        x = self.v[name]
        if x.type == "Enumeration":
            items = {i.name: int(i.value) for i in x.declaredType.items}
            self.fmu.setInteger([x.valueReference], [items[value]])
        else:
            self.fmu.setReal([x.valueReference], [float(value)])

    def start(self, parameters):
        self.fmu.setupExperiment(startTime=0.0)
        for n, x in parameters.items():
            self.set(n, x)
        self.fmu.enterInitializationMode()
        self.fmu.exitInitializationMode()

    def close(self):
        self.fmu.terminate()
        self.fmu.freeInstance()
        shutil.rmtree(self.dir, ignore_errors=True)


def run(packaged, stop, tune):  # noqa: F811
    """The loop in the interface page's order; `tune(t, plant, controller)` at each t_k.
    Returns the times and the flags (n x 3)."""
    plant = Slave(str(packaged["Puma560.fmu"]), "plant")
    ctrl = Slave(str(packaged["Aftc.fmu"]), "controller")
    plant.start({"fault_scenario": "custom", "qd0[2]": -OMEGA})
    ctrl.start({})
    y_vr = plant.vrs("q") + plant.vrs("qd")
    u_vr = ctrl.vrs("q") + ctrl.vrs("qd")
    n = round(stop / H)
    time = np.arange(n) * H
    flags = np.zeros((n, 3), dtype=bool)
    try:
        for k in range(n):
            t = k * H
            tune(t, plant, ctrl)
            ctrl.fmu.setReal(u_vr, plant.fmu.getReal(y_vr))
            plant.fmu.setReal(plant.vrs("tau"), ctrl.fmu.getReal(ctrl.vrs("tau")))
            flags[k] = ctrl.fmu.getBoolean(ctrl.vrs("fault_detected"))
            plant.fmu.doStep(currentCommunicationPoint=t, communicationStepSize=H)
            ctrl.fmu.doStep(currentCommunicationPoint=t, communicationStepSize=H)
    finally:
        plant.close()
        ctrl.close()
    return time, flags


def test_a_fault_injected_and_a_threshold_retuned_mid_run(packaged):  # noqa: F811
    refused = []

    def tune(t, plant, ctrl):
        if k_of(t) == 4000:
            plant.set("fault[2].time", 4.0)
            plant.set("fault[2].value", 30.0)
            plant.set("fault[2].kind", "bias")
        if k_of(t) == 4500:
            with pytest.raises(FMICallException):
                ctrl.set("torque_threshold[2]", -1.0)  # refused: thresholds are > 0
            refused.append(t)
            assert "torque_threshold" in ctrl.messages[-1], ctrl.messages[-1:]
        if k_of(t) == 4600:
            ctrl.set("torque_threshold[2]", 1000.0)

    time, flags = run(packaged, 5.0, tune)
    assert refused == [4.5]
    joint2 = time[flags[:, 1]]
    assert not flags[(time > 0.5) & (time < 4.0)].any(), "healthy before the injection"
    assert joint2.size and 4.0 <= joint2[0] < 4.05, joint2[:3]
    # The refused value changed nothing: still flagged between 4.5 and 4.6 s.
    assert flags[(time >= 4.5) & (time < 4.6), 1].all()
    # Retuned to 1000 N.m: the flag drops from the sample at 4.6 s on.
    assert not flags[time >= 4.6, 1].any()
    assert not flags[time >= 0.5][:, [0, 2]].any()


def k_of(t):
    return round(t / H)
