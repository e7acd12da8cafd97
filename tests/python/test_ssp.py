"""ClosedLoop.ssp (ssp/SystemStructure.ssd with both FMUs, packaged next to them by
``cargo run --release -p fmu-build``) in three SSP masters from PyPI: fmpy's
``fmpy.ssp.simulation.simulate_ssp``, Ecos (``ecospy``) and libcosim (``libcosimpy``).

All three are Jacobi masters: both FMUs step on the values exchanged after the previous
step, so the controller's torque lags the measurement by one step (ssp/README.md says what
that costs). Each run is compared with the Rust master running the same Jacobi loop on the
same FMUs (``closed-loop --jacobi --as <runner>``), which reproduces the runner's first
exchange (fmpy: zeros; Ecos, libcosim: the outputs after initialization) and its clock
(fmpy, Ecos: t += h; libcosim: whole nanoseconds). With those the trajectories agree to the
bit (observed 0); the bound below leaves room for a libm difference between processes. Any
other clock differs by one ulp in t_k, which this loop amplifies to 1e-3 rad within 30 s,
so no looser bound would mean anything.

What each runner applies of the SSD's parameter set "paper1" (fault_scenario = 2, i.e.
paper1, and qd0[2] = -pi/5):
- fmpy reads the bindings but simulate_ssp applies only the parameter_set argument: the
  test passes the bindings through it;
- Ecos and libcosim skip FMI 2 Enumeration variables (fault_scenario is one): with the
  shipped SSP they run fault-free (asserted below, so that a release that supports them
  shows up); the fault runs use a copy whose Puma560.fmu declares its enumerations as
  Integer (``integer_enumerations``, the workaround ssp/README.md documents).
"""

import zipfile
from pathlib import Path

import numpy as np
import pytest

from fmpy_support import names
from closed_loop_support import (  # noqa: F401  (fixtures)
    FAULT_TIME,
    OMEGA,
    RMSE_BOUND,
    ROOT,
    assert_fault_1_isolated,
    first_detections,
    packaged,
    rmse,
    rust_run,
    ssp_with_integer_enumerations,
)

STOP = 30.0
H = 1e-3
N = 30000
TOL = 1e-9  # rad: |q_master - q_rust| at every communication point
ON_REFERENCE = (f"qd0[2]={-OMEGA!r}",)  # fault-free, the arm on the reference



def compare(label, q, rust_q):
    dq = np.abs(q - rust_q).max()
    print(f"{label}: max |q - q_rust| = {dq:.3e} rad")
    assert dq <= TOL, f"{label}: {dq}"


def report(label, time, q, detected):
    r = rmse(time, q)
    print(f"{label}: RMSE {r} rad, first detections {first_detections(time, detected)}")
    assert (r < RMSE_BOUND).all(), r


@pytest.fixture(scope="module")
def integer_ssp(packaged, tmp_path_factory):  # noqa: F811
    return ssp_with_integer_enumerations(
        packaged["ClosedLoop.ssp"], tmp_path_factory.mktemp("ssp") / "ClosedLoopInteger.ssp")


# ---------------------------------------------------------------------------------------------
# The archive
# ---------------------------------------------------------------------------------------------


def test_archive_holds_the_committed_ssd_and_the_packaged_fmus(packaged):  # noqa: F811
    with zipfile.ZipFile(packaged["ClosedLoop.ssp"]) as z:
        assert sorted(z.namelist()) == [
            "SystemStructure.ssd", "resources/Aftc.fmu", "resources/Puma560.fmu"]
        assert z.read("SystemStructure.ssd") == (ROOT / "ssp" / "SystemStructure.ssd").read_bytes()
        for name in ("Puma560.fmu", "Aftc.fmu"):
            assert z.read(f"resources/{name}") == packaged[name].read_bytes(), name


def test_ssd_is_valid_ssp_1_0():
    from lxml import etree
    import fmpy.ssp

    schema = etree.XMLSchema(file=str(Path(fmpy.ssp.__file__).parent / "schema" / "SystemStructureDescription.xsd"))
    doc = etree.parse(str(ROOT / "ssp" / "SystemStructure.ssd"))
    assert schema.validate(doc), schema.error_log


