"""Sweep throughput: runs per second of `cosim sweep` (worker threads on the local cores)
and of the Dask driver (`python -m cosim_dask`, a LocalCluster of as many worker
processes), the same sweep file, one after the other in one invocation.

    .venv/bin/python benchmarks/sweep_throughput.py [--repeat N] [--sweep FILE]

The default sweep is 64 runs of fixed-spring-damper over 2 s (8 controller mass
errors x 8 wall-stiffness estimates). The Dask figure includes starting the cluster,
as a user running the driver pays it.
"""

import argparse
import os
import pathlib
import statistics
import subprocess
import sys
import tempfile
import time

ROOT = pathlib.Path(__file__).resolve().parents[1]
COSIM = ROOT / "target" / "release" / "cosim"

SWEEP = """
scenario = "fixed-spring-damper"
[[factor]]
name = "controller.model.m2"
range = [0.25, 0.75]
count = 8
[[factor]]
name = "controller.kEnv"
range = [3e5, 3e6]
count = 8
scale = "log"
"""


def timed(command):
    started = time.perf_counter()
    p = subprocess.run(command, capture_output=True, text=True)
    if p.returncode != 0:
        sys.exit(f"{' '.join(map(str, command))} failed:\n{p.stderr}")
    return time.perf_counter() - started


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--sweep", help="a sweep file (default: the 64-run one above)")
    args = parser.parse_args()
    cores = os.cpu_count() or 1
    with tempfile.TemporaryDirectory() as d:
        sweep = pathlib.Path(args.sweep) if args.sweep else pathlib.Path(d) / "throughput.toml"
        if not args.sweep:
            sweep.write_text(SWEEP)
        runs = int(subprocess.run([COSIM, "sweep", sweep, "--count"], capture_output=True,
                                  text=True, check=True).stdout)
        local, dask = [], []
        for _ in range(args.repeat):
            local.append(timed([COSIM, "sweep", sweep, "--out", pathlib.Path(d) / "local.csv",
                                "--restart", "--quiet", "--jobs", str(cores)]))
            dask.append(timed([sys.executable, "-m", "cosim_dask", sweep, "--out",
                               pathlib.Path(d) / "dask.csv", "--workers", str(cores),
                               "--cosim", COSIM]))
    lm, dm = statistics.median(local), statistics.median(dask)
    print(f"{runs} runs, {cores} cores, median of {args.repeat}:")
    print(f"  cosim sweep --jobs {cores}:            {lm:7.2f} s  {runs / lm:7.1f} runs/s")
    print(f"  python -m cosim_dask --workers {cores}: {dm:7.2f} s  {runs / dm:7.1f} runs/s")
    print(f"  ratio (cosim sweep / Dask driver):  {dm / lm:.2f}")


if __name__ == "__main__":
    os.chdir(ROOT)
    main()
