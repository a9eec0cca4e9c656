"""The generated SSP (dist/robot-contact.ssp) read and run by FMPy's SSP support.

Build it first with `cargo run --release -q -p fmu-packer -- --out dist`.

What `fmpy.ssp.simulation.simulate_ssp` (FMPy 0.3.32) does, and how this test copes:

- It never applies the SSD's ParameterBindings: `read_ssd` parses them (and validates the
  bound .ssv against the SSP 1.0 schema), but `simulate_ssp` only applies a parameter set
  passed as its `parameter_set` argument. So the test passes the set the SSD binds
  (`system.parameterBindings[0].parameterValues[0]`) explicitly. Names are matched as
  `<component>.<variable>`, which is how the .ssv names them (SSP 1.0 hierarchical names
  for a binding on the system).
- Its `set_value` sets a Boolean as `value != 0.0`; values read from an .ssv are strings,
  so "false" would become True. The test converts Boolean values to Python bools first.
- Parameters are set after instantiate/setupExperiment and before
  enterInitializationMode, as SSP requires.
- Stepping: every connector starts at 0.0, and no outputs are read before the first step.
  Each step sets every FMU's inputs from the connector values, calls doStep on each FMU
  (robot, environment, controller, in SSD order), reads its outputs, and only then copies
  outputs to inputs along the connections. That is a Jacobi scheme with a one-step delay
  on every connection, direct feedthrough included (force <- tip, sensor <- force,
  torque <- sensor); docs/model.md §6 settles those within the communication point
  instead. During the first step every input is 0.0 (the controller sees q = 0, the
  environment a tip at the origin).
- The row stamped `time` holds the outputs after the step from `time` to `time + h`.
- There is no output interval: one row per step, here 1e-3 s (the SSD's default step),
  which is the statistics' grid.
- Parameter connectors are result columns too, but FMPy never reads them: they stay 0.0.

The runs at 1e-3 s are judged against the converged answer by docs/model.md §8's rule
(converged.py, `cosim converged`), the interface models connected by the SSP.
"""

import csv
import os
import sys
import time
import zipfile
from pathlib import Path

import pytest

from fmpy.ssp.ssd import read_ssd, read_ssv
from fmpy.ssp.simulation import simulate_ssp

import converged
from registry import paper_fmus

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "examples"))
from fmpy_ssp_settled import settled_start  # noqa: E402  (the example is code under test)

ROOT = Path(__file__).resolve().parents[2]
SSP = ROOT / "dist" / "robot-contact.ssp"
STEP_1MS = 1e-3
STOP_1MS = 2.0


@pytest.fixture(scope="module")
def ssp():
    if not SSP.exists():
        pytest.fail(
            f"{SSP} is missing: build it with `cargo run --release -q -p fmu-packer -- --out dist`"
        )
    return str(SSP)


def bound_parameter_set(ssd):
    """The parameter set the SSD's system binds, with Booleans as Python bools."""
    bindings = ssd.system.parameterBindings
    assert len(bindings) == 1
    assert bindings[0].source == "resources/fixed-spring-damper.ssv"
    (parameter_set,) = bindings[0].parameterValues
    for parameter in parameter_set.parameters:
        if parameter.type == "Boolean":
            assert parameter.value in ("true", "false", "1", "0"), parameter
            parameter.value = parameter.value in ("true", "1")
    return parameter_set


def test_ssd_and_ssv_validate_against_the_ssp_1_0_schema(ssp):
    # The normative SSP 1.0 XML schemas, as shipped with FMPy.
    from lxml import etree
    import fmpy.ssp

    schema_dir = Path(fmpy.ssp.__file__).parent / "schema"
    ssd_schema = etree.XMLSchema(file=str(schema_dir / "SystemStructureDescription.xsd"))
    ssv_schema = etree.XMLSchema(file=str(schema_dir / "SystemStructureParameterValues.xsd"))
    with zipfile.ZipFile(ssp) as archive:
        names = archive.namelist()
        ssd = etree.fromstring(archive.read("SystemStructure.ssd"))
        assert ssd_schema.validate(ssd), ssd_schema.error_log
        assert ssd.get("version") == "1.0"
        ssvs = [n for n in names if n.endswith(".ssv")]
        assert len(ssvs) == 9
        for name in ssvs:
            ssv = etree.fromstring(archive.read(name))
            assert ssv_schema.validate(ssv), (name, ssv_schema.error_log)
            assert ssv.get("version") == "1.0"
            assert f"resources/{ssv.get('name')}.ssv" == name
    for fmu in paper_fmus():
        assert f"resources/{fmu}.fmu" in names


