"""A counter that ends its own run, written with PythonFMU (the master's terminate test).

Every step adds one to `count` until `count` reaches `limit`; the step after that is
refused with a terminate request: PythonFMU answers fmi2DoStep with fmi2Discard (do_step
returned False) and fmi2GetBooleanStatus(fmi2Terminated) with true, its
fmi2LastSuccessfulTime the start of that step (FMI 2.0 §4.2.3). A master that honours it
ends the run there, its last row at that time.

    count  (Integer output)  steps taken
    level  (Real output)     count / 4 (exact in binary)
    full   (Boolean output)  count == limit
    limit  (Integer parameter, 7)

DefaultExperiment 0..2 s, stepSize 0.1 s: the run ends at t = 0.7 s, long before 2 s.
"""

from pythonfmu import Boolean, Fmi2Causality, Fmi2Slave, Fmi2Variability, Integer, Real
from pythonfmu.default_experiment import DefaultExperiment


class TerminatingCounter(Fmi2Slave):
    author = "robot-contact co-simulation project (foreign-model tests)"
    description = "Counts steps and asks to terminate once count reaches limit"
    default_experiment = DefaultExperiment(start_time=0.0, stop_time=2.0, step_size=0.1)
    # No inputs: nothing to depend on.
    output_dependencies = {"count": [], "level": [], "full": []}

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.modelName = "terminating_counter"
        self.count = 0
        self.limit = 7
        self.register_variable(Integer(
            "count", causality=Fmi2Causality.output, variability=Fmi2Variability.discrete,
            description="Steps taken", getter=lambda: self.count))
        self.register_variable(Real(
            "level", causality=Fmi2Causality.output, variability=Fmi2Variability.discrete,
            description="count / 4", getter=lambda: self.count / 4))
        self.register_variable(Boolean(
            "full", causality=Fmi2Causality.output, variability=Fmi2Variability.discrete,
            description="count has reached limit", getter=lambda: self.count == self.limit))
        self.register_variable(Integer(
            "limit", causality=Fmi2Causality.parameter, variability=Fmi2Variability.fixed,
            description="The count after which the FMU asks to terminate",
            getter=lambda: self.limit, setter=lambda v: setattr(self, "limit", v)))

    def do_step(self, current_time, step_size):
        if self.count >= self.limit:
            return False  # PythonFMU: fmi2Discard, fmi2Terminated true
        self.count += 1
        return True

    def _get_fmu_state(self):
        return {"count": self.count, "limit": self.limit}

    def _set_fmu_state(self, state):
        self.count, self.limit = state["count"], state["limit"]
