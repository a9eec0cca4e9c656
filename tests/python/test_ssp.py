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
  torque <- sensor); MODEL.md section 6 settles those within the communication point
  instead. During the first step every input is 0.0 (the controller sees q = 0, the
  environment a tip at the origin).
- The row stamped `time` holds the outputs after the step from `time` to `time + h`.
- There is no output interval: one row per step. The test keeps every 100th row
  (1e-3 s at h = 1e-5 s).
- Parameter connectors are result columns too, but FMPy never reads them: they stay 0.0.
"""

import os
import time
import zipfile
from pathlib import Path

import numpy as np
import pytest

from fmpy.ssp.ssd import read_ssd
from fmpy.ssp.simulation import simulate_ssp

ROOT = Path(__file__).resolve().parents[2]
SSP = ROOT / "dist" / "robot-contact.ssp"
STEP = 1e-5
STOP = 0.5
OUTPUT_INTERVAL = 1e-3
WALL_X = 0.5
TIP_X0 = 0.3649
TIP_Y0 = 0.3418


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
    for fmu in ("robot", "controller", "environment"):
        assert f"resources/{fmu}.fmu" in names


def test_fmpy_reads_the_system(ssp):
    ssd = read_ssd(ssp)  # validates against the SSP 1.0 schema
    components = {c.name: c for c in ssd.system.elements}
    assert sorted(components) == ["controller", "environment", "robot"]
    for name, component in components.items():
        assert component.source == f"resources/{name}.fmu"
        assert component.type == "application/x-fmu-sharedlibrary"
    assert len(ssd.system.connections) == 14
    parameter_set = bound_parameter_set(ssd)
    values = {p.name: p.value for p in parameter_set.parameters}
    assert values["robot.tool.kind"] == "2"
    assert float(values["robot.tool.k"]) == 1e3
    assert float(values["robot.tool.d"]) == 75.0
    assert values["environment.disturbance.enabled"] is False


def test_simulate_ssp_runs_fixed_spring_damper(ssp):
    ssd = read_ssd(ssp)
    parameter_set = bound_parameter_set(ssd)

    started = time.perf_counter()
    result = simulate_ssp(ssp, stop_time=STOP, step_size=STEP, parameter_set=parameter_set)
    elapsed = time.perf_counter() - started
    print(f"simulate_ssp: {len(result)} steps of {STEP} s in {elapsed:.1f} s")

    assert len(result) in (round(STOP / STEP), round(STOP / STEP) + 1)
    every = round(OUTPUT_INTERVAL / STEP)
    sampled = result[::every]
    # Row k holds the outputs at time[k] + STEP (see the module docstring).
    t = sampled["time"] + STEP
    assert t[-1] == pytest.approx(STOP, abs=2 * OUTPUT_INTERVAL)

    tip_x = sampled["robot.tip.x"]
    tip_y = sampled["robot.tip.y"]
    for name in result.dtype.names:
        if result.dtype[name].kind == "f":
            assert np.all(np.isfinite(result[name])), name

    # Starts at the initial pose of MODEL.md section 2.4 ...
    assert tip_x[0] == pytest.approx(TIP_X0, abs=1e-4)
    assert tip_y[0] == pytest.approx(TIP_Y0, abs=1e-4)
    # ... and approaches the wall at x = 0.5 without passing it (no contact within 0.5 s:
    # the free-space approach is bounded by the force-rate term, MODEL.md section 9.4).
    assert np.all(np.diff(tip_x) > -1e-6), "the tip moves away from the wall"
    assert tip_x[-1] > TIP_X0 + 0.03
    assert np.max(result["robot.tip.x"]) < WALL_X + 1e-3
    # The tangential reference starts at traj.y0 = 0: the tip is pulled down toward it.
    assert abs(tip_y[-1]) < abs(tip_y[0])

    # The controller's torques are finite and bounded.
    for name in ("controller.tau1", "controller.tau2"):
        tau = result[name]
        assert np.all(np.isfinite(tau)), name
        assert np.max(np.abs(tau)) < 1e3, name
    assert result["controller.tau1"][-1] == pytest.approx(result["robot.tau1"][-1])

    # The bound parameters reached the FMUs: tool.kind = 2 (the FMU's default is 0, rigid)
    # gives the passive joint a deflection; a rigid tool keeps passive.s at 0.
    assert np.max(np.abs(result["robot.passive.s"])) > 1e-6
    assert not np.any(result["environment.inContact"])


if __name__ == "__main__":
    raise SystemExit(pytest.main([os.path.abspath(__file__), "-v", "-s"]))
