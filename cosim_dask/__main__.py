"""Runs a `cosim sweep` file on a Dask cluster: `python -m cosim_dask SWEEP.toml`.

The runs of the sweep (`cosim sweep SWEEP.toml --count`) are cut into shares; each share
is one Dask task that runs `cosim sweep SWEEP.toml --runs A..B` on a worker and returns
its table; the tables are joined in run order into one, the same table `cosim sweep`
writes on one machine (its rows are the runs in order, each computed by the same code
from the same sweep file; only the wall_seconds column is the machine's).

It runs any sweep file `cosim sweep` runs: factors of one parameter or of several
(`[[factor.set]]`), among them the files `cosim robustness --write-sweeps DIR` writes for
the robustness study's sweeps.

`--scheduler ADDRESS` connects to a running cluster; without it a LocalCluster of
`--workers` processes is started. The workers run the `cosim` binary and read the sweep
file, its SSP and the FMU directory at the paths given here: on a cluster, a shared file
system (or the same paths on every node).
"""

from __future__ import annotations

import argparse
import math
import os
import pathlib
import shutil
import subprocess
import sys
import tempfile

ROOT = pathlib.Path(__file__).resolve().parent.parent


def default_cosim() -> str:
    """The workspace's release build, else `cosim` on the PATH."""
    built = ROOT / "target" / "release" / "cosim"
    if built.is_file():
        return str(built)
    found = shutil.which("cosim")
    if found:
        return found
    sys.exit(f"cosim_dask: no cosim binary: build it (`cargo build --release -p cosim` in {ROOT}) or pass --cosim")


def count_runs(cosim: str, sweep: str) -> int:
    p = subprocess.run([cosim, "sweep", sweep, "--count"], capture_output=True, text=True)
    if p.returncode != 0:
        sys.exit(f"cosim_dask: {cosim} sweep {sweep} --count failed:\n{p.stderr.strip()}")
    return int(p.stdout.strip())


def run_share(cosim: str, sweep: str, start: int, end: int, fmu_dir: str | None) -> bytes:
    """Runs `start..end` of the sweep on this worker and returns its table as written."""
    with tempfile.TemporaryDirectory() as d:
        out = os.path.join(d, "share.csv")
        command = [cosim, "sweep", sweep, "--runs", f"{start}..{end}", "--out", out, "--jobs", "1", "--quiet"]
        if fmu_dir:
            command += ["--fmu-dir", fmu_dir]
        p = subprocess.run(command, capture_output=True, text=True)
        if p.returncode != 0:
            raise RuntimeError(f"{' '.join(command)} exited with {p.returncode}:\n{p.stderr.strip()}")
        return pathlib.Path(out).read_bytes()


def shares(runs: int, size: int) -> list[tuple[int, int]]:
    return [(a, min(a + size, runs)) for a in range(0, runs, size)]


def join(tables: list[bytes]) -> bytes:
    """One table from the shares' tables, in order: one header, then every share's rows."""
    header = None
    rows = []
    for table in tables:
        first, _, rest = table.partition(b"\n")
        if header is None:
            header = first
        elif first != header:
            raise RuntimeError(f"the shares' tables have different columns: {header!r} and {first!r}")
        rows.append(rest)
    return (header or b"") + b"\n" + b"".join(rows)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m cosim_dask", description=__doc__.split("\n\n")[0])
    parser.add_argument("sweep", help="the sweep file (SWEEP.toml)")
    parser.add_argument("--scheduler", metavar="ADDRESS", help="a running Dask scheduler (default: start a LocalCluster)")
    parser.add_argument("--workers", type=int, default=os.cpu_count() or 1, help="LocalCluster worker processes (default: the cores)")
    parser.add_argument("--share", type=int, help="runs per task (default: about four tasks per worker)")
    parser.add_argument("--out", help="the table (default: results/<sweep name>.csv)")
    parser.add_argument("--cosim", help="the cosim binary (default: target/release/cosim, else cosim on the PATH)")
    parser.add_argument("--fmu-dir", help="the directory of robot-contact.ssp for a sweep over a scenario (cosim's --fmu-dir)")
    args = parser.parse_args(argv)
    if args.workers < 1 or (args.share is not None and args.share < 1):
        parser.error("--workers and --share must be at least 1")

    from dask.distributed import Client, LocalCluster

    cosim = args.cosim or default_cosim()
    sweep = str(pathlib.Path(args.sweep).resolve())
    fmu_dir = str(pathlib.Path(args.fmu_dir).resolve()) if args.fmu_dir else None
    out = pathlib.Path(args.out) if args.out else ROOT / "results" / (pathlib.Path(sweep).stem + ".csv")
    runs = count_runs(cosim, sweep)

    if args.scheduler:
        client = Client(args.scheduler)
        cluster = None
    else:
        cluster = LocalCluster(n_workers=args.workers, threads_per_worker=1, processes=True, dashboard_address=None)
        client = Client(cluster)
    try:
        workers = max(1, len(client.scheduler_info()["workers"]))
        size = args.share or max(1, math.ceil(runs / (4 * workers)))
        parts = shares(runs, size)
        futures = [client.submit(run_share, cosim, sweep, a, b, fmu_dir, pure=False) for a, b in parts]
        try:
            tables = client.gather(futures)
        except RuntimeError as e:
            # A share that failed: its command and cosim's own message.
            sys.exit(f"cosim_dask: {e}")
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_bytes(join(tables))
    print(f"{runs} runs in {len(parts)} tasks on {workers} workers -> {out}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
