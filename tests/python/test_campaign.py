"""The example campaign through run-campaign.sh, locally and on a Ray head this test
starts on 127.0.0.1 (and stops, by its own process id): the same rows and summary
either way, the figures written, and a wrong campaign file refused with the key and
line. The campaign runner's own tests (resume, threads, the loop against the
project's closed loop) are Rust tests in src/campaign/tests."""

import csv
import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "scripts"))
from local_ray_head import LOOPBACK_ENV, local_ray_head  # noqa: E402

EXAMPLE = ROOT / "campaigns" / "example.toml"
COLUMNS = ("id,kind,joint,value,time,rate,diverged,first_detection_1,first_detection_2,"
           "first_detection_3,delay_ms,detected,isolated,false_alarm,rmse_1,rmse_2,rmse_3").split(",")
RAY_ENV = dict(os.environ, **LOOPBACK_ENV)


def run_campaign(*args, env=None, check=True):
    r = subprocess.run(["bash", str(ROOT / "run-campaign.sh"), *map(str, args)], cwd=ROOT,
                       capture_output=True, text=True, env=env)
    if check:
        assert r.returncode == 0, f"run-campaign.sh {args} failed:\n{r.stdout}\n{r.stderr}"
    return r


@pytest.fixture(scope="module")
def ray_head():
    """A Ray head on 127.0.0.1, stopped by its own pid afterwards (never `ray stop`)."""
    with local_ray_head(cpus=2) as address:
        yield address


@pytest.fixture(scope="module")
def local_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("campaign") / "local"
    r = run_campaign(EXAMPLE, "--out", out)
    return out, r


def test_the_example_campaign_runs_locally_with_its_outputs(local_run):
    out, r = local_run
    with open(out / "scenarios.csv", newline="") as f:
        reader = csv.reader(f)
        assert next(reader) == COLUMNS
        rows = list(reader)
    assert len(rows) >= 500
    assert [int(r[0]) for r in rows] == list(range(len(rows)))
    kinds = {r[1] for r in rows}
    assert kinds == {"bias", "gain", "none"}
    assert {r[2] for r in rows if r[1] != "none"} == {"1", "2", "3"}
    summary = json.loads((out / "summary.json").read_text())
    for key in ("scenarios", "faulty", "healthy", "detection_rate", "isolation_rate",
                "false_alarm_rate", "delay_ms", "rmse_max", "by_kind", "by_joint"):
        assert key in summary, key
    assert set(summary["delay_ms"]) == {"p50", "p95", "max"}
    assert summary["scenarios"] == len(rows) == summary["faulty"] + summary["healthy"]
    assert set(summary["by_joint"]) == {"1", "2", "3"}
    # What the rows say, recounted here from the definitions.
    faulty = [r for r in rows if r[1] != "none"]
    detected = sum(1 for r in faulty if r[11] == "true")
    assert summary["detection_rate"] == pytest.approx(detected / len(faulty))
    # The big faults are found: every 20 N.m bias is detected on its own joint.
    big = [r for r in faulty if r[1] == "bias" and float(r[3]) == 20.0]
    assert big and all(r[11] == "true" and r[12] == "true" for r in big)
    # A healthy run started on the reference raises no flag.
    assert all(r[13] == "false" for r in rows if r[1] == "none")
    for png in ("delay_histogram.png", "detection_rate.png", "rmse.png"):
        data = (out / png).read_bytes()
        assert data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) > 10_000, png
    assert "| all |" in r.stdout


def test_the_example_campaign_on_ray_gives_the_same_rows(local_run, ray_head, tmp_path):
    local, _ = local_run
    out = tmp_path / "ray"
    r = run_campaign(EXAMPLE, "--out", out, "--ray", ray_head, env=RAY_ENV)
    assert "on Ray" in r.stderr
    assert (out / "scenarios.csv").read_bytes() == (local / "scenarios.csv").read_bytes()
    assert (out / "summary.json").read_bytes() == (local / "summary.json").read_bytes()
    assert (out / "detection_rate.png").exists()


def test_a_wrong_campaign_file_is_refused_with_key_and_line(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text(EXAMPLE.read_text().replace('start = "reference"', 'start = "reference"\nspeed = 3', 1))
    r = run_campaign(bad, "--out", tmp_path / "out", check=False)
    assert r.returncode != 0
    line = next(i for i, l in enumerate(bad.read_text().splitlines(), 1) if l.startswith("speed"))
    assert f"line {line}: unknown field `speed`" in r.stderr, r.stderr
    assert not (tmp_path / "out").exists()
