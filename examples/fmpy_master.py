"""A hand-written co-simulation master for the three FMUs with FMPy's FMU2Slave.

Couples robot, environment and controller the way docs/model.md §6 says: at each
communication point the robot's state outputs go to the environment and the
controller, the environment's force goes back to the robot, the robot's sensor
reading goes to the controller, and the controller's torques go to the robot; then
every FMU steps. This is the loop many users write themselves. With the signals, it
connects the interface models of docs/model.md §11 (the environment's normal law and the
controller's torque model, to the robot inputs of the same names), which let the robot
integrate the contact and the force loop inside its step: that is what makes a step of
1 ms as accurate as the converged answer. `--held-inputs` leaves them out (every input
is then held over a step, as with a master that knows nothing of them).

    python examples/fmpy_master.py [--fmu-dir dist] [--stop 0.5] [--step 1e-3]
                                   [--scenario fixed-spring-damper] [--held-inputs]
                                   [--out run.csv]
"""

import argparse
import csv
import os
import shutil

from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

# docs/model.md §6, in settling order: (from, output, to, input).
ROUNDS = [
    [("robot", "tip.x", "environment", "tip.x"), ("robot", "tip.y", "environment", "tip.y"),
     ("robot", "tip.vx", "environment", "tip.vx"), ("robot", "tip.vy", "environment", "tip.vy"),
     ("robot", "q1", "controller", "q1"), ("robot", "q2", "controller", "q2"),
     ("robot", "qd1", "controller", "qd1"), ("robot", "qd2", "controller", "qd2")],
    [("environment", "force.fx", "robot", "contact.fx"), ("environment", "force.fy", "robot", "contact.fy")],
    [("robot", "sensor.fx", "controller", "force.fx"), ("robot", "sensor.fy", "controller", "force.fy")],
    [("controller", "tau1", "robot", "tau1"), ("controller", "tau2", "robot", "tau2")],
]

# docs/model.md §11: the models, each to the robot input of the same name; the law settles
# with the wall force (round 2), the torque model with the torques (round 4).
LAW = ["law.valid", "law.x", "law.c0", "law.k", "law.d", "law.offset", "law.offsetRate",
       "law.offsetGated", "law.mu", "law.vEps"]
TORQUE_MODEL = ["torqueModel.valid"] + [
    f"{prefix}{i}.{part}" for i in (1, 2)
    for prefix, parts in (("tau", ["c0"]), ("dtau", ["dq1", "dq2", "dqd1", "dqd2", "dfx", "dfy", "dt"]))
    for part in parts]
MODEL_ROUNDS = {1: [("environment", n, "robot", n) for n in LAW],
                3: [("controller", n, "robot", n) for n in TORQUE_MODEL]}

# The parameter sets of the paper's fixed-environment runs (study/system/src/lib.rs).
SCENARIOS = {
    "fixed-rigid": {"robot": {"tool.kind": 0}},
    "fixed-spring": {"robot": {"tool.kind": 1, "tool.k": 1e3, "tool.d": 0.0}},
    "fixed-spring-damper": {"robot": {"tool.kind": 2, "tool.k": 1e3, "tool.d": 75.0}},
}
COMMON = {
    "environment": {"wall.model": 2, "wall.k": 1e6, "wall.d": 1e2, "disturbance.enabled": False},
    "controller": {"gain.kTP": 1e3, "gain.kTV": 1e2, "gain.kNP": 1e7, "gain.kNV": 1e3},
}


class Component:
    def __init__(self, name, path):
        self.name = name
        self.md = read_model_description(path)
        self.unzipped = extract(path)
        self.vars = {v.name: v for v in self.md.modelVariables}
        self.fmu = FMU2Slave(guid=self.md.guid, unzipDirectory=self.unzipped,
                             modelIdentifier=self.md.coSimulation.modelIdentifier,
                             instanceName=name)
        self.fmu.instantiate()

    def vr(self, name):
        return self.vars[name].valueReference

    def set(self, name, value):
        v = self.vars[name]
        if v.type == "Real":
            self.fmu.setReal([v.valueReference], [float(value)])
        elif v.type == "Integer":
            self.fmu.setInteger([v.valueReference], [int(value)])
        else:
            self.fmu.setBoolean([v.valueReference], [bool(value)])

    def outputs(self):
        return [v for v in self.md.modelVariables if v.causality == "output"]

    def close(self, terminate=True):
        try:
            if terminate:
                self.fmu.terminate()
        finally:
            self.fmu.freeInstance()
            shutil.rmtree(self.unzipped, ignore_errors=True)


