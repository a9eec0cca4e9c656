//! The observers of one run as an algorithm feeds them: started once the FMUs are
//! initialized, handed the recorded row at every output instant, finished at the end.

use crate::MasterError;
use crate::observer::{Flow, Observer};
use crate::system::{System, Termination};

/// The observers of a run and the row they are handed.
pub(crate) struct Feed<'o, 'a> {
    observers: &'o mut [&'a mut dyn Observer],
    /// Whether any observer reads the values (else no row is read from the FMUs).
    reads: bool,
    row: Vec<f64>,
    /// The String columns' texts, read only when an observer reads them.
    texts: Option<Vec<String>>,
    /// Output instants so far.
    pub rows: u64,
}

impl<'o, 'a> Feed<'o, 'a> {
    /// Starts every observer on `system`'s columns for a run from `start` to `stop`.
    pub(crate) fn start(
        system: &System,
        observers: &'o mut [&'a mut dyn Observer],
        start: f64,
        stop: f64,
    ) -> Result<Feed<'o, 'a>, MasterError> {
        let reads = observers.iter().any(|o| o.reads_values());
        let strings = &system.columns().strings;
        let texts = (!strings.is_empty() && observers.iter().any(|o| o.reads_strings()))
            .then(|| vec![String::new(); strings.len()]);
        for o in observers.iter_mut() {
            o.start(system.headers(), start, stop)?;
            o.columns(system.columns())?;
        }
        Ok(Feed {
            observers,
            reads,
            row: vec![0.0; if reads { system.headers().len() } else { 0 }],
            texts,
            rows: 0,
        })
    }

    /// The output instant `time` (the signals settled): the row read once, every
    /// observer handed it; [`Flow::Stop`] if any of them asks to stop.
    pub(crate) fn output(&mut self, system: &mut System, time: f64) -> Result<Flow, MasterError> {
        if self.reads {
            system.record(time, &mut self.row)?;
        }
        if let Some(texts) = self.texts.as_mut() {
            system.record_strings(time, texts)?;
            for o in self.observers.iter_mut() {
                o.observe_strings(time, texts)?;
            }
        }
        let mut flow = Flow::Continue;
        for o in self.observers.iter_mut() {
            if o.observe(time, &self.row)? == Flow::Stop {
                flow = Flow::Stop;
            }
        }
        self.rows += 1;
        Ok(flow)
    }

    /// The run ends at an FMU's terminate request: the row at its last successful time,
    /// whatever the output grid, read as the FMUs stand (FMI 2.0 allows only getters
    /// after the discarded step, so nothing is settled).
    pub(crate) fn terminated(
        &mut self,
        system: &mut System,
        end: &Termination,
    ) -> Result<(), MasterError> {
        self.output(system, end.time).map(|_| ())
    }

    /// Finishes every observer, and gives back `result`, a failure with the observers'
    /// notes added (where the rows before it are); a failure to finish fails a run that
    /// had not failed.
    pub(crate) fn finish<T>(&mut self, result: Result<T, MasterError>) -> Result<T, MasterError> {
        let mut finished = Ok(());
        for o in self.observers.iter_mut() {
            if let Err(e) = o.finish()
                && finished.is_ok()
            {
                finished = Err(e);
            }
        }
        match result {
            Ok(value) => finished.map(|()| value),
            Err(e) => {
                let notes: Vec<String> = self
                    .observers
                    .iter()
                    .filter_map(|o| o.after_failure())
                    .collect();
                Err(if notes.is_empty() {
                    e
                } else {
                    MasterError(format!("{e}\n  {}", notes.join("\n  ")))
                })
            }
        }
    }
}
