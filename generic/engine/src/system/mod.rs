//! A loaded system and the coupling of its FMUs: every FMU instantiated, its connections
//! checked and compiled into a settling plan, the variables it records chosen. What every
//! algorithm (`crate::algorithm`) drives: initialize, settle the signals at a point, step
//! every FMU, save and restore their states, read the recorded row, terminate.

mod assignment;
mod compile;
mod plan;
mod recorded;
mod spec;
mod states;
mod stepping;
mod wiring;

pub use assignment::{Assignment, ParamValue, apply, convert};
pub use recorded::{Column, Columns, Recording};
pub use spec::{Affine, Connection, SystemSpec};
pub(crate) use states::States;
pub(crate) use stepping::StepOutcome;
pub use stepping::Termination;

use crate::MasterError;
use crate::call::check;
use crate::fmu::{Fmu, Loading};
use crate::interrupt::Interrupt;
use crate::loops::Loops;
use plan::Plan;
use recorded::Recorder;

/// A loaded, connected system ready to run.
pub struct System {
    pub fmus: Vec<Fmu>,
    plan: Plan,
    recorder: Recorder,
    /// The tolerance every FMU is given in `fmi2SetupExperiment` (None: undefined).
    tolerance: Option<f64>,
    /// What the user should know of how the system was loaded (a loop solved).
    warnings: Vec<String>,
    /// Looked at after every step: a run stops at the end of the step it is in.
    interrupt: Interrupt,
}

impl System {
    /// Loads every FMU of `spec` and plans the settling order from the connections; an
    /// algebraic loop is refused.
    pub fn load(spec: &SystemSpec) -> Result<System, MasterError> {
        Self::load_with(spec, Loops::Refuse)
    }

    /// [`System::load`], with algebraic loops refused or solved as `loops` says.
    pub fn load_with(spec: &SystemSpec, loops: Loops) -> Result<System, MasterError> {
        Self::load_as(spec, loops, &Loading::default())
    }

    /// [`System::load_with`], every FMU loaded as `loading` says (its logging, the
    /// Python runtime a PythonFMU binary is given).
    pub fn load_as(
        spec: &SystemSpec,
        loops: Loops,
        loading: &Loading,
    ) -> Result<System, MasterError> {
        let mut fmus = Vec::new();
        for (name, path) in &spec.components {
            if fmus.iter().any(|f: &Fmu| &f.name == name) {
                return Err(MasterError(format!(
                    "component name '{name}' is used twice"
                )));
            }
            let fmu = Fmu::load_as(name, path, loading)?;
            // An FMU that may be instantiated once per process cannot be a component twice.
            let once = fmu
                .model_description
                .coSimulation
                .as_ref()
                .is_some_and(|c| c.canBeInstantiatedOnlyOncePerProcess);
            if let Some(other) = fmus
                .iter()
                .find(|f: &&Fmu| once && f.model_description.guid == fmu.model_description.guid)
            {
                return Err(MasterError(format!(
                    "components '{}' and '{name}' are the same FMU ({}), which declares canBeInstantiatedOnlyOncePerProcess",
                    other.name, fmu.model_description.modelName
                )));
            }
            fmus.push(fmu);
        }
        let (links, wires) = wiring::wire(&fmus, &spec.connections)?;
        let (plan, warnings) = Plan::new(&fmus, &links, &wires, loops)?;
        let recorder = Recorder::new(&fmus, Recording::Outputs);
        Ok(System {
            fmus,
            plan,
            recorder,
            tolerance: None,
            warnings,
            interrupt: Interrupt::new(),
        })
    }

    /// Lets `interrupt` stop this system's runs at the end of a step.
    pub fn set_interrupt(&mut self, interrupt: Interrupt) {
        self.interrupt = interrupt;
    }

    /// Refuses to go on once a stop was asked for, saying where the run stopped.
    #[inline(always)]
    pub(crate) fn check_interrupt(&self, time: f64) -> Result<(), MasterError> {
        match self.interrupt.signal() {
            None => Ok(()),
            Some(_) => Err(MasterError(format!(
                "interrupted by {} at t = {time} s: the run stopped at the end of its step there",
                self.interrupt.requested().unwrap_or_default()
            ))),
        }
    }

