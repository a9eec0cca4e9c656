"""Runs dist/robot-contact.ssp in libcosim, the Open Simulation Platform's co-simulation
library (Python package libcosimpy), with one of the paper's scenarios.

    python examples/libcosim_ssp.py [--ssp dist/robot-contact.ssp] [--scenario fixed-spring-damper]
                                    [--step 1e-3] [--stop 2] [--output-interval 1e-3]
                                    [--out run.csv]

libcosim loads the .ssp archive itself (the three FMUs and the connections of the SSD:
the signals and the interface models of docs/model.md §11, which let the robot
integrate the contact and the force loop inside its step, so that a step of 1 ms gives
the converged answer).
Two things it does differently from `cosim`, which a user of it should know:

- It applies only the ParameterBindings of a component, not those of the system. The SSD
  binds the scenario on the system (SSP 1.0 hierarchical names, `robot.tool.kind`), so
  libcosim alone would run every FMU with its default values (a rigid tool). This script
  reads the scenario's `resources/<scenario>.ssv` from the archive and sets each value
  with `real_initial_value` / `integer_initial_value` / `boolean_initial_value` before
  the first step.
- Its fixed-step algorithm steps every FMU, then copies every output to the connected
  inputs (a Jacobi scheme): each connection, direct feedthrough included (force <- tip,
  sensor <- force, torque <- sensor), adds one step of delay, where `cosim` settles them
  at the communication point (docs/model.md §6).

The CSV has a row every output interval from the first one on (libcosim initializes the
FMUs in its first step, so there is no row at the start time), with the columns of
`cosim`: `time`, then `<component>.<variable>` for every output (Integers and Booleans
as numbers).
"""

import argparse
import csv
import xml.etree.ElementTree as ET
import zipfile

from libcosimpy.CosimEnums import CosimVariableCausality, CosimVariableType
from libcosimpy.CosimExecution import CosimExecution
from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
from libcosimpy.CosimObserver import CosimObserver

SSV = "{http://ssp-standard.org/SSP1/SystemStructureParameterValues}"
# The output types recorded, each with how its last values are read.
RECORDED = {
    CosimVariableType.REAL.value: "last_real_values",
    CosimVariableType.INTEGER.value: "last_integer_values",
    CosimVariableType.BOOLEAN.value: "last_boolean_values",
}


def scenario_values(ssp, scenario):
    """(component, variable, type, text) for every parameter of the scenario's .ssv."""
    with zipfile.ZipFile(ssp) as archive:
        sets = sorted(n[len("resources/"):-len(".ssv")] for n in archive.namelist()
                      if n.startswith("resources/") and n.endswith(".ssv"))
        if scenario not in sets:
            raise ValueError(f"scenario {scenario!r}: {ssp} has no resources/{scenario}.ssv "
                             f"(its parameter sets: {', '.join(sets)})")
        root = ET.fromstring(archive.read(f"resources/{scenario}.ssv"))
    for parameter in root.iter(f"{SSV}Parameter"):
        component, variable = parameter.get("name").split(".", 1)
        (value,) = list(parameter)
        yield component, variable, value.tag[len(SSV):], value.get("value")


class Run:
    """A libcosim execution of the SSP with a scenario's values applied."""

    def __init__(self, ssp, scenario, step, observe=True):
        log_output_level(CosimLogLevel.WARNING)
        step_ns = round(step * 1e9)
        if step_ns <= 0 or abs(step_ns - step * 1e9) > 1e-6 * step * 1e9:
            raise ValueError(f"step {step} s is not a whole number of nanoseconds (libcosim's time unit)")
        self.step = step
        self.execution = CosimExecution.from_ssp_file(ssp_path=str(ssp), step_size=step_ns)
        self.slaves = {info.name.decode(): info.index for info in self.execution.slave_infos()}
        self.variables = {
            (name, v.name.decode()): v
            for name, index in self.slaves.items()
            for v in self.execution.slave_variables(slave_index=index)
        }
        for component, variable, kind, text in scenario_values(ssp, scenario):
            self.set_initial(component, variable, kind, text)
        # An observer reads every output after every step; without one (a timing run)
        # libcosim records nothing.
        self.observer = CosimObserver.create_last_value() if observe else None
        if observe:
            self.execution.add_observer(observer=self.observer)
        self.outputs = sorted(
            (name, var_name)
            for (name, var_name), v in self.variables.items()
            if v.type in RECORDED and v.causality == CosimVariableCausality.OUTPUT.value
        )

    def set_initial(self, component, variable, kind, text):
        v = self.variables[(component, variable)]
        index = self.slaves[component]
        if kind == "Real":
            ok = self.execution.real_initial_value(index, v.reference, float(text))
        elif kind == "Integer":
            ok = self.execution.integer_initial_value(index, v.reference, int(text))
        elif kind == "Boolean":
            ok = self.execution.boolean_initial_value(index, v.reference, text in ("true", "1"))
        else:
            raise ValueError(f"{component}.{variable}: parameter type {kind} is not handled")
        if not ok:
            raise RuntimeError(f"libcosim refused {component}.{variable} = {text}")

    def integer(self, component, name):
        ref = self.variables[(component, name)].reference
        (value,) = self.observer.last_integer_values(slave_index=self.slaves[component], variable_references=[ref])
        return value

    def advance(self, steps):
        if not self.execution.step(step_count=steps):
            raise RuntimeError("libcosim stopped: a step failed (see its log)")

    def record(self, stop, output_interval):
        """Rows (time, every Real output) every output interval up to `stop`."""
        per_row = round(output_interval / self.step)
        if per_row < 1 or abs(per_row * self.step - output_interval) > 1e-9 * output_interval:
            raise ValueError("the output interval must be a whole number of steps")
        # One read per component and type; the columns in the order of self.outputs.
        groups = {}
        for column, (component, name) in enumerate(self.outputs):
            v = self.variables[(component, name)]
            group = groups.setdefault((component, v.type), ([], []))
            group[0].append(v.reference)
            group[1].append(column)
        rows = []
        for k in range(1, round(stop / output_interval) + 1):
            self.advance(per_row)
            row = [0.0] * len(self.outputs)
            for (component, kind), (refs, columns) in groups.items():
                read = getattr(self.observer, RECORDED[kind])
                values = read(slave_index=self.slaves[component], variable_references=refs)
                for column, value in zip(columns, values):
                    row[column] = float(value)
            rows.append([k * output_interval] + row)
        headers = ["time"] + [f"{c}.{n}" for c, n in self.outputs]
        return headers, rows


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--ssp", default="dist/robot-contact.ssp")
    parser.add_argument("--scenario", default="fixed-spring-damper")
    parser.add_argument("--step", type=float, default=1e-3)
    parser.add_argument("--stop", type=float, default=2.0)
    parser.add_argument("--output-interval", type=float, default=1e-3)
    parser.add_argument("--out", default="libcosim.csv")
    args = parser.parse_args()
    run = Run(args.ssp, args.scenario, args.step)
    headers, rows = run.record(args.stop, args.output_interval)
    with open(args.out, "w", newline="") as f:
        writer = csv.writer(f, quoting=csv.QUOTE_NONNUMERIC)
        writer.writerow(headers)
        writer.writerows(rows)
    print(f"{len(rows)} rows, {len(headers) - 1} outputs -> {args.out}")


if __name__ == "__main__":
    main()
