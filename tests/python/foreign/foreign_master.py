"""A small fixed-step FMPy master for the foreign test systems, against analytical.py.

    python tests/python/foreign/foreign_master.py mass-spring [--fmu-dir DIR] [--step 1e-3]
                                                  [--stop 2] [--scheme jacobi|gauss-seidel]
    python tests/python/foreign/foreign_master.py loop [--fmu-dir DIR] [--step 1e-3] [--stop 2]

Without --fmu-dir the FMUs are built into a temporary folder first (build_fmus.py).

mass-spring: point_mass + spring_mass. Scheme `jacobi` (the default, and what our masters
do): at each communication point settle point_mass.x -> spring_mass.x1 -> spring_mass.force
-> point_mass.force (the order the ModelStructure dependencies allow: x is a state, force
depends on x1), then step both FMUs over the same interval. Scheme `gauss-seidel`: step
point_mass first, pass its new x to spring_mass, step spring_mass (so it holds the x1 of
the end of the step), then pass the new force back. Prints the max error of x1 and x2
against the closed form over the run; it also saves the FMU state of both FMUs halfway,
runs on, restores it and checks that the rerun gives bit-identical values (the
fmi2Get/SetFMUstate a master's step control uses).

loop: gain_a + cubic_b, whose outputs each depend directly on the other's. At each
communication point the loop is solved by fixed-point iteration (set gain_a.u, read
gain_a.y, set cubic_b.u, read cubic_b.y, until y stops changing), then both FMUs step.
Prints the max difference of y_a and y_b from the closed form and the iteration counts.
"""

import argparse
import shutil
import sys
import tempfile
from pathlib import Path

from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
import analytical  # noqa: E402


class Component:
    def __init__(self, path, name):
        self.md = read_model_description(path)
        self.dir = extract(path)
        self.vr = {v.name: v.valueReference for v in self.md.modelVariables}
        self.fmu = FMU2Slave(guid=self.md.guid, unzipDirectory=self.dir,
                             modelIdentifier=self.md.coSimulation.modelIdentifier,
                             instanceName=name)
        self.fmu.instantiate()

    def get(self, name):
        return self.fmu.getReal([self.vr[name]])[0]

    def set(self, name, value):
        self.fmu.setReal([self.vr[name]], [value])

    def close(self):
        self.fmu.terminate()
        self.fmu.freeInstance()
        shutil.rmtree(self.dir, ignore_errors=True)


def start(components, stop):
    for c in components:
        c.fmu.setupExperiment(startTime=0.0, stopTime=stop)
        c.fmu.enterInitializationMode()


def mass_spring(fmu_dir, step, stop, scheme="jacobi", replay_steps=50):
    """(max |x1 error|, max |x2 error|, state round trip bit-identical)."""
    mass = Component(fmu_dir / "point_mass.fmu", "mass1")
    spring = Component(fmu_dir / "spring_mass.fmu", "spring")
    both = (mass, spring)
    try:
        start(both, stop)

        def settle():
            spring.set("x1", mass.get("x"))
            mass.set("force", spring.get("force"))

        settle()
        for c in both:
            c.fmu.exitInitializationMode()

        def sample(k):
            """The positions at point k (settled first in the Jacobi scheme)."""
            if scheme == "jacobi":
                settle()
            return mass.get("x"), spring.get("x2")

        def advance(k):
            t = k * step
            if scheme == "jacobi":
                for c in both:
                    c.fmu.doStep(currentCommunicationPoint=t, communicationStepSize=step)
            else:
                mass.fmu.doStep(currentCommunicationPoint=t, communicationStepSize=step)
                spring.set("x1", mass.get("x"))
                spring.fmu.doStep(currentCommunicationPoint=t, communicationStepSize=step)
                mass.set("force", spring.get("force"))

        n = int(round(stop / step))
        half = n // 2
        errors = [0.0, 0.0]
        firsts, seconds = [], []

        def run(k_from, k_to, record=None):
            for k in range(k_from, k_to + 1):
                x1, x2 = sample(k)
                x1e, _, x2e, _ = analytical.two_masses(k * step)
                errors[0] = max(errors[0], abs(x1 - x1e))
                errors[1] = max(errors[1], abs(x2 - x2e))
                if record is not None:
                    record.append((x1, x2))
                if k < k_to:
                    advance(k)

        run(0, half)
        # The FMU states hold the inputs too (PythonFMU's state is the slave's dict), so
        # restoring them also restores what the master had set.
        saved = [c.fmu.getFMUstate() for c in both]
        end = min(half + replay_steps, n)
        run(half, end, firsts)
        for c, s in zip(both, saved):
            c.fmu.setFMUstate(s)
        run(half, end, seconds)
        for c, s in zip(both, saved):
            c.fmu.freeFMUstate(s)
        run(end, n)
        return errors[0], errors[1], firsts == seconds and len(firsts) > 1
    finally:
        mass.close()
        spring.close()


