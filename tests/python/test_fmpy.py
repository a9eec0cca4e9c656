"""The packaged FMUs checked with FMPy, an importer independent of this project.

- ``fmpy.validation.validate_fmu`` finds no problem in any FMU of dist/;
- each FMU simulates with its defaults;
- the environment FMU alone, driven by an input table of a tip moving into the wall and
  out, gives at every sample the outputs of docs/model.md §3 (computed here from the
  formulas), for each wall model, with the disturbance and friction;
- a bad parameter makes the simulation fail with a message naming it.

The FMUs are found relative to the repository root (``dist/<id>.fmu``); build them with
``cargo run --release -q -p fmu-packer -- --out dist``.
"""

import math
from pathlib import Path

import numpy as np
import pytest

import fmpy
import fmpy.validation
from fmpy.fmi1 import FMICallException

from registry import paper_fmus

ROOT = Path(__file__).resolve().parents[2]
DIST = ROOT / "dist"
PACKER = "cargo run --release -q -p fmu-packer -- --out dist"

# Every FMU in dist/, as the packer lists them from the registry.
FMUS = paper_fmus()


def fmu_path(model_id):
    path = DIST / f"{model_id}.fmu"
    if not path.is_file():
        pytest.fail(f"{path} is missing: package the FMUs first with `{PACKER}` in {ROOT}")
    return str(path)


def test_every_packaged_fmu_is_checked():
    packaged = sorted(p.stem for p in DIST.glob("*.fmu"))
    assert packaged == sorted(FMUS), "dist/ holds FMUs that dist/fmus.json does not list"


@pytest.mark.parametrize("model_id", FMUS)
def test_validate_reports_no_problem(model_id):
    problems = fmpy.validation.validate_fmu(fmu_path(model_id))
    assert problems == [], f"{model_id}: {problems}"


@pytest.mark.parametrize("model_id", FMUS)
def test_model_description_is_co_simulation(model_id):
    md = fmpy.read_model_description(fmu_path(model_id))
    assert md.fmiVersion == "2.0"
    assert md.coSimulation is not None and md.modelExchange is None
    assert md.coSimulation.modelIdentifier == model_id
    assert md.coSimulation.canGetAndSetFMUstate
    assert md.coSimulation.canSerializeFMUstate


@pytest.mark.parametrize("model_id", FMUS)
def test_simulates_with_defaults(model_id):
    messages = []
    result = fmpy.simulate_fmu(
        fmu_path(model_id),
        stop_time=0.02,
        output_interval=1e-3,
        logger=collector(messages),
    )
    assert len(result) == 21
    assert np.allclose(result["time"], np.arange(21) * 1e-3, rtol=0, atol=1e-15)
    for name in result.dtype.names:
        assert np.all(np.isfinite(result[name].astype(float))), f"{model_id}: {name}"
    errors = [m for m in messages if m[0] >= 3]
    assert errors == [], errors


def collector(messages):
    """An FMPy logger callback that keeps (status, category, message)."""

    def logger(component_environment, instance_name, status, category, message):
        messages.append((status, category.decode(), message.decode()))

    return logger


# docs/model.md §3 defaults.
DEFAULTS = {
    "wall.model": 2,
    "wall.x": 0.5,
    "wall.k": 1e6,
    "wall.d": 1e2,
    "wall.n": 1.5,
    "wall.lambda": 0.0,
    "disturbance.enabled": False,
    "disturbance.A": 10.0,
    "disturbance.B": 50.0,
    "disturbance.T": 22.0,
    "disturbance.phi": 0.0,
    "disturbance.gating": 0,
    "friction.mu": 0.0,
    "friction.vEps": 1e-3,
}


def expected(p, t, x, y, vx, vy):
    """docs/model.md §3, term by term."""
    delta = x - p["wall.x"]
    rate = vx
    in_contact = delta > 0
    if in_contact:
        model = p["wall.model"]
        k, d, n, lam = p["wall.k"], p["wall.d"], p["wall.n"], p["wall.lambda"]
        wall = {
            0: 0.0,
            1: k * delta,
            2: k * delta + d * rate,
            3: k * delta**n + lam * delta**n * rate,
        }[model]
    else:
        wall = 0.0
    fn = max(wall, 0.0)
    if p["disturbance.enabled"] and (in_contact or p["disturbance.gating"] == 1):
        dist = (
            p["disturbance.A"]
            * math.sin(2 * math.pi * t / p["disturbance.T"] + p["disturbance.phi"])
            + p["disturbance.B"]
        )
    else:
        dist = 0.0
    ft = -p["friction.mu"] * (fn + dist) * math.tanh(vy / p["friction.vEps"])
    fx = -(fn + dist)
    return {
        "force.fx": fx,
        "force.fy": ft,
        "force.normal": fn + dist,
        "penetration": delta,
        "inContact": in_contact,
        "power": fx * vx + ft * vy,
    }


