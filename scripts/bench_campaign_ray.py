"""The Ray path's overhead per scenario against a local campaign, side by side:

    cargo run --release -p fmu-build && cargo build --release -p campaign
    .venv/bin/python scripts/bench_campaign_ray.py [FILE] [--reps 3]

Starts a Ray head on 127.0.0.1 with as many CPUs as the machine has (stopped by its
own pid at the end), then alternates (a) `campaign run FILE --jobs nproc` and (b)
`scripts/campaign_ray.py FILE` (driver start, connection, tasks of batches, rows
appended, finish) into fresh folders, and prints the median wall time per scenario
of each, their ratio and the difference in ms per scenario. Checks the two folders
hold the same scenarios.csv.
"""

import argparse
import os
import statistics
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, HERE)
from local_ray_head import LOOPBACK_ENV, local_ray_head  # noqa: E402


def main():
    p = argparse.ArgumentParser()
    p.add_argument("file", nargs="?", default=os.path.join(ROOT, "campaigns", "example.toml"))
    p.add_argument("--reps", type=int, default=3)
    a = p.parse_args()
    binary = os.path.join(ROOT, "target", "release", "campaign")
    n = int(subprocess.run([binary, "check", a.file], capture_output=True, text=True, check=True)
            .stdout.split(": ")[1].split()[0])
    cpus = os.cpu_count()
    env = dict(os.environ, **LOOPBACK_ENV)
    local, ray, ratio = [], [], []
    with tempfile.TemporaryDirectory() as tmp, local_ray_head(cpus=cpus) as address:
        for rep in range(a.reps):
            def run_local():
                out = os.path.join(tmp, f"local{rep}")
                t = time.monotonic()
                subprocess.run([binary, "run", a.file, "--out", out, "--jobs", str(cpus), "--quiet"],
                               check=True, stdout=subprocess.DEVNULL)
                return time.monotonic() - t, out

            def run_ray():
                out = os.path.join(tmp, f"ray{rep}")
                t = time.monotonic()
                subprocess.run([sys.executable, os.path.join(HERE, "campaign_ray.py"), a.file,
                                "--address", address, "--out", out, "--binary", binary],
                               check=True, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
                return time.monotonic() - t, out

            if rep % 2 == 0:
                (tl, ol), (tr, orr) = run_local(), run_ray()
            else:
                (tr, orr), (tl, ol) = run_ray(), run_local()
            with open(os.path.join(ol, "scenarios.csv"), "rb") as f1, open(os.path.join(orr, "scenarios.csv"), "rb") as f2:
                assert f1.read() == f2.read(), "local and Ray rows differ"
            local.append(tl / n)
            ray.append(tr / n)
            ratio.append(tr / tl)
    ml, mr = statistics.median(local), statistics.median(ray)
    print(f"{n} scenarios of {os.path.basename(a.file)}, {cpus} CPU(s), {a.reps} alternating reps (rows identical)")
    print("| what | wall per scenario (median) | ratio |")
    print("|---|---|---|")
    print(f"| (a) local campaign, {cpus} threads | {1e3 * ml:.1f} ms | 1 |")
    print(f"| (b) Ray head on 127.0.0.1, {cpus} CPUs, driver and tasks included | {1e3 * mr:.1f} ms | "
          f"**{statistics.median(ratio):.3f}** × (a); overhead {1e3 * (mr - ml):+.1f} ms per scenario |")


if __name__ == "__main__":
    main()
