#!/usr/bin/env python3
"""Figures 2-11 of the paper's section V from the study's output folder.

Usage: plot_study.py OUTDIR

Reads OUTDIR/study.json and OUTDIR/series/*.csv, written by
`cargo run --release -p study --bin study` (or ./run-study.sh), and writes
OUTDIR/fig02_*.png ... OUTDIR/fig11_*.png. Needs numpy and matplotlib
(tests/requirements.txt; `bash tests/setup-venv.sh` makes .venv with them).
"""

import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

JOINTS = (1, 2, 3)
# The seven controllers of Tables I and II, with fixed colours and styles.
CONTROLLERS = [
    ("CTC", "tab:gray", "-"),
    ("PFTC-Continuous", "tab:orange", "--"),
    ("AFTC-Continuous", "tab:orange", "-"),
    ("PFTC-Sigmoid", "tab:green", "--"),
    ("AFTC-Sigmoid", "tab:green", "-"),
    ("PFTC-STW", "tab:blue", "--"),
    ("AFTC-STW", "tab:blue", "-"),
]
FAULT_NAMES = {"none": "fault-free", "paper1": "δτ1", "paper2": "δτ2 (as printed)",
               "paper2Loss": "δτ2 (75 % loss)"}
DPI = 110
# The offset start of the second Fig. 11 set (study::OFFSET).
OFFSET_Q0 = 0.3


def load(outdir):
    with open(os.path.join(outdir, "study.json"), encoding="utf-8") as f:
        meta = json.load(f)
    series = {}
    for case in meta["cases"]:
        path = os.path.join(outdir, "series", case["id"] + ".csv")
        series[case["id"]] = np.genfromtxt(path, delimiter=",", names=True)
    return meta, series


def find(meta, **want):
    """The first case whose fields equal `want` (None if there is none)."""
    for case in meta["cases"]:
        if all(case.get(k) == v for k, v in want.items()):
            return case
    return None


def table_runs(meta, fault):
    """(name, colour, line style, case) of each controller's Table I/II run under `fault`
    that the study holds, in the order of CONTROLLERS."""
    for name, col, ls in CONTROLLERS:
        case = find(meta, purpose="table", controller=name, fault=fault)
        if case is not None:
            yield name, col, ls, case


def fault_items(meta):
    """The plant's fault_scenario items of fault 1 and fault 2 in this study."""
    f2 = "paper2Loss" if meta["loss"] else "paper2"
    return "paper1", f2


def mark_faults(ax, meta, fault, label=True):
    for k, t in enumerate(meta["fault_times"].get(fault, [])):
        if t <= meta["stop_time"]:
            ax.axvline(t, color="k", ls=":", lw=1.0,
                       label="fault onset" if (label and k == 0) else None)


def mark_stop(ax, case, d, col):
    """An x where a run ended in fmi2Discard."""
    if case.get("stopped_at") is not None and len(d) > 0:
        y = d[col][-1]
        ax.plot([d["time"][-1]], [np.clip(y, *ax.get_ylim())], "x", color="red", ms=9, mew=2,
                label=f"fmi2Discard at {case['stopped_at']:.2f} s")


def robust_limit(values, q=99.9, floor=0.0):
    v = np.abs(np.concatenate([np.ravel(x) for x in values if len(x)]))
    v = v[np.isfinite(v)]
    if v.size == 0:
        return max(floor, 1.0)
    return max(floor, np.percentile(v, q) * 1.15)


def save(fig, outdir, name):
    path = os.path.join(outdir, name)
    fig.savefig(path, dpi=DPI)
    plt.close(fig)
    print(f"wrote {path}")


def save_joint_figure(fig, axes, outdir, name, title, bottom):
    """Finishes a figure of one panel per joint (time axis below the last, the first
    panel's legend under all, ``title`` above) and saves it as ``name``."""
    axes[-1].set_xlabel("time (s)")
    handles, labels = axes[0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="lower center", ncol=5, fontsize=9, frameon=False)
    fig.suptitle(title)
    fig.tight_layout(rect=(0, bottom, 1, 1))
    save(fig, outdir, name)


