"""Another master's run against the converged answer (test_ssp.py, test_libcosim.py).

The rule is docs/model.md §8's, and it is written once, in Rust: this module writes the
run as a master's CSV (`time`, then `<component>.<variable>` columns) on the 1 ms grid
and asks `cosim converged --scenario NAME --result FILE.csv`, which runs the scenario's
reference (the loop as one ODE, every contact event located) and judges every statistic
of Tables V-VIII (72 per scenario): it agrees when it differs by at most 1 % of its value
or 0.1 % of its signal's range, and a knife-edge extreme, set by a sample within 10 us
after a contact onset or lift-off, is left out when the two runs place that event within
10 us of each other.
"""

import csv
import subprocess
from dataclasses import dataclass
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
COSIM = ROOT / "target" / "release" / "cosim"

# The columns the rule reads: the report's signals and the robot's located events.
COLUMNS = [
    "robot.tip.x", "robot.tip.y", "robot.tip.vx", "robot.tip.vy",
    "robot.sensor.fx", "robot.sensor.fy", "robot.passive.s",
    "robot.event.inContact", "robot.event.onsets", "robot.event.liftOffs",
    "robot.event.firstOnset", "robot.event.lastOnset", "robot.event.lastLiftOff",
    "controller.ref.x", "controller.ref.y", "controller.ref.vy", "controller.ref.fx",
    "controller.taskForce.fx", "controller.taskForce.fy",
    "robot.applied.tau1", "robot.applied.tau2",
]


@dataclass
class Statistic:
    verdict: str  # "agrees", "differs" or "left-out"
    row: str
    stat: str
    reference: float
    result: float
    allowed: float

    def __str__(self):
        return (f"{self.row} {self.stat}: {self.result:.6g} against the reference's "
                f"{self.reference:.6g} (allowed difference {self.allowed:.3g})")


def build_cosim():
    subprocess.run(["cargo", "build", "--release", "--locked", "-q", "-p", "cosim"],
                   cwd=ROOT, check=True)


def write_csv(path, times, value_of):
    """A master's CSV of the rule's columns: `value_of(name)` gives each column's values
    at `times` (every millisecond from 0 to the stop time)."""
    columns = [list(map(float, value_of(name))) for name in COLUMNS]
    with open(path, "w", newline="") as f:
        writer = csv.writer(f, quoting=csv.QUOTE_NONNUMERIC)
        writer.writerow(["time"] + COLUMNS)
        for k, t in enumerate(times):
            writer.writerow([float(t)] + [c[k] for c in columns])


def judge(scenario, path, extra_sets=()):
    """Every statistic of the run in `path` against the reference of `scenario`."""
    if not COSIM.is_file():
        pytest.fail(f"{COSIM} is missing: build it with `cargo build --release -p cosim`")
    args = [str(COSIM), "converged", "--scenario", scenario, "--result", str(path)]
    for s in extra_sets:
        args += ["--set", s]
    done = subprocess.run(args, capture_output=True, text=True)
    if done.returncode not in (0, 1):
        pytest.fail(f"cosim converged failed ({done.returncode}):\n{done.stderr}")
    stats = []
    for line in done.stdout.splitlines():
        parts = line.split("\t")
        if len(parts) == 6:
            verdict, row, stat, reference, result, allowed = parts
            stats.append(Statistic(verdict, row, stat, float(reference), float(result),
                                   float(allowed)))
    assert len(stats) == 72, done.stdout
    return stats


def differing(stats):
    return [s for s in stats if s.verdict == "differs"]


# What a Jacobi master (libcosim's fixed step, FMPy's simulate_ssp with its start-up
# settled) gets at h = 1e-3 s beyond the rule, measured, by scenario (65 / 59 / 66 of 72
# agree): the torques are compared where they act, the robot's `applied.tau1/2`, so what
# is left is the task-space force J^-T tau, computed from the controller's torque, which
# such a master records one step behind the robot (its row at 1 ms holds the start's
# J^-T tau), and on the spring tool the extremes of the impact, where the torque model the
# robot evaluates was taken a step earlier than in `cosim`.
JACOBI_DIFFERENCES = {
    "fixed-rigid": {
        "FANDFE [f] min", "FANDFT [J⁻ᵀτ] max", "FATDFT [J⁻ᵀτ] min", "FATDFT [J⁻ᵀτ] std",
        "FANDFE [J⁻ᵀτ] min", "FATDFE [J⁻ᵀτ] max", "FATDFE [J⁻ᵀτ] std",
    },
    "fixed-spring": {
        "SANDFT [f] max", "SANDFE [f] min", "SANDFT [J⁻ᵀτ] max", "SANDFT [J⁻ᵀτ] min",
        "SATDFT [J⁻ᵀτ] min", "SATDFT [J⁻ᵀτ] std", "SANDFE [J⁻ᵀτ] max", "SANDFE [J⁻ᵀτ] min",
        "SATDFE [J⁻ᵀτ] max", "SATDFE [J⁻ᵀτ] std", "SAFJT max", "SASJT max", "SASJT min",
    },
    "fixed-spring-damper": {
        "TANDFT [J⁻ᵀτ] max", "TATDFT [J⁻ᵀτ] min", "TATDFT [J⁻ᵀτ] std", "TANDFE [J⁻ᵀτ] min",
        "TATDFE [J⁻ᵀτ] max", "TATDFE [J⁻ᵀτ] std",
    },
}

# The rows computed from the controller's outputs (the task-space force J^-T tau).
CONTROLLER_ROWS = ("[J⁻ᵀτ]",)


def names(stats):
    return {f"{s.row} {s.stat}" for s in stats}
