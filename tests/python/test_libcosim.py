"""libcosim (Open Simulation Platform, package libcosimpy) runs dist/robot-contact.ssp.

A second, independent co-simulation master, in C++, loads the SSP archive (its SSD, the
three FMUs through the FMI Library, the connections of the signals and of the interface
models) and steps the FMUs from its own
worker threads. examples/libcosim_ssp.py applies the scenario's parameter set (libcosim
applies only component-level bindings; the SSD binds the scenario on the system) and
records every output every millisecond.

Both masters run fixed-spring-damper at a communication step of 1e-5 s for 1.6 s: the
approach along the double-S profile, the impact on the wall (the first sample in contact
is 1.352 s in both) and 0.2 s of steady contact. At its default step of 1e-6 s the run
would take 2.5 min in libcosim (about 0.1 ms per step against 0.4 µs in `cosim`).

libcosim's fixed-step algorithm steps every FMU and then copies outputs to inputs, so the
bounds of peer_bounds.py apply (the robot's sensor, one more link down the chain than the
wall force, still reads 0 N at 1.352 s in libcosim):

- outside the impact window (1.345 s to 1.40 s), every output agrees within 5e-3 of
  the column's range over the run (measured: 2.5e-3, robot.passive.sd at 1 ms), and
  within 1e-3 of it after the first 50 ms (measured: 1.2e-4, robot.energy.kinetic);
- inside it, the robot locates the first contact onset at the same instant in both, to
  within the 10 us docs/model.md §8 allows between two masters.
"""

import csv
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
DIST = ROOT / "dist"
SSP = DIST / "robot-contact.ssp"
COSIM = ROOT / "target" / "release" / "cosim"
PACKER = "cargo run --release -q -p fmu-packer -- --out dist"
sys.path.insert(0, str(ROOT / "examples"))

from libcosim_ssp import Run  # noqa: E402  (the example is the code under test)

from peer_bounds import IMPACT, OUTPUT_INTERVAL, STEP, STOP, disagreements  # noqa: E402
import converged  # noqa: E402

SCENARIO = "fixed-spring-damper"
ONSET_BETWEEN_MASTERS = 10e-6


def read(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    return rows[0], [[float(x) for x in row] for row in rows[1:] if row]


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    if not SSP.is_file():
        pytest.fail(f"{SSP} is missing: package the FMUs with `{PACKER}`")
    subprocess.run(["cargo", "build", "--release", "--locked", "-q", "-p", "cosim"],
                   cwd=ROOT, check=True)
    out = tmp_path_factory.mktemp("libcosim")
    cosim_csv = out / "cosim.csv"
    # cosim first: it repackages dist/ when the FMUs are older than their sources.
    subprocess.run([str(COSIM), "run", "--fmu-dir", str(DIST), "--scenario", SCENARIO,
                    "--stop", str(STOP), "--step", str(STEP), "--out", str(cosim_csv),
                    "--quiet"], cwd=ROOT, check=True)
    run = Run(SSP, SCENARIO, STEP)
    headers, rows = run.record(STOP, OUTPUT_INTERVAL)
    tool_kind = run.integer("robot", "tool.kind")
    return tool_kind, (headers, rows), read(cosim_csv)


def column(headers, rows, name):
    j = headers.index(name)
    return [r[j] for r in rows]


def test_libcosim_applies_the_scenario(runs):
    tool_kind, (headers, rows), _ = runs
    # The FMU's default is 0 (rigid): the parameter set reached the robot ...
    assert tool_kind == 2
    # ... and the spring-damper deflects once in contact (a rigid tool keeps s at 0).
    assert max(abs(s) for s in column(headers, rows, "robot.passive.s")) > 1e-4


def test_libcosim_records_the_outputs_cosim_records(runs):
    _, (lib_headers, lib_rows), (cosim_headers, cosim_rows) = runs
    assert lib_headers[0] == "time"
    # Every output, as cosim records them.
    assert set(lib_headers) == set(cosim_headers)
    assert len(lib_rows) == round(STOP / OUTPUT_INTERVAL)
    assert len(cosim_rows) == len(lib_rows) + 1, "cosim also writes the row at t = 0"
    for lib, ours in zip(lib_rows, cosim_rows[1:]):
        assert lib[0] == pytest.approx(ours[0], abs=1e-9)
    for row in lib_rows:
        assert all(x == x and abs(x) != float("inf") for x in row)


def test_libcosim_agrees_with_cosim_outside_the_impact(runs):
    _, (lib_headers, lib_rows), (cosim_headers, cosim_rows) = runs

    def value_of(name, k):
        # libcosim's rows start one output interval in: its row k - 1 is cosim's row k.
        return lib_rows[k - 1][lib_headers.index(name)]

    failures = disagreements(lib_headers[1:], cosim_headers, cosim_rows, value_of)
    assert not failures, "\n".join(failures)


def test_both_runs_locate_the_same_first_onset(runs):
    """The robot locates the onset inside its steps in both masters: the instants agree
    within the 10 us docs/model.md §8 asks of two masters (measured: a few ns)."""
    _, (lib_headers, lib_rows), (cosim_headers, cosim_rows) = runs
    ours = column(cosim_headers, cosim_rows, "robot.event.firstOnset")[-1]
    lib = column(lib_headers, lib_rows, "robot.event.firstOnset")[-1]
    print(f"first onset: cosim {ours!r} s, libcosim {lib!r} s")
    assert IMPACT[0] < ours < IMPACT[1]
    assert abs(lib - ours) <= ONSET_BETWEEN_MASTERS


@pytest.mark.parametrize("scenario", ["fixed-rigid", "fixed-spring", "fixed-spring-damper"])
def test_libcosim_at_1_ms_gets_the_converged_answer(scenario, tmp_path):
    """libcosim's fixed-step master at the SSD's default step of 1e-3 s, the interface
    models connected by the SSP: every statistic of Tables V-VIII agrees with the
    reference by docs/model.md §8's rule, but those a Jacobi master records one step
    late or moves at the impact (converged.JACOBI_DIFFERENCES, measured: 7 / 13 / 6 of
    72; every one of them the task-space force, from the controller's outputs, or an
    extreme of the impact)."""
    if not SSP.is_file():
        pytest.fail(f"{SSP} is missing: package the FMUs with `{PACKER}`")
    converged.build_cosim()
    run = Run(SSP, scenario, 1e-3)
    headers, rows = run.record(2.0, 1e-3)
    path = tmp_path / f"{scenario}.csv"
    converged.write_csv(path, [r[0] for r in rows],
                        lambda name: [r[headers.index(name)] for r in rows])
    stats = converged.judge(scenario, path)
    differing = converged.differing(stats)
    print(f"{scenario}: {72 - len(differing)} of 72 agree; "
          + "; ".join(str(s) for s in differing))
    assert converged.names(differing) == converged.JACOBI_DIFFERENCES[scenario], (
        "\n".join(str(s) for s in differing))
    for s in differing:
        assert s.row.endswith(converged.CONTROLLER_ROWS) or s.stat in ("max", "min"), s


def test_the_example_names_a_bad_scenario_and_a_bad_step():
    if not SSP.is_file():
        pytest.fail(f"{SSP} is missing: package the FMUs with `{PACKER}`")
    with pytest.raises(ValueError, match=r"scenario 'fixed-rigd': .* has no resources/fixed-rigd.ssv "
                                         r"\(its parameter sets: fixed-rigid, "):
        Run(SSP, "fixed-rigd", STEP)
    with pytest.raises(ValueError, match=r"step 1e-10 s is not a whole number of nanoseconds"):
        Run(SSP, SCENARIO, 1e-10)
