"""Small pieces the fmpy tests share: variable names of a joint vector, a logged
simulate_fmu, the FMU Manipulation Toolbox's check, and the closed loop of the two FMUs
through fmpy's FMU2Slave or FMU3Slave (``closed_loop``)."""

import math
import re
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
from fmpy import extract, read_model_description, simulate_fmu
from fmpy.fmi2 import FMU2Slave
from fmpy.fmi3 import FMU3Slave

JOINTS = (1, 2, 3)


def names(base):
    """The FMI 2.0 names of a joint vector: ``base[1]``, ``base[2]``, ``base[3]``."""
    return [f"{base}[{i}]" for i in JOINTS]


def simulate_logged(path, messages, **options):
    """``fmpy.simulate_fmu(path, **options)`` with what the FMU logs appended to
    ``messages`` (also when the call raises)."""
    return simulate_fmu(path, logger=lambda *args: messages.append(args[-1]), **options)


def simulate_to_a_discard(path, **options):
    """A run of 1 s at 1 ms through ``simulate_fmu`` that the FMU is expected to end early
    (fmi2Discard); returns the result and what the FMU logged."""
    messages = []
    result = simulate_logged(path, messages, stop_time=1.0, output_interval=1e-3, **options)
    return result, messages


def fmutool_check(path):
    """Runs ``fmutool -check`` on ``path`` and asserts it found the FMU compliant with
    FMI 2.0 and reported no error."""
    fmutool = Path(sys.executable).parent / "fmutool"
    if not fmutool.exists():
        fmutool = shutil.which("fmutool")
    assert fmutool, "fmutool (fmu-manipulation-toolbox) is not installed in the venv"
    result = subprocess.run(
        [str(fmutool), "-input", str(path), "-check"], capture_output=True, text=True, timeout=120
    )
    output = result.stdout + result.stderr
    assert result.returncode == 0, output
    assert not [line for line in output.splitlines() if "ERROR" in line], output
    assert "compliant with FMI-2.0" in output, output


# The closed loop of Puma560.fmu and Aftc.fmu through fmpy (FMU2Slave or FMU3Slave), in
# the interface page's order or as a Jacobi master, on the Rust master's time grid.

OMEGA = math.pi / 5  # rad/s, the controller's default reference frequency
# The arm starting on the paper reference: q0 = q_ref(0) = 0, qd0 = qd_ref(0) = (0, -omega, 0).
ON_REFERENCE = (("qd0[2]", -OMEGA),)
_INDEXED = re.compile(r"^(?P<base>[^\[]+)\[(?P<i>[123])\](?P<rest>.*)$")


