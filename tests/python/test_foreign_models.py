"""External models in `cosim`: FMUs nobody on the team wrote, built here with PythonFMU
(tests/python/foreign/), and the FMU Manipulation Toolbox's container of our SSP.

- (a) A Kelvin-Voigt wall written in Python swapped in for our environment with
  `cosim run dist/robot-contact.ssp --parameter-set fixed-rigid --held-inputs
  --fmu environment=kelvin_voigt_wall.fmu`: every common column equals our environment's
  run to 1e-9 relative (measured: equal to the last bit).
- (b) The container FMU of the SSP (`fmucontainer`) run by `cosim run robot-contact.fmu`
  as a single component (`--record all`: a container's connected signals are locals):
  every signal is the number FMPy's run of that container gives.
- (c) Two masses and a spring split across two FMUs, against the closed form
  (analytical.two_masses) within the bound a Jacobi master reaches at each step.
- (d) `cosim sweep` over that two-mass system: the metrics its file names ([[metric]]:
  which output, which statistic, from when), every run under step control
  ([step_control]), against the closed form on the output grid; the same sweep at the
  fixed step misses it by far more.
- An algebraic loop (gain_a, cubic_b) solved by default to the closed form
  (analytical.loop_solution) within 1e-12, and refused with `--loops refuse`, its variables
  named.

A PythonFMU FMU embeds the interpreter but is not linked against libpython, so a host that
is not Python must load libpython first. cosim does that itself (test_conformance.py runs it
with no environment variables); these tests run it the README's way, with LD_PRELOAD set to
the running interpreter's shared library and PYTHONHOME to its prefix, which keeps working.
"""

import csv
import math
import os
import shutil
import subprocess
import sys
import sysconfig
from pathlib import Path

import pytest
from fmpy import simulate_fmu
from registry import paper_fmus

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE / "foreign"))
import analytical  # noqa: E402
import build_ssps  # noqa: E402

ROOT = HERE.parents[1]
DIST = ROOT / "dist"
SSP = DIST / "robot-contact.ssp"
COSIM = ROOT / "target" / "release" / "cosim"
BIN = Path(sys.executable).parent


def python_host_env():
    """The environment a non-Python host needs to run a PythonFMU FMU."""
    lib = Path(sysconfig.get_config_var("LIBDIR") or "") / (sysconfig.get_config_var("INSTSONAME") or "")
    if not lib.is_file():
        pytest.fail(f"this Python ({sys.executable}) has no shared libpython ({lib}): a PythonFMU "
                    "FMU cannot be loaded by a non-Python host without one")
    return dict(os.environ, LD_PRELOAD=str(lib), PYTHONHOME=sys.base_prefix)


def cosim(*args, env=None):
    if not COSIM.is_file():
        pytest.fail(f"{COSIM} is missing: build it with `cargo build --release -p cosim`")
    out = subprocess.run([str(COSIM), *map(str, args), "--quiet"], capture_output=True,
                         text=True, env=env)
    return out


def read_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    header = rows[0]
    return header, [[float(x) for x in r] for r in rows[1:]]


@pytest.fixture(scope="module")
def foreign(tmp_path_factory):
    """The PythonFMU FMUs and the SSPs of the foreign systems."""
    for name in [f"{m}.fmu" for m in paper_fmus()] + ["robot-contact.ssp"]:
        if not (DIST / name).is_file():
            pytest.fail(f"dist/{name} is missing: package the FMUs first")
    out = tmp_path_factory.mktemp("foreign")
    subprocess.run([sys.executable, str(HERE / "foreign" / "build_fmus.py"), "--out", str(out)],
                   check=True, capture_output=True, text=True)
    build_ssps.build(out, DIST, out)
    return out


def test_a_python_wall_swapped_in_equals_our_environment(foreign, tmp_path):
    common = ["run", SSP, "--parameter-set", "fixed-rigid", "--held-inputs"]
    ours = cosim(*common, "--output", tmp_path / "ours.csv")
    assert ours.returncode == 0, ours.stderr
    theirs = cosim(*common, "--fmu", f"environment={foreign / 'kelvin_voigt_wall.fmu'}",
                   "--output", tmp_path / "wall.csv", env=python_host_env())
    assert theirs.returncode == 0, theirs.stderr
    h_ours, ours = read_csv(tmp_path / "ours.csv")
    h_wall, wall = read_csv(tmp_path / "wall.csv")
    shared = [h for h in h_wall if h in h_ours]
    assert "environment.force.fx" in shared and "robot.tip.x" in shared
    assert len(ours) == len(wall) == 2001
    worst = 0.0
    for a, b in zip(ours, wall):
        for h in shared:
            x, y = a[h_ours.index(h)], b[h_wall.index(h)]
            worst = max(worst, abs(x - y) / max(abs(x), 1e-300) if x != y else 0.0)
    assert worst <= 1e-9, worst
    # The wall was touched: the comparison covers the contact.
    fx = [r[h_wall.index("environment.force.fx")] for r in wall]
    assert min(fx) < -1.0


