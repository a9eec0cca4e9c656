//! A loaded system as the step-control driver sees it ([`Coupled`]): its FMUs' snapshots,
//! steps that may be discarded and rolled back, the watched output, the observers fed at
//! each output instant.

use super::drive::{Coupled, Stepped};
use crate::MasterError;
use crate::algorithm::feed::Feed;
use crate::call::check;
use crate::observer::Flow;
use crate::system::{States, StepOutcome, System, Termination};

/// The system under step control.
pub(crate) struct Controlled<'s, 'o, 'a> {
    pub system: &'s mut System,
    pub states: States,
    /// The watched output: the FMU's index and the value reference.
    pub event: Option<(usize, u32)>,
    pub feed: Feed<'o, 'a>,
    /// `fmi2DoStep` calls, summed over the FMUs.
    pub do_steps: u64,
    /// The name of each connected value, for messages.
    pub names: Vec<String>,
}

impl Drop for Controlled<'_, '_, '_> {
    fn drop(&mut self) {
        // The snapshots go before the FMUs terminate or are dropped.
        self.states.free(&self.system.fmus);
    }
}

impl Coupled for Controlled<'_, '_, '_> {
    fn save(&mut self, t: f64) -> Result<(), MasterError> {
        self.states.save(&self.system.fmus, t)
    }

    fn restore(&mut self, t: f64) -> Result<(), MasterError> {
        self.states.restore(&self.system.fmus, t)
    }

    fn step(&mut self, t: f64, h: f64) -> Result<Stepped, MasterError> {
        self.system.check_interrupt(t)?;
        // The FMUs stepped before one that did not finish count too.
        self.do_steps += self.system.fmus.len() as u64;
        Ok(match self.system.step(t, h, true)? {
            StepOutcome::Done => Stepped::Done,
            StepOutcome::Discarded(fmu) => Stepped::Discarded(self.system.discarded(fmu, t, h)),
            StepOutcome::Terminated(end) => Stepped::Terminated(end),
        })
    }

    fn settle(&mut self, t: f64) -> Result<&[f64], MasterError> {
        self.system.settle(t)?;
        Ok(self.system.connected())
    }

    fn event_value(&mut self, t: f64) -> Result<f64, MasterError> {
        let (i, vr) = self.event.expect("an event is watched");
        let fmu = &self.system.fmus[i];
        let mut value = [0.0];
        check(
            fmu,
            "fmi2GetReal",
            t,
            fmu.instance.getReal(&[vr], &mut value),
        )?;
        Ok(value[0])
    }

    fn output(&mut self, t: f64) -> Result<Flow, MasterError> {
        self.feed.output(self.system, t)
    }

    fn terminated(&mut self, end: &Termination) -> Result<(), MasterError> {
        self.feed.terminated(self.system, end)
    }

    fn signal_name(&self, i: usize) -> String {
        self.names
            .get(i)
            .cloned()
            .unwrap_or_else(|| format!("signal {i}"))
    }
}
