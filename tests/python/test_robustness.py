"""Diverging and hostile runs of the packaged FMUs through fmpy.simulate_fmu: they end
gracefully. fmpy's co-simulation loop (fmpy/simulation.py, simulateCS) handles an
fmi2Discard of fmi2DoStep by asking fmi2GetBooleanStatus(fmi2Terminated) and, when it is
true, fmi2GetRealStatus(fmi2LastSuccessfulTime): it records the outputs at that time and
stops without raising, then calls fmi2Terminate. Any other failing status (fmi2Error, or a
discard outside fmi2DoStep) is raised as fmpy's FMICallException, after the FMU has logged
why; the process is never taken down.
"""

import math
import time
from pathlib import Path

import numpy as np
import pytest
from fmpy import simulate_fmu
from fmpy.fmi1 import FMICallException  # fmpy raises it for FMI 2.0 calls too

from fmpy_support import names, simulate_logged, simulate_to_a_discard

H = 1e-3



def torque_table(switch_time, huge):
    """tau = (5, 20, -3) N.m, then `huge` on every joint from `switch_time` (a step)."""
    dtype = [("time", np.float64)] + [(n, np.float64) for n in names("tau")]
    rows = [
        (0.0, 5.0, 20.0, -3.0),
        (switch_time, 5.0, 20.0, -3.0),
        (switch_time, huge, huge, huge),
        (1.0, huge, huge, huge),
    ]
    return np.array(rows, dtype=dtype)


def test_plant_diverging_mid_run_stops_at_the_last_successful_time(fmu_path):
    result, messages = simulate_to_a_discard(
        fmu_path,
        input=torque_table(0.25, 1e300),
        output=names("q") + names("qd") + names("tau_actual"),
    )
    t = result["time"]
    # Stopped at the step that diverged, not at the stop time, without raising.
    assert 0.2 < t[-1] <= 0.26, t[-1]
    assert t[-1] == t[-2], "fmpy records the last successful time once more"
    for n in names("q") + names("qd") + names("tau_actual"):
        assert np.all(np.isfinite(result[n])), n
    assert any(b"non-finite" in m and b"discarded" in m for m in messages), messages


def test_a_hostile_controller_gain_ends_gracefully(fmu_path):
    aftc = str(Path(fmu_path).with_name("Aftc.fmu"))
    # Measurements moving along a sine: the differentiator with lambda3 = 1e300 overflows.
    dtype = [("time", np.float64)] + [(n, np.float64) for n in names("q")]
    ts = np.arange(0.0, 0.5 + H / 2, H)
    table = np.array(
        [(t, 0.1 * math.sin(3 * t), 0.2 * math.sin(2 * t), -0.1 * math.sin(t)) for t in ts],
        dtype=dtype,
    )
    messages = []
    outputs = names("tau") + names("residual")
    # Only q is driven: fmpy warns about the other inputs, which keep their start values.
    try:
        result = simulate_logged(
            aftc,
            messages,
            stop_time=0.5,
            output_interval=H,
            input=table,
            start_values={"lambda3": 1e300},
            output=outputs,
        )
    except FMICallException as e:
        # A clean exception: the controller computes its outputs when they are read,
        # so the divergence is reported by fmi2GetReal (fmi2Discard), which fmpy's
        # loop does not handle (it handles a discard of fmi2DoStep only). The FMU
        # logged why before.
        assert "fmi2GetReal" in str(e) and "discard" in str(e), e
    else:
        assert result["time"][-1] < 0.5, "the run diverged and stopped"
        for n in outputs:
            assert np.all(np.isfinite(result[n])), n
    assert any(b"non-finite" in m for m in messages), messages


def test_invalid_parameter_raises_a_clean_exception(fmu_path):
    messages = []
    with pytest.raises(FMICallException):
        simulate_logged(
            fmu_path,
            messages,
            stop_time=0.01,
            start_values={"fault_scenario": 4, "fault[1].kind": 2, "fault[1].rate": 0.0},
        )
    assert any(b"fault[1].rate" in m for m in messages), messages


def test_a_step_too_large_to_compute_is_refused_at_once(fmu_path):
    messages = []
    started = time.monotonic()
    with pytest.raises(FMICallException):
        simulate_logged(
            fmu_path,
            messages,
            stop_time=1e6,
            output_interval=1e6,
            output=names("q"),
        )
    assert time.monotonic() - started < 10.0
    assert any(b"substeps" in m for m in messages), messages