def test_the_toolbox_container_runs_as_one_component(tmp_path):
    shutil.copy(SSP, tmp_path / SSP.name)
    subprocess.run([str(BIN / "fmucontainer"), "-fmu-directory", str(tmp_path),
                    "-container", f"{SSP.name}:1e-4"], check=True, capture_output=True,
                   text=True, cwd=tmp_path)
    container = tmp_path / "robot-contact.fmu"
    assert container.is_file()
    out = cosim("run", container, "--step", "1e-3", "--stop", "1.6", "--record", "all",
                "--output", tmp_path / "container.csv")
    assert out.returncode == 0, out.stderr
    header, rows = read_csv(tmp_path / "container.csv")
    # The container has no outputs: its connected signals are locals, which --record all
    # writes, and which FMPy is told to record too.
    locals_ = [h.removeprefix("robot-contact.") for h in header[1:]]
    assert "environment.force.fx" in locals_ and "controller.tau1" in locals_, header
    result = simulate_fmu(str(container), stop_time=1.6, step_size=1e-3, output_interval=1e-3,
                          fmi_type="CoSimulation", output=locals_, logger=lambda *a: None)
    names = [n for n in result.dtype.names if n != "time"]
    assert sorted(names) == sorted(locals_)
    # FMPy records after each step, from 0; cosim's rows are at the same times.
    checked = 0
    for name in names:
        column = header.index(f"robot-contact.{name}")
        for i in range(1, len(result)):
            t = result["time"][i]
            row = rows[round(t / 1e-3)]
            assert abs(row[0] - t) < 1e-9
            x, y = float(result[name][i]), row[column]
            assert abs(x - y) <= 1e-12 * max(abs(x), 1.0), (name, t, x, y)
            checked += 1
    assert checked == len(names) * 1600
    # The tool reached the wall (fixed-rigid's defaults): the run covers the contact.
    assert max(r[header.index("robot-contact.robot.tip.x")] for r in rows) > 0.499


@pytest.mark.parametrize("step", [1e-3, 1e-4])
def test_two_masses_split_across_two_fmus_follow_the_closed_form(foreign, tmp_path, step):
    out = cosim("run", foreign / "mass_spring.ssp", "--step", step, "--output",
                tmp_path / "masses.csv", env=python_host_env())
    assert out.returncode == 0, out.stderr
    header, rows = read_csv(tmp_path / "masses.csv")
    assert rows[-1][0] == pytest.approx(analytical.MASS_SPRING_STOP)
    x1, x2 = header.index("mass1.x"), header.index("spring.x2")
    worst = max(max(abs(r[x1] - analytical.two_masses(r[0])[0]),
                    abs(r[x2] - analytical.two_masses(r[0])[2])) for r in rows)
    assert worst <= analytical.MASS_SPRING_TOLERANCE["jacobi"][step], worst
    # The error is the step's: it shrinks with it.
    assert worst >= 0.1 * analytical.MASS_SPRING_TOLERANCE["jacobi"][step], worst


def test_an_algebraic_loop_of_foreign_fmus_is_refused_naming_it(foreign, tmp_path):
    out = cosim("run", foreign / "algebraic_loop.ssp", "--loops", "refuse", "--output",
                tmp_path / "loop.csv", env=python_host_env())
    assert out.returncode == 2, out.stderr
    assert "algebraic loop" in out.stderr, out.stderr
    assert "a.y -> b.u" in out.stderr and "b.y -> a.u" in out.stderr, out.stderr


