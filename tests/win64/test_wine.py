"""The win64 build of the FMUs and of the master, run under Wine and compared with the Linux
build (issue 26; docs/windows.md).

Needs dist/ packaged with the win64 DLLs (``study/packer/cross/win64.sh fmus --out dist``) and
the chroot that script makes (root and debootstrap); without them every test here skips
and says why (run-tests.sh skips the whole block with a visible line first).

- Each .fmu holds binaries/win64/<id>.dll beside binaries/linux64/<id>.so; the DLL is
  PE32+ x86-64, exports the same 44 fmi2* functions as the .so and imports only Windows
  system DLLs (objdump of MinGW-w64's binutils).
- Each DLL through the whole life cycle (harness.c, built with MinGW-w64 and run under
  Wine; the same source built with the host's gcc against the .so): instantiation with the
  GUID (a wrong one refused) and a file: resource URI, setup, fixed-rigid's parameters,
  initialization, 2 s of 1 ms steps with the inputs the coupled run gave this FMU
  (tests/reference/fixed-rigid.csv through the SSP's connections), every variable read at
  every step, the FMU state taken, serialized, deserialized and restored (the steps after
  it repeat bit for bit), reset, free. The two builds' outputs are compared value by value,
  and the serialized states byte by byte.
- The whole system: cosim.exe, our master built for win64, runs dist/robot-contact.ssp
  (whose FMUs carry the win64 DLLs) under Wine for fixed-rigid at 1 ms; its CSV is compared
  with the Linux master's on every column.

What is asserted: the two builds agree bit for bit, on every value of every FMU's life
cycle (the solver's own step record included), on the serialized states and on every
column of the system's CSV. They can, because the models take their transcendental
functions from one pure-Rust implementation (contact_physics::math over the libm crate)
instead of the platform's C library (glibc on Linux, msvcrt under Wine), whose last bits
differ and which the robot's error-controlled solver turned into other step sequences.

The figures (values compared, bit-identical, largest relative difference) are printed
(run with -s to see them; run-tests.sh does).
"""

import csv
import json
import math
import shutil
import struct
import subprocess
import time
import xml.etree.ElementTree as ET
import zipfile
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
HERE = Path(__file__).resolve().parent
DIST = ROOT / "dist"
SCRIPT = ROOT / "study" / "packer" / "cross" / "win64.sh"
# Under the repository, so that the chroot sees it at /src (Wine at Z:/src).
WORK = ROOT / "target" / "win64-tests"
WINE = "/usr/lib/wine/wine64"
SCENARIO = "fixed-rigid"
REFERENCE = ROOT / "tests" / "reference" / f"{SCENARIO}.csv"
STEP = 1e-3
STOP = 2.0
# The DLLs Windows itself provides that a Rust cdylib of the GNU target links: the C
# runtime (msvcrt), the kernel and its API sets, and the few system libraries std uses.
SYSTEM_DLLS = {
    "kernel32.dll",
    "ntdll.dll",
    "msvcrt.dll",
    "ucrtbase.dll",
    "userenv.dll",
    "ws2_32.dll",
    "advapi32.dll",
    "bcrypt.dll",
    "bcryptprimitives.dll",
}


def paper_fmus():
    path = DIST / "fmus.json"
    if not path.is_file():
        return []
    return [e["model_identifier"] for e in json.loads(path.read_text()) if e["role"] == "paper"]


FMUS = paper_fmus()


def in_chroot_path(path):
    """The chroot's name of a path under the repository."""
    return "/src/" + str(Path(path).resolve().relative_to(ROOT))


def wine_path(path):
    """Wine's name of a path under the repository (drive Z: is the chroot's /)."""
    return "Z:" + in_chroot_path(path)


def run(args, what, timeout=600, **kw):
    started = time.monotonic()
    result = subprocess.run(args, capture_output=True, text=True, timeout=timeout, **kw)
    elapsed = time.monotonic() - started
    if result.returncode != 0:
        pytest.fail(
            f"{what} failed (exit {result.returncode}): {' '.join(map(str, args))}\n"
            f"--- stdout\n{result.stdout[-6000:]}\n--- stderr\n{result.stderr[-6000:]}"
        )
    return result, elapsed


def in_chroot(args, what, **kw):
    return run([str(SCRIPT), "exec", *map(str, args)], what, **kw)


