"""A point mass driven by a force, written with PythonFMU (mass 1 of the two-mass system).

    m x'' = F

Input `force` (N); outputs `x` (m) and `v` (m/s), which are states: they do NOT depend
directly on the input, and the FMU says so with dependencies="" in ModelStructure (written
by build_fmus.py, since PythonFMU 0.7.0 writes no dependencies attribute). Without that a
master sees force -> x -> (spring) -> force as an algebraic loop.

doStep integrates exactly for the force held over the step (the zero-order hold a
fixed-step master applies), so the co-simulation error comes from the communication step
alone:

    x(t + h) = x + v h + F h^2 / (2 m),   v(t + h) = v + F h / m

Parameters: m (1 kg), x0 (0 m), v0 (0 m/s). See analytical.py for the closed form of the
coupled system with spring_mass.py.
"""

from pythonfmu import Fmi2Causality, Fmi2Initial, Fmi2Slave, Fmi2Variability, Real


class PointMass(Fmi2Slave):
    author = "robot-contact co-simulation project (foreign-model tests)"
    description = "Point mass m x'' = F; outputs x, v are states (no direct feedthrough)"

    # Output -> the inputs it depends on directly; build_fmus.py writes these into
    # ModelStructure/Outputs. Empty: the position and velocity are states.
    output_dependencies = {"x": [], "v": []}

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.modelName = "point_mass"
        self.values = {"m": 1.0, "x0": 0.0, "v0": 0.0, "force": 0.0}
        # The state; taken from x0, v0 when initialization ends (the master may set the
        # parameters up to then).
        self.x = 0.0
        self.v = 0.0
        self.started = False

        self._expose("m", "Mass, kg", Fmi2Causality.parameter, Fmi2Variability.fixed)
        self._expose("x0", "Initial position, m", Fmi2Causality.parameter, Fmi2Variability.fixed)
        self._expose("v0", "Initial velocity, m/s", Fmi2Causality.parameter, Fmi2Variability.fixed)
        self._expose("force", "Force on the mass, N (held over a step)",
                     Fmi2Causality.input, Fmi2Variability.continuous)
        self.register_variable(Real(
            "x", causality=Fmi2Causality.output, variability=Fmi2Variability.continuous,
            initial=Fmi2Initial.calculated, description="Position, m",
            getter=lambda: self.x if self.started else self.values["x0"]))
        self.register_variable(Real(
            "v", causality=Fmi2Causality.output, variability=Fmi2Variability.continuous,
            initial=Fmi2Initial.calculated, description="Velocity, m/s",
            getter=lambda: self.v if self.started else self.values["v0"]))

    def _expose(self, name, text, causality, variability):
        self.register_variable(Real(
            name, causality=causality, variability=variability, description=text,
            getter=lambda: self.values[name],
            setter=lambda value: self.values.__setitem__(name, value)))

    def exit_initialization_mode(self):
        if not self.values["m"] > 0.0:
            raise ValueError(f"m = {self.values['m']}: must be > 0")
        self.x = self.values["x0"]
        self.v = self.values["v0"]
        self.started = True

    def do_step(self, current_time, step_size):
        h = step_size
        a = self.values["force"] / self.values["m"]
        # Exact for a force constant over the step: no integration error of our own.
        self.x = self.x + self.v * h + 0.5 * a * h * h
        self.v = self.v + a * h
        return True

    # PythonFMU's default FMU state holds the variables' values only, not x, v.
    def _get_fmu_state(self):
        return {"values": dict(self.values), "x": self.x, "v": self.v, "started": self.started}

    def _set_fmu_state(self, state):
        self.values = dict(state["values"])
        self.x, self.v, self.started = state["x"], state["v"], state["started"]