class Slave:
    """One instance of an FMI 2.0 (``FMU2Slave``) or FMI 3.0 (``FMU3Slave``) FMU, with the
    FMI 2.0 names of the interface page on both: ``name[i]`` (and ``fault[i].kind``) is
    element i of the FMI 3.0 array ``name`` (``fault.kind``)."""

    def __init__(self, path, name, record_log=False):
        """With ``record_log`` (FMI 2.0), what the instance logs is appended to
        ``messages`` (text) by a logger of its own: fmpy's default logger goes through its
        printf proxy, which keeps one process-wide logger, and after a
        ``simulate_fmu(logger=...)`` elsewhere in the process that one may be gone."""
        md = read_model_description(str(path))
        self.fmi3 = md.fmiVersion.startswith("3")
        self.vars = {v.name: v for v in md.modelVariables}
        kind = FMU3Slave if self.fmi3 else FMU2Slave
        self.fmu = kind(guid=md.guid, unzipDirectory=extract(str(path)),
                        modelIdentifier=md.coSimulation.modelIdentifier, instanceName=name)
        self.messages = []
        if record_log:
            assert not self.fmi3, "record_log is for FMI 2.0 instances"
            from fmpy import calloc, free
            from fmpy.fmi2 import (fmi2CallbackAllocateMemoryTYPE, fmi2CallbackFreeMemoryTYPE,
                                   fmi2CallbackFunctions, fmi2CallbackLoggerTYPE)
            self.callbacks = fmi2CallbackFunctions()
            self.callbacks.logger = fmi2CallbackLoggerTYPE(
                lambda env, name, status, category, message: self.messages.append(message.decode()))
            self.callbacks.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
            self.callbacks.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
            self.fmu.instantiate(callbacks=self.callbacks)
        else:
            self.fmu.instantiate()

    @staticmethod
    def _value(var, value):
        """An enumeration item (by name or integer), a Boolean, or a real."""
        if var.type == "Enumeration":
            items = {i.name: int(i.value) for i in var.declaredType.items}
            return items[value] if isinstance(value, str) else int(value)
        if var.type == "Boolean":
            return value if isinstance(value, bool) else value == "true"
        return float(value)

    def set_parameters(self, parameters):
        """Sets ``(name, value)`` pairs (FMI 2.0 names; enumerations by item name) before
        initialization; in FMI 3.0 the elements of an array are set as the whole array,
        the others at their start values."""
        arrays = {}
        for name, value in parameters:
            m = _INDEXED.match(name)
            if self.fmi3 and m:
                base = m["base"] + m["rest"]
                var = self.vars[base]
                if base not in arrays:
                    arrays[base] = [self._value(var, x) for x in _starts(var)]
                arrays[base][int(m["i"]) - 1] = self._value(var, value)
            else:
                arrays[name] = [self._value(self.vars[name], value)]
        for name, values in arrays.items():
            var = self.vars[name]
            vr = [var.valueReference]
            if var.type in ("Enumeration", "Integer", "Int64"):
                (self.fmu.setInt64 if self.fmi3 else self.fmu.setInteger)(vr, values)
            elif var.type == "Boolean":
                self.fmu.setBoolean(vr, values)
            else:
                (self.fmu.setFloat64 if self.fmi3 else self.fmu.setReal)(vr, values)

    def initialize(self, stop):
        if self.fmi3:
            self.fmu.enterInitializationMode(startTime=0.0, stopTime=stop)
        else:
            self.fmu.setupExperiment(startTime=0.0, stopTime=stop)
            self.fmu.enterInitializationMode()
        self.fmu.exitInitializationMode()

    def port(self, *bases, boolean=False):
        """The joint vectors ``bases`` one after the other (3 values each), reals or, with
        ``boolean``, Booleans: a :class:`Port`."""
        if self.fmi3:
            vr = [self.vars[b].valueReference for b in bases]
        else:
            vr = [self.vars[x].valueReference for b in bases for x in names(b)]
        return Port(self, vr, 3 * len(bases), boolean)

    def step(self, t, h):
        if self.fmi3:
            event, terminate, early, last = self.fmu.doStep(t, h)
            assert not (event or terminate or early) and last == t + h, (event, terminate, early, last)
        else:
            self.fmu.doStep(currentCommunicationPoint=t, communicationStepSize=h)

    def free(self):
        self.fmu.terminate()
        self.fmu.freeInstance()


class Port:
    """Reads and writes a fixed set of an instance's values through fmpy's bound FMI
    functions (``fmi2GetReal``, ``fmi3GetFloat64``, ..., which check the status), with
    the value references and the value buffer made once: what FMU2Slave.getReal does on
    every call, without re-making them. ``get()`` returns the buffer itself (a ctypes
    array, overwritten by the next call); ``set(values)`` takes a buffer or a list."""

    def __init__(self, slave, vr, n, boolean):
        fmu = slave.fmu
        if slave.fmi3:
            from fmpy.fmi3 import fmi3Boolean as b_type, fmi3Float64 as r_type, \
                fmi3ValueReference as vr_type
            kind = "Boolean" if boolean else "Float64"
            get, set_ = getattr(fmu, f"fmi3Get{kind}"), getattr(fmu, f"fmi3Set{kind}")
            extra = (n,)
        else:
            from fmpy.fmi2 import fmi2Boolean as b_type, fmi2Real as r_type, \
                fmi2ValueReference as vr_type
            kind = "Boolean" if boolean else "Real"
            get, set_ = getattr(fmu, f"fmi2Get{kind}"), getattr(fmu, f"fmi2Set{kind}")
            extra = ()
        self.array = (b_type if boolean else r_type) * n
        self.buffer = self.array()
        args = (fmu.component, (vr_type * len(vr))(*vr), len(vr))
        self._get = lambda: get(*args, self.buffer, *extra)
        self._set = lambda values: set_(*args, values, *extra)

    def get(self):
        self._get()
        return self.buffer

    def set(self, values):
        if not isinstance(values, self.array):
            values = self.array(*values)
        self._set(values)


