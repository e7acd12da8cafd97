"""Figures of a campaign folder (run-campaign.sh calls it):

    .venv/bin/python scripts/plot_campaign.py DIR

reads DIR/scenarios.csv and DIR/summary.json and writes
- delay_histogram.png: detection delays of the detected faults, by kind;
- detection_rate.png: detection rate against fault size per joint and kind, one line
  per onset rate (the minimum detectable fault of summary.json marked);
- rmse.png: distribution of the largest per-link RMSE of each scenario, by kind.
"""

import csv
import json
import math
import os
import sys
from collections import defaultdict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read_rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def num(x):
    return float(x) if x != "" else None


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    out = sys.argv[1]
    rows = read_rows(os.path.join(out, "scenarios.csv"))
    with open(os.path.join(out, "summary.json")) as f:
        summary = json.load(f)
    name = summary.get("name", "campaign")
    kinds = [k for k in ("bias", "gain") if any(r["kind"] == k for r in rows)]
    colours = {"bias": "tab:blue", "gain": "tab:orange", "none": "tab:green"}

    # Delay histogram (log-spaced bins: delays span ms to seconds).
    fig, ax = plt.subplots(figsize=(7, 4))
    delays = {k: [num(r["delay_ms"]) for r in rows if r["kind"] == k and r["delay_ms"] != ""] for k in kinds}
    everything = [d for v in delays.values() for d in v if d > 0]
    if everything:
        lo, hi = max(min(everything), 0.5), max(everything)
        bins = [lo * (hi / lo) ** (i / 30) for i in range(31)] if hi > lo else 10
        ax.hist([[max(d, lo) for d in delays[k]] for k in kinds], bins=bins, stacked=True,
                label=[f"{k} ({len(delays[k])} detected)" for k in kinds],
                color=[colours[k] for k in kinds])
        ax.set_xscale("log")
        ax.legend()
    else:
        ax.text(0.5, 0.5, "no fault detected", ha="center", transform=ax.transAxes)
    d = summary["delay_ms"]
    ax.set_title(f"{name}: detection delay (p50 {d['p50']} ms, p95 {d['p95']} ms)")
    ax.set_xlabel("first detection of the faulty joint − onset (ms)")
    ax.set_ylabel("scenarios")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "delay_histogram.png"), dpi=110)
    plt.close(fig)

    # Detection rate against fault size, per kind (rows) and joint (columns).
    fig, axes = plt.subplots(len(kinds) or 1, 3, figsize=(12, 3.2 * max(len(kinds), 1)), squeeze=False)
    for a, kind in enumerate(kinds):
        for j in (1, 2, 3):
            ax = axes[a][j - 1]
            of = [r for r in rows if r["kind"] == kind and r["joint"] == str(j)]
            by_rate = defaultdict(lambda: defaultdict(list))
            for r in of:
                label = "abrupt" if r["rate"] == "" else f"rate {float(r['rate']):g}/s"
                by_rate[label][float(r["value"])].append(r["detected"] == "true")
                by_rate["all"][float(r["value"])].append(r["detected"] == "true")
            for label, values in sorted(by_rate.items(), key=lambda kv: (kv[0] != "all", kv[0])):
                xs = sorted(values)
                ys = [sum(values[x]) / len(values[x]) for x in xs]
                style = dict(lw=2.5, color="black") if label == "all" else dict(lw=1, alpha=0.8)
                ax.plot(xs, ys, marker="o", ms=3, label=label, **style)
            m = summary.get("min_detectable", {}).get(kind, {}).get(str(j), {})
            marks = [m[s] for s in ("negative", "positive") if m.get(s) is not None]
            for x in marks:
                ax.axvline(x, color="red", ls="--", lw=1)
            unit = "N.m" if kind == "bias" else "fraction of τ0"
            ax.set_title(f"{kind}, joint {j}" + (f" (detected from {' and '.join(f'{x:g}' for x in marks)})" if marks else ""))
            ax.set_xlabel(f"fault size ({unit})")
            ax.set_ylim(-0.05, 1.05)
            if kind == "bias":
                ax.set_xscale("log")
            if j == 1:
                ax.set_ylabel("detection rate")
            if a == 0 and j == 3:
                ax.legend(fontsize=7)
    fig.suptitle(f"{name}: detection rate against fault size (red: from there on every scenario detected)")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "detection_rate.png"), dpi=110)
    plt.close(fig)

    # RMSE distribution: the largest link RMSE of each scenario.
    fig, ax = plt.subplots(figsize=(7, 4))
    groups = [k for k in ("bias", "gain", "none") if any(r["kind"] == k for r in rows)]
    values = {k: [max(float(r["rmse_1"]), float(r["rmse_2"]), float(r["rmse_3"]))
                  for r in rows if r["kind"] == k and r["diverged"] == ""] for k in groups}
    allv = [v for vs in values.values() for v in vs if v > 0]
    if allv:
        lo, hi = min(allv), max(allv)
        bins = [lo * (hi / lo) ** (i / 40) for i in range(41)] if hi > lo * 1.0001 else 10
        ax.hist([values[k] for k in groups], bins=bins, stacked=True,
                label=[("healthy" if k == "none" else k) + f" ({len(values[k])})" for k in groups],
                color=[colours[k] for k in groups])
        if hi > lo * 1.0001:
            ax.set_xscale("log")
        ax.legend()
    diverged = sum(1 for r in rows if r["diverged"] != "")
    ax.set_title(f"{name}: largest RMSE over links per scenario" + (f" ({diverged} diverged, left out)" if diverged else ""))
    ax.set_xlabel("RMSE of q − q_ref (rad)")
    ax.set_ylabel("scenarios")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "rmse.png"), dpi=110)
    plt.close(fig)
    print(f"wrote delay_histogram.png, detection_rate.png, rmse.png into {out}")


if __name__ == "__main__":
    main()
