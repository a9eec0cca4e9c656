"""Runs dist/robot-contact.ssp in libcosim, the Open Simulation Platform's co-simulation
library (Python package libcosimpy), with one of the paper's scenarios.

    python examples/libcosim_ssp.py [--ssp dist/robot-contact.ssp] [--scenario fixed-spring-damper]
                                    [--step 1e-5] [--stop 1.6] [--output-interval 1e-3]
                                    [--out run.csv]

libcosim loads the .ssp archive itself (the three FMUs and the 14 connections of the SSD).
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
  at the communication point (MODEL.md section 6).

The CSV has a row every output interval from the first one on (libcosim initializes the
FMUs in its first step, so there is no row at the start time), with the columns of
`cosim`: `time`, then `<component>.<variable>` for every Real output.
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
            if v.type == CosimVariableType.REAL.value and v.causality == CosimVariableCausality.OUTPUT.value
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

    def reals(self, component, names):
        refs = [self.variables[(component, n)].reference for n in names]
        return self.observer.last_real_values(slave_index=self.slaves[component], variable_references=refs)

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
        by_component = {}
        for component, name in self.outputs:
            by_component.setdefault(component, []).append(name)
        rows = []
        for k in range(1, round(stop / output_interval) + 1):
            self.advance(per_row)
            row = [k * output_interval]
            for component, names in by_component.items():
                row.extend(self.reals(component, names))
            rows.append(row)
        headers = ["time"] + [f"{c}.{n}" for c, names in by_component.items() for n in names]
        return headers, rows


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--ssp", default="dist/robot-contact.ssp")
    parser.add_argument("--scenario", default="fixed-spring-damper")
    parser.add_argument("--step", type=float, default=1e-5)
    parser.add_argument("--stop", type=float, default=1.6)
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
