"""A Kelvin-Voigt wall written with PythonFMU: a foreign stand-in for our environment FMU.

Nobody on the team wrote this against our Rust code; it is written from docs/model.md §3
and from what models/fmu-environment/src/lib.rs and models/physics/src/{environment,contact}.rs do, so
that `robot + controller + kelvin_voigt_wall` run with held inputs (only the connections of
docs/model.md §6; no `law.*` interface model, which this FMU does not publish) gives the
same numbers as `robot + controller + environment`.

The interface is the part of the environment's that the master connects and that the
scenario `fixed-rigid` sets (study/system/src/lib.rs): inputs tip.x, tip.y, tip.vx, tip.vy;
outputs force.fx, force.fy (F on the tool), penetration, plus force.normal, inContact and
power; parameters wall.model (Integer), wall.k, wall.d (Real), disturbance.enabled
(Boolean), and the other environment parameters with the same names, types and defaults.

The law, for delta = tip.x - wall.x and delta' = tip.vx:

    push   = K delta + D delta'            (wall.model 2; K delta for 1, 0 for 0)
    mode   = free     if delta <= 0 (or NaN)
             clipped  if push <= 0         (the wall would pull: it lets go)
             pushing  otherwise
    Fn     = push while pushing, else 0
    d(t)   = A sin(2 pi t / T + phi) + B   if disturbance.enabled, added to Fn while in
                                           contact (gating 0) or always (gating 1)
    Ft     = -mu max(Fn + d, 0) tanh(vy / vEps)   only in contact and when mu != 0
    force  = (-(Fn + d), Ft),  power = force . v

It has no state: the outputs are computed when they are read, from the inputs as they are
then and the FMU's time (the disturbance is a function of time), exactly as our
environment computes them lazily at fmi2Get* time. wall.model 3 (Hunt-Crossley) is not
implemented here and is refused at fmi2ExitInitializationMode.
"""

import math

from pythonfmu import (Boolean, Fmi2Causality, Fmi2Initial, Fmi2Slave, Fmi2Variability,
                       Integer, Real)

# The names docs/model.md §10 gives, with the types and defaults of our environment
# (modelDescription/environment.xml): a master setting them must find the same variables.
PARAMETERS_REAL = [
    ("wall.x", 0.5, "Position of the wall surface (the wall occupies x > wall.x), m"),
    ("wall.k", 1e6, "Wall stiffness K_env, N/m"),
    ("wall.d", 1e2, "Wall damping D_env of the Kelvin-Voigt model, N.s/m"),
    ("disturbance.A", 10.0, "Disturbance amplitude A of d(t) = A sin(2 pi t / T + phi) + B, N"),
    ("disturbance.B", 50.0, "Disturbance offset B, N"),
    ("disturbance.T", 22.0, "Disturbance period T (> 0), s"),
    ("disturbance.phi", 0.0, "Disturbance phase phi, rad"),
    ("friction.mu", 0.0, "Tangential friction coefficient mu (0: frictionless wall)"),
    ("friction.vEps", 1e-3, "Velocity scale v_eps of the tanh friction law (> 0), m/s"),
]
PARAMETERS_INTEGER = [
    ("wall.model", 2, "Normal contact law: 0 none, 1 elastic, 2 kelvin-voigt (3 is refused)"),
    ("disturbance.gating", 0, "Where the disturbance acts: 0 only while in contact, 1 always"),
]
PARAMETERS_BOOLEAN = [
    ("disturbance.enabled", False, "Switches the normal disturbance d(t) on"),
]
# Our environment's input start values: the robot's initial tip (docs/model.md §2.4).
INPUTS = [
    ("tip.x", 0.3649, "Tool tip position along the wall normal, m"),
    ("tip.y", 0.3418, "Tool tip position along the wall, m"),
    ("tip.vx", 0.0, "Tool tip velocity along the wall normal, m/s"),
    ("tip.vy", 0.0, "Tool tip velocity along the wall, m/s"),
]
OUTPUTS_REAL = [
    ("force.fx", "Normal contact force on the tool, -(Fn + d), N"),
    ("force.fy", "Tangential friction force on the tool, N"),
    ("force.normal", "Normal force Fn + d (d counted where it applies), N"),
    ("penetration", "Penetration delta = tip.x - wall.x (negative: in free space), m"),
    ("power", "Power F . v delivered by the wall to the tool, W"),
]


