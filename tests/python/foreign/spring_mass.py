"""A spring k from mass 1 to a second mass m2, written with PythonFMU (the rest of the
two-mass system).

    m2 x2'' = -k (x2 - x1 - L)         the spring's force on mass 2
    force   =  k (x2 - x1 - L)         the spring's force on mass 1 (an output)

Input `x1` (m, the position of mass 1, from mass.py). Outputs: `force` (N), a direct
function of the input (direct feedthrough: it depends on x1), and `x2`, `v2`, which are
states (dependencies="", written into ModelStructure by build_fmus.py).

doStep integrates exactly for x1 held over the step: mass 2 then oscillates about
x1 + L at w2 = sqrt(k / m2),

    e = x2 - x1 - L:  e(h) = e cos(w2 h) + (v2 / w2) sin(w2 h),
                      v2(h) = -e w2 sin(w2 h) + v2 cos(w2 h)

so the co-simulation error comes from the communication step alone.

Parameters: k (3 pi^2 N/m), m2 (3 kg), L (0 m, rest length), x0 (0.1 m) and v0 (0.2 m/s),
the initial position and velocity of mass 2. With mass.py's m = 1 kg at rest at 0 the
relative motion has w = sqrt(k (m1 + m2) / (m1 m2)) = 2 pi rad/s: see analytical.py.
"""

import math

from pythonfmu import Fmi2Causality, Fmi2Initial, Fmi2Slave, Fmi2Variability, Real


class SpringMass(Fmi2Slave):
    author = "robot-contact co-simulation project (foreign-model tests)"
    description = "Spring k from an input position x1 to a mass m2; outputs the force on mass 1"

    # force depends on x1 directly; mass 2's position and velocity are states.
    output_dependencies = {"force": ["x1"], "x2": [], "v2": []}

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.modelName = "spring_mass"
        self.values = {"k": 3.0 * math.pi ** 2, "m2": 3.0, "L": 0.0, "x0": 0.1, "v0": 0.2,
                       "x1": 0.0}
        self.x2 = 0.0
        self.v2 = 0.0
        self.started = False

        self._expose("k", "Spring stiffness, N/m", Fmi2Causality.parameter)
        self._expose("m2", "Mass 2, kg", Fmi2Causality.parameter)
        self._expose("L", "Spring rest length, m", Fmi2Causality.parameter)
        self._expose("x0", "Initial position of mass 2, m", Fmi2Causality.parameter)
        self._expose("v0", "Initial velocity of mass 2, m/s", Fmi2Causality.parameter)
        self._expose("x1", "Position of mass 1, m (held over a step)", Fmi2Causality.input)
        self.register_variable(Real(
            "force", causality=Fmi2Causality.output, variability=Fmi2Variability.continuous,
            initial=Fmi2Initial.calculated,
            description="Spring force on mass 1, k (x2 - x1 - L), N",
            getter=self.force))
        self.register_variable(Real(
            "x2", causality=Fmi2Causality.output, variability=Fmi2Variability.continuous,
            initial=Fmi2Initial.calculated, description="Position of mass 2, m",
            getter=lambda: self.x2 if self.started else self.values["x0"]))
        self.register_variable(Real(
            "v2", causality=Fmi2Causality.output, variability=Fmi2Variability.continuous,
            initial=Fmi2Initial.calculated, description="Velocity of mass 2, m/s",
            getter=lambda: self.v2 if self.started else self.values["v0"]))

    def _expose(self, name, text, causality):
        variability = (Fmi2Variability.continuous if causality == Fmi2Causality.input
                       else Fmi2Variability.fixed)
        self.register_variable(Real(
            name, causality=causality, variability=variability, description=text,
            getter=lambda: self.values[name],
            setter=lambda value: self.values.__setitem__(name, value)))

    def force(self):
        # Read at get time from the current input: the direct feedthrough.
        x2 = self.x2 if self.started else self.values["x0"]
        v = self.values
        return v["k"] * (x2 - v["x1"] - v["L"])

    def exit_initialization_mode(self):
        if not self.values["m2"] > 0.0 or not self.values["k"] >= 0.0:
            raise ValueError("m2 must be > 0 and k >= 0")
        self.x2 = self.values["x0"]
        self.v2 = self.values["v0"]
        self.started = True

    def do_step(self, current_time, step_size):
        v = self.values
        h = step_size
        w = math.sqrt(v["k"] / v["m2"])
        centre = v["x1"] + v["L"]
        e = self.x2 - centre
        if w == 0.0:
            # No spring: free flight.
            self.x2 = self.x2 + self.v2 * h
            return True
        c, s = math.cos(w * h), math.sin(w * h)
        # The exact solution of the oscillator about the held x1 + L.
        self.x2 = centre + e * c + (self.v2 / w) * s
        self.v2 = -e * w * s + self.v2 * c
        return True

    def _get_fmu_state(self):
        return {"values": dict(self.values), "x2": self.x2, "v2": self.v2,
                "started": self.started}

    def _set_fmu_state(self, state):
        self.values = dict(state["values"])
        self.x2, self.v2, self.started = state["x2"], state["v2"], state["started"]