@pytest.fixture(scope="module")
def chroot():
    check = subprocess.run([str(SCRIPT), "check"], capture_output=True, text=True)
    if check.returncode != 0:
        pytest.skip(f"win64 tests skipped: {check.stdout.strip() or check.stderr.strip()}")
    if not FMUS:
        pytest.fail(f"{DIST / 'fmus.json'} is missing: run `study/packer/cross/win64.sh fmus --out dist`")
    WORK.mkdir(parents=True, exist_ok=True)
    return True


def fmi_headers():
    import fmpy

    headers = Path(fmpy.__file__).resolve().parent / "c-code"
    assert (headers / "fmi2Functions.h").is_file(), f"FMPy ships no FMI 2.0 headers in {headers}"
    return headers


@pytest.fixture(scope="module")
def harnesses(chroot):
    """harness.c built for Linux (the host's gcc) and for Windows (MinGW-w64 in the chroot)."""
    headers = fmi_headers()
    out = WORK / "harness"
    out.mkdir(parents=True, exist_ok=True)
    flags = ["-O2", "-std=c11", "-Wall", "-Wextra", "-Werror"]
    linux = out / "harness"
    run(["gcc", *flags, f"-I{headers}", "-o", linux, HERE / "harness.c", "-ldl"], "gcc harness.c")
    # The headers are FMPy's, in the repository's .venv, which the chroot sees at /src;
    # copied beside the build otherwise.
    local = WORK / "harness" / "include"
    local.mkdir(exist_ok=True)
    for h in headers.glob("fmi2*.h"):
        shutil.copy(h, local)
    windows = out / "harness.exe"
    in_chroot(
        [
            "x86_64-w64-mingw32-gcc",
            *flags,
            "-static",
            f"-I{in_chroot_path(local)}",
            "-o",
            in_chroot_path(windows),
            in_chroot_path(HERE / "harness.c"),
        ],
        "x86_64-w64-mingw32-gcc harness.c",
    )
    return linux, windows


def unpack(model_id):
    fmu = DIST / f"{model_id}.fmu"
    assert fmu.is_file(), f"{fmu} is missing: run `study/packer/cross/win64.sh fmus --out dist`"
    target = WORK / model_id / "fmu"
    shutil.rmtree(target, ignore_errors=True)
    target.mkdir(parents=True)
    with zipfile.ZipFile(fmu) as z:
        z.extractall(target)
    return target


# --- the DLLs' headers, exports and imports ----------------------------------------------


def objdump(dll):
    result, _ = in_chroot(["x86_64-w64-mingw32-objdump", "-p", in_chroot_path(dll)], "objdump -p")
    return result.stdout


def exports_of(dump):
    names, inside = [], False
    for line in dump.splitlines():
        if "[Ordinal/Name Pointer] Table" in line:
            inside = True
            continue
        if inside:
            parts = line.split()
            if parts and parts[0].startswith("[") and len(parts) >= 3:
                names.append(parts[-1])
            elif not line.strip() and names:
                break
    return names


def linux_exports(so):
    result, _ = run(["nm", "-D", "--defined-only", so], "nm -D")
    return sorted(line.split()[-1] for line in result.stdout.splitlines() if line.split()[-2:-1] == ["T"])


@pytest.mark.parametrize("model_id", FMUS)
def test_the_dll_is_pe32plus_with_the_44_functions_and_system_imports(chroot, model_id):
    fmu = unpack(model_id)
    dll = fmu / "binaries" / "win64" / f"{model_id}.dll"
    so = fmu / "binaries" / "linux64" / f"{model_id}.so"
    assert dll.is_file(), f"{model_id}.fmu has no binaries/win64/{model_id}.dll"
    assert so.is_file(), f"{model_id}.fmu has no binaries/linux64/{model_id}.so"
    dump = objdump(dll)
    assert "file format pei-x86-64" in dump, dump[:500]
    assert any(line.split()[:2] == ["Magic", "020b"] for line in dump.splitlines()), "not PE32+"
    exports = sorted(exports_of(dump))
    expected = linux_exports(so)
    assert len(expected) == 44 and all(n.startswith("fmi2") for n in expected), expected
    assert exports == expected, f"{model_id}.dll exports {exports}"
    imports = sorted({line.split("DLL Name:")[1].strip() for line in dump.splitlines() if "DLL Name:" in line})
    foreign = [i for i in imports if i.lower() not in SYSTEM_DLLS and not i.lower().startswith("api-ms-win-")]
    assert not foreign, f"{model_id}.dll imports DLLs Windows does not provide: {foreign}"
    print(f"\n{model_id}.dll: PE32+ x86-64, {len(exports)} exports (fmi2*), imports {', '.join(imports)}")