def test_bound_fault_scenario_is_the_paper1_item(packaged):  # noqa: F811
    from fmpy import read_model_description
    from fmpy.ssp.ssd import find_components, read_ssd

    md = read_model_description(str(packaged["Puma560.fmu"]))
    items = {i.name: int(i.value) for t in md.typeDefinitions if t.name == "FaultScenario" for i in t.items}
    plant = next(c for c in find_components(read_ssd(str(packaged["ClosedLoop.ssp"])).system) if c.name == "plant")
    bound = {p.name: p.value for b in plant.parameterBindings for s in b.parameterValues for p in s.parameters}
    assert bound == {"fault_scenario": str(items["paper1"]), "qd0[2]": repr(-OMEGA)}


# ---------------------------------------------------------------------------------------------
# fmpy
# ---------------------------------------------------------------------------------------------


def bound_parameters(ssp):
    """The SSD's parameter bindings as one fmpy ParameterSet with component-prefixed names,
    the form simulate_ssp's parameter_set argument takes."""
    from fmpy.ssp.ssd import Parameter, ParameterSet, find_components, read_ssd

    out = ParameterSet(name="bindings")
    for c in find_components(read_ssd(str(ssp)).system):
        for binding in c.parameterBindings:
            for s in binding.parameterValues:
                for p in s.parameters:
                    q = Parameter(name=f"{c.name}.{p.name}")
                    q.type, q.value, q.unit = p.type, p.value, p.unit
                    out.parameters.append(q)
    return out


def test_fmpy_simulate_ssp(packaged, rust_run):  # noqa: F811
    from fmpy.ssp.simulation import simulate_ssp

    r = simulate_ssp(str(packaged["ClosedLoop.ssp"]), stop_time=STOP, step_size=H,
                     parameter_set=bound_parameters(packaged["ClosedLoop.ssp"]))
    assert len(r) == N
    # A row holds the time t_k at which its step started and the values after the step.
    q = np.column_stack([r[f"plant.{n}"] for n in names("q")])
    detected = np.column_stack([r[f"controller.{n}"] for n in names("fault_detected")])
    rust = rust_run("--jacobi", "--as", "fmpy-ssp")
    compare("fmpy simulate_ssp", q[:-1], rust["q"][1:])
    assert np.array_equal(detected[:-1], rust["detected"][1:])
    time = r["time"] + H
    report("fmpy simulate_ssp", time, q, detected)
    # simulate_ssp starts every connector at 0: the plant runs its first millisecond
    # without torque, which the motion residual sees (about half of actuator 2's threshold,
    # ssp/README.md) without a flag: none before the fault, as with the other runners.
    t1 = assert_fault_1_isolated(time, detected)
    print(f"fmpy simulate_ssp: fault detected at {t1:.3f} s")


# ---------------------------------------------------------------------------------------------
# Ecos
# ---------------------------------------------------------------------------------------------


def run_ecos(ssp, stop):
    from ecospy import EcosLib, EcosSimulation

    EcosLib.set_log_level("err")
    n = round(stop / H)
    time, q, detected = np.empty(n + 1), np.empty((n + 1, 3)), np.empty((n + 1, 3), bool)
    sim = EcosSimulation(ssp_path=str(ssp), step_size=H)
    try:
        assert sim.init(parameter_set="paper1")

        def record(k):
            time[k] = sim.get_time()
            q[k] = [sim.get_real(f"plant::{x}") for x in names("q")]
            detected[k] = [sim.get_bool(f"controller::{x}") for x in names("fault_detected")]

        record(0)
        for k in range(n):
            sim.step(1)
            record(k + 1)
        try:
            scenario = sim.get_integer("plant::fault_scenario")
        except Exception:
            scenario = None  # not a variable Ecos knows
        sim.terminate()
    finally:
        sim.free()
    return time, q, detected, scenario


