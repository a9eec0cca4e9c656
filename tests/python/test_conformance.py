"""`cosim run` on FMUs nobody here wrote, with no options: what FMI 2.0 says a master does,
against FMPy's `simulate_fmu` on the same FMUs (tests/python/foreign/, built with
PythonFMU 0.7.0).

- The DefaultExperiment alone: typed_signals (step 0.01 s), terminating_counter (0.1 s)
  and ramp (0.2 s, a stop time off the step grid: one shorter last step) run with no
  option but the output file, and every row equals FMPy's to the last digit: the time,
  the Reals, the Integers and Booleans (written as integers), the String column (which
  simulate_fmu does not record: compared with FMPy's fmi2GetString after each step).
- A terminate request (terminating_counter): exit 0, the last row at the terminate time,
  equal to FMPy's.
- String, Integer and Boolean inputs and parameters set with --set, an Integer beyond
  Int32 refused by name.
- Two PythonFMU FMUs connected both ways with no `dependencies` (a loop on paper) in an
  SSP with a parameter set: `cosim run SYSTEM.ssp --parameter-set soft` solves the loop
  with one warning, within the Jacobi bound of the closed form; `--loops refuse` refuses.
- The DefaultExperiment edited: a stop off the step grid refused naming
  canHandleVariableCommunicationStepSize when the FMU declares it false; no stepSize, FMPy's
  default step, said in a warning, every row FMPy's.
- A .ssv naming a parameter twice: a warning with the file and both lines.
- --log prints the FMU's messages of the categories asked for, with the instance name.
- No LD_PRELOAD, no PYTHONHOME: cosim loads the Python runtime itself; with no
  interpreter to be found, the error names what to install. A binary the loader refuses
  is reported with the loader's own reason.
"""

import csv
import os
import re
import shutil
import subprocess
import sys
import zipfile
from pathlib import Path

import pytest
from fmpy import read_model_description, simulate_fmu
from fmpy.fmi2 import FMU2Slave
from fmpy import extract

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE / "foreign"))
import analytical  # noqa: E402
import build_ssps  # noqa: E402

ROOT = HERE.parents[1]
DIST = ROOT / "dist"
COSIM = ROOT / "target" / "release" / "cosim"

# What a user of a non-Python host would otherwise set by hand (README's recipe): none
# of it reaches cosim here.
HOST_VARIABLES = ["LD_PRELOAD", "PYTHONHOME", "PYTHONPATH", "COSIM_PYTHON"]


def bare_env(**extra):
    env = {k: v for k, v in os.environ.items() if k not in HOST_VARIABLES}
    env.update(extra)
    return env


def cosim(*args, env=None):
    if not COSIM.is_file():
        pytest.fail(f"{COSIM} is missing: build it with `cargo build --release -p cosim`")
    return subprocess.run([str(COSIM), *map(str, args), "--quiet"], capture_output=True,
                          text=True, env=env if env is not None else bare_env())


