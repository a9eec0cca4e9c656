"""An affine, time-varying gain written with PythonFMU: one half of an algebraic loop.

    y = a u + b(t),   b(t) = b0 + b1 t

Input `u`, output `y`, which depends directly on `u` (direct feedthrough; the FMI default
when ModelStructure gives no dependencies, and build_fmus.py writes it out explicitly).
t is the FMU's own time: the start time of fmi2SetupExperiment plus the steps taken, so
the loop's solution moves from one communication point to the next.

Parameters: a = 0.5, b0 = 0.5, b1 = 0.5 (1/s). Connected with cubic_b.py as
y_a -> u_b and y_b -> u_a; the loop's solution is in analytical.py.
"""

from pythonfmu import Fmi2Causality, Fmi2Initial, Fmi2Slave, Fmi2Variability, Real


class GainA(Fmi2Slave):
    author = "robot-contact co-simulation project (foreign-model tests)"
    description = "y = a u + b0 + b1 t (direct feedthrough, time-varying)"

    output_dependencies = {"y": ["u"]}

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.modelName = "gain_a"
        self.values = {"a": 0.5, "b0": 0.5, "b1": 0.5, "u": 0.0}
        self.time = 0.0
        for name, text in [("a", "Gain a"), ("b0", "Offset b0"), ("b1", "Offset rate b1, 1/s")]:
            self._expose(name, text, Fmi2Causality.parameter, Fmi2Variability.fixed)
        self._expose("u", "Input u", Fmi2Causality.input, Fmi2Variability.continuous)
        self.register_variable(Real(
            "y", causality=Fmi2Causality.output, variability=Fmi2Variability.continuous,
            initial=Fmi2Initial.calculated, description="y = a u + b0 + b1 t",
            getter=self.y))

    def _expose(self, name, text, causality, variability):
        self.register_variable(Real(
            name, causality=causality, variability=variability, description=text,
            getter=lambda: self.values[name],
            setter=lambda value: self.values.__setitem__(name, value)))

    def y(self):
        v = self.values
        return v["a"] * v["u"] + (v["b0"] + v["b1"] * self.time)

    def setup_experiment(self, start_time, stop_time=None, tolerance=None):
        self.time = start_time

    def do_step(self, current_time, step_size):
        self.time = current_time + step_size
        return True

    def _get_fmu_state(self):
        return {"values": dict(self.values), "time": self.time}

    def _set_fmu_state(self, state):
        self.values = dict(state["values"])
        self.time = state["time"]