H = 1e-3
N = 200


def tip_table(wall_x):
    """A tip from 5 mm outside the wall to 7 mm inside and back, sliding along it, sampled
    exactly at the communication points k * H (so FMPy applies the samples themselves)."""
    t = np.arange(N + 1) * H
    w = math.pi / (N * H)
    rows = np.zeros(
        N + 1,
        dtype=[("time", np.float64), ("tip.x", np.float64), ("tip.y", np.float64),
               ("tip.vx", np.float64), ("tip.vy", np.float64)],
    )
    rows["time"] = t
    rows["tip.x"] = wall_x - 0.005 + 0.012 * np.sin(w * t)
    rows["tip.y"] = 0.3 + 0.05 * t
    rows["tip.vx"] = 0.012 * w * np.cos(w * t)
    rows["tip.vy"] = 0.003 * np.sin(2 * w * t)
    # A few samples exactly at the surface and leaving fast (the wall would pull).
    rows["tip.x"][50] = wall_x
    rows["tip.x"][120] = wall_x + 1e-3
    rows["tip.vx"][120] = -30.0
    return rows


CASES = {
    "none": {"wall.model": 0},
    "elastic": {"wall.model": 1, "wall.k": 2e5},
    "kelvin-voigt": {},
    "hunt-crossley": {"wall.model": 3, "wall.lambda": 1e3},
    "disturbance in contact": {"disturbance.enabled": True, "disturbance.T": 0.07,
                               "disturbance.phi": 0.3},
    "disturbance always": {"disturbance.enabled": True, "disturbance.gating": 1,
                           "disturbance.T": 0.07},
    "friction": {"friction.mu": 0.3},
    "friction and disturbance": {"friction.mu": 0.5, "disturbance.enabled": True,
                                 "disturbance.T": 0.05, "wall.model": 1},
    "wall elsewhere": {"wall.x": 0.43, "wall.model": 3, "wall.n": 2.2, "wall.k": 5e7},
}


def close(actual, wanted):
    return abs(actual - wanted) <= 1e-12 * max(1.0, abs(wanted))


@pytest.mark.parametrize("case", sorted(CASES))
def test_environment_follows_model_section_3(case):
    params = dict(DEFAULTS, **CASES[case])
    start_values = {k: v for k, v in CASES[case].items()}
    table = tip_table(params["wall.x"])
    messages = []
    result = fmpy.simulate_fmu(
        fmu_path("environment"),
        start_time=0.0,
        stop_time=N * H,
        output_interval=H,
        input=table,
        start_values=start_values,
        logger=collector(messages),
    )
    assert len(result) == N + 1, case
    contact = 0
    for k, row in enumerate(result):
        t = row["time"]
        assert t == table["time"][k]
        # FMPy sets the inputs at each communication point and then steps: the outputs
        # recorded at t_k are those at t_k of the inputs applied at t_(k-1) (at t_0, of
        # the inputs applied in initialization mode).
        applied = table[max(k - 1, 0)]
        want = expected(params, t, applied["tip.x"], applied["tip.y"], applied["tip.vx"],
                        applied["tip.vy"])
        for name, value in want.items():
            got = row[name]
            if name == "inContact":
                assert bool(got) == value, f"{case}: {name} at sample {k}"
            else:
                assert close(float(got), value), (
                    f"{case}: {name} at sample {k} (t = {t}): FMU {got}, docs/model.md {value}"
                )
        contact += bool(want["inContact"])
    assert contact > 50, f"{case}: the table goes into the wall"
    assert [m for m in messages if m[0] >= 2] == []


def test_bad_parameter_is_named():
    messages = []
    with pytest.raises(FMICallException) as raised:
        fmpy.simulate_fmu(
            fmu_path("environment"),
            stop_time=0.01,
            output_interval=1e-3,
            start_values={"wall.model": 7},
            logger=collector(messages),
        )
    assert "fmi2ExitInitializationMode" in str(raised.value)
    errors = [m for (status, _, m) in messages if status == 3]
    assert any("`wall.model` = 7" in m and "fmi2ExitInitializationMode" in m for m in errors), (
        messages
    )
