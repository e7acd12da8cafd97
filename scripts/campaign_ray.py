"""A campaign on a running Ray cluster (`run-campaign.sh FILE --ray ADDRESS`).

The driver asks the project's `campaign` binary which scenarios are still to run
(`campaign prepare`), sends them out in batches as Ray tasks and appends the CSV rows
each task returns to DIR/scenarios.csv (one write per batch, whole lines, so an
interrupt leaves the folder consistent), then has the binary sort the rows and write
the summary (`campaign finish`). Every task runs its batch with the same binary and
the same packaged FMUs (`campaign batch`: the project's Rust master over the FMUs' C
ABI), shipped to the workers through Ray's object store and unpacked once per node;
no Python runs in the simulation loop, so a row does not depend on where it ran.

    .venv/bin/python scripts/campaign_ray.py FILE --address HOST:PORT --out DIR
        [--resume] [--binary PATH] [--fmus DIR] [--batch N]
"""

import argparse
import hashlib
import os
import subprocess
import sys
import tempfile
import time


def _loopback(argv):
    """Whether --address names this machine's loopback (a head started for tests)."""
    for i, a in enumerate(argv):
        value = argv[i + 1] if a == "--address" and i + 1 < len(argv) else a[len("--address="):] if a.startswith("--address=") else None
        if value is not None:
            return value.split(":")[0] in ("127.0.0.1", "localhost")
    return False


# Ray replaces a loopback node address by the machine's outward one unless told not to
# (the same variable a head on 127.0.0.1 is started with); read when ray is imported.
if _loopback(sys.argv):
    os.environ.setdefault("RAY_ENABLE_WINDOWS_OR_OSX_CLUSTER", "0")

import ray  # noqa: E402


def unpack(bundle_key, bundle_refs):
    """The binary and the FMUs of `bundle_key` in a folder of this node (made once)."""
    root = os.path.join(tempfile.gettempdir(), f"campaign-worker-{bundle_key}")
    if os.path.isdir(root):
        return root
    files = ray.get(bundle_refs[0])
    partial = tempfile.mkdtemp(prefix=f"campaign-worker-{bundle_key}-partial-")
    for name, data in files.items():
        path = os.path.join(partial, name)
        with open(path, "wb") as f:
            f.write(data)
        if name == "campaign":
            os.chmod(path, 0o755)
    try:
        os.rename(partial, root)
    except OSError:
        # Another task of this node was first; its folder has the same files.
        subprocess.run(["rm", "-rf", partial], check=False)
    return root


@ray.remote(num_cpus=1)
def run_batch(bundle_key, bundle_refs, campaign_text, ids):
    """Runs the scenarios `ids` with the project's binary; returns their CSV lines."""
    root = unpack(bundle_key, bundle_refs)
    r = subprocess.run(
        [os.path.join(root, "campaign"), "batch", "-", "--ids", ids, "--fmus", root],
        input=campaign_text.encode(),
        capture_output=True,
    )
    if r.returncode != 0:
        raise RuntimeError(f"campaign batch {ids} failed: {r.stderr.decode(errors='replace')}")
    return r.stdout.decode()


def id_ranges(ids):
    """3,4,5,9 -> '3-5,9' (the --ids syntax)."""
    parts, start, prev = [], None, None
    for i in ids:
        if start is None:
            start = prev = i
        elif i == prev + 1:
            prev = i
        else:
            parts.append(f"{start}-{prev}" if prev > start else f"{start}")
            start = prev = i
    if start is not None:
        parts.append(f"{start}-{prev}" if prev > start else f"{start}")
    return ",".join(parts)


