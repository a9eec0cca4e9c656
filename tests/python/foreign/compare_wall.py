"""robot + controller + kelvin_voigt_wall against robot + controller + environment.

    python tests/python/foreign/compare_wall.py [--wall DIR/kelvin_voigt_wall.fmu]
        [--dist dist] [--stop 2] [--step 1e-3]

Runs the scenario fixed-rigid with held inputs (docs/model.md §6 connections only)
twice with the project's hand-written FMPy master, examples/fmpy_master.py (imported, not
copied, so both runs make the very same FMI calls): once with dist/environment.fmu, once
with the PythonFMU wall in its place (a folder where environment.fmu is the wall; the
master loads the FMU by its own modelIdentifier, so the file name does not matter). Then
prints, for every output column the two runs share, the largest relative difference

    |a - b| / max(|a|, |b|, 1e-12 * max|column|)

(the floor keeps values crossing zero from dividing by nothing) and exits non-zero if any
exceeds --rtol (1e-9). Without --wall it builds the wall into a temporary folder first.

Before the runs it checks that every variable the master connects (and `penetration`)
and every environment parameter the scenario sets exists in the wall with the same type,
causality and variability, and it sweeps the law beyond fixed-rigid: both FMUs on their
own, wall.model 0-2, disturbance on and off, both gatings, friction on and off, random tip
states inside and outside the wall (moving in, out, and out fast enough to clip), at
advancing times; those outputs must agree too.
"""

import argparse
import importlib.util
import os
import random
import shutil
import sys
import tempfile
from pathlib import Path

from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[2]


