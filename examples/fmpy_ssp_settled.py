"""FMPy's `simulate_ssp` with its start-up settled.

FMPy 0.3.32's `fmpy.ssp.simulation.simulate_ssp` starts every connector at 0.0 and reads
no output before the first step, so over the first step the controller sees q = 0 (a
stretched arm) and the environment a tip at the origin; at a step of 1 ms the torque
model the controller then publishes kicks the arm (tests/python/test_ssp.py measures
what that moves). Inside a `with settled_start(ssp):` block, `simulate_ssp` first carries
every connection's source value at the start time to its target, as an FMI 2.0
co-simulation master does before its first step; the rest is simulate_ssp's own loop.

    from fmpy.ssp.simulation import simulate_ssp
    with settled_start("dist/robot-contact.ssp"):
        result = simulate_ssp("dist/robot-contact.ssp", stop_time=2.0, step_size=1e-3,
                              parameter_set=...)
"""

from unittest import mock

import fmpy.ssp.simulation as sim
from fmpy.ssp.ssd import read_ssd


def settled_start(ssp):
    """simulate_ssp with its start-up replaced: before the first step every connection
    carries its source's value at the start time (three passes, the depth of the
    system's dependency chain), as a master settles its connections before the first
    step, instead of 0.0. Everything else is simulate_ssp's own loop."""
    components = {}
    original_instantiate, original_step = sim.instantiate_fmu, sim.do_step

    def instantiate(component, *args, **kwargs):
        original_instantiate(component, *args, **kwargs)
        components[component.name] = component

    def do_step(component, time, step_size):
        if components.pop("__unsettled__", None) is not None:
            for _ in range(3):
                for c in links:
                    source = components[c.startElement]
                    target = components[c.endElement]
                    value = sim.get_value(source, c.startConnector)
                    sim.set_value(target, c.endConnector, value)
                    for connector in target.connectors:
                        if connector.name == c.endConnector and connector.kind == "input":
                            connector.value = value
        return original_step(component, time, step_size)

    links = read_ssd(str(ssp)).system.connections
    components["__unsettled__"] = True
    return mock.patch.multiple(sim, instantiate_fmu=instantiate, do_step=do_step)