def read_rows(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    return rows[0], rows[1:]


@pytest.fixture(scope="module")
def foreign(tmp_path_factory):
    """The PythonFMU FMUs and the SSPs of tests/python/foreign/."""
    if not (DIST / "robot-contact.ssp").is_file():
        pytest.fail("dist/robot-contact.ssp is missing: package the FMUs first")
    out = tmp_path_factory.mktemp("conformance")
    subprocess.run([sys.executable, str(HERE / "foreign" / "build_fmus.py"), "--out", str(out)],
                   check=True, capture_output=True, text=True)
    build_ssps.build(out, DIST, out)
    return out


def fmpy_strings(fmu, names, start_values=None):
    """Each step's String outputs as FMPy reads them (fmi2GetString), from the start to the
    DefaultExperiment's stop at its step: what simulate_fmu would record if it recorded
    Strings. FMPy's own time grid (start + (n + 1) * step)."""
    md = read_model_description(str(fmu))
    refs = {v.name: v for v in md.modelVariables}
    ex = md.defaultExperiment
    start, stop, step = float(ex.startTime or 0), float(ex.stopTime), float(ex.stepSize)
    unzipped = extract(str(fmu))
    slave = FMU2Slave(guid=md.guid, unzipDirectory=unzipped,
                      modelIdentifier=md.coSimulation.modelIdentifier, instanceName="fmpy")
    try:
        slave.instantiate()
        slave.setupExperiment(startTime=start, stopTime=stop)
        for name, value in (start_values or {}).items():
            v = refs[name]
            if v.type == "String":
                slave.setString([v.valueReference], [value])
            elif v.type == "Integer":
                slave.setInteger([v.valueReference], [int(value)])
            elif v.type == "Boolean":
                slave.setBoolean([v.valueReference], [bool(value)])
            else:
                slave.setReal([v.valueReference], [float(value)])
        slave.enterInitializationMode()
        slave.exitInitializationMode()
        vrs = [refs[n].valueReference for n in names]
        read = lambda: [s.decode() for s in slave.getString(vrs)]  # noqa: E731
        rows, time, n = [(start, read())], start, 0
        while time < stop and abs(time - stop) > 1e-9 * max(abs(stop), 1.0):
            next_time = min(start + (n + 1) * step, stop)
            slave.doStep(currentCommunicationPoint=time, communicationStepSize=next_time - time)
            time, n = next_time, n + 1
            rows.append((time, read()))
        slave.terminate()
        return rows
    finally:
        slave.freeInstance()
        shutil.rmtree(unzipped, ignore_errors=True)


def assert_rows_equal_fmpy(header, rows, reference, component, skip=()):
    """Every row of a cosim CSV equals FMPy's result row, column by column, to the last
    digit; Integers and Booleans are written as integers."""
    assert len(rows) == len(reference), (len(rows), len(reference))
    names = [n for n in reference.dtype.names if n != "time" and n not in skip]
    assert names
    for row, ref in zip(rows, reference):
        assert float(row[0]) == float(ref["time"]), (row[0], ref["time"])
        for name in names:
            field = row[header.index(f"{component}.{name}")]
            expected = ref[name]
            if reference.dtype[name].kind in "iub":
                # An integer in the file: "3", never "3.0".
                assert field == str(int(expected)), (name, ref["time"], field, expected)
            else:
                assert float(field) == float(expected), (name, ref["time"], field, expected)


@pytest.mark.parametrize("model,step,rows", [
    ("typed_signals", 0.01, 51),
    ("ramp", 0.2, 17),
    ("terminating_counter", 0.1, 9),
])
def test_with_no_options_the_default_experiment_runs_and_every_row_is_fmpys(
        foreign, tmp_path, model, step, rows):
    fmu = foreign / f"{model}.fmu"
    md = read_model_description(str(fmu))
    assert float(md.defaultExperiment.stepSize) == step
    out = cosim("run", fmu, "--output", tmp_path / "run.csv")
    assert out.returncode == 0, out.stderr
    header, ours = read_rows(tmp_path / "run.csv")
    reference = simulate_fmu(str(fmu))
    assert len(reference) == rows
    assert_rows_equal_fmpy(header, ours, reference, model)


def test_the_string_column_is_written_and_equals_fmpys_reads(foreign, tmp_path):
    fmu = foreign / "typed_signals.fmu"
    out = cosim("run", fmu, "--output", tmp_path / "run.csv")
    assert out.returncode == 0, out.stderr
    header, ours = read_rows(tmp_path / "run.csv")
    column = header.index("typed_signals.text")
    theirs = fmpy_strings(fmu, ["text"])
    assert len(ours) == len(theirs) == 51
    for row, (time, texts) in zip(ours, theirs):
        assert float(row[0]) == time
        assert row[column] == texts[0]
    # The text has a comma and quotes: the file quotes it as CSV does.
    raw = (tmp_path / "run.csv").read_text().splitlines()
    assert raw[2].endswith('"run in #1, ""1"""'), raw[2]


def test_a_terminate_request_ends_the_run_at_its_time_with_exit_0(foreign, tmp_path):
    fmu = foreign / "terminating_counter.fmu"
    out = cosim("run", fmu, "--output", tmp_path / "run.csv")
    assert out.returncode == 0, out.stderr
    # The communication point 7 × 0.1 s, as both masters compute it.
    end = 7 * 0.1
    assert f"ended at t = {end!r} by terminating_counter's terminate request" in out.stderr, \
        out.stderr
    header, ours = read_rows(tmp_path / "run.csv")
    reference = simulate_fmu(str(fmu))
    # FMPy records the terminate time once more (recorder.sample(time, force=True)), and
    # so does cosim: the last row is the FMU at its last successful time.
    assert float(ours[-1][0]) == float(reference["time"][-1]) == end
    assert float(ours[-2][0]) == end
    assert ours[-1][header.index("terminating_counter.count")] == "7"
    assert ours[-1][header.index("terminating_counter.full")] == "1"
    assert_rows_equal_fmpy(header, ours, reference, "terminating_counter")
    # Stopped at the limit set: the run ends where the FMU says.
    out = cosim("run", fmu, "--set", "terminating_counter.limit=3", "--output",
                tmp_path / "three.csv")
    assert out.returncode == 0, out.stderr
    _, three = read_rows(tmp_path / "three.csv")
    assert float(three[-1][0]) == 3 * 0.1 and len(three) == 5


def test_string_integer_and_boolean_inputs_and_parameters_are_set(foreign, tmp_path):
    fmu = foreign / "typed_signals.fmu"
    starts = {"prefix": "a, b ", "label": " spaced ", "n": 5, "flag": True, "offset": -2}
    sets = ["--set", "typed_signals.prefix=a, b ", "--set", "typed_signals.label= spaced ",
            "--set", "typed_signals.n=5", "--set", "typed_signals.flag=true",
            "--set", "typed_signals.offset=-2"]
    out = cosim("run", fmu, *sets, "--output", tmp_path / "set.csv")
    assert out.returncode == 0, out.stderr
    header, ours = read_rows(tmp_path / "set.csv")
    reference = simulate_fmu(str(fmu), start_values=starts)
    assert_rows_equal_fmpy(header, ours, reference, "typed_signals")
    assert ours[1][header.index("typed_signals.total")] == "3"  # -2 + 5 * 1
    theirs = fmpy_strings(fmu, ["text"], starts)
    column = header.index("typed_signals.text")
    assert [r[column] for r in ours] == [t[0] for _, t in theirs]
    assert ours[1][column] == 'a, b  spaced  #1, "1"'
    # An Integer beyond fmi2Integer is refused by name.
    out = cosim("run", fmu, "--set", "typed_signals.n=2147483648", "--output",
                tmp_path / "big.csv")
    assert out.returncode == 2, out.stderr
    assert "`typed_signals.n` is Integer: '2147483648' is outside the Int32 range" in out.stderr, \
        out.stderr


def test_a_loop_from_undeclared_dependencies_is_solved_with_a_warning(foreign, tmp_path):
    ssp = foreign / "undeclared_mass_spring.ssp"
    out = cosim("run", ssp, "--parameter-set", "soft", "--output", tmp_path / "run.csv")
    assert out.returncode == 0, out.stderr
    warnings = [line for line in out.stderr.splitlines() if "warning: algebraic loop" in line]
    assert len(warnings) == 1, out.stderr
    assert "mass1.x -> spring.x1" in warnings[0] and "spring.force -> mass1.force" in warnings[0]
    assert "undeclared dependencies" in warnings[0], warnings[0]
    header, rows = read_rows(tmp_path / "run.csv")
    assert len(rows) == 2001
    x1, x2 = header.index("mass1.x"), header.index("spring.x2")
    worst = 0.0
    for r in rows:
        exact = analytical.two_masses(float(r[0]), k=build_ssps.SOFT_K, x2_0=build_ssps.SOFT_X0)
        worst = max(worst, abs(float(r[x1]) - exact[0]), abs(float(r[x2]) - exact[2]))
    # The Jacobi bound of the declared pair at 1 ms (analytical.MASS_SPRING_TOLERANCE): the
    # solved loop settles the same values a master that knew the dependencies would.
    assert worst <= analytical.MASS_SPRING_TOLERANCE["jacobi"][1e-3], worst
    assert worst >= 0.05 * analytical.MASS_SPRING_TOLERANCE["jacobi"][1e-3], worst
    # --loops refuse keeps the refusal, naming the loop.
    out = cosim("run", ssp, "--parameter-set", "soft", "--loops", "refuse", "--output",
                tmp_path / "refused.csv")
    assert out.returncode == 2, out.stderr
    assert "algebraic loop" in out.stderr and "mass1.x -> spring.x1" in out.stderr, out.stderr


def test_log_prints_the_fmus_messages_of_the_categories_asked_for(foreign, tmp_path):
    fmu = foreign / "typed_signals.fmu"
    out = cosim("run", fmu, "--log", "logStatusWarning", "--output", tmp_path / "a.csv")
    assert out.returncode == 0, out.stderr
    assert "typed_signals: [fmi2Warning] [logStatusWarning] the first step is taken" in out.stderr, \
        out.stderr
    out = cosim("run", fmu, "--log", "logStatusError", "--output", tmp_path / "b.csv")
    assert out.returncode == 0, out.stderr
    assert "the first step is taken" not in out.stderr, out.stderr
    out = cosim("run", fmu, "--output", tmp_path / "c.csv")
    assert "the first step is taken" not in out.stderr, out.stderr


def test_without_an_interpreter_the_error_says_what_to_install(foreign, tmp_path):
    out = cosim("run", foreign / "ramp.fmu", "--output", tmp_path / "r.csv",
                env=bare_env(COSIM_PYTHON="/nonexistent/python3"))
    assert out.returncode == 2, out.stderr
    for needle in ["needs a Python runtime it does not link", "/nonexistent/python3",
                   "install Python 3"]:
        assert needle in out.stderr, (needle, out.stderr)
    # The undefined symbol that told it, named.
    assert re.search(r"leaves `_?Py[A-Z_]\w*` undefined", out.stderr), out.stderr


def test_a_binary_that_is_no_library_is_refused_before_the_loader_naming_its_path(foreign, tmp_path):
    broken = tmp_path / "ramp.fmu"
    with zipfile.ZipFile(foreign / "ramp.fmu") as src, zipfile.ZipFile(broken, "w") as dst:
        for item in src.infolist():
            data = src.read(item.filename)
            if item.filename == "binaries/linux64/ramp.so":
                data = b"not a shared library"
            dst.writestr(item, data)
    out = cosim("run", broken, "--output", tmp_path / "r.csv")
    assert out.returncode == 2, out.stderr
    # The one form of every load failure; the check refuses it before dlopen (the
    # loader's own text, for a library that passes the check, is in hostile_archives.rs).
    assert "cannot load binaries/linux64/ramp.so: it is not a shared library" in out.stderr, \
        out.stderr
    assert not (tmp_path / "r.csv").exists()


def edited_fmu(src, dst, edit):
    """A copy of the FMU `src` at `dst` with its modelDescription.xml passed through `edit`."""
    with zipfile.ZipFile(src) as zin, zipfile.ZipFile(dst, "w", zipfile.ZIP_DEFLATED) as zout:
        for item in zin.infolist():
            data = zin.read(item.filename)
            if item.filename == "modelDescription.xml":
                edited = edit(data.decode())
                assert edited != data.decode(), "the edit changed nothing"
                data = edited.encode()
            zout.writestr(item, data)
    return dst


def test_a_stop_off_the_step_grid_needs_a_variable_step(foreign, tmp_path):
    # ramp's stop (3.1 s) is off its 0.2 s grid: with the flag false, no shorter last step.
    rigid = edited_fmu(foreign / "ramp.fmu", tmp_path / "ramp.fmu", lambda text: re.sub(
        r'canHandleVariableCommunicationStepSize="true"',
        'canHandleVariableCommunicationStepSize="false"', text))
    out = cosim("run", rigid, "--output", tmp_path / "r.csv")
    assert out.returncode == 2, out.stderr
    assert "stop time 3.1 is not a whole number of communication steps of 0.2 s" in out.stderr, \
        out.stderr
    assert 'declares canHandleVariableCommunicationStepSize="false"' in out.stderr, out.stderr
    assert not (tmp_path / "r.csv").exists()
    # A stop on the grid runs.
    out = cosim("run", rigid, "--stop", "3", "--output", tmp_path / "r.csv")
    assert out.returncode == 0, out.stderr


def test_with_no_step_size_the_stated_default_step_is_fmpys(foreign, tmp_path):
    bare = edited_fmu(foreign / "ramp.fmu", tmp_path / "ramp.fmu",
                      lambda text: re.sub(r'\s+stepSize="[^"]*"', "", text))
    assert read_model_description(str(bare)).defaultExperiment.stepSize is None
    out = cosim("run", bare, "--output", tmp_path / "r.csv")
    assert out.returncode == 0, out.stderr
    assert "gives no communication step" in out.stderr, out.stderr
    assert "stepping by 0.005 s, FMPy's default for a run of 3.1 s" in out.stderr, out.stderr
    header, ours = read_rows(tmp_path / "r.csv")
    reference = simulate_fmu(str(bare))
    assert_rows_equal_fmpy(header, ours, reference, "ramp")


def test_a_parameter_given_twice_in_a_set_is_warned_with_both_lines(foreign, tmp_path):
    text = build_ssps.parameter_set(
        "twice", {"spring.k": build_ssps.SOFT_K, "spring.x0": build_ssps.SOFT_X0})
    # The spring's k once more, on the line after x0: the later value is the one set.
    lines = text.splitlines(keepends=True)
    at = next(i for i, line in enumerate(lines) if "spring.x0" in line)
    lines.insert(at + 1, '    <ssv:Parameter name="spring.k"><ssv:Real value="1.5"/>'
                         '</ssv:Parameter>\n')
    twice = "".join(lines)
    ssp = tmp_path / "twice.ssp"
    with zipfile.ZipFile(foreign / "undeclared_mass_spring.ssp") as src, \
            zipfile.ZipFile(ssp, "w", zipfile.ZIP_DEFLATED) as dst:
        for item in src.infolist():
            dst.writestr(item, src.read(item.filename))
        dst.writestr("twice.ssv", twice)
    out = cosim("run", ssp, "--parameter-set", "twice", "--stop", "0.01", "--output",
                tmp_path / "r.csv")
    assert out.returncode == 0, out.stderr
    first = next(i for i, line in enumerate(lines) if "spring.k" in line) + 1
    assert (f"parameter 'spring.k' of set 'twice' is given twice, at twice.ssv line {first} "
            f"and at twice.ssv line {at + 2}: the later value (Real(1.5)) is the one set"
            ) in out.stderr, out.stderr