def test_the_algebraic_loop_solved_follows_the_closed_form(foreign, tmp_path):
    out = cosim("run", foreign / "algebraic_loop.ssp", "--loop-tolerance", "1e-14", "--output",
                tmp_path / "loop.csv", env=python_host_env())
    assert out.returncode == 0, out.stderr
    assert "warning: algebraic loop a.y -> b.u, b.y -> a.u solved" in out.stderr, out.stderr
    header, rows = read_csv(tmp_path / "loop.csv")
    ya, yb = header.index("a.y"), header.index("b.y")
    assert len(rows) == 2001
    worst = 0.0
    for r in rows:
        exact_a, exact_b = analytical.loop_solution(r[0])
        worst = max(worst, abs(r[ya] - exact_a), abs(r[yb] - exact_b))
    assert worst <= analytical.LOOP_TOLERANCE, worst
    # The answer moves with b(t): the loop is solved anew at every point.
    assert rows[-1][ya] - rows[0][ya] > 0.9


# A sweep over the two-mass system, which nobody here wrote: its own metrics (which
# output, which statistic, from when), every run under step control. At the fixed step of
# the output interval (10 ms) the three metrics miss the closed form by 6e-3 to 9e-3 in
# all (measured); under step control at 1e-9 by 1.5e-4 at most, so the metrics show that
# the steps were controlled.
MASS_SPRING_SWEEP = """
ssp = "{ssp}"
stop = 1.0
step = 0.01

[step_control]
tolerance = 1e-9

[[metric]]
name = "x2_max"
signal = "spring.x2"
statistic = "max"

[[metric]]
name = "v2_min"
signal = "spring.v2"
statistic = "min"

[[metric]]
name = "x1_std_after"
signal = "mass1.x"
statistic = "std"
after = {{ signal = "spring.x2", above = 0.15 }}

[[factor]]
name = "spring.k"
levels = [{k1!r}, {k2!r}]
"""


def closed_form_metrics(k, step=0.01, stop=1.0):
    """The sweep's three metrics of the exact solution on the output grid."""
    times = [i * step for i in range(round(stop / step) + 1)]
    states = [analytical.two_masses(t, k=k) for t in times]
    x1 = [s[0] for s in states]
    x2 = [s[2] for s in states]
    v2 = [s[3] for s in states]
    first = next(i for i, x in enumerate(x2) if x > 0.15)
    after = x1[first:]
    mean = sum(after) / len(after)
    std = (sum((x - mean) ** 2 for x in after) / (len(after) - 1)) ** 0.5
    return {"x2_max": max(x2), "v2_min": min(v2), "x1_std_after": std}


def test_a_sweep_over_a_foreign_system_keeps_its_own_metrics_under_step_control(foreign, tmp_path):
    ks = [3.0 * math.pi ** 2, 2.0 * math.pi ** 2]
    sweep = tmp_path / "masses.toml"
    sweep.write_text(MASS_SPRING_SWEEP.format(ssp=foreign / "mass_spring.ssp", k1=ks[0], k2=ks[1]))
    table = tmp_path / "masses.csv"
    out = cosim("sweep", sweep, "--out", table, "--jobs", "1", env=python_host_env())
    assert out.returncode == 0, out.stderr
    header, rows = read_csv_fields(table)
    assert header == ["run", "point", "spring.k", "x2_max", "v2_min", "x1_std_after",
                      "status", "diverged_at", "reason", "wall_seconds"], header
    assert [r[header.index("status")] for r in rows] == ["completed", "completed"], rows

    def misses(rows):
        """Per level, the metrics' distances from the closed form."""
        return [[abs(float(row[header.index(name)]) - value)
                 for name, value in closed_form_metrics(k).items()] for row, k in zip(rows, ks)]

    for row, k in zip(rows, ks):
        assert float(row[header.index("spring.k")]) == k
    controlled = misses(rows)
    assert max(max(m) for m in controlled) <= 1.5e-4, controlled
    # The same sweep at the fixed step: the same columns, and metrics off by far more.
    fixed = tmp_path / "fixed.toml"
    fixed.write_text(sweep.read_text().replace("[step_control]\ntolerance = 1e-9\n", ""))
    assert "step_control" not in fixed.read_text()
    out = cosim("sweep", fixed, "--out", tmp_path / "fixed.csv", "--jobs", "1",
                env=python_host_env())
    assert out.returncode == 0, out.stderr
    h, fixed_rows = read_csv_fields(tmp_path / "fixed.csv")
    assert h == header
    held = misses(fixed_rows)
    for c, f in zip(controlled, held):
        assert sum(f) > 3e-3 and sum(f) > 10 * sum(c), (controlled, held)


def read_csv_fields(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    return rows[0], rows[1:]
