"""A staircase counted in steps, written with PythonFMU (the master's 0.2 s default step).

    k      (Integer output)  steps taken
    y      (Real output)     k / 2 (exact in binary)
    short  (Boolean output)  the last step was shorter than stepSize (a master that ends
                             a stop time off the step grid with one shorter step)

DefaultExperiment 0..3.1 s, stepSize 0.2 s: fifteen steps of 0.2 s and one of 0.1 s, which
the FMU takes (canHandleVariableCommunicationStepSize, PythonFMU's default).
"""

from pythonfmu import Boolean, Fmi2Causality, Fmi2Slave, Fmi2Variability, Integer, Real
from pythonfmu.default_experiment import DefaultExperiment


class Ramp(Fmi2Slave):
    author = "robot-contact co-simulation project (foreign-model tests)"
    description = "A staircase of steps taken; says whether the last one was shorter"
    default_experiment = DefaultExperiment(start_time=0.0, stop_time=3.1, step_size=0.2)
    output_dependencies = {"k": [], "y": [], "short": []}

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.modelName = "ramp"
        self.k = 0
        self.short = False
        self.register_variable(Integer(
            "k", causality=Fmi2Causality.output, variability=Fmi2Variability.discrete,
            getter=lambda: self.k))
        self.register_variable(Real(
            "y", causality=Fmi2Causality.output, variability=Fmi2Variability.discrete,
            getter=lambda: self.k / 2))
        self.register_variable(Boolean(
            "short", causality=Fmi2Causality.output, variability=Fmi2Variability.discrete,
            getter=lambda: self.short))

    def do_step(self, current_time, step_size):
        self.k += 1
        self.short = step_size < 0.15
        return True

    def _get_fmu_state(self):
        return {"k": self.k, "short": self.short}

    def _set_fmu_state(self, state):
        self.k, self.short = state["k"], state["short"]
