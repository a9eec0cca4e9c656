"""A cubic static map written with PythonFMU: the other half of the algebraic loop.

    y = c u + d u^3 + e

Input `u`, output `y`, which depends directly on `u` (direct feedthrough). No state and
no time dependence.

Parameters: c = 0.5, d = -0.1, e = 0.6. With d < 0 and a > 0 in gain_a.py the loop
equation has exactly one real root at every t (analytical.py), and near it the loop's
fixed-point map is a contraction, so both Newton and plain iteration find it.
"""

from pythonfmu import Fmi2Causality, Fmi2Initial, Fmi2Slave, Fmi2Variability, Real


class CubicB(Fmi2Slave):
    author = "robot-contact co-simulation project (foreign-model tests)"
    description = "y = c u + d u^3 + e (direct feedthrough, static)"

    output_dependencies = {"y": ["u"]}

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.modelName = "cubic_b"
        self.values = {"c": 0.5, "d": -0.1, "e": 0.6, "u": 0.0}
        for name, text in [("c", "Linear coefficient c"), ("d", "Cubic coefficient d"),
                           ("e", "Offset e")]:
            self._expose(name, text, Fmi2Causality.parameter, Fmi2Variability.fixed)
        self._expose("u", "Input u", Fmi2Causality.input, Fmi2Variability.continuous)
        self.register_variable(Real(
            "y", causality=Fmi2Causality.output, variability=Fmi2Variability.continuous,
            initial=Fmi2Initial.calculated, description="y = c u + d u^3 + e",
            getter=self.y))

    def _expose(self, name, text, causality, variability):
        self.register_variable(Real(
            name, causality=causality, variability=variability, description=text,
            getter=lambda: self.values[name],
            setter=lambda value: self.values.__setitem__(name, value)))

    def y(self):
        v = self.values
        u = v["u"]
        return v["c"] * u + v["d"] * u * u * u + v["e"]

    def do_step(self, current_time, step_size):
        # Static: nothing to advance.
        return True

    def _get_fmu_state(self):
        return {"values": dict(self.values)}

    def _set_fmu_state(self, state):
        self.values = dict(state["values"])