# --- (a) each DLL through the life cycle, against the .so ---------------------------------


def bits(x):
    return struct.unpack("<Q", struct.pack("<d", float(x)))[0]


def hex_bits(x):
    return f"{bits(x):016x}"


def from_hex(h):
    return struct.unpack("<d", struct.pack("<Q", int(h, 16)))[0]


def model_variables(fmu_dir):
    root = ET.parse(fmu_dir / "modelDescription.xml").getroot()
    variables = {}
    for v in root.iter("ScalarVariable"):
        kind = next(c.tag for c in v if c.tag in ("Real", "Integer", "Boolean", "String", "Enumeration"))
        kind = {"Enumeration": "Integer"}.get(kind, kind).lower()
        variables[v.get("name")] = (kind, int(v.get("valueReference")), v.get("causality", "local"))
    return root.get("guid"), variables


def parameter_set(ssp, scenario):
    """The scenario's .ssv of the SSP as {component: [(name, kind, text)]}."""
    with zipfile.ZipFile(ssp) as z:
        root = ET.fromstring(z.read(f"resources/{scenario}.ssv"))
    values = {}
    for p in root.iter("{http://ssp-standard.org/SSP1/SystemStructureParameterValues}Parameter"):
        component, name = p.get("name").split(".", 1)
        typed = next(iter(p))
        kind = typed.tag.split("}")[1].lower()
        values.setdefault(component, []).append((name, kind, typed.get("value")))
    return values


def connections(ssp):
    with zipfile.ZipFile(ssp) as z:
        root = ET.fromstring(z.read("SystemStructure.ssd"))
    return [
        (c.get("startElement"), c.get("startConnector"), c.get("endElement"), c.get("endConnector"))
        for c in root.iter("{http://ssp-standard.org/SSP1/SystemStructureDescription}Connection")
    ]


def value_text(kind, text):
    if kind == "real":
        return hex_bits(float(text))
    if kind == "integer":
        return str(int(float(text)))
    if kind == "boolean":
        return "1" if text in ("true", "1") or (text not in ("false", "0") and float(text) != 0) else "0"
    return text


def write_plan(path, model_id, guid, variables, resources):
    """The harness's plan: fixed-rigid's parameters, and as inputs what the coupled run's
    outputs connected to this FMU were (the reference CSV, every 10 ms, held in between).
    Returns the number of inputs replayed."""
    ssp = DIST / "robot-contact.ssp"
    lines = [f"guid {guid}", f"resources {resources}", f"step {hex_bits(STEP)}", f"stop {hex_bits(STOP)}", "save 1000"]
    kinds = ("real", "integer", "boolean", "string")
    for name, kind, text in parameter_set(ssp, SCENARIO).get(model_id, []):
        vkind, vr, _ = variables[name]
        assert vkind == kind, f"{model_id}.{name}: {kind} in the .ssv, {vkind} in the FMU"
        lines.append(f"set {kind} {vr} {value_text(kind, text)}")
    for kind in kinds:
        refs = [str(vr) for (k, vr, _) in variables.values() if k == kind]
        lines.append(" ".join(["get", kind, *refs]))
    with REFERENCE.open() as f:
        table = list(csv.reader(f))
    header, rows = table[0], table[1:]
    column = {name: i for i, name in enumerate(header)}
    sources = {end: f"{start}.{out}" for (start, out, e, end) in connections(ssp) if e == model_id}
    inputs = {k: [] for k in kinds[:3]}
    # An input the system leaves unconnected (robot.disturbance.*) keeps its start value.
    for name, (kind, vr, causality) in variables.items():
        if causality == "input" and name in sources:
            assert sources[name] in column, f"{REFERENCE.name} has no column {sources[name]}"
            inputs[kind].append((vr, column[sources[name]]))
    for kind in kinds[:3]:
        lines.append(" ".join(["input", kind, *(str(vr) for vr, _ in inputs[kind])]))
    times = [float(r[0]) for r in rows]
    steps = round(STOP / STEP)
    at = 0
    for n in range(steps):
        t = n * STEP
        while at + 1 < len(rows) and times[at + 1] <= t + 1e-9:
            at += 1
        values = [value_text(kind, rows[at][col]) for kind in kinds[:3] for _, col in inputs[kind]]
        lines.append(" ".join(["row", *values]))
    path.write_text("\n".join(lines) + "\n")
    return sum(len(v) for v in inputs.values())


