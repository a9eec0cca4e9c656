"""Builds the foreign-model FMUs of this folder with PythonFMU, into --out DIR.

    python tests/python/foreign/build_fmus.py --out DIR

Builds, with the interpreter that runs this script (it needs only `pythonfmu`, from
tests/python/requirements.txt):

    kelvin_voigt_wall.fmu   drop-in for the environment FMU (fixed-rigid, held inputs)
    point_mass.fmu          mass.py: m x'' = F, states x, v
    spring_mass.fmu         spring_mass.py: spring to a second mass, force on mass 1
    gain_a.fmu, cubic_b.fmu an algebraic loop with a closed-form answer
    terminating_counter.fmu counts steps and asks to terminate (DefaultExperiment step 0.1 s)
    typed_signals.fmu       String, Integer and Boolean inputs and outputs (step 0.01 s)
    ramp.fmu                a staircase whose stop time is off its step grid (step 0.2 s)
    undeclared/point_mass.fmu, undeclared/spring_mass.fmu
                            the two masses as PythonFMU writes them: no `dependencies`
                            attribute, so that connected both ways they form a loop on
                            paper (FMI's "every output depends on every input")

and prints the path of each FMU.

Post-processing (why this script does more than call PythonFMU): PythonFMU 0.7.0 writes
`<Unknown index="i"/>` for every output and nothing else in ModelStructure, that is "this
output depends on every input" and no InitialUnknowns. A master then sees the point mass's
x and v as direct functions of its force input and reports an algebraic loop. So each
slave class states `output_dependencies` (output -> the inputs it depends on directly),
and this script rewrites modelDescription.xml inside the zip: the `dependencies`
attribute of every declared output (empty for a state), and an InitialUnknowns list
holding every output with initial="calculated", as FMI 2.0 (section 2.2.8) requires and
as importers that validate the ModelStructure (fmi-rs) expect.

The FMUs declare canGetAndSetFMUstate and canSerializeFMUstate: PythonFMU implements
fmi2Get/SetFMUstate by calling the slave's _get_fmu_state/_set_fmu_state (which every slave
here overrides to include its internal state) and serializes that dict as JSON.
"""

import argparse
import importlib
import inspect
import shutil
import sys
import tempfile
import zipfile
from pathlib import Path
from xml.etree import ElementTree

from pythonfmu import Fmi2Slave
from pythonfmu.builder import FmuBuilder

HERE = Path(__file__).resolve().parent
SCRIPTS = ["kelvin_voigt_wall.py", "mass.py", "spring_mass.py", "gain_a.py", "cubic_b.py",
           "terminating_counter.py", "typed_signals.py", "ramp.py"]
# Built again into undeclared/ with PythonFMU's own ModelStructure (no dependencies).
UNDECLARED = ["mass.py", "spring_mass.py"]
OPTIONS = {"canGetAndSetFMUstate": True, "canSerializeFMUstate": True}


def slave_class(script):
    """The Fmi2Slave subclass a script defines (as PythonFMU itself finds it)."""
    if str(script.parent) not in sys.path:
        sys.path.insert(0, str(script.parent))
    module = importlib.import_module(script.stem)
    classes = [c for _, c in inspect.getmembers(module, inspect.isclass)
               if issubclass(c, Fmi2Slave) and c is not Fmi2Slave
               and c.__module__ == module.__name__]
    if len(classes) != 1:
        raise SystemExit(f"{script}: expected one Fmi2Slave subclass, found {classes}")
    return classes[0]


def fix_model_structure(xml_bytes, dependencies):
    """modelDescription.xml with the declared output dependencies and InitialUnknowns."""
    root = ElementTree.fromstring(xml_bytes)
    variables = root.find("ModelVariables").findall("ScalarVariable")
    index = {v.get("name"): i + 1 for i, v in enumerate(variables)}
    inputs = {v.get("name") for v in variables if v.get("causality") == "input"}
    structure = root.find("ModelStructure")
    outputs = structure.find("Outputs")
    if outputs is not None and dependencies is not None:
        declared = set(dependencies)
        for unknown in outputs.findall("Unknown"):
            name = variables[int(unknown.get("index")) - 1].get("name")
            if name not in dependencies:
                raise SystemExit(f"output {name} has no entry in output_dependencies")
            declared.discard(name)
            for dep in dependencies[name]:
                if dep not in inputs:
                    raise SystemExit(f"output {name} depends on {dep}, which is no input")
            unknown.set("dependencies", " ".join(str(index[d]) for d in dependencies[name]))
        if declared:
            raise SystemExit(f"output_dependencies names no outputs: {sorted(declared)}")
    # Every output with initial = calculated (or approx) is an initial unknown. No
    # dependencies attribute there: it may depend on every known, which is true.
    initial = [i + 1 for i, v in enumerate(variables)
               if v.get("causality") == "output" and v.get("initial") in ("calculated", "approx")]
    if initial and structure.find("InitialUnknowns") is None:
        node = ElementTree.SubElement(structure, "InitialUnknowns")
        for i in initial:
            ElementTree.SubElement(node, "Unknown", index=str(i))
    ElementTree.indent(root, space="  ")
    return ElementTree.tostring(root, encoding="UTF-8", xml_declaration=True)


def rewrite_model_description(fmu, dependencies):
    """Replaces modelDescription.xml inside the FMU (a zip cannot be edited in place)."""
    mode = fmu.stat().st_mode
    with tempfile.NamedTemporaryFile(dir=fmu.parent, suffix=".fmu", delete=False) as tmp:
        tmp_path = Path(tmp.name)
    try:
        with zipfile.ZipFile(fmu) as src, zipfile.ZipFile(tmp_path, "w", zipfile.ZIP_DEFLATED) as dst:
            for item in src.infolist():
                data = src.read(item.filename)
                if item.filename == "modelDescription.xml":
                    data = fix_model_structure(data, dependencies)
                dst.writestr(item, data)
        shutil.move(tmp_path, fmu)
        fmu.chmod(mode)  # the temporary file was 0600
    finally:
        tmp_path.unlink(missing_ok=True)


def build(out):
    out = Path(out).resolve()
    out.mkdir(parents=True, exist_ok=True)
    built = []
    for name in SCRIPTS:
        script = HERE / name
        cls = slave_class(script)
        fmu = Path(FmuBuilder.build_FMU(script, dest=out, **OPTIONS))
        rewrite_model_description(fmu, getattr(cls, "output_dependencies", None))
        built.append(fmu)
    undeclared = out / "undeclared"
    undeclared.mkdir(exist_ok=True)
    for name in UNDECLARED:
        fmu = Path(FmuBuilder.build_FMU(HERE / name, dest=undeclared, **OPTIONS))
        # InitialUnknowns only: the outputs keep PythonFMU's "depends on every input".
        rewrite_model_description(fmu, None)
        built.append(fmu)
    return built


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--out", required=True, help="directory to write the FMUs into")
    a = p.parse_args()
    for fmu in build(a.out):
        print(fmu)


if __name__ == "__main__":
    main()