def fig_residuals(meta, series, outdir, fault, number):
    case = find(meta, purpose="table", controller="AFTC-STW", fault=fault)
    if case is None:
        return
    d = series[case["id"]]
    t = d["time"]
    startup = t >= 0.5
    fig, axes = plt.subplots(2, 3, figsize=(15, 7.5), sharex=True)
    rows = [
        ("residual", "threshold", "residual H̄ (rad/s²)", "acceleration"),
        ("fault_estimate", "torque_threshold", "fault estimate M H̄ (N·m)", "torque"),
    ]
    for r, (col, thr_key, ylabel, test) in enumerate(rows):
        active = meta["detection"] == test
        for j in JOINTS:
            ax = axes[r][j - 1]
            y = d[f"{col}{j}"]
            thr = meta[thr_key][j - 1]
            ax.plot(t, y, color="tab:blue", lw=0.9, label=f"{col}[{j}]")
            ax.axhline(thr, color="tab:red", ls="--", lw=1.2,
                       label=f"threshold ±{thr:g}" + (" (active test)" if active else ""))
            ax.axhline(-thr, color="tab:red", ls="--", lw=1.2)
            if active:
                det = d[f"detected{j}"] > 0.5
                if det.any():
                    ax.fill_between(t, 0, 1, where=det, transform=ax.get_xaxis_transform(),
                                    color="tab:red", alpha=0.12, lw=0, label="fault_detected")
            mark_faults(ax, meta, fault)
            lim = robust_limit([y[startup]], q=100, floor=1.5 * thr)
            ax.set_ylim(-lim, lim)
            ax.set_title(f"joint {j}: {col}" + (" - detection test" if active else ""))
            if j == 1:
                ax.set_ylabel(ylabel)
            if r == 1:
                ax.set_xlabel("time (s)")
            ax.grid(alpha=0.3)
            ax.legend(loc="upper left", fontsize=8)
    titles = {2: "Fig. 2: residuals of the healthy system and the thresholds",
              4: "Fig. 4: residuals under fault δτ1 (12 N·m on actuator 1 from 10 s)",
              6: f"Fig. 6: residuals under fault {FAULT_NAMES[fault]} (actuator 2 from 10 s, 3 from 20 s)"}
    fig.suptitle(f"{titles[number]} - AFTC-STW from rest (y range from t ≥ 0.5 s; the start-up may be clipped)")
    fig.tight_layout()
    names = {2: "fig02_residuals_fault_free.png", 4: "fig04_residuals_fault1.png",
             6: "fig06_residuals_fault2.png"}
    save(fig, outdir, names[number])


def fig_trajectories(meta, series, outdir, fault, number):
    shown = ["CTC", "PFTC-STW", "AFTC-STW"]
    cases = [(c, find(meta, purpose="table", controller=c, fault=fault)) for c in shown]
    cases = [(c, k) for c, k in cases if k is not None]
    if not cases:
        return
    styles = {"CTC": ("tab:gray", 2.2), "PFTC-STW": ("tab:orange", 1.6), "AFTC-STW": ("tab:blue", 1.2)}
    fig, axes = plt.subplots(3, 1, figsize=(12, 9), sharex=True)
    ref = series[cases[-1][1]["id"]]
    for j in JOINTS:
        ax = axes[j - 1]
        for name, case in cases:
            d = series[case["id"]]
            col, lw = styles[name]
            ax.plot(d["time"], d[f"q{j}"], color=col, lw=lw, label=name)
        ax.plot(ref["time"], ref[f"q_ref{j}"], color="k", ls=(0, (4, 4)), lw=1.0, zorder=5,
                label="reference q_ref")
        mark_faults(ax, meta, fault)
        ax.set_ylabel(f"q{j} (rad)")
        ax.set_title(f"joint {j}")
        ax.grid(alpha=0.3)
    save_joint_figure(
        fig, axes, outdir, f"fig{number:02d}_trajectories_fault{1 if number == 3 else 2}.png",
        f"Fig. {number}: desired and actual joint angles under fault {FAULT_NAMES[fault]} "
        "(the FTC controllers lie on the reference at this scale; errors in Figs. 8, 9)",
        bottom=0.04)