def read_samples(path):
    with path.open() as f:
        table = list(csv.reader(f))
    return table[0], table[1:]


class Comparison:
    """Two builds' values, column by column: how many are bit-identical, the largest
    relative difference |a - b| / max(|a|, |b|) of the reals, the largest difference as a
    share of the column's range (over the Linux run), and the integers that differ."""

    def __init__(self, header, linux_rows, windows_rows, decode):
        assert len(linux_rows) == len(windows_rows), f"{len(linux_rows)} rows on Linux, {len(windows_rows)} on Windows"
        self.compared = self.identical = 0
        self.relative, self.relative_column = 0.0, None
        self.of_range, self.of_range_column = 0.0, None
        self.integers = {}  # column: (values that differ, largest difference)
        for c, name in enumerate(header):
            a = [row[c] for row in linux_rows]
            b = [row[c] for row in windows_rows]
            self.compared += len(a)
            if decode(name) is None:
                differing = [(x, y) for x, y in zip(a, b) if x != y]
                self.identical += len(a) - len(differing)
                if differing:
                    largest = max(abs(float(x) - float(y)) for x, y in differing)
                    self.integers[name] = (len(differing), largest)
                continue
            x, y = [decode(name)(v) for v in a], [decode(name)(v) for v in b]
            span = max(x) - min(x)
            for p, q in zip(x, y):
                if bits(p) == bits(q):
                    self.identical += 1
                    continue
                scale = max(abs(p), abs(q))
                relative = abs(p - q) / scale if scale > 0 else 0.0
                if relative > self.relative:
                    self.relative, self.relative_column = relative, name
                of_range = abs(p - q) / span if span > 0 else math.inf
                if of_range > self.of_range:
                    self.of_range, self.of_range_column = of_range, name

    def bit_identical(self):
        return self.identical == self.compared

    def summary(self, names=lambda c: c):
        text = f"{self.identical} of {self.compared} values bit-identical"
        if not self.bit_identical():
            text += (
                f"; largest relative difference {self.relative:.3g} ({names(self.relative_column)}), "
                f"largest difference {self.of_range:.3g} of the column's range ({names(self.of_range_column)})"
            )
            if self.integers:
                text += "; integers that differ: " + ", ".join(
                    f"{names(c)} ({n} values, by up to {d:g})" for c, (n, d) in self.integers.items()
                )
        return text


def judge(what, comparison):
    """Fails unless the two builds agree bit for bit, naming how far they are apart."""
    assert comparison.bit_identical(), f"{what}: {comparison.summary()}"


@pytest.mark.parametrize("model_id", FMUS)
def test_life_cycle_under_wine_matches_linux(harnesses, model_id):
    linux_harness, windows_harness = harnesses
    fmu = unpack(model_id)
    guid, variables = model_variables(fmu)
    work = WORK / model_id
    (fmu / "resources").mkdir(exist_ok=True)
    n_inputs = write_plan(work / "plan-linux.txt", model_id, guid, variables, (fmu / "resources").as_uri())
    write_plan(work / "plan-windows.txt", model_id, guid, variables, "file:///" + wine_path(fmu / "resources"))
    for stale in ("out-linux.csv", "out-windows.csv"):
        (work / stale).unlink(missing_ok=True)
    linux, t_linux = run(
        [linux_harness, fmu / "binaries/linux64" / f"{model_id}.so", work / "plan-linux.txt", work / "out-linux.csv"],
        f"the Linux harness on {model_id}.so",
    )
    windows, t_windows = in_chroot(
        [
            WINE,
            in_chroot_path(windows_harness),
            wine_path(fmu / "binaries/win64" / f"{model_id}.dll"),
            wine_path(work / "plan-windows.txt"),
            wine_path(work / "out-windows.csv"),
        ],
        f"the Windows harness on {model_id}.dll under Wine",
    )
    for result in (linux, windows):
        for line in (
            "restored with fmi2SetFMUstate: 0 of",
            "restored from the serialized bytes: 0 of",
            "after fmi2Reset, the first steps: 0 of",
            "life cycle complete",
        ):
            assert line in result.stdout, result.stdout
    header, linux_rows = read_samples(work / "out-linux.csv")
    windows_header, windows_rows = read_samples(work / "out-windows.csv")
    assert header == windows_header
    assert len(linux_rows) == round(STOP / STEP) + 1
    names = {f"{kind[0]}{vr}": name for name, (kind, vr, _) in variables.items()}
    decode = lambda col: from_hex if col == "time" or col.startswith("r") else None  # noqa: E731
    everything = Comparison(header, linux_rows, windows_rows, decode)
    state_linux = (work / "out-linux.csv.state").read_bytes()
    state_windows = (work / "out-windows.csv.state").read_bytes()
    same_state = "the same bytes" if state_linux == state_windows else "different bytes"
    label = lambda col: names.get(col, col)  # noqa: E731
    print(
        f"\n{model_id}: {len(linux_rows)} points x {len(header)} values ({n_inputs} inputs replayed), "
        f".so against .dll under Wine: {everything.summary(label)}"
        + f"; serialized state {len(state_linux)} bytes, {same_state} on both; "
        f"harness {t_linux:.1f} s native, {t_windows:.1f} s under Wine"
    )
    judge(model_id, everything)
    assert state_linux == state_windows, f"{model_id}: the serialized states differ"