class KelvinVoigtWall(Fmi2Slave):
    author = "robot-contact co-simulation project (foreign-model tests)"
    description = ("Kelvin-Voigt wall at x = wall.x with optional sinusoidal normal "
                   "disturbance and tanh friction; a PythonFMU stand-in for the environment FMU")

    # Read by build_fmus.py, which writes them into ModelStructure (PythonFMU 0.7.0 writes
    # no dependencies attribute). The default, "every input", is right here: every output
    # is a direct-feedthrough function of the tip inputs. None keeps that default.
    output_dependencies = None

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        # The modelIdentifier (and the FMU's file name) comes from modelName.
        self.modelName = "kelvin_voigt_wall"
        # Values by FMI name: the names hold dots, which cannot be Python attributes.
        self.values = {}
        self.time = 0.0
        for name, start, text in PARAMETERS_REAL:
            self._expose(Real, name, start, text, Fmi2Causality.parameter, Fmi2Variability.fixed)
        for name, start, text in PARAMETERS_INTEGER:
            self._expose(Integer, name, start, text, Fmi2Causality.parameter, Fmi2Variability.fixed)
        for name, start, text in PARAMETERS_BOOLEAN:
            self._expose(Boolean, name, start, text, Fmi2Causality.parameter, Fmi2Variability.fixed)
        for name, start, text in INPUTS:
            self._expose(Real, name, start, text, Fmi2Causality.input, Fmi2Variability.continuous)
        for name, text in OUTPUTS_REAL:
            # Outputs have no setter: a getter computes them from the inputs when read.
            self.register_variable(Real(
                name, causality=Fmi2Causality.output, variability=Fmi2Variability.continuous,
                initial=Fmi2Initial.calculated, description=text,
                getter=lambda name=name: self.contact()[name]))
        # A Boolean cannot be continuous in FMI 2.0.
        self.register_variable(Boolean(
            "inContact", causality=Fmi2Causality.output, variability=Fmi2Variability.discrete,
            initial=Fmi2Initial.calculated, description="True while penetration > 0",
            getter=lambda: self.contact()["inContact"]))

    def _expose(self, kind, name, start, text, causality, variability):
        self.values[name] = start
        self.register_variable(kind(
            name, causality=causality, variability=variability, description=text,
            getter=lambda: self.values[name],
            setter=lambda value: self.values.__setitem__(name, value)))

    # --- FMI calls ---------------------------------------------------------------------

    def setup_experiment(self, start_time, stop_time=None, tolerance=None):
        # The disturbance is a function of absolute time: start where the master says.
        self.time = start_time

    def exit_initialization_mode(self):
        model = self.values["wall.model"]
        if model not in (0, 1, 2):
            # An exception is how PythonFMU reports a failure (the call returns fmi2Fatal).
            raise ValueError(f"wall.model = {model}: this wall implements 0 (none), "
                             "1 (elastic) and 2 (kelvin-voigt) only")
        if not self.values["friction.vEps"] > 0.0:
            raise ValueError("friction.vEps must be > 0")
        if self.values["disturbance.enabled"] and not self.values["disturbance.T"] > 0.0:
            raise ValueError("disturbance.T must be > 0")

    def do_step(self, current_time, step_size):
        # No state to integrate; the outputs at the new time follow from the inputs the
        # master sets next, read lazily by contact().
        self.time = current_time + step_size
        return True

    # The master's step control saves and restores the FMU: the time is the only thing
    # besides the variables (PythonFMU's default state holds the variables only).
    def _get_fmu_state(self):
        return {"values": dict(self.values), "time": self.time}

    def _set_fmu_state(self, state):
        self.values = dict(state["values"])
        self.time = state["time"]

    # --- the law -----------------------------------------------------------------------

    def contact(self):
        """Every output at the current inputs and time, in the order our environment
        computes them (models/physics/src/environment.rs contact_in, contact.rs contact_output),
        so that the floating-point results are the same, not merely close."""
        v = self.values
        penetration = v["tip.x"] - v["wall.x"]
        rate = v["tip.vx"]
        model = v["wall.model"]
        if model == 2:
            push = v["wall.k"] * penetration + v["wall.d"] * rate
        elif model == 1:
            push = v["wall.k"] * penetration
        else:
            push = 0.0

        # The mode from the signs of the two guards. delta = 0 is not contact. A NaN push
        # counts as pushing so that it reaches the output instead of being clipped away.
        if math.isnan(penetration) or penetration <= 0.0:
            mode = "free"
        elif push <= 0.0:
            mode = "clipped"
        else:
            mode = "pushing"
        in_contact = mode != "free"

        # The disturbance pushes the tool out of the wall, at the contact interface only
        # (gating 0) or everywhere (gating 1). It is added after the wall's clip: the clip
        # is the wall's own (a wall letting go still transmits the disturbance).
        gated = v["disturbance.gating"] == 0
        if v["disturbance.enabled"] and (in_contact or not gated):
            d = (v["disturbance.A"]
                 * math.sin(math.tau * self.time / v["disturbance.T"] + v["disturbance.phi"])
                 + v["disturbance.B"])
        else:
            d = 0.0

        wall = push if mode == "pushing" else 0.0
        normal = wall + d
        # Friction needs a surface, and its normal load is taken as >= 0 so that a pulling
        # disturbance never propels the tool.
        mu = v["friction.mu"]
        if in_contact and mu != 0.0:
            # Written as a comparison, not max(), so that a NaN load gives 0 as Rust's
            # f64::max(NaN, 0.0) does.
            load = normal if normal > 0.0 else 0.0
            tangential = -mu * load * math.tanh(v["tip.vy"] / v["friction.vEps"])
        else:
            tangential = 0.0
        fx, fy = -normal, tangential
        return {
            "force.fx": fx,
            "force.fy": fy,
            "force.normal": normal,
            "penetration": penetration,
            "power": fx * v["tip.vx"] + fy * v["tip.vy"],
            "inContact": in_contact,
        }
