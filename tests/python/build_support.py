"""What the importer tests' fixtures share: the project's folders, whether packaged files are
older than their sources, and running cargo (a failure fails the test with cargo's stderr)."""

import os
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


def target_dir() -> Path:
    return Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target"))


def newest_source_mtime(sources) -> float:
    """The newest modification time of the files and folders `sources` (relative to ROOT)."""
    newest = 0.0
    for entry in sources:
        path = ROOT / entry
        files = [path] if path.is_file() else path.rglob("*")
        for f in files:
            if f.is_file():
                newest = max(newest, f.stat().st_mtime)
    return newest


def cargo(*args: str) -> str:
    result = subprocess.run(["cargo", *args], cwd=ROOT, capture_output=True, text=True)
    if result.returncode != 0:
        pytest.fail(f"cargo {' '.join(args)} failed ({result.returncode}):\n{result.stderr[-4000:]}")
    return result.stdout