def test_fmpy_reads_the_system(ssp):
    ssd = read_ssd(ssp)  # validates against the SSP 1.0 schema
    components = {c.name: c for c in ssd.system.elements}
    assert sorted(components) == ["controller", "environment", "robot"]
    for name, component in components.items():
        assert component.source == f"resources/{name}.fmu"
        assert component.type == "application/x-fmu-sharedlibrary"
    # docs/model.md §6: 14 signals and 27 interface-model connections (section 11).
    assert len(ssd.system.connections) == 41
    parameter_set = bound_parameter_set(ssd)
    values = {p.name: p.value for p in parameter_set.parameters}
    assert values["robot.tool.kind"] == "2"
    assert float(values["robot.tool.k"]) == 1e3
    assert float(values["robot.tool.d"]) == 75.0
    assert values["environment.disturbance.enabled"] is False


def scenario_set(ssp, scenario):
    """resources/<scenario>.ssv with Booleans as Python bools (see the docstring)."""
    parameter_set = read_ssv(ssp, resource=f"resources/{scenario}.ssv")
    for parameter in parameter_set.parameters:
        if parameter.type == "Boolean":
            parameter.value = parameter.value in ("true", "1")
    return parameter_set


def run_at_1_ms(ssp, scenario, tmp_path, settled):
    """simulate_ssp of `scenario` at 1e-3 s, written as a master's CSV for the rule."""
    started = time.perf_counter()
    if settled:
        with settled_start(SSP):
            result = simulate_ssp(ssp, stop_time=STOP_1MS, step_size=STEP_1MS,
                                  parameter_set=scenario_set(ssp, scenario))
    else:
        result = simulate_ssp(ssp, stop_time=STOP_1MS, step_size=STEP_1MS,
                              parameter_set=scenario_set(ssp, scenario))
    elapsed = time.perf_counter() - started
    # One row per step, stamped with the step's start; the last step may end past the
    # stop time (simulate_ssp steps while time < stop): keep the rows up to it.
    times = result["time"] + STEP_1MS
    keep = times <= STOP_1MS + 1e-9
    path = tmp_path / f"{scenario}-{'settled' if settled else 'as-shipped'}.csv"
    converged.write_csv(path, times[keep], lambda name: result[name][keep])
    return converged.judge(scenario, path), elapsed


FIXED = ["fixed-rigid", "fixed-spring", "fixed-spring-damper"]


@pytest.mark.parametrize("scenario", FIXED)
def test_simulate_ssp_at_1_ms_with_a_settled_start_gets_the_converged_answer(
        ssp, scenario, tmp_path):
    """With the start-up settled, simulate_ssp is a Jacobi master like libcosim's fixed
    step, and agrees with the reference on every statistic but the ones a Jacobi master
    records one step late or moves at the impact (converged.JACOBI_DIFFERENCES)."""
    stats, elapsed = run_at_1_ms(ssp, scenario, tmp_path, settled=True)
    differing = converged.names(converged.differing(stats))
    print(f"{scenario}: {72 - len(differing)} of 72 agree in {elapsed:.2f} s; "
          + "; ".join(str(s) for s in converged.differing(stats)))
    assert differing == converged.JACOBI_DIFFERENCES[scenario], (
        "\n".join(str(s) for s in converged.differing(stats)))


@pytest.mark.parametrize("scenario", FIXED)
def test_simulate_ssp_at_1_ms_as_shipped_is_moved_by_its_start_up(ssp, scenario, tmp_path):
    """simulate_ssp as shipped holds every connector at 0.0 over the first step: the
    controller computes its torque model for q = 0, a stretched arm, and the robot
    applies it over the second step at its real pose (the tip leaves at up to 21 m/s).
    That start-up, not the step, is what moves the statistics the settled run has right
    (measured: 46 / 41 / 47 of them for rigid / spring / spring-damper; the first onset
    comes 176 / 205 / 198 ms late); the run still reaches the wall and presses on it."""
    stats, elapsed = run_at_1_ms(ssp, scenario, tmp_path, settled=False)
    settled, _ = run_at_1_ms(ssp, scenario, tmp_path, settled=True)
    moved = converged.names(converged.differing(stats)) - converged.names(
        converged.differing(settled))
    print(f"{scenario}: {72 - len(converged.differing(stats))} of 72 agree in "
          f"{elapsed:.2f} s; the start-up moves {len(moved)} more: {sorted(moved)}")
    assert moved, "the start-up moves nothing: the test's premise has changed"
    path = tmp_path / f"{scenario}-as-shipped.csv"
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    header = rows[0]
    fx = [float(r[header.index("robot.sensor.fx")]) for r in rows[1:]]
    onset = float(rows[-1][header.index("robot.event.firstOnset")])
    print(f"{scenario}: first onset at {onset:.6f} s, fx at the end {fx[-1]:.4f} N")
    assert float(rows[-1][header.index("robot.event.onsets")]) >= 1
    assert 1.352 < onset < STOP_1MS
    assert 5.0 < fx[-1] < 15.0


if __name__ == "__main__":
    raise SystemExit(pytest.main([os.path.abspath(__file__), "-v", "-s"]))
