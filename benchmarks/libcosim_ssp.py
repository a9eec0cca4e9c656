"""Times libcosim (libcosimpy) on dist/robot-contact.ssp (run by the `libcosim` section of
the benchmarks binary; see BENCHMARKS.md).

usage: .venv/bin/python benchmarks/libcosim_ssp.py SSP SCENARIO STEP STOP [STOP...]

Prints one line "stop steps wall_seconds" per stop time, as benchmarks/fmpy_ssp.py does:
the wall time of loading the SSP into a new execution (`CosimExecution.from_ssp_file`:
unzipping the SSP and the FMUs, loading them), applying the scenario's parameter set
(examples/libcosim_ssp.py explains why libcosim needs that done by hand) and stepping to
STOP with one `step(step_count)` call; Python start-up and imports excluded. No observer
is attached, so libcosim records nothing (our master, timed against it, writes no CSV).
"""

import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "examples"))

from libcosim_ssp import Run  # noqa: E402


def main(argv):
    if len(argv) < 5:
        print(__doc__, file=sys.stderr)
        return 2
    ssp, scenario, step = argv[1], argv[2], float(argv[3])
    stops = [float(s) for s in argv[4:]]
    # Warm-up: imports, the first unzip, the shared libraries' first load.
    Run(ssp, scenario, step, observe=False).advance(10)
    for stop in stops:
        steps = round(stop / step)
        started = time.perf_counter()
        run = Run(ssp, scenario, step, observe=False)
        run.advance(steps)
        wall = time.perf_counter() - started
        print(f"{stop!r} {steps} {wall!r}", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