def _starts(var):
    """The start values of an FMI 3.0 array of three (enumeration items as integers)."""
    texts = var.start.split() if var.start else ["0"] * 3
    if var.type in ("Enumeration", "Int64"):
        return [int(x) for x in texts]
    return [x == "true" for x in texts] if var.type == "Boolean" else [float(x) for x in texts]


def communication_points(stop, step=1e-3, pattern=()):
    """The communication points t_k and steps h_k of the Rust master
    (``cosim::closed_loop::Scenario::steps`` and ``step_from``), to the bit: fixed steps
    t_k = k h, or with ``pattern`` those sizes in turn, t_(k+1) = t_k + pattern[k mod n];
    the last step ends on ``stop``."""
    if pattern:
        n, t = 0, 0.0
        while t < stop - 1e-9 * pattern[0]:
            t += pattern[n % len(pattern)]
            n += 1
    else:
        n = math.ceil(stop / step - 1e-9)
    t = 0.0
    for k in range(n):
        h = pattern[k % len(pattern)] if pattern else step
        if k + 1 == n:
            h = stop - t
        yield t, h
        t = t + h if pattern else (k + 1) * step


def closed_loop(plant_path, controller_path, stop, step=1e-3, pattern=(), jacobi=False,
                plant=(), controller=()):
    """The closed loop of the plant and controller FMUs at ``plant_path``,
    ``controller_path`` (FMI 2.0 or 3.0) with the parameters ``plant``, ``controller``
    (``(name, value)`` pairs, FMI 2.0 names), on :func:`communication_points`.

    In the interface page's order (Gauss-Seidel): read q, qd from the plant; set them on
    the controller; read its tau; set it on the plant; step both. With ``jacobi``
    (fixed steps only), as ``cosim::closed_loop::run_fmus_jacobi`` with its plain master:
    both FMUs stepped on the values exchanged after the previous step (before the first,
    the outputs after initialization), so the torque the plant gets on [t_k, t_k + h] and
    the flags read with it come from the measurement at t_(k-1).

    Returns the arrays ``time``, ``q``, ``tau``, ``error`` (n x 3) and ``detected`` (n x 3
    Booleans) of every communication point t_k, before the step from t_k."""
    assert not (jacobi and pattern), "the Jacobi master runs fixed steps"
    p, c = Slave(plant_path, "plant"), Slave(controller_path, "controller")
    p.set_parameters(plant)
    c.set_parameters(controller)
    for s in (p, c):
        s.initialize(stop)
    y_out, tau_in = p.port("q", "qd"), p.port("tau")
    y_in, u_out = c.port("q", "qd"), c.port("tau", "error")
    det = c.port("fault_detected", boolean=True)
    time, q, u, detected = [], [], [], []
    if jacobi:
        y = y_out.get()[:]
        y_in.set(y)
        tau, d = u_out.get()[:], det.get()[:]
    for t, h in communication_points(stop, step, pattern):
        if jacobi:
            tau_in.set(tau[:3])
            y_in.set(y)
        else:
            y = y_out.get()      # 1. read q, qd from the plant
            y_in.set(y)          # 2. set them on the controller,
            tau = u_out.get()    #    read its torque
            d = det.get()
            tau_in.set(tau[:3])  # 3. set it on the plant
        time.append(t)
        q.append(y[:3])
        u.append(tau[:])
        detected.append(d[:])
        p.step(t, h)             # 4. step both
        c.step(t, h)
        if jacobi:
            y, tau, d = y_out.get()[:], u_out.get()[:], det.get()[:]
    for s in (p, c):
        s.free()
    u = np.array(u).reshape(-1, 6)
    return {"time": np.array(time), "q": np.array(q).reshape(-1, 3), "tau": u[:, :3],
            "error": u[:, 3:], "detected": np.array(detected, bool).reshape(-1, 3)}