def progress(done, total, new, started, final=False):
    elapsed = time.monotonic() - started
    rate = new / elapsed if elapsed > 0 else 0.0
    left = (total - done) / rate if rate > 0 else float("nan")
    width = 30
    filled = done * width // max(total, 1)
    bar = "#" * filled + "." * (width - filled)
    left_s = "?" if left != left else f"{int(left) // 3600}:{int(left) // 60 % 60:02}:{int(left) % 60:02}"
    line = f"[{bar}] {done}/{total} scenarios  {rate:.1f}/s  {left_s} left"
    if sys.stderr.isatty():
        sys.stderr.write("\r" + line + "\x1b[K" + ("\n" if final else ""))
    else:
        sys.stderr.write(line + "\n")
    sys.stderr.flush()


def main():
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("file")
    p.add_argument("--address", required=True, help="the Ray cluster (HOST:PORT of its head)")
    p.add_argument("--out", required=True)
    p.add_argument("--resume", action="store_true")
    p.add_argument("--binary", default=os.path.join(root, "target", "release", "campaign"))
    p.add_argument("--fmus", default=os.path.join(root, "target", "fmu"))
    p.add_argument("--batch", type=int, default=0, help="scenarios per task (default: about 8 tasks per CPU)")
    a = p.parse_args()

    with open(a.file) as f:
        text = f.read()
    prepare = [a.binary, "prepare", a.file, "--out", a.out] + (["--resume"] if a.resume else [])
    r = subprocess.run(prepare, capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit(r.stderr.strip() or f"campaign prepare failed ({r.returncode})")
    pending = [int(x) for x in r.stdout.strip().split(",") if x]
    with open(os.path.join(a.out, "scenarios.csv")) as f:
        total = len(pending) + sum(1 for _ in f) - 1

    files = {"campaign": open(a.binary, "rb").read()}
    for name in ("Puma560.fmu", "Aftc.fmu"):
        files[name] = open(os.path.join(a.fmus, name), "rb").read()
    digest = hashlib.sha256()
    for name in sorted(files):
        digest.update(name.encode() + b"\0" + files[name])
    bundle_key = digest.hexdigest()[:16]

    ray.init(address=a.address, logging_level="ERROR", log_to_driver=False)
    try:
        cpus = max(1, int(ray.cluster_resources().get("CPU", 1)))
        size = a.batch or max(1, min(64, -(-len(pending) // (8 * cpus))))
        batches = [pending[i : i + size] for i in range(0, len(pending), size)]
        sys.stderr.write(
            f"campaign on Ray at {a.address}: {len(pending)} of {total} scenarios to run, "
            f"{len(batches)} tasks of up to {size} on {cpus} CPU(s)\n"
        )
        bundle_refs = [ray.put(files)]
        futures = {
            run_batch.remote(bundle_key, bundle_refs, text, id_ranges(b)): len(b) for b in batches
        }
        fd = os.open(os.path.join(a.out, "scenarios.csv"), os.O_WRONLY | os.O_APPEND)
        started = time.monotonic()
        done, new = total - len(pending), 0
        remaining = list(futures)
        try:
            while remaining:
                ready, remaining = ray.wait(remaining, num_returns=1)
                for ref in ready:
                    lines = ray.get(ref)
                    data = lines.encode()
                    # One write of whole lines: an interrupt keeps or loses the batch.
                    while data:
                        data = data[os.write(fd, data) :]
                    new += futures[ref]
                    done += futures[ref]
                progress(done, total, new, started, final=not remaining)
        except KeyboardInterrupt:
            for ref in remaining:
                ray.cancel(ref, force=True)
            sys.stderr.write(
                f"\ninterrupted: {done} of {total} scenarios are in {a.out}; continue with --resume\n"
            )
            sys.exit(130)
        finally:
            os.close(fd)
        elapsed = time.monotonic() - started
        sys.stderr.write(
            f"{new} scenarios in {elapsed:.1f} s on Ray ({1e3 * elapsed / max(new, 1):.1f} ms per scenario)\n"
        )
    finally:
        ray.shutdown()
    r = subprocess.run([a.binary, "finish", a.file, "--out", a.out])
    sys.exit(r.returncode)


if __name__ == "__main__":
    main()
