//! Snapshots of every FMU of a system (`fmi2GetFMUstate`), to set them all back to one
//! instant (`fmi2SetFMUstate`): what a rolled-back step needs.

use crate::MasterError;
use crate::call::check;
use crate::fmu::Fmu;
use fmi_rs::fmi2::types::fmi2FMUstate;

/// One snapshot slot per FMU, filled by [`States::save`] and overwritten in place by the
/// next save (FMI 2.0 §2.1.8); freed with [`States::free`] before the FMUs terminate.
pub(crate) struct States {
    slots: Vec<fmi2FMUstate>,
}

impl States {
    pub(crate) fn new(fmus: &[Fmu]) -> States {
        States {
            slots: vec![std::ptr::null_mut(); fmus.len()],
        }
    }

    /// Keeps the state of every FMU at `time`.
    pub(crate) fn save(&mut self, fmus: &[Fmu], time: f64) -> Result<(), MasterError> {
        for (fmu, state) in fmus.iter().zip(self.slots.iter_mut()) {
            check(
                fmu,
                "fmi2GetFMUstate",
                time,
                fmu.instance.getFMUstate(state),
            )?;
        }
        Ok(())
    }

    /// Sets every FMU back to the state the last [`States::save`] kept.
    pub(crate) fn restore(&self, fmus: &[Fmu], time: f64) -> Result<(), MasterError> {
        for (fmu, state) in fmus.iter().zip(&self.slots) {
            check(
                fmu,
                "fmi2SetFMUstate",
                time,
                fmu.instance.setFMUstate(*state),
            )?;
        }
        Ok(())
    }

    /// Frees every snapshot.
    pub(crate) fn free(&mut self, fmus: &[Fmu]) {
        for (fmu, state) in fmus.iter().zip(self.slots.iter_mut()) {
            if !state.is_null() {
                // A failure to free is not worth failing a finished run for.
                let _ = fmu.instance.freeFMUstate(state);
                *state = std::ptr::null_mut();
            }
        }
    }
}