    /// Chooses which variables a run records.
    pub fn set_recording(&mut self, which: Recording) {
        self.recorder = Recorder::new(&self.fmus, which);
    }

    /// What the user should know of how the system was loaded: each algebraic loop
    /// solved, with its connections and where its feedthrough comes from.
    pub fn warnings(&self) -> &[String] {
        &self.warnings
    }

    /// The relative tolerance handed to every FMU in `fmi2SetupExperiment` from the next
    /// run on (a file's DefaultExperiment tolerance; None leaves it undefined).
    pub fn set_tolerance(&mut self, tolerance: Option<f64>) {
        self.tolerance = tolerance;
    }

    /// "<component>.<variable>" of every recorded column, in the order of a row.
    pub fn headers(&self) -> &[String] {
        &self.recorder.headers
    }

    /// Brings every FMU back to its state after instantiation (`fmi2Reset`), so the same
    /// loaded system runs again with other parameters.
    pub fn reset(&mut self) -> Result<(), MasterError> {
        for fmu in &self.fmus {
            check(fmu, "fmi2Reset", 0.0, fmu.instance.reset())?;
        }
        Ok(())
    }

    /// Sets up the experiment, applies the parameters and initializes every FMU with the
    /// signals settled at the start: the same start for every way of stepping.
    pub fn initialize(
        &mut self,
        assignments: &[Assignment],
        start_time: f64,
        stop_time: f64,
    ) -> Result<(), MasterError> {
        for fmu in &self.fmus {
            check(
                fmu,
                "fmi2SetupExperiment",
                start_time,
                fmu.instance
                    .setupExperiment(self.tolerance, start_time, Some(stop_time)),
            )?;
        }
        apply(&self.fmus, assignments)?;
        for fmu in &self.fmus {
            check(
                fmu,
                "fmi2EnterInitializationMode",
                start_time,
                fmu.instance.enterInitializationMode(),
            )?;
        }
        self.settle(start_time)?;
        for fmu in &self.fmus {
            check(
                fmu,
                "fmi2ExitInitializationMode",
                start_time,
                fmu.instance.exitInitializationMode(),
            )?;
        }
        Ok(())
    }

    /// Transfers every connected value at `time`, in the plan's order.
    #[inline(always)]
    pub(crate) fn settle(&mut self, time: f64) -> Result<(), MasterError> {
        self.plan.settle(&self.fmus, time)
    }

    /// Reads the recorded row at `time` (settled) into `row`, one value per column.
    pub(crate) fn record(&mut self, time: f64, row: &mut [f64]) -> Result<(), MasterError> {
        self.recorder.read(&self.fmus, time, row)
    }

    /// Reads the recorded String columns at `time` into `texts`, one per column.
    pub(crate) fn record_strings(
        &mut self,
        time: f64,
        texts: &mut [String],
    ) -> Result<(), MasterError> {
        self.recorder.read_strings(&self.fmus, time, texts)
    }

    /// Every recorded column with its type, and the String columns.
    pub fn columns(&self) -> &Columns {
        &self.recorder.columns
    }

    /// Ends the run of every FMU at `time` (`fmi2Terminate`).
    pub(crate) fn terminate(&self, time: f64) -> Result<(), MasterError> {
        for fmu in &self.fmus {
            check(fmu, "fmi2Terminate", time, fmu.instance.terminate())?;
        }
        Ok(())
    }

    /// The connected Real values the settling reads, in the order of
    /// [`Self::connected_names`]: the signals step control estimates its error on.
    pub(crate) fn connected(&self) -> &[f64] {
        self.plan.connected()
    }

    /// "<component>.<output>" of each value of [`Self::connected`], for messages.
    pub(crate) fn connected_names(&self) -> Vec<String> {
        self.plan.connected_names(&self.fmus)
    }
}
