"""Runs a scenario of dist/robot-contact.ssp in another master and writes the measured
force (run by the `interface-models` section of the benchmarks binary; see BENCHMARKS.md).

usage: .venv/bin/python benchmarks/accuracy_peers.py MASTER SSP SCENARIO STEP STOP OUT.csv

MASTER is one of
  fmpy           FMPy 0.3.32's simulate_ssp as shipped (every connector 0.0 over the first step)
  fmpy-settled   the same with its start-up settled (examples/fmpy_ssp_settled.py)
  libcosim       libcosim's fixed-step master (examples/libcosim_ssp.py), one read per 1 ms
  ecco           libcosim's ECCO algorithm (adaptive steps from the energy residual of power
                 bonds; Sadjina and Pedersen 2020), the signals of docs/model.md §6
                 connected and the interface models not (every input held over a step):
                 STEP is then its tolerance (absolute and relative), its steps run from
                 1e-8 s to 1e-3 s, and the power bonds are the wall's (tip.vx with
                 force.fx, contact.fx with tip.vx) and the joints' (qd_i with tau_i).
                 A sample is the first step end at or after each 1 ms.

Prints "steps wall_seconds": the wall time of the whole call (loading the SSP included,
Python start-up and imports excluded). OUT.csv has the columns `time` and
`robot.sensor.fx`, a row every 1 ms from the first one the master gives.
"""

import csv
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "examples"))

INTERVAL = 1e-3


def parameter_set(ssp, scenario):
    from fmpy.ssp.ssd import read_ssv
    parameters = read_ssv(ssp, resource=f"resources/{scenario}.ssv")
    for p in parameters.parameters:
        if p.type == "Boolean":
            p.value = p.value in ("true", "1")
    return parameters


def fmpy(ssp, scenario, step, stop, settled):
    from fmpy.ssp.simulation import simulate_ssp
    from fmpy_ssp_settled import settled_start
    parameters = parameter_set(ssp, scenario)
    started = time.perf_counter()
    if settled:
        with settled_start(ssp):
            result = simulate_ssp(ssp, stop_time=stop, step_size=step, parameter_set=parameters)
    else:
        result = simulate_ssp(ssp, stop_time=stop, step_size=step, parameter_set=parameters)
    wall = time.perf_counter() - started
    # Row k holds the outputs at time[k] + step; keep those on the 1 ms grid up to stop.
    every = max(1, round(INTERVAL / step))
    rows = [(t + step, fx) for k, (t, fx) in
            enumerate(zip(result["time"], result["robot.sensor.fx"]))
            if (k + 1) % every == 0 and t + step <= stop + 1e-9]
    return len(result), wall, rows


def libcosim(ssp, scenario, step, stop):
    from libcosim_ssp import Run
    started = time.perf_counter()
    run = Run(ssp, scenario, step)
    per_row = round(INTERVAL / step)
    rows = []
    for k in range(1, round(stop / INTERVAL) + 1):
        run.advance(per_row)
        (fx,) = run.observer.last_real_values(
            slave_index=run.slaves["robot"],
            variable_references=[run.variables[("robot", "sensor.fx")].reference])
        rows.append((k * INTERVAL, fx))
    wall = time.perf_counter() - started
    return round(stop / step), wall, rows