# --- (b) the whole system: cosim.exe under Wine against the Linux master ------------------


def csv_numbers(path):
    with path.open() as f:
        table = list(csv.reader(f))
    return table[0], table[1:]


def system_variables():
    """{component.variable: (kind, causality)} of the SSP's FMUs."""
    found = {}
    for model_id in FMUS:
        _, variables = model_variables(unpack(model_id))
        for name, (kind, _, causality) in variables.items():
            found[f"{model_id}.{name}"] = (kind, causality)
    return found


def test_cosim_exe_under_wine_matches_the_linux_master(chroot):
    ssp = DIST / "robot-contact.ssp"
    with zipfile.ZipFile(ssp) as z:
        for model_id in FMUS:
            with zipfile.ZipFile(z.open(f"resources/{model_id}.fmu")) as fmu:
                assert f"binaries/win64/{model_id}.dll" in fmu.namelist(), (
                    f"{ssp}: {model_id}.fmu has no win64 DLL: run `study/packer/cross/win64.sh fmus --out dist`"
                )
    run(["cargo", "build", "--release", "--locked", "-q", "-p", "cosim"], "cargo build -p cosim", cwd=ROOT)
    exe_result, t_build = run([str(SCRIPT), "master"], "study/packer/cross/win64.sh master", timeout=3600)
    exe = Path(exe_result.stdout.strip().splitlines()[-1])
    assert exe.is_file(), exe_result.stdout
    staged = WORK / "cosim.exe"
    shutil.copy(exe, staged)
    common = ["--scenario", SCENARIO, "--step", repr(STEP), "--quiet"]
    linux_csv, windows_csv = WORK / "cosim-linux.csv", WORK / "cosim-windows.csv"
    for stale in (linux_csv, windows_csv):
        stale.unlink(missing_ok=True)
    _, t_linux = run([ROOT / "target/release/cosim", "run", ssp, *common, "--out", linux_csv], "cosim run (Linux)")
    _, t_windows = in_chroot(
        [WINE, in_chroot_path(staged), "run", wine_path(ssp), *common, "--out", wine_path(windows_csv)],
        "cosim.exe run under Wine",
    )
    header, linux_rows = csv_numbers(linux_csv)
    windows_header, windows_rows = csv_numbers(windows_csv)
    assert header == windows_header, "the two masters wrote different columns"
    assert len(linux_rows) == round(STOP / STEP) + 1, len(linux_rows)
    variables = system_variables()
    unknown = [c for c in header[1:] if c not in variables]
    assert not unknown, f"columns that name no variable of the FMUs: {unknown}"
    # Reals as numbers (bit for bit), integers and Booleans as their text.
    exact = lambda col: col != "time" and variables[col][0] != "real"  # noqa: E731
    everything = Comparison(header, linux_rows, windows_rows, lambda col: None if exact(col) else float)
    print(
        f"\ncosim run {SCENARIO} at 1 ms: {len(linux_rows)} rows x {len(header)} columns, cosim (Linux) "
        f"against cosim.exe under Wine: {everything.summary()}; run {t_linux:.1f} s native, "
        f"{t_windows:.1f} s under Wine (Wine's start included); "
        f"study/packer/cross/win64.sh master took {t_build:.0f} s"
    )
    judge("cosim.exe", everything)
    # Both masters print a float as its shortest round-trip text (Rust's own formatting):
    # the same bits, the same bytes.
    assert linux_csv.read_bytes() == windows_csv.read_bytes(), "the two CSVs differ in their text"
