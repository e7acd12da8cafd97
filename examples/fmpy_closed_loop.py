"""The PUMA560 closed loop with fmpy as the co-simulation master.

Puma560.fmu (the plant) and Aftc.fmu (the fault-tolerant controller) are wired in the order
of the interface page: at each communication point t_k

1. read q, qd from the plant;
2. set them on the controller and read its torque tau (computed from the measurement at t_k);
3. set tau on the plant;
4. doStep(t_k, h) on both.

The run is the paper's fault 1 (a 12 N.m bias on actuator 1 from t = 10 s) with the arm
starting on the reference (qd0[2] = -omega = -pi/5) and the controller's default parameters.

    pip install fmpy numpy
    cargo run --release -p fmu-build          # makes target/fmu/Puma560.fmu and Aftc.fmu
    python examples/fmpy_closed_loop.py [--stop 30] [--step 1e-3] [--out result.csv]
"""

import argparse
import math
from pathlib import Path

import numpy as np
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

JOINTS = (1, 2, 3)
OMEGA = math.pi / 5  # the controller's default reference frequency (rad/s)


class Slave:
    """One instantiated FMU, with its variables' value references by name."""

    def __init__(self, path, instance_name):
        self.md = read_model_description(path)
        self.variables = {v.name: v for v in self.md.modelVariables}
        self.unzipdir = extract(path)
        self.fmu = FMU2Slave(
            guid=self.md.guid,
            unzipDirectory=self.unzipdir,
            modelIdentifier=self.md.coSimulation.modelIdentifier,
            instanceName=instance_name,
        )
        self.fmu.instantiate()

    def vrs(self, base):
        """Value references of base[1], base[2], base[3]."""
        return [self.variables[f"{base}[{i}]"].valueReference for i in JOINTS]

    def set_parameter(self, name, value):
        """Sets a parameter by name; an enumeration takes its item's name."""
        v = self.variables[name]
        vr = [v.valueReference]
        if v.type == "Real":
            self.fmu.setReal(vr, [float(value)])
        elif v.type == "Enumeration":
            items = {item.name: int(item.value) for item in v.declaredType.items}
            self.fmu.setInteger(vr, [items[value] if isinstance(value, str) else int(value)])
        elif v.type == "Integer":
            self.fmu.setInteger(vr, [int(value)])
        elif v.type == "Boolean":
            self.fmu.setBoolean(vr, [bool(value)])
        else:
            raise ValueError(f"{name}: unsupported type {v.type}")

    def initialize(self, parameters, stop_time):
        self.fmu.setupExperiment(startTime=0.0, stopTime=stop_time)
        for name, value in parameters.items():
            self.set_parameter(name, value)
        self.fmu.enterInitializationMode()
        self.fmu.exitInitializationMode()

    def close(self):
        self.fmu.terminate()
        self.fmu.freeInstance()


def closed_loop(plant_path, controller_path, stop_time=30.0, step=1e-3,
                plant_parameters=None, controller_parameters=None):
    """Runs the loop; returns arrays sampled at t_k = k h (before the step from t_k):
    time, q (n x 3), qd, tau (the torque applied on [t_k, t_k + h]), detected (bool)."""
    if plant_parameters is None:
        plant_parameters = {"fault_scenario": "paper1", "qd0[2]": -OMEGA}
    plant = Slave(plant_path, "plant")
    controller = Slave(controller_path, "controller")
    plant.initialize(plant_parameters, stop_time)
    controller.initialize(controller_parameters or {}, stop_time)

    plant_out = plant.vrs("q") + plant.vrs("qd")
    plant_tau = plant.vrs("tau")
    controller_in = controller.vrs("q") + controller.vrs("qd")
    controller_tau = controller.vrs("tau")
    detected_vr = controller.vrs("fault_detected")

    n = math.ceil(stop_time / step - 1e-9)
    time = np.empty(n)
    y = np.empty((n, 6))
    tau = np.empty((n, 3))
    detected = np.empty((n, 3), dtype=bool)
    t = 0.0
    for k in range(n):
        h = stop_time - t if k + 1 == n else step  # the last step ends on stop_time
        measurement = plant.fmu.getReal(plant_out)          # 1. q, qd at t_k
        controller.fmu.setReal(controller_in, measurement)  # 2. to the controller ...
        command = controller.fmu.getReal(controller_tau)    #    ... its torque for [t_k, t_k + h]
        plant.fmu.setReal(plant_tau, command)               # 3. to the plant
        time[k], y[k], tau[k] = t, measurement, command
        detected[k] = controller.fmu.getBoolean(detected_vr)
        plant.fmu.doStep(currentCommunicationPoint=t, communicationStepSize=h)  # 4.
        controller.fmu.doStep(currentCommunicationPoint=t, communicationStepSize=h)
        t = (k + 1) * step  # no accumulated rounding: t_k = k h exactly as computed
    plant.close()
    controller.close()
    return {"time": time, "q": y[:, :3], "qd": y[:, 3:], "tau": tau, "detected": detected}


def paper_reference(t, omega=OMEGA):
    """The controller's default reference q_ref(t) (section V of the paper), n x 3."""
    c, s = np.cos(omega * t), np.sin(omega * t)
    return np.column_stack([c - 1.0, -s, c - 1.0])


def main():
    root = Path(__file__).resolve().parents[1]
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--stop", type=float, default=30.0, help="stop time (s)")
    parser.add_argument("--step", type=float, default=1e-3, help="communication step (s)")
    parser.add_argument("--fmu-dir", type=Path, default=root / "target" / "fmu",
                        help="folder of Puma560.fmu and Aftc.fmu")
    parser.add_argument("--out", type=Path, help="write the trajectory to this CSV file")
    args = parser.parse_args()

    r = closed_loop(str(args.fmu_dir / "Puma560.fmu"), str(args.fmu_dir / "Aftc.fmu"),
                    stop_time=args.stop, step=args.step)
    error = r["q"] - paper_reference(r["time"])
    rmse = np.sqrt(np.mean(error ** 2, axis=0))
    print(f"{len(r['time'])} steps of {args.step} s up to {args.stop} s")
    print("RMSE of q - q_ref (rad):", " ".join(f"{x:.3e}" for x in rmse))
    for i in range(3):
        flagged = np.flatnonzero(r["detected"][:, i])
        first = f"{r['time'][flagged[0]]:.3f} s" if flagged.size else "never"
        print(f"fault_detected[{i + 1}]: first at {first}")
    if args.out:
        columns = np.column_stack([r["time"], r["q"], r["tau"], r["detected"].astype(float)])
        np.savetxt(args.out, columns, delimiter=",", fmt="%.17e", comments="",
                   header="time,q1,q2,q3,tau1,tau2,tau3,detected1,detected2,detected3")
        print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
