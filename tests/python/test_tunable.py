"""Tunable parameters from fmpy: the closed loop of the two packaged FMUs driven with fmpy's
FMU2Slave, retuned mid-run as a system-level user would (interface page, round 2).

- a fault injected into the plant at t = 4 s through fault[2].* is flagged on joint 2;
- raising torque_threshold[2] on the controller at t = 4.5 s drops that flag (0 ... a
  threshold the residual never reaches), and an invalid value is refused with an exception
  (fmi2Error) while the run goes on with the old one.
"""

import math

import numpy as np
import pytest
from fmpy.fmi1 import FMICallException

from closed_loop_support import packaged  # noqa: F401  (fixture)
from fmpy_support import Slave

OMEGA = math.pi / 5
H = 1e-3


def run(packaged, stop, tune):  # noqa: F811
    """The loop in the interface page's order; `tune(t, plant, controller)` at each t_k.
    Returns the times and the flags (n x 3)."""
    plant = Slave(packaged["Puma560.fmu"], "plant")
    ctrl = Slave(packaged["Aftc.fmu"], "controller", record_log=True)
    plant.set_parameters([("fault_scenario", "custom"), ("qd0[2]", -OMEGA)])
    plant.initialize(stop)
    ctrl.initialize(stop)
    y, u = plant.port("q", "qd"), ctrl.port("q", "qd")
    tau_c, tau_p = ctrl.port("tau"), plant.port("tau")
    detected = ctrl.port("fault_detected", boolean=True)
    n = round(stop / H)
    time = np.arange(n) * H
    flags = np.zeros((n, 3), dtype=bool)
    try:
        for k in range(n):
            t = k * H
            tune(t, plant, ctrl)
            u.set(y.get())
            tau_p.set(tau_c.get())
            flags[k] = list(detected.get())
            plant.step(t, H)
            ctrl.step(t, H)
    finally:
        plant.free()
        ctrl.free()
    return time, flags


def test_a_fault_injected_and_a_threshold_retuned_mid_run(packaged):  # noqa: F811
    refused = []

    def tune(t, plant, ctrl):
        if k_of(t) == 4000:
            plant.set_parameters([("fault[2].time", 4.0), ("fault[2].value", 30.0),
                                  ("fault[2].kind", "bias")])
        if k_of(t) == 4500:
            with pytest.raises(FMICallException):
                ctrl.set_parameters([("torque_threshold[2]", -1.0)])  # refused: thresholds are > 0
            refused.append(t)
            assert "torque_threshold" in ctrl.messages[-1], ctrl.messages[-1:]
        if k_of(t) == 4600:
            ctrl.set_parameters([("torque_threshold[2]", 1000.0)])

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
