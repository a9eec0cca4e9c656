"""Times FMPy's simulate_ssp on dist/robot-contact.ssp (run by the `fmpy` section of the
benchmarks binary; see BENCHMARKS.md).

usage: .venv/bin/python benchmarks/fmpy_ssp.py SSP SCENARIO STEP STOP [STOP...]

Prints one line "stop steps wall_seconds" per stop time: the wall time of one
`simulate_ssp(SSP, stop_time=STOP, step_size=STEP, parameter_set=<SCENARIO's .ssv>)` call,
everything that call does included (read_ssd, unzipping the SSP and the FMUs,
instantiation, the steps, building the result array), Python start-up and imports
excluded. `steps` is the number of result rows (one per step).

The parameter set is resources/<SCENARIO>.ssv from the SSP, passed explicitly and with
Booleans converted to Python bools, exactly as tests/python/test_ssp.py explains
(simulate_ssp applies no ParameterBindings itself and would set "false" as True).
"""

import sys
import time

from fmpy.ssp.simulation import simulate_ssp
from fmpy.ssp.ssd import read_ssv


def parameter_set(ssp, scenario):
    parameters = read_ssv(ssp, resource=f"resources/{scenario}.ssv")
    for p in parameters.parameters:
        if p.type == "Boolean":
            p.value = p.value in ("true", "1")
    return parameters


def main(argv):
    if len(argv) < 5:
        print(__doc__, file=sys.stderr)
        return 2
    ssp, scenario, step = argv[1], argv[2], float(argv[3])
    stops = [float(s) for s in argv[4:]]
    parameters = parameter_set(ssp, scenario)
    # Warm-up: imports, the first unzip, the shared libraries' first load.
    simulate_ssp(ssp, stop_time=10 * step, step_size=step, parameter_set=parameters)
    for stop in stops:
        started = time.perf_counter()
        result = simulate_ssp(ssp, stop_time=stop, step_size=step, parameter_set=parameters)
        wall = time.perf_counter() - started
        print(f"{stop!r} {len(result)} {wall!r}", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