def ecco(ssp, scenario, tolerance, stop):
    import xml.etree.ElementTree as ET
    import zipfile
    from libcosim_ssp import scenario_values
    from libcosimpy.CosimAlgorithm import CosimAlgorithm, EccoParams
    from libcosimpy.CosimEnums import CosimVariableType
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    from libcosimpy.CosimObserver import CosimObserver
    from libcosimpy.CosimSlave import CosimLocalSlave

    log_output_level(CosimLogLevel.ERROR)
    ssd_ns = "{http://ssp-standard.org/SSP1/SystemStructureDescription}"
    started = time.perf_counter()
    temporary = tempfile.TemporaryDirectory()
    unzipped = Path(temporary.name)
    with zipfile.ZipFile(ssp) as archive:
        archive.extractall(unzipped)
        root = ET.fromstring(archive.read("SystemStructure.ssd"))
    algorithm = CosimAlgorithm.create_ecco_algorithm(EccoParams(
        safety_factor=0.8, step_size=1e-4, min_step_size=1e-8, max_step_size=1e-3,
        min_change_rate=0.2, max_change_rate=1.5, abs_tolerance=tolerance,
        rel_tolerance=tolerance, p_gain=0.2, i_gain=0.15))
    execution = CosimExecution.from_algorithm(algorithm)
    index = {}
    for name in ("robot", "environment", "controller"):
        slave = CosimLocalSlave(fmu_path=str(unzipped / "resources" / f"{name}.fmu"),
                                instance_name=name)
        index[name] = execution.add_local_slave(local_slave=slave)
    variables = {(name, v.name.decode()): v for name, i in index.items()
                 for v in execution.slave_variables(slave_index=i)}
    model_signal = ("law.", "torqueModel.", "tau1.", "tau2.", "dtau1.", "dtau2.")
    for c in root.iter(f"{ssd_ns}Connection"):
        src, out = c.get("startElement"), c.get("startConnector")
        dst, inp = c.get("endElement"), c.get("endConnector")
        if out.startswith(model_signal):
            continue
        a, b = variables[(src, out)], variables[(dst, inp)]
        assert a.type == CosimVariableType.REAL.value, (src, out)
        if execution.connect_real_variables(index[src], a.reference, index[dst], b.reference) != 0:
            raise RuntimeError(f"libcosim refused the connection {src}.{out} -> {dst}.{inp}")
    bonds = [("robot", "tip.vx", "contact.fx", "environment", "force.fx", "tip.vx")] + [
        ("robot", f"qd{i}", f"tau{i}", "controller", f"tau{i}", f"qd{i}") for i in (1, 2)]
    for m1, out1, in1, m2, out2, in2 in bonds:
        status = algorithm.add_power_bond(index[m1], variables[(m1, out1)].reference,
                                          variables[(m1, in1)].reference, index[m2],
                                          variables[(m2, out2)].reference,
                                          variables[(m2, in2)].reference)
        if status != 0:
            raise RuntimeError(f"libcosim refused the power bond {m1}.{out1}/{in1} - {m2}.{out2}/{in2}")
    for component, variable, kind, text in scenario_values(ssp, scenario):
        v, i = variables[(component, variable)], index[component]
        if kind == "Real":
            execution.real_initial_value(i, v.reference, float(text))
        elif kind == "Integer":
            execution.integer_initial_value(i, v.reference, int(text))
        else:
            execution.boolean_initial_value(i, v.reference, text in ("true", "1"))
    observer = CosimObserver.create_last_value()
    execution.add_observer(observer=observer)
    fx_ref = [variables[("robot", "sensor.fx")].reference]
    rows, steps, k = [], 0, 1
    samples = round(stop / INTERVAL)
    while k <= samples:
        if not execution.step(step_count=1):
            raise RuntimeError(f"libcosim ECCO stopped after {steps} steps")
        steps += 1
        now = execution.status().current_time * 1e-9
        while k <= samples and now >= k * INTERVAL - 1e-12:
            (fx,) = observer.last_real_values(slave_index=index["robot"],
                                              variable_references=fx_ref)
            rows.append((k * INTERVAL, fx))
            k += 1
    wall = time.perf_counter() - started
    del execution
    temporary.cleanup()
    return steps, wall, rows


def main(argv):
    if len(argv) != 7:
        print(__doc__, file=sys.stderr)
        return 2
    master, ssp, scenario, step, stop, out = argv[1], argv[2], argv[3], float(argv[4]), float(argv[5]), argv[6]
    if master in ("fmpy", "fmpy-settled"):
        steps, wall, rows = fmpy(ssp, scenario, step, stop, master == "fmpy-settled")
    elif master == "libcosim":
        steps, wall, rows = libcosim(ssp, scenario, step, stop)
    elif master == "ecco":
        steps, wall, rows = ecco(ssp, scenario, step, stop)
    else:
        print(f"unknown master {master!r}\n{__doc__}", file=sys.stderr)
        return 2
    with open(out, "w", newline="") as f:
        w = csv.writer(f, quoting=csv.QUOTE_NONNUMERIC)
        w.writerow(["time", "robot.sensor.fx"])
        w.writerows(rows)
    print(f"{steps} {wall!r}", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
