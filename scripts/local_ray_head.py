"""A Ray head on 127.0.0.1 for tests and benchmarks, started and stopped by its own pid.

    with local_ray_head(cpus=2) as address:   # "127.0.0.1:PORT"
        ...

`ray stop` would stop every Ray of the machine (another user's too): the head runs
`ray start --block` in a session of its own; on exit it gets SIGTERM (it then shuts
down the processes it started) and whatever is left of its session is killed.
"""

import contextlib
import os
import signal
import socket
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
# Ray replaces a loopback node address by the machine's outward one unless told not to;
# the drivers of such a head need the same variable (scripts/campaign_ray.py sets it).
LOOPBACK_ENV = {"RAY_ENABLE_WINDOWS_OR_OSX_CLUSTER": "0"}


def _free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@contextlib.contextmanager
def local_ray_head(cpus=2, timeout=120):
    port = _free_port()
    temp = tempfile.mkdtemp(prefix="rayc-", dir="/tmp")  # short: Ray's socket paths
    log_path = os.path.join(temp, "head.log")
    ray = os.path.join(os.path.dirname(sys.executable), "ray")
    with open(log_path, "w") as log:
        head = subprocess.Popen(
            [ray, "start", "--head", "--block", "--node-ip-address=127.0.0.1", f"--port={port}",
             f"--num-cpus={cpus}", "--include-dashboard=false", "--disable-usage-stats",
             f"--temp-dir={temp}"],
            stdout=log, stderr=subprocess.STDOUT, env=dict(os.environ, **LOOPBACK_ENV),
            start_new_session=True)
    try:
        deadline = time.monotonic() + timeout
        while "--block" not in open(log_path).read():
            if head.poll() is not None:
                raise RuntimeError(f"ray start failed:\n{open(log_path).read()}")
            if time.monotonic() > deadline:
                raise RuntimeError(f"the Ray head did not come up in {timeout} s")
            time.sleep(0.5)
        yield f"127.0.0.1:{port}"
    finally:
        head.send_signal(signal.SIGTERM)
        try:
            head.wait(timeout=60)
        except subprocess.TimeoutExpired:
            pass
        with contextlib.suppress(ProcessLookupError, PermissionError):
            os.killpg(head.pid, signal.SIGKILL)
        subprocess.run(["rm", "-rf", temp], check=False)
