"""SSP archives of the foreign test systems, for masters that run an SSP (cosim run).

    python tests/python/foreign/build_ssps.py --fmus DIR [--dist dist] --out DIR

DIR holds the FMUs of build_fmus.py. Writes, printing the paths:

    robot_kelvin_voigt_wall.ssp  dist/robot-contact.ssp with the environment component's
                                 FMU replaced by kelvin_voigt_wall.fmu and the interface
                                 model connections environment.law.* -> robot.law.* (and
                                 the environment's law.* connectors) left out, since the
                                 wall has no such outputs; its parameter sets (.ssv,
                                 fixed-rigid among them) are kept. Run it with held inputs.
    mass_spring.ssp              point_mass (component mass1) + spring_mass (spring):
                                 mass1.x -> spring.x1, spring.force -> mass1.force.
    algebraic_loop.ssp           gain_a (a) + cubic_b (b): a.y -> b.u, b.y -> a.u; a master
                                 that does not solve loops must refuse it.
    undeclared_mass_spring.ssp   mass_spring.ssp with the FMUs of undeclared/ (no
                                 `dependencies`: a loop on paper), and a parameter set
                                 soft.ssv (spring.k = SOFT_K, spring.x0 = SOFT_X0).

The new systems have a DefaultExperiment of 0..2 s and a 1 ms fixed-step annotation.
"""

import argparse
import math
import re
import zipfile
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[2]

SSD_HEAD = """<?xml version="1.0" encoding="UTF-8"?>
<ssd:SystemStructureDescription xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription" xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon" xmlns:oms="https://raw.githubusercontent.com/OpenModelica/OMSimulator/master/schema/oms.xsd" version="1.0" name="{name}">
  <ssd:System name="{name}">
    <ssd:Elements>
"""
SSD_TAIL = """    </ssd:Connections>
    <ssd:Annotations>
      <ssc:Annotation type="org.openmodelica">
        <oms:Annotations>
          <oms:SimulationInformation>
            <oms:FixedStepMaster description="oms-ma" stepSize="0.001"/>
          </oms:SimulationInformation>
        </oms:Annotations>
      </ssc:Annotation>
    </ssd:Annotations>
  </ssd:System>
  <ssd:DefaultExperiment startTime="0" stopTime="2"/>
</ssd:SystemStructureDescription>
"""


def ssd(name, components, connections):
    """components: [(instance, fmu file, [(connector, kind)])]; connections: [(from, out, to, in)]."""
    text = SSD_HEAD.format(name=name)
    for instance, fmu, connectors in components:
        text += (f'      <ssd:Component name="{instance}" type="application/x-fmu-sharedlibrary" '
                 f'source="resources/{fmu}">\n        <ssd:Connectors>\n')
        for connector, kind in connectors:
            text += (f'          <ssd:Connector name="{connector}" kind="{kind}">\n'
                     f'            <ssc:Real/>\n          </ssd:Connector>\n')
        text += "        </ssd:Connectors>\n      </ssd:Component>\n"
    text += "    </ssd:Elements>\n    <ssd:Connections>\n"
    for a, out, b, inp in connections:
        text += (f'      <ssd:Connection startElement="{a}" startConnector="{out}" '
                 f'endElement="{b}" endConnector="{inp}"/>\n')
    return text + SSD_TAIL


def write_ssp(path, ssd_text, resources, parameter_sets=None):
    """parameter_sets: {file name: .ssv text}, at the archive's root."""
    with zipfile.ZipFile(path, "w", zipfile.ZIP_DEFLATED) as z:
        z.writestr("SystemStructure.ssd", ssd_text)
        for name, data in resources.items():
            z.writestr(f"resources/{name}", data)
        for name, text in (parameter_sets or {}).items():
            z.writestr(name, text)
    return path


# The parameter set of the undeclared pair: a softer spring and another start.
SOFT_K = 2.0 * math.pi ** 2
SOFT_X0 = 0.05


