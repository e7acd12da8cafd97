"""Small pieces the fmpy tests share: variable names of a joint vector, a logged
simulate_fmu and the FMU Manipulation Toolbox's check."""

import shutil
import subprocess
import sys
from pathlib import Path

from fmpy import simulate_fmu

JOINTS = (1, 2, 3)


def names(base):
    """The FMI 2.0 names of a joint vector: ``base[1]``, ``base[2]``, ``base[3]``."""
    return [f"{base}[{i}]" for i in JOINTS]


def simulate_logged(path, messages, **options):
    """``fmpy.simulate_fmu(path, **options)`` with what the FMU logs appended to
    ``messages`` (also when the call raises)."""
    return simulate_fmu(path, logger=lambda *args: messages.append(args[-1]), **options)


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