def fig_errors(meta, series, outdir, fault, number):
    fig, axes = plt.subplots(3, 1, figsize=(12, 10), sharex=True)
    for j in JOINTS:
        ax = axes[j - 1]
        for name, col, ls, case in table_runs(meta, fault):
            d = series[case["id"]]
            y = d[f"error{j}"]
            label = name + (" (diverged)" if case.get("stopped_at") is not None else "")
            ax.plot(d["time"], np.clip(y, -10, 10), color=col, ls=ls, lw=1.0, label=label)
        ax.set_yscale("symlog", linthresh=1e-4, linscale=0.6)
        ax.set_ylim(-1.0, 1.0)
        ax.axhspan(-1e-4, 1e-4, color="k", alpha=0.04)
        mark_faults(ax, meta, fault)
        for name, _, _, case in table_runs(meta, fault):
            if case.get("stopped_at") is not None:
                ax.axvline(case["stopped_at"], color="red", lw=1.0, ls="-.",
                           label=f"{name}: fmi2Discard at {case['stopped_at']:.2f} s")
        ax.set_ylabel(f"e{j} = q{j} - q_ref{j} (rad)")
        ax.set_title(f"joint {j} (symmetric log scale, linear within ±1e-4 rad)")
        ax.grid(alpha=0.3, which="both")
    save_joint_figure(
        fig, axes, outdir, f"fig{number:02d}_errors_fault{1 if number == 8 else 2}.png",
        f"Fig. {number}: tracking errors of the seven controllers under fault "
        f"{FAULT_NAMES[fault]}, from rest",
        bottom=0.05)


def fig_torques(meta, series, outdir, fault):
    fig, axes = plt.subplots(3, 1, figsize=(12, 10), sharex=True)
    for j in JOINTS:
        ax = axes[j - 1]
        finite = []
        for name, col, ls, case in table_runs(meta, fault):
            d = series[case["id"]]
            y = d[f"tau{j}"]
            diverged = case.get("stopped_at") is not None
            if not diverged:
                finite.append(y[d["time"] >= 0.5])
            label = name + (f" (diverged, ends {case['stopped_at']:.2f} s)" if diverged else "")
            # The sigmoid law chatters (b = 1000): draw it underneath, lighter.
            chatter = "Sigmoid" in name
            ax.plot(d["time"], y, color=col, ls=ls, lw=0.6 if chatter else 1.0,
                    alpha=0.45 if chatter else 1.0, zorder=1 if chatter else 3, label=label)
        lim = robust_limit(finite, q=99.9)
        ax.set_ylim(-lim, lim)
        mark_faults(ax, meta, fault)
        ax.set_ylabel(f"τ{j} (N·m)")
        ax.set_title(f"joint {j}: torque command τ0,{j}")
        ax.grid(alpha=0.3)
    save_joint_figure(
        fig, axes, outdir, "fig10_torques_fault2.png",
        f"Fig. 10: control efforts under fault {FAULT_NAMES[fault]} (samples every 10 ms; "
        "y range from the runs that did not diverge)",
        bottom=0.05)


