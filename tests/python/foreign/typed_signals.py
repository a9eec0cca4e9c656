"""String, Integer and Boolean inputs, outputs and parameters, written with PythonFMU.

Every step (k = steps taken so far):

    text   (String output)   f"{prefix}{label} #{k}, \"{k % 3}\""  (a comma and quotes,
                             so that a CSV writer has to quote it)
    total  (Integer output)  offset + n * k
    odd    (Boolean output)  (k is odd) != flag
    ratio  (Real output)     k / 8 (exact in binary)

    label  (String input, "in")      n (Integer input, 3)      flag (Boolean input, false)
    prefix (String parameter, "run ")                          offset (Integer parameter, 0)

The outputs are computed when a step ends, from the inputs held over it, so none depends
directly on an input (dependencies=""). DefaultExperiment 0..0.5 s, stepSize 0.01 s. The
first step logs one message, of category logStatusWarning (the step still ends OK).
"""

from pythonfmu import (Boolean, Fmi2Causality, Fmi2Slave, Fmi2Variability, Integer, Real,
                       String)
from pythonfmu.enums import Fmi2Status
from pythonfmu.default_experiment import DefaultExperiment


class TypedSignals(Fmi2Slave):
    author = "robot-contact co-simulation project (foreign-model tests)"
    description = "String, Integer and Boolean inputs and outputs"
    default_experiment = DefaultExperiment(start_time=0.0, stop_time=0.5, step_size=0.01)
    output_dependencies = {"text": [], "total": [], "odd": [], "ratio": []}

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.modelName = "typed_signals"
        self.k = 0
        self.inputs = {"label": "in", "n": 3, "flag": False, "prefix": "run ", "offset": 0}
        self.outputs = {}
        self._compute()
        for name, kind, causality, variability in [
                ("label", String, Fmi2Causality.input, Fmi2Variability.discrete),
                ("n", Integer, Fmi2Causality.input, Fmi2Variability.discrete),
                ("flag", Boolean, Fmi2Causality.input, Fmi2Variability.discrete),
                ("prefix", String, Fmi2Causality.parameter, Fmi2Variability.fixed),
                ("offset", Integer, Fmi2Causality.parameter, Fmi2Variability.fixed)]:
            self.register_variable(kind(
                name, causality=causality, variability=variability,
                getter=lambda name=name: self.inputs[name],
                setter=lambda value, name=name: self.inputs.__setitem__(name, value)))
        for name, kind in [("text", String), ("total", Integer), ("odd", Boolean),
                           ("ratio", Real)]:
            self.register_variable(kind(
                name, causality=Fmi2Causality.output, variability=Fmi2Variability.discrete,
                getter=lambda name=name: self.outputs[name]))

    def _compute(self):
        i, k = self.inputs, self.k
        self.outputs = {
            "text": f'{i["prefix"]}{i["label"]} #{k}, "{k % 3}"',
            "total": i["offset"] + i["n"] * k,
            "odd": (k % 2 == 1) != bool(i["flag"]),
            "ratio": k / 8,
        }

    def exit_initialization_mode(self):
        self._compute()

    def do_step(self, current_time, step_size):
        self.k += 1
        self._compute()
        if self.k == 1:
            # One message, for a master's --log: category logStatusWarning.
            self.log("the first step is taken", Fmi2Status.warning)
        return True

    def _get_fmu_state(self):
        return {"k": self.k, "inputs": dict(self.inputs), "outputs": dict(self.outputs)}

    def _set_fmu_state(self, state):
        self.k, self.inputs, self.outputs = state["k"], state["inputs"], state["outputs"]