def load_example_master():
    spec = importlib.util.spec_from_file_location("fmpy_master", ROOT / "examples" / "fmpy_master.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def max_relative_differences(run_a, run_b):
    """{column: max relative difference} over the columns both runs have."""
    (ha, ra), (hb, rb) = run_a, run_b
    if len(ra) != len(rb):
        raise SystemExit(f"the runs have {len(ra)} and {len(rb)} rows")
    common = [h for h in ha if h in hb]
    ia = {h: i for i, h in enumerate(ha)}
    ib = {h: i for i, h in enumerate(hb)}
    result = {}
    for h in common:
        a = [row[ia[h]] for row in ra]
        b = [row[ib[h]] for row in rb]
        floor = 1e-12 * max(max(abs(x) for x in a), max(abs(x) for x in b), 1e-300)
        result[h] = max(abs(x - y) / max(abs(x), abs(y), floor) for x, y in zip(a, b))
    return result, sorted(set(ha) - set(hb)), sorted(set(hb) - set(ha))


def interface_problems(environment_fmu, wall_fmu, settings, connected):
    """The variables the master connects or the scenario sets that the wall lacks, or has
    with another type, causality or variability."""
    ours = {v.name: v for v in read_model_description(environment_fmu).modelVariables}
    theirs = {v.name: v for v in read_model_description(wall_fmu).modelVariables}
    problems = []
    for name in list(settings) + list(connected):
        a, b = ours[name], theirs.get(name)
        if b is None:
            problems.append(f"{name}: missing")
        elif (a.type, a.causality, a.variability) != (b.type, b.causality, b.variability):
            problems.append(f"{name}: {(a.type, a.causality, a.variability)} here, "
                            f"{(b.type, b.causality, b.variability)} in the wall")
    return problems


class Standalone:
    """One environment-like FMU on its own, for the law sweep."""

    def __init__(self, path, name):
        self.md = read_model_description(path)
        self.dir = extract(path)
        self.vars = {v.name: v for v in self.md.modelVariables}
        self.fmu = FMU2Slave(guid=self.md.guid, unzipDirectory=self.dir,
                             modelIdentifier=self.md.coSimulation.modelIdentifier,
                             instanceName=name)
        self.fmu.instantiate()

    def set(self, name, value):
        v = self.vars[name]
        {"Real": lambda: self.fmu.setReal([v.valueReference], [float(value)]),
         "Integer": lambda: self.fmu.setInteger([v.valueReference], [int(value)]),
         "Boolean": lambda: self.fmu.setBoolean([v.valueReference], [bool(value)])}[v.type]()

    def get(self, name):
        v = self.vars[name]
        if v.type == "Boolean":
            return float(self.fmu.getBoolean([v.valueReference])[0])
        return self.fmu.getReal([v.valueReference])[0]

    def close(self):
        self.fmu.terminate()
        self.fmu.freeInstance()
        shutil.rmtree(self.dir, ignore_errors=True)


OUTPUTS = ["force.fx", "force.fy", "force.normal", "penetration", "power", "inContact"]


def law_sweep(environment_fmu, wall_fmu, samples=400, seed=1):
    """Beyond fixed-rigid: both FMUs alone, with every wall model the wall implements,
    the disturbance on and off, both gatings, and friction, stepped in time and fed the
    same random tip states (inside and outside the wall, moving in and out, fast enough
    to clip). Returns the largest relative difference of any output, and the count of
    (configuration, sample) pairs."""
    rng = random.Random(seed)
    worst, count = 0.0, 0
    for model in (0, 1, 2):
        for enabled in (False, True):
            for gating in (0, 1):
                for mu in (0.0, 0.3):
                    params = {"wall.model": model, "wall.x": 0.5, "wall.k": 1e6, "wall.d": 1e2,
                              "disturbance.enabled": enabled, "disturbance.A": 10.0,
                              "disturbance.B": 50.0, "disturbance.T": 22.0,
                              "disturbance.phi": 0.3, "disturbance.gating": gating,
                              "friction.mu": mu, "friction.vEps": 1e-3}
                    pair = [Standalone(environment_fmu, "environment"), Standalone(wall_fmu, "wall")]
                    try:
                        for c in pair:
                            c.fmu.setupExperiment(startTime=0.0)
                            for k, v in params.items():
                                c.set(k, v)
                            c.fmu.enterInitializationMode()
                            c.fmu.exitInitializationMode()
                        t, h = 0.0, 0.05
                        for _ in range(samples // 24 + 1):
                            tip = {"tip.x": 0.5 + rng.choice([-1, 1]) * 10 ** rng.uniform(-7, -2),
                                   "tip.y": rng.uniform(0, 0.5),
                                   "tip.vx": rng.uniform(-30.0, 3.0),
                                   "tip.vy": rng.choice([0.0, 1e-4, -5e-4, 0.2, -1.0])}
                            values = []
                            for c in pair:
                                for k, v in tip.items():
                                    c.set(k, v)
                                values.append([c.get(n) for n in OUTPUTS])
                            for a, b in zip(*values):
                                if a != b:
                                    worst = max(worst, abs(a - b) / max(abs(a), abs(b)))
                            count += 1
                            for c in pair:
                                c.fmu.doStep(currentCommunicationPoint=t, communicationStepSize=h)
                            t += h
                    finally:
                        for c in pair:
                            c.close()
    return worst, count


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--wall", help="kelvin_voigt_wall.fmu (default: build it now)")
    p.add_argument("--dist", default=str(ROOT / "dist"))
    p.add_argument("--scenario", default="fixed-rigid")
    p.add_argument("--stop", type=float, default=2.0, help="fixed-rigid's stop time")
    p.add_argument("--step", type=float, default=1e-3)
    p.add_argument("--rtol", type=float, default=1e-9)
    a = p.parse_args()
    master = load_example_master()
    dist = Path(a.dist).resolve()
    scenario_settings = dict(master.COMMON["environment"],
                             **master.SCENARIOS[a.scenario].get("environment", {}))
    connected = [inp for round_ in master.ROUNDS for src, out, dst, inp in round_
                 if dst == "environment"] + [
                out for round_ in master.ROUNDS for src, out, dst, inp in round_
                if src == "environment"] + ["penetration"]
    with tempfile.TemporaryDirectory(prefix="foreign_wall_") as tmp:
        tmp = Path(tmp)
        wall = Path(a.wall).resolve() if a.wall else None
        if wall is None:
            sys.path.insert(0, str(HERE))
            import build_fmus
            wall = next(f for f in build_fmus.build(tmp / "built") if f.name == "kelvin_voigt_wall.fmu")
        problems = interface_problems(dist / "environment.fmu", wall, scenario_settings, connected)
        print(f"interface: {len(scenario_settings)} settings ({', '.join(scenario_settings)}) "
              f"and {len(connected)} connected variables checked: "
              + ("; ".join(problems) if problems else "same names, types, causalities, variabilities"))
        sweep_worst, sweep_count = law_sweep(dist / "environment.fmu", wall)
        print(f"law sweep: {sweep_count} tip states over 24 configurations (wall.model 0-2, "
              f"disturbance off/on, gating 0/1, mu 0/0.3): max relative difference {sweep_worst:.3e}")
        swapped = tmp / "swapped"
        swapped.mkdir()
        for name in ["robot", "controller"]:
            os.symlink(dist / f"{name}.fmu", swapped / f"{name}.fmu")
        os.symlink(wall, swapped / "environment.fmu")

        runs = []
        for fmu_dir in [dist, swapped]:
            headers, rows = master.simulate(str(fmu_dir), a.scenario, a.stop, a.step,
                                            interface_models=False)
            # simulate() puts the time first in every row but not in the headers.
            runs.append((["time"] + headers, rows))
        ours, theirs = runs

    diffs, only_ours, only_theirs = max_relative_differences(ours, theirs)
    worst = max(max(diffs.values()), sweep_worst)
    for h, d in sorted(diffs.items(), key=lambda kv: -kv[1]):
        print(f"{d:.3e}  {h}")
    print(f"columns compared: {len(diffs)}; only with our environment: {len(only_ours)} "
          f"({', '.join(only_ours)}); only with the wall: {len(only_theirs)}")
    headers, rows = ours
    fx = headers.index("environment.force.fx")
    touched = [r[0] for r in rows if r[fx] != 0.0]
    print(f"rows: {len(rows)}; contact force non-zero in {len(touched)} rows"
          + (f", first at t = {touched[0]:.3f} s" if touched else ""))
    print(f"max relative difference over all common columns: {worst:.3e} (bound {a.rtol:g})")
    sys.exit(0 if worst <= a.rtol and not problems else 1)


if __name__ == "__main__":
    main()