def fig_velocity(meta, series, outdir):
    f1, _ = fault_items(meta)
    pairs = []
    for encoder in (None, "encoder"):
        bd = next((c for c in meta["cases"] if c["fault"] == f1 and c["surface"] == "NFTSM"
                   and c["velocity_source"] == "backwardDifference"
                   and ((c["encoder"] is None) == (encoder is None))), None)
        so = next((c for c in meta["cases"] if c["fault"] == f1 and c["surface"] == "NFTSM"
                   and c["velocity_source"] == "SOED" and c["controller"] == "AFTC-STW"
                   and c["q0"] is None
                   and c["purpose"] in ("table", "velocity")
                   and ((c["encoder"] is None) == (encoder is None))), None)
        if bd and so:
            pairs.append((encoder, bd, so))
    if not pairs:
        return
    ncol = 1 + len(pairs)
    fig, axes = plt.subplots(3, ncol, figsize=(5.2 * ncol, 9.5), squeeze=False)
    window = (9.8, 10.6)
    zoom_enc, zoom_bd, zoom_so = pairs[-1]
    for j in JOINTS:
        # Column 1: real and estimated velocity around the fault.
        ax = axes[j - 1][0]
        d_bd, d_so = series[zoom_bd["id"]], series[zoom_so["id"]]
        m = (d_so["time"] >= window[0]) & (d_so["time"] <= window[1])
        mb = (d_bd["time"] >= window[0]) & (d_bd["time"] <= window[1])
        ax.plot(d_so["time"][m], d_so[f"qd{j}"][m], color="k", lw=1.8, label="real qd")
        ax.plot(d_bd["time"][mb], d_bd[f"qd_est{j}"][mb], color="tab:orange", lw=0.9, label="BD estimate")
        ax.plot(d_so["time"][m], d_so[f"qd_est{j}"][m], color="tab:blue", lw=0.9, label="SOED estimate")
        mark_faults(ax, meta, f1)
        ax.set_xlim(*window)
        ax.set_ylabel(f"qd{j} (rad/s)")
        enc = "18-bit encoder" if zoom_enc else "ideal angle"
        ax.set_title(f"joint {j}: velocity around the fault ({enc})", fontsize=10)
        ax.grid(alpha=0.3)
        ax.legend(loc="best", fontsize=8)
        # Further columns: the estimation error over the run.
        for c, (encoder, bd, so) in enumerate(pairs, start=1):
            ax = axes[j - 1][c]
            for case, col, name in ((bd, "tab:orange", "BD"), (so, "tab:blue", "SOED")):
                d = series[case["id"]]
                k = d["time"] >= 0.5
                err = d[f"qd_est{j}"][k] - d[f"qd{j}"][k]
                rms = np.sqrt(np.mean(err[d["time"][k] >= 1.0] ** 2))
                ax.plot(d["time"][k], err, color=col, lw=0.7, alpha=0.85,
                        label=f"{name} (RMS {rms:.2e} rad/s)")
            mark_faults(ax, meta, f1)
            ax.set_ylabel("estimate - real (rad/s)")
            enc = "18-bit encoder" if encoder else "ideal angle"
            ax.set_title(f"joint {j}: estimation error, {enc}", fontsize=10)
            ax.grid(alpha=0.3)
            ax.legend(loc="upper right", fontsize=8)
    for ax in axes[-1]:
        ax.set_xlabel("time (s)")
    res = next((bd["encoder"] for e, bd, _ in pairs if e), None)
    fig.suptitle("Fig. 7: real and estimated velocities, BD vs SOED (AFTC-STW, δτ1; the estimate is recovered "
                 "from the sliding output)" + (f"\n18-bit encoder: q quantized to {res:.3e} rad; "
                                               "samples every 10 ms, from t = 0.5 s" if res else ""))
    fig.tight_layout()
    save(fig, outdir, "fig07_velocity_bd_soed.png")


