"""FMPy as a hand-written master: examples/fmpy_master.py against the project's master.

The example couples the three FMUs with FMPy's ``FMU2Slave`` in the order of docs/model.md
section 6 (robot outputs -> environment -> robot sensor -> controller -> robot inputs, then
every FMU steps). ``cosim run`` settles the same signals in the order the FMUs'
ModelStructure dependencies imply, which is the same order. Both connect the interface
models of docs/model.md §11 and run fixed-spring-damper at a communication step of
1e-3 s, recording every output every millisecond: for 0.5 s (the approach along the
double-S profile, in free space), and for 2 s (the whole run: the tip reaches the wall at
1.352 s, so the contact force, the sensor and the force law are compared too). A third
run leaves the models out on both sides (`--held-inputs`) at 1e-5 s for 1.45 s.

Bound: every value of every column agrees within 1e-9 relative (with an absolute floor of
1e-12 times the column's largest magnitude, for values crossing zero). What we measure is
stricter: the two files hold bit-identical numbers (the largest relative difference is 0),
since both masters make the same FMI calls with the same arguments in the same order.
"""

import csv
import subprocess
import sys
from pathlib import Path

import pytest
from registry import paper_fmus

ROOT = Path(__file__).resolve().parents[2]
DIST = ROOT / "dist"
EXAMPLE = ROOT / "examples" / "fmpy_master.py"
COSIM = ROOT / "target" / "release" / "cosim"
PACKER = "cargo run --release -q -p fmu-packer -- --out dist"

RTOL = 1e-9
ATOL_OF_SCALE = 1e-12
# (stop time, step, with the interface models)
RUNS = [("0.5", "1e-3", True), ("2", "1e-3", True), ("1.45", "1e-5", False)]


def read(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    headers = rows[0]
    values = [[float(x) for x in row] for row in rows[1:] if row]
    return headers, values


@pytest.fixture(scope="module", params=RUNS, ids=lambda r: f"{r[0]}s-{r[1]}-{'models' if r[2] else 'held'}")
def runs(request, tmp_path_factory):
    stop, step, models = request.param
    held = [] if models else ["--held-inputs"]
    for model_id in paper_fmus():
        if not (DIST / f"{model_id}.fmu").is_file():
            pytest.fail(f"dist/{model_id}.fmu is missing: package the FMUs with `{PACKER}`")
    # Up to date with the sources (a no-op after `cargo test --release`).
    subprocess.run(["cargo", "build", "--release", "--locked", "-q", "-p", "cosim"],
                   cwd=ROOT, check=True)
    out = tmp_path_factory.mktemp("fmpy_master")
    fmpy_csv = out / "fmpy.csv"
    cosim_csv = out / "cosim.csv"
    # cosim first: it repackages dist/ when the FMUs are older than their sources, and
    # FMPy must then load the same build.
    subprocess.run([str(COSIM), "run", "--fmu-dir", str(DIST),
                    "--scenario", "fixed-spring-damper", "--stop", stop, "--step", step,
                    "--out", str(cosim_csv), "--quiet"] + held, cwd=ROOT, check=True)
    subprocess.run([sys.executable, str(EXAMPLE), "--fmu-dir", str(DIST),
                    "--scenario", "fixed-spring-damper", "--stop", stop, "--step", step,
                    "--out", str(fmpy_csv)] + held, cwd=out, check=True)
    return stop, read(fmpy_csv), read(cosim_csv)


def test_same_columns_and_times(runs):
    stop, (h1, a), (h2, b) = runs
    assert h1 == h2, "the same outputs of the same FMUs, in the same order"
    assert h1[0] == "time"
    rows = round(float(stop) / 1e-3) + 1
    assert len(a) == len(b) == rows, f"a row every millisecond from 0 to {stop} s"
    assert [r[0] for r in a] == [r[0] for r in b]


def test_fmpy_master_agrees_with_cosim(runs):
    stop, (headers, a), (_, b) = runs
    worst = (0.0, None)
    for j, name in enumerate(headers):
        scale = max(max(abs(r[j]) for r in a), max(abs(r[j]) for r in b))
        for i, (x, y) in enumerate(zip((r[j] for r in a), (r[j] for r in b))):
            diff = abs(x - y)
            bound = RTOL * max(abs(x), abs(y)) + ATOL_OF_SCALE * scale
            assert diff <= bound, (
                f"{name} at t = {a[i][0]}: FMPy master {x!r}, cosim {y!r} "
                f"(difference {diff:.3e} > bound {bound:.3e})")
            if diff > 0:
                relative = diff / max(abs(x), abs(y))
                if relative > worst[0]:
                    worst = (relative, f"{name} at t = {a[i][0]}")
    print(f"{stop} s: largest relative difference {worst[0]:.3e} "
          f"({worst[1] or 'bit-identical'})")


def test_the_runs_cover_the_motion_and_the_contact(runs):
    """The tip travels towards the wall; the longer run reaches it and presses on it."""
    stop, (headers, a), _ = runs
    tip = headers.index("robot.tip.x")
    assert a[-1][tip] - a[0][tip] > 0.01, "the tip moves by more than 1 cm"
    if float(stop) > 1.4:
        contact = headers.index("environment.inContact")
        force = headers.index("environment.force.fx")
        sensor = headers.index("robot.sensor.fx")
        assert any(r[contact] == 1.0 for r in a), "the tip reaches the wall"
        assert min(r[force] for r in a) < -1.0, "a contact force of more than 1 N"
        assert max(abs(r[sensor]) for r in a) > 1.0, "the sensor measures it"