def simulate(fmu_dir, scenario, stop, step, output_interval=1e-3, interface_models=True):
    """Returns (headers, rows) with every output of every FMU every output_interval."""
    names = ["robot", "environment", "controller"]
    comps = {n: Component(n, os.path.join(fmu_dir, n + ".fmu")) for n in names}
    settings = {n: dict(COMMON.get(n, {}), **SCENARIOS[scenario].get(n, {})) for n in names}
    # One get and one set per (from, to, type) and round, as a fast master would.
    plan = []
    for r, round_ in enumerate(ROUNDS):
        if interface_models:
            round_ = round_ + MODEL_ROUNDS.get(r, [])
        groups = {}
        for src, out, dst, inp in round_:
            kind = comps[src].vars[out].type
            groups.setdefault((src, dst, kind), ([], []))
            groups[(src, dst, kind)][0].append(comps[src].vr(out))
            groups[(src, dst, kind)][1].append(comps[dst].vr(inp))
        plan.append([(comps[s], comps[d], k, o, i) for (s, d, k), (o, i) in groups.items()])

    def settle():
        for round_ in plan:
            for src, dst, kind, outs, ins in round_:
                if kind == "Real":
                    dst.fmu.setReal(ins, src.fmu.getReal(outs))
                else:
                    dst.fmu.setBoolean(ins, src.fmu.getBoolean(outs))

    # On a failure (FMPy raises on fmi2Error), the instances are still freed and the
    # unzipped FMUs removed; terminate only after a complete run.
    finished = False
    try:
        for n, c in comps.items():
            c.fmu.setupExperiment(startTime=0.0, stopTime=stop)
            for k, v in settings[n].items():
                c.set(k, v)
        for c in comps.values():
            c.fmu.enterInitializationMode()
        settle()
        for c in comps.values():
            c.fmu.exitInitializationMode()

        columns = [(c, v) for n in names for c in [comps[n]] for v in c.outputs()]
        headers = [f"{c.name}.{v.name}" for c, v in columns]
        steps = int(round(stop / step))
        every = int(round(output_interval / step))
        rows = []
        for k in range(steps + 1):
            t = k * step
            settle()
            if k % every == 0:
                row = [t]
                for c, v in columns:
                    if v.type == "Real":
                        row.append(c.fmu.getReal([v.valueReference])[0])
                    elif v.type == "Integer":
                        row.append(float(c.fmu.getInteger([v.valueReference])[0]))
                    else:
                        row.append(float(c.fmu.getBoolean([v.valueReference])[0]))
                rows.append(row)
            if k == steps:
                break
            for c in comps.values():
                c.fmu.doStep(currentCommunicationPoint=t, communicationStepSize=step)
        finished = True
    finally:
        for c in comps.values():
            c.close(terminate=finished)
    return headers, rows


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--fmu-dir", default="dist")
    p.add_argument("--scenario", default="fixed-spring-damper", choices=sorted(SCENARIOS))
    p.add_argument("--stop", type=float, default=0.5)
    p.add_argument("--step", type=float, default=1e-3)
    p.add_argument("--held-inputs", action="store_true",
                   help="leave the interface models of docs/model.md §11 unconnected")
    p.add_argument("--out", default="fmpy_master.csv")
    a = p.parse_args()
    headers, rows = simulate(a.fmu_dir, a.scenario, a.stop, a.step,
                             interface_models=not a.held_inputs)
    with open(a.out, "w", newline="") as f:
        w = csv.writer(f, quoting=csv.QUOTE_NONNUMERIC)
        w.writerow(["time"] + headers)
        w.writerows(rows)
    print(f"{len(rows)} rows -> {a.out}")


if __name__ == "__main__":
    main()