def fig_surfaces(meta, series, outdir, q0, name):
    f1, _ = fault_items(meta)
    styles = {"NTSM": ("tab:green", "-"), "FTSM": ("tab:red", "--"), "NFTSM": ("tab:blue", "-")}
    cases = []
    for surface in ("NTSM", "FTSM", "NFTSM"):
        c = next((c for c in meta["cases"] if c["fault"] == f1 and c["surface"] == surface
                  and c["controller"] == "AFTC-STW" and c["velocity_source"] == "SOED"
                  and c["encoder"] is None and c["q0"] == q0
                  and c["purpose"] in ("table", "surface")), None)
        if c:
            cases.append((surface, c))
    if not cases:
        return
    conv = {c["surface"]: c for c in meta.get("convergence", []) if c["q0"] == q0}
    bound = meta["convergence_bound"]
    # The left column shows the start: up to a little after the slowest convergence.
    times = [c.get("all") for c in conv.values() if c.get("all") is not None]
    window = max(1.5, 1.3 * max(times)) if times else 1.5
    fig, axes = plt.subplots(3, 2, figsize=(14, 9.5), squeeze=False)
    for j in JOINTS:
        left, right = axes[j - 1]
        for surface, case in cases:
            d = series[case["id"]]
            col, ls = styles[surface]
            t = d["time"]
            k = t <= window
            cv = conv.get(surface, {})
            ct = cv.get("per_link", [None] * 3)[j - 1]
            label = surface + (f" (|e| < {bound:g} from {ct:.3f} s)" if ct is not None else "")
            if case.get("stopped_at") is not None:
                label += f", fmi2Discard at {case['stopped_at']:.2f} s (singularity)"
            left.plot(t[k], d[f"error{j}"][k], color=col, ls=ls, lw=1.3, label=label)
            right.semilogy(t, np.maximum(np.abs(d[f"error{j}"]), 1e-9), color=col, ls=ls, lw=0.8,
                           label=surface)
            if ct is not None and ct > 0:
                left.axvline(ct, color=col, ls=":", lw=1.0)
            if case.get("stopped_at") is not None:
                for ax in (left, right):
                    ax.axvline(case["stopped_at"], color=col, lw=1.2, ls="-.")
        left.axhline(bound, color="k", ls="--", lw=0.8, label=f"±{bound:g} rad")
        left.axhline(-bound, color="k", ls="--", lw=0.8)
        right.axhline(bound, color="k", ls="--", lw=0.8, label=f"{bound:g} rad")
        mark_faults(right, meta, f1)
        left.set_title(f"joint {j}: error from rest, first {window:.1f} s", fontsize=10)
        right.set_title(f"joint {j}: |error| over the run (log scale)", fontsize=10)
        left.set_ylabel(f"e{j} (rad)")
        right.set_ylabel(f"|e{j}| (rad)")
        right.set_ylim(1e-8, 1.0)
        left.grid(alpha=0.3, which="both")
        left.legend(loc="best", fontsize=8)
        right.grid(alpha=0.3, which="both")
        right.legend(loc="lower right", fontsize=8)
    axes[-1][0].set_xlabel("time (s)")
    axes[-1][1].set_xlabel("time (s)")
    start = "from rest at q = 0" if q0 is None else f"from rest at q0 = {q0:g} rad on every joint"
    fig.suptitle(f"Fig. 11: tracking errors of AFTC-STW with NTSM, FTSM and NFTSM under δτ1, {start} "
                 "(dotted: convergence time)")
    fig.tight_layout()
    save(fig, outdir, name)


def main(argv):
    if len(argv) != 2:
        print(__doc__.strip(), file=sys.stderr)
        return 2
    outdir = argv[1]
    meta, series = load(outdir)
    f1, f2 = fault_items(meta)
    fig_residuals(meta, series, outdir, "none", 2)
    fig_trajectories(meta, series, outdir, f1, 3)
    fig_residuals(meta, series, outdir, f1, 4)
    fig_trajectories(meta, series, outdir, f2, 5)
    fig_residuals(meta, series, outdir, f2, 6)
    fig_velocity(meta, series, outdir)
    fig_errors(meta, series, outdir, f1, 8)
    fig_errors(meta, series, outdir, f2, 9)
    fig_torques(meta, series, outdir, f2)
    fig_surfaces(meta, series, outdir, None, "fig11_surfaces_fault1.png")
    fig_surfaces(meta, series, outdir, OFFSET_Q0, "fig11b_surfaces_fault1_offset.png")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