def parameter_set(name, reals):
    """An .ssv of Real parameters {name: value} (repr: the value read back exactly)."""
    rows = "".join(f'    <ssv:Parameter name="{n}"><ssv:Real value="{v!r}"/></ssv:Parameter>\n'
                   for n, v in reals.items())
    return ('<?xml version="1.0" encoding="UTF-8"?>\n'
            '<ssv:ParameterSet xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues" '
            f'version="1.0" name="{name}">\n  <ssv:Parameters>\n{rows}  </ssv:Parameters>\n'
            '</ssv:ParameterSet>\n')


def wall_system(dist_ssp, wall_fmu, out):
    """The paper's system with the wall as its environment and no law.* connections."""
    with zipfile.ZipFile(dist_ssp) as z:
        entries = {i.filename: z.read(i.filename) for i in z.infolist() if not i.is_dir()}
    text = entries.pop("SystemStructure.ssd").decode("utf-8")
    start = text.index('<ssd:Component name="environment"')
    end = text.index("</ssd:Component>", start)
    component = text[start:end]
    # The wall publishes no interface model: drop the environment's law.* connectors...
    component = re.sub(r'\s*<ssd:Connector name="law\.[^"]*" kind="output">.*?</ssd:Connector>',
                       "", component, flags=re.S)
    component = component.replace('source="resources/environment.fmu"',
                                  'source="resources/kelvin_voigt_wall.fmu"')
    text = text[:start] + component + text[end:]
    # ...and the connections that carried them (the robot's law.valid input then keeps its
    # default, false: the robot holds contact.* over a step).
    text = re.sub(r'\s*<ssd:Connection startElement="environment" startConnector="law\.[^"]*"[^>]*/>',
                  "", text)
    entries.pop("resources/environment.fmu")
    entries["resources/kelvin_voigt_wall.fmu"] = wall_fmu.read_bytes()
    entries = {k.removeprefix("resources/"): v for k, v in entries.items()}
    return write_ssp(out, text, entries)


# The two masses of mass_spring.ssp and undeclared_mass_spring.ssp, and their wiring.
MASS_SPRING = [
    ("mass1", "point_mass.fmu", [("force", "input"), ("x", "output"), ("v", "output")]),
    ("spring", "spring_mass.fmu", [("x1", "input"), ("force", "output"), ("x2", "output"),
                                   ("v2", "output")])]
MASS_SPRING_WIRES = [("mass1", "x", "spring", "x1"), ("spring", "force", "mass1", "force")]


def build(fmus, dist, out):
    fmus, out = Path(fmus).resolve(), Path(out).resolve()
    out.mkdir(parents=True, exist_ok=True)
    built = [wall_system(Path(dist) / "robot-contact.ssp", fmus / "kelvin_voigt_wall.fmu",
                         out / "robot_kelvin_voigt_wall.ssp")]
    for name, folder, sets in [
            ("mass_spring", fmus, None),
            ("undeclared_mass_spring", fmus / "undeclared",
             {"soft.ssv": parameter_set("soft", {"spring.k": SOFT_K, "spring.x0": SOFT_X0})})]:
        built.append(write_ssp(out / f"{name}.ssp", ssd(name, MASS_SPRING, MASS_SPRING_WIRES),
                               {f: (folder / f).read_bytes()
                                for f in ["point_mass.fmu", "spring_mass.fmu"]},
                               sets))
    built.append(write_ssp(out / "algebraic_loop.ssp", ssd(
        "algebraic_loop",
        [("a", "gain_a.fmu", [("u", "input"), ("y", "output")]),
         ("b", "cubic_b.fmu", [("u", "input"), ("y", "output")])],
        [("a", "y", "b", "u"), ("b", "y", "a", "u")]),
        {f: (fmus / f).read_bytes() for f in ["gain_a.fmu", "cubic_b.fmu"]}))
    return built


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--fmus", required=True, help="the FMUs of build_fmus.py")
    p.add_argument("--dist", default=str(ROOT / "dist"), help="where robot-contact.ssp is")
    p.add_argument("--out", required=True)
    a = p.parse_args()
    for path in build(a.fmus, a.dist, a.out):
        print(path)


if __name__ == "__main__":
    main()
