"""Each FMU simulated alone by FMPy with an input table gives the outputs that the
physics crate gives for the same inputs (study/cosim/examples/model_reference.rs computes
those without FMI, sampling as FMPy does)."""

import pathlib
import subprocess

import numpy as np
import pytest
from fmpy import simulate_fmu

ROOT = pathlib.Path(__file__).resolve().parents[2]
DIST = ROOT / "dist"


def reference(model, table, tmp_path, settings):
    inp = tmp_path / "input.csv"
    out = tmp_path / "expected.csv"
    names = [n for n in table.dtype.names if n != "time"]
    with open(inp, "w") as f:
        f.write(",".join(f'"{n}"' for n in ["time"] + names) + "\n")
        for row in table:
            f.write(",".join(repr(float(row[n])) for n in ["time"] + names) + "\n")
    subprocess.run(
        ["cargo", "run", "--release", "--locked", "-q", "-p", "cosim", "--example", "model_reference", "--",
         model, str(inp), str(out)] + [f"{k}={v}" for k, v in settings.items()],
        cwd=ROOT, check=True)
    return np.genfromtxt(out, delimiter=",", names=True, deletechars="")


def compare(result, expected, names, rtol=1e-9, atol=1e-9):
    assert len(result) == len(expected), (len(result), len(expected))
    np.testing.assert_allclose(result["time"], expected["time"], rtol=0, atol=1e-12)
    for n in names:
        scale = max(1.0, float(np.max(np.abs(expected[n]))))
        np.testing.assert_allclose(result[n], expected[n], rtol=rtol, atol=atol * scale, err_msg=n)


def table(columns, step, stop):
    t = np.round(np.arange(0.0, stop + step / 2, step), 12)
    dtype = [("time", np.float64)] + [(name, np.float64) for name in columns]
    rows = np.zeros(len(t), dtype=dtype)
    rows["time"] = t
    for name, f in columns.items():
        rows[name] = f(t)
    return rows


@pytest.mark.parametrize("kind", [0, 1, 2])
def test_robot_alone_matches_the_physics(tmp_path, kind):
    step, stop = 1e-4, 0.2
    inputs = table({
        "tau1": lambda t: 4.0 + 2.0 * np.sin(20 * t),
        "tau2": lambda t: 0.2 * np.cos(30 * t),
        "contact.fx": lambda t: np.where(t > 0.1, -8.0, 0.0),
        "contact.fy": lambda t: np.where(t > 0.15, 1.0, 0.0),
    }, step, stop)
    settings = {"tool.kind": kind, "tool.k": 1e3, "tool.d": 75.0}
    result = simulate_fmu(str(DIST / "robot.fmu"), stop_time=stop, output_interval=step,
                          start_values=settings, input=inputs,
                          output=["q1", "q2", "qd1", "qd2", "tip.x", "tip.y", "tip.vx", "tip.vy",
                                  "sensor.fx", "sensor.fy", "passive.s", "passive.sd"])
    expected = reference("robot", inputs, tmp_path, settings)
    compare(result, expected, ["q1", "q2", "qd1", "qd2", "tip.x", "tip.y", "tip.vx", "tip.vy",
                               "sensor.fx", "sensor.fy", "passive.s", "passive.sd"])
    if kind > 0:
        assert np.max(np.abs(result["passive.s"])) > 1e-4, "the passive element moved"


def test_controller_alone_matches_the_physics(tmp_path):
    step, stop = 1e-4, 0.2
    inputs = table({
        "q1": lambda t: 0.109190 + 0.3 * t,
        "q2": lambda t: 1.570883 - 0.2 * t,
        "qd1": lambda t: 0.3 + 0 * t,
        "qd2": lambda t: -0.2 + 0 * t,
        "force.fx": lambda t: np.where(t > 0.1, 9.0 + 2.0 * np.sin(50 * t), 0.0),
        "force.fy": lambda t: 0.0 * t,
    }, step, stop)
    settings = {"forceRate.source": 1}
    names = ["tau1", "tau2", "ref.y", "ref.vy", "error.x", "error.y", "error.fx",
             "command.ax", "command.ay", "taskForce.fx", "taskForce.fy"]
    result = simulate_fmu(str(DIST / "controller.fmu"), stop_time=stop, output_interval=step,
                          start_values=settings, input=inputs, output=names)
    expected = reference("controller", inputs, tmp_path, settings)
    compare(result, expected, names)
