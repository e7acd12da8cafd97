#!/usr/bin/env python3
"""The diagnosis under two host conditions of the README's condition table: the torque
residual |fault_estimate[i]| (the motion residual for the default test, M(q) H for
detection = adaptive) and the threshold it is compared with (detection_threshold[i])
per joint, fault 1 of the paper (12 N.m on joint 1 from t = 10 s), the arm on the reference,
12 s, with the default test (detection = torque) and with detection = adaptive:

- steps of h = 5 ms;
- a 16-bit encoder at h = 1 ms (plant encoder_resolution = controller q_resolution = 2 pi / 2^16).

Usage: plot_conditions.py [FMU_DIR] [OUT.png]
(defaults: target/fmu, docs/figures/fig_conditions_residuals.png). The FMUs come from
``cargo run --release -p fmu-build``; the loop is fmpy's FMU2Slave (through the wrapper of
examples/fmpy_closed_loop.py) in the interface page's order (read q, qd from the plant, set
them on the controller, read tau, set it, step both).
Needs fmpy, numpy and matplotlib (tests/requirements.txt).
"""

import math
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "examples"))
from fmpy_closed_loop import Slave  # noqa: E402  (the example's FMU wrapper)

OMEGA = math.pi / 5
ENCODER = 2 * math.pi / 2**16
STOP = 12.0


def run(fmu_dir, h, encoder, detection):
    plant = Slave(str(fmu_dir / "Puma560.fmu"), "plant")
    ctrl = Slave(str(fmu_dir / "Aftc.fmu"), "controller")
    plant_parameters = {"fault_scenario": "paper1", "qd0[2]": -OMEGA}
    controller_parameters = {"detection": detection}
    if encoder:
        plant_parameters["encoder_resolution"] = encoder
        controller_parameters["q_resolution"] = encoder
    plant.initialize(plant_parameters, STOP)
    ctrl.initialize(controller_parameters, STOP)
    y_vr = plant.vrs("q") + plant.vrs("qd")
    u_vr = ctrl.vrs("q") + ctrl.vrs("qd")
    tau_c, tau_p = ctrl.vrs("tau"), plant.vrs("tau")
    diag_vr = ctrl.vrs("fault_estimate") + ctrl.vrs("detection_threshold")
    n = math.ceil(STOP / h - 1e-9)
    time, residual, threshold = np.empty(n), np.empty((n, 3)), np.empty((n, 3))
    t = 0.0
    for k in range(n):
        step = STOP - t if k + 1 == n else h
        y = plant.fmu.getReal(y_vr)
        ctrl.fmu.setReal(u_vr, y)
        plant.fmu.setReal(tau_p, ctrl.fmu.getReal(tau_c))
        d = ctrl.fmu.getReal(diag_vr)
        time[k], residual[k], threshold[k] = t, np.abs(d[:3]), d[3:]
        plant.fmu.doStep(currentCommunicationPoint=t, communicationStepSize=step)
        ctrl.fmu.doStep(currentCommunicationPoint=t, communicationStepSize=step)
        t = (k + 1) * h
    plant.close()
    ctrl.close()
    return time, residual, threshold


def main():
    fmu_dir = Path(sys.argv[1]) if len(sys.argv) > 1 else ROOT / "target" / "fmu"
    out = Path(sys.argv[2]) if len(sys.argv) > 2 else ROOT / "docs" / "figures" / "fig_conditions_residuals.png"
    conditions = [("h = 5 ms", 5e-3, 0.0), ("16-bit encoder, h = 1 ms", 1e-3, ENCODER)]
    fig, axes = plt.subplots(3, 4, figsize=(16, 9), sharex=True)
    for c, (label, h, encoder) in enumerate(conditions):
        for d, detection in enumerate(("torque", "adaptive")):
            time, residual, threshold = run(fmu_dir, h, encoder, detection)
            col = 2 * c + d
            for j in range(3):
                ax = axes[j, col]
                ax.plot(time, residual[:, j], lw=0.6, label="|fault_estimate|")
                ax.plot(time, threshold[:, j], lw=1.0, color="tab:red", label="detection_threshold")
                ax.set_ylim(0, max(20.0, 1.2 * np.percentile(threshold[:, j], 99)))
                ax.axvline(10.0, color="gray", ls=":", lw=0.8)
                if j == 0:
                    ax.set_title(f"{label}\ndetection = {detection}", fontsize=9)
                if col == 0:
                    ax.set_ylabel(f"joint {j + 1} (N.m)")
                if j == 2:
                    ax.set_xlabel("t (s)")
    axes[0, 0].legend(fontsize=7, loc="upper left")
    fig.suptitle("Torque residual and threshold, fault 1 (12 N.m on joint 1 from 10 s), arm on the reference")
    fig.tight_layout()
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, dpi=110)
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
