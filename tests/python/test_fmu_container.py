"""The FMU Manipulation Toolbox (Renault, package fmu-manipulation-toolbox) checks the three
FMUs and packs the SSP into one container FMU, which FMPy then runs.

- `fmutool -input X.fmu -check`: its FMI 2.0 conformity checks (the modelDescription
  against the standard's schema) and semantic checks (ModelStructure against causality,
  start values against `initial`, ...), written independently of FMPy's `validate_fmu`.
- `fmucontainer -container robot-contact.ssp:1e-5`: a co-simulation FMU whose own C
  runtime loads the three FMUs and steps them at 1e-5 s, with the SSD's connections
  inside (the signals and the interface models of docs/model.md §11) and their
  sources exposed as its variables: the way a tool that imports one
  FMU at a time (Simulink's FMU Import block, say) can load the whole system (not tried
  in such a tool here: none is on this machine).

The container applies no parameter set of the SSP: the FMUs run with their defaults,
which are the fixed-rigid scenario's values. Its runtime steps the three FMUs and then
copies outputs to inputs, so the bounds of peer_bounds.py apply, as for libcosim; its row
at t = 0 holds what it computed before the connections carried any value (the
controller's torque for q = 0) and is not compared. Against `cosim run --scenario
fixed-rigid --step 1e-5` over 1.6 s:

- outside the impact window (1.345 s to 1.40 s), every connected signal agrees within
  5e-3 of its range over the run (measured: 2.7e-3, robot.tip.vx at 1 ms), and within
  1e-3 of it after the first 50 ms (measured: 1.2e-4, robot.qd2);
- the first sample with a wall force is 1.352 s in `cosim` and at most one sample later
  in the container: the tip touches the wall 0.6 us before that sample, and the
  container's environment computes its force from the tip position of the step before.

FMPy runs the container with a Python logger: the container logs from inside
fmi2Instantiate with statuses that do not match its messages, and FMPy's C logger
(fmpy/logging) has crashed the process on them once other FMUs had been loaded in it.
"""

import csv
import shutil
import subprocess
import sys
import xml.etree.ElementTree as ET
import zipfile
from pathlib import Path

import pytest
from fmpy import read_model_description, simulate_fmu

from registry import paper_fmus
from peer_bounds import IMPACT, OUTPUT_INTERVAL, STEP, STOP, disagreements

ROOT = Path(__file__).resolve().parents[2]
DIST = ROOT / "dist"
SSP = DIST / "robot-contact.ssp"
COSIM = ROOT / "target" / "release" / "cosim"
PACKER = "cargo run --release -q -p fmu-packer -- --out dist"
BIN = Path(sys.executable).parent

SSD = "{http://ssp-standard.org/SSP1/SystemStructureDescription}"


def connection_sources():
    """`<element>.<connector>` of every connection's start, from the SSD."""
    with zipfile.ZipFile(SSP) as archive:
        root = ET.fromstring(archive.read("SystemStructure.ssd"))
    return {f"{c.get('startElement')}.{c.get('startConnector')}"
            for c in root.iter(f"{SSD}Connection")}


def require_dist():
    for name in [f"{m}.fmu" for m in paper_fmus()] + ["robot-contact.ssp"]:
        if not (DIST / name).is_file():
            pytest.fail(f"dist/{name} is missing: package the FMUs with `{PACKER}`")


@pytest.mark.parametrize("model_id", paper_fmus())
def test_fmutool_finds_no_error(model_id):
    require_dist()
    out = subprocess.run([str(BIN / "fmutool"), "-input", str(DIST / f"{model_id}.fmu"), "-check"],
                         capture_output=True, text=True, check=True)
    text = out.stdout + out.stderr
    assert "This FMU seems to be compliant with FMI-2.0." in text, text
    assert "No semantic error against the FMI-2 standard." in text, text
    assert "ERROR" not in text, text


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    require_dist()
    subprocess.run(["cargo", "build", "--release", "--locked", "-q", "-p", "cosim"],
                   cwd=ROOT, check=True)
    out = tmp_path_factory.mktemp("container")
    cosim_csv = out / "cosim.csv"
    # cosim first: it repackages dist/ when the FMUs are older than their sources.
    subprocess.run([str(COSIM), "run", "--fmu-dir", str(DIST), "--scenario", "fixed-rigid",
                    "--stop", str(STOP), "--step", str(STEP), "--out", str(cosim_csv),
                    "--quiet"], cwd=ROOT, check=True)
    shutil.copy(SSP, out / SSP.name)
    subprocess.run([str(BIN / "fmucontainer"), "-fmu-directory", str(out),
                    "-container", f"{SSP.name}:{STEP}"],
                   cwd=out, capture_output=True, text=True, check=True)
    container = out / "robot-contact.fmu"
    assert container.is_file()
    md = read_model_description(str(container))
    names = [v.name for v in md.modelVariables if v.causality == "local"]
    messages = []
    result = simulate_fmu(str(container), stop_time=STOP, step_size=OUTPUT_INTERVAL,
                          output_interval=OUTPUT_INTERVAL, output=names,
                          logger=lambda *message: messages.append(message))
    with open(cosim_csv, newline="") as f:
        rows = list(csv.reader(f))
    cosim = {"headers": rows[0], "rows": [[float(x) for x in r] for r in rows[1:] if r]}
    return names, result, cosim


def test_the_container_carries_the_ssp_connections(runs):
    names, result, _ = runs
    assert set(names) == connection_sources()
    assert len(names) == len(connection_sources())
    assert len(result) == round(STOP / OUTPUT_INTERVAL) + 1
    assert result["time"][-1] == pytest.approx(STOP)


def test_the_container_agrees_with_cosim_outside_the_impact(runs):
    names, result, cosim = runs
    headers, rows = cosim["headers"], cosim["rows"]
    assert len(rows) == len(result)
    for k, row in enumerate(rows):
        assert result["time"][k] == pytest.approx(row[0], abs=1e-9)
    failures = disagreements(names, headers, rows, lambda name, k: float(result[name][k]))
    assert not failures, "\n".join(failures)


def test_the_same_first_contact(runs):
    _, result, cosim = runs
    headers, rows = cosim["headers"], cosim["rows"]
    i = headers.index("environment.force.fx")
    ours = next(r[0] for r in rows if r[i] < 0.0)
    theirs = next(float(t) for t, f in zip(result["time"], result["environment.force.fx"])
                  if f < 0.0)
    assert IMPACT[0] < ours < IMPACT[1]
    assert ours - 1e-9 <= theirs <= ours + OUTPUT_INTERVAL + 1e-9