def run_integer_ssp(run, ssp, rust_run, runner):
    """The SSP that binds ``fault_scenario`` as an integer (paper1's item, 2) through
    ``run`` (``run_ecos``, ``run_libcosim``) for STOP s, and the Rust Jacobi loop stepped
    as ``runner`` steps it: ``time, q, detected`` of the runner, and the Rust run."""
    time, q, detected, scenario = run(ssp, STOP)
    assert scenario == 2
    return time, q, detected, rust_run("--jacobi", "--as", runner)


def test_ecos(integer_ssp, rust_run):
    time, q, detected, rust = run_integer_ssp(run_ecos, integer_ssp, rust_run, "ecos")
    assert np.array_equal(time[:N], rust["time"])
    compare("Ecos", q[:N], rust["q"])
    report("Ecos", time, q, detected)
    t1 = assert_fault_1_isolated(time, detected)
    # Ecos reads the flags after setting the new inputs (a second pass after the exchange),
    # the Rust Jacobi trace with the torque the plant gets: one step apart at most.
    t1_rust = first_detections(rust["time"], rust["detected"])[0]
    assert abs(t1 - t1_rust) <= H + 1e-9, (t1, t1_rust)


def test_ecos_skips_the_enumeration_of_the_shipped_ssp(packaged, rust_run):  # noqa: F811
    time, q, detected, scenario = run_ecos(packaged["ClosedLoop.ssp"], 12.0)
    assert scenario is None, "Ecos now sets enumerations: run the shipped SSP with the fault"
    rust = rust_run("--jacobi", "--as", "ecos", plant=ON_REFERENCE, stop=12.0)
    compare("Ecos, shipped SSP (fault-free)", q[:-1], rust["q"])
    assert not detected.any()


# ---------------------------------------------------------------------------------------------
# libcosim
# ---------------------------------------------------------------------------------------------


def run_libcosim(ssp, stop):
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    from libcosimpy.CosimObserver import CosimObserver

    log_output_level(CosimLogLevel.ERROR)
    step_ns = round(H * 1e9)
    execution = CosimExecution.from_ssp_file(str(ssp), step_size=step_ns)
    observer = CosimObserver.create_last_value()
    assert execution.add_observer(observer)
    plant = execution.slave_index_from_instance_name("plant")
    ctrl = execution.slave_index_from_instance_name("controller")
    pv = {v.name.decode(): v.reference for v in execution.slave_variables(plant)}
    cv = {v.name.decode(): v.reference for v in execution.slave_variables(ctrl)}
    q_vr = [pv[x] for x in names("q")]
    d_vr = [cv[x] for x in names("fault_detected")]
    n = round(stop / H)
    time, q, detected = np.empty(n), np.empty((n, 3)), np.empty((n, 3), bool)
    # The first step initializes the execution: values are observed after each step.
    for k in range(n):
        assert execution.step(), k
        time[k] = execution.status().current_time * 1e-9
        q[k] = observer.last_real_values(plant, q_vr)
        detected[k] = observer.last_boolean_values(ctrl, d_vr)
    scenario = observer.last_integer_values(plant, [pv["fault_scenario"]])[0] if "fault_scenario" in pv else None
    execution.stop()
    return time, q, detected, scenario


def test_libcosim(integer_ssp, rust_run):
    time, q, detected, rust = run_integer_ssp(run_libcosim, integer_ssp, rust_run, "libcosim")
    compare("libcosim", q[:-1], rust["q"][1:])
    assert np.array_equal(detected[:-1], rust["detected"][1:])
    report("libcosim", time, q, detected)
    assert_fault_1_isolated(time, detected)


def test_libcosim_skips_the_enumeration_of_the_shipped_ssp(packaged, rust_run):  # noqa: F811
    time, q, detected, scenario = run_libcosim(packaged["ClosedLoop.ssp"], 12.0)
    assert scenario is None, "libcosim now sets enumerations: run the shipped SSP with the fault"
    rust = rust_run("--jacobi", "--as", "libcosim", plant=ON_REFERENCE, stop=12.0)
    compare("libcosim, shipped SSP (fault-free)", q[:-1], rust["q"][1:])
    assert not detected.any()