def loop(fmu_dir, step, stop, tol=1e-14, max_iterations=200):
    """(max |y_a error|, max |y_b error|, min and max iterations per point)."""
    a = Component(fmu_dir / "gain_a.fmu", "a")
    b = Component(fmu_dir / "cubic_b.fmu", "b")
    try:
        start([a, b], stop)
        y_b = 0.0

        def solve(y_b):
            for i in range(1, max_iterations + 1):
                a.set("u", y_b)
                y_a = a.get("y")
                b.set("u", y_a)
                y_b_new = b.get("y")
                if abs(y_b_new - y_b) <= tol * max(1.0, abs(y_b)):
                    return y_a, y_b_new, i
                y_b = y_b_new
            raise RuntimeError("the loop did not converge")

        y_a, y_b, _ = solve(y_b)
        for c in (a, b):
            c.fmu.exitInitializationMode()
        n = int(round(stop / step))
        err_a = err_b = 0.0
        its = []
        for k in range(n + 1):
            t = k * step
            y_a, y_b, i = solve(y_b)
            its.append(i)
            ea, eb = analytical.loop_solution(t)
            err_a = max(err_a, abs(y_a - ea))
            err_b = max(err_b, abs(y_b - eb))
            if k == n:
                break
            for c in (a, b):
                c.fmu.doStep(currentCommunicationPoint=t, communicationStepSize=step)
        return err_a, err_b, min(its), max(its)
    finally:
        a.close()
        b.close()


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("system", choices=["mass-spring", "loop"])
    p.add_argument("--fmu-dir")
    p.add_argument("--step", type=float, default=1e-3)
    p.add_argument("--stop", type=float, default=2.0)
    p.add_argument("--scheme", choices=["jacobi", "gauss-seidel"], default="jacobi")
    a = p.parse_args()
    with tempfile.TemporaryDirectory(prefix="foreign_") as tmp:
        if a.fmu_dir:
            fmu_dir = Path(a.fmu_dir).resolve()
        else:
            import build_fmus
            fmu_dir = Path(tmp)
            build_fmus.build(fmu_dir)
        if a.system == "mass-spring":
            e1, e2, same = mass_spring(fmu_dir, a.step, a.stop, a.scheme)
            print(f"mass-spring, {a.scheme}, step {a.step:g} s, 0..{a.stop:g} s: "
                  f"max |x1 - exact| = {e1:.3e} m, max |x2 - exact| = {e2:.3e} m; "
                  f"FMU state round trip {'bit-identical' if same else 'DIFFERS'}")
            ok = same
            bound = analytical.MASS_SPRING_TOLERANCE[a.scheme].get(a.step)
            if bound is not None and a.stop == analytical.MASS_SPRING_STOP:
                ok = ok and max(e1, e2) <= bound
                print(f"  analytical.MASS_SPRING_TOLERANCE[{a.scheme!r}][{a.step:g}] = {bound:g}: "
                      f"{'met' if max(e1, e2) <= bound else 'NOT met'}")
        else:
            ea, eb, lo, hi = loop(fmu_dir, a.step, a.stop)
            print(f"loop, step {a.step:g} s, 0..{a.stop:g} s: max |y_a - exact| = {ea:.3e}, "
                  f"max |y_b - exact| = {eb:.3e}; fixed-point iterations per point {lo}..{hi}")
            ok = max(ea, eb) <= analytical.LOOP_TOLERANCE
    sys.exit(0 if ok else 1)


if __name__ == "__main__":
    main()
