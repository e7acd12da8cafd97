#!/usr/bin/env python3
"""The importer's view: the paper's closed loop (30 s at h = 1 ms, AFTC defaults,
fault paper1, the arm started on the reference) driven by fmpy's FMU2Slave in the
master order of the interface page (plant fmi2GetReal q, qd; controller fmi2SetReal
q, qd; fmi2GetReal tau, error, residual, fault_estimate, sliding; fmi2GetBoolean
fault_detected; plant fmi2SetReal tau; fmi2DoStep both), against the same loop on
two trivial FMUs with the same inputs and outputs and no physics, built from the
project's FMI layer (target/fmu/fixtures/, `cargo run --release -p fmu-build --bin
package-fixtures`). Runs alternate ours, trivial, ours, trivial, ... in one process;
prints the median ratio ours/trivial (goal <= 1.2) with the absolute times.

    cargo run --release -p fmu-build
    cargo run --release -p fmu-build --bin package-fixtures
    .venv/bin/python scripts/bench_fmpy.py [--reps N] [--stop SECONDS]
"""

import argparse
import datetime
import math
import os
import shutil
import statistics
import sys
import time

from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
TARGET = os.environ.get("CARGO_TARGET_DIR", os.path.join(ROOT, "target"))
FMU_DIR = os.path.join(TARGET, "fmu")


def machine():
    cpu = "unknown CPU"
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    cpu = line.split(":", 1)[1].strip()
                    break
    except OSError:
        pass
    date = datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ")
    return f"machine: nproc {os.cpu_count()}, {cpu}, {date}; Python {sys.version.split()[0]}"


class Loaded:
    """An extracted FMU with its variables by name."""

    def __init__(self, path):
        if not os.path.exists(path):
            sys.exit(f"{path} is missing: see the usage at the top of {__file__}")
        self.path = path
        self.md = read_model_description(path)
        self.dir = extract(path)
        self.vr = {v.name: v.valueReference for v in self.md.modelVariables}
        self.vars = {v.name: v for v in self.md.modelVariables}

    def vr3(self, *names):
        return [self.vr[f"{n}[{i}]"] for n in names for i in (1, 2, 3)]

    def slave(self, name):
        return FMU2Slave(
            guid=self.md.guid,
            unzipDirectory=self.dir,
            modelIdentifier=self.md.coSimulation.modelIdentifier,
            instanceName=name,
        )

    def set_parameters(self, slave, parameters):
        for name, value in parameters.items():
            v = self.vars[name]
            if v.type == "Real":
                slave.setReal([v.valueReference], [float(value)])
            elif v.type == "Boolean":
                slave.setBoolean([v.valueReference], [bool(value)])
            elif v.type == "Enumeration":
                items = [item.name for item in v.declaredType.items]
                slave.setInteger([v.valueReference], [items.index(value) + 1])
            else:
                slave.setInteger([v.valueReference], [int(value)])

    def close(self):
        shutil.rmtree(self.dir, ignore_errors=True)


def closed_loop(plant, ctrl, plant_parameters, stop, h):
    """One run in the interface order; returns (seconds, final q, steps)."""
    p = plant.slave("plant")
    c = ctrl.slave("controller")
    plant_out = plant.vr3("q", "qd")
    plant_tau = plant.vr3("tau")
    ctrl_in = ctrl.vr3("q", "qd")
    ctrl_out = ctrl.vr3("tau", "error", "residual", "fault_estimate", "sliding")
    detected = ctrl.vr3("fault_detected")
    n = math.ceil(stop / h - 1e-9)
    start = time.perf_counter()
    p.instantiate()
    c.instantiate()
    plant.set_parameters(p, plant_parameters)
    for s in (p, c):
        s.setupExperiment(startTime=0.0, stopTime=stop)
        s.enterInitializationMode()
        s.exitInitializationMode()
    y = None
    for k in range(n):
        t = k * h
        step = stop - t if k + 1 == n else h
        y = p.getReal(plant_out)
        c.setReal(ctrl_in, y)
        u = c.getReal(ctrl_out)
        c.getBoolean(detected)
        p.setReal(plant_tau, u[:3])
        p.doStep(t, step)
        c.doStep(t, step)
    for s in (p, c):
        s.terminate()
        s.freeInstance()
    return time.perf_counter() - start, y[:3], n


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--reps", type=int, default=5, help="pairs of runs (default 5)")
    ap.add_argument("--stop", type=float, default=30.0, help="stop time, s (default 30)")
    args = ap.parse_args()
    h = 1e-3
    ours = (Loaded(os.path.join(FMU_DIR, "Puma560.fmu")), Loaded(os.path.join(FMU_DIR, "Aftc.fmu")))
    trivial = (
        Loaded(os.path.join(FMU_DIR, "fixtures", "TrivialPlant.fmu")),
        Loaded(os.path.join(FMU_DIR, "fixtures", "TrivialController.fmu")),
    )
    paper1 = {"fault_scenario": "paper1", "qd0[2]": -math.pi / 5}
    # One short warm-up of each (imports, first dlopen, caches).
    closed_loop(*ours, paper1, 0.1, h)
    closed_loop(*trivial, {}, 0.1, h)
    t_ours, t_trivial, ratios = [], [], []
    for _ in range(args.reps):
        a, q, n = closed_loop(*ours, paper1, args.stop, h)
        b, _, _ = closed_loop(*trivial, {}, args.stop, h)
        t_ours.append(a)
        t_trivial.append(b)
        ratios.append(a / b)
    for fmu in ours + trivial:
        fmu.close()
    print(machine())
    print(f"fmpy FMU2Slave, {args.stop} s at h = {h} s ({n} steps), {args.reps} interleaved pairs")
    print(f"{'run':<44} {'median s':>10} {'us/step':>10} {'x real time':>12}")
    for name, ts in (
        ("Puma560.fmu + Aftc.fmu (paper1)", t_ours),
        ("TrivialPlant.fmu + TrivialController.fmu", t_trivial),
    ):
        m = statistics.median(ts)
        print(f"{name:<44} {m:>10.3f} {m / n * 1e6:>10.2f} {args.stop / m:>12.1f}")
    r = statistics.median(ratios)
    print(
        f"ours/trivial: median {r:.3f} (min {min(ratios):.3f}, max {max(ratios):.3f}); "
        f"goal <= 1.2: {'met' if r <= 1.2 else 'NOT met'}"
    )
    print(f"final q of our loop: {q}")


if __name__ == "__main__":
    main()
