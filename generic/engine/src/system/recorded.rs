//! The variables a run records of each FMU (its outputs, and the locals if asked), and
//! the reading of one row of them at an output instant.

use crate::MasterError;
use crate::call::check;
use crate::fmu::{Fmu, Kind};
use fmi_rs::model_description::fmi2::Causality;

/// The recorded variables of one FMU.
struct Recorded {
    fmu: usize,
    real_refs: Vec<u32>,
    int_refs: Vec<u32>,
    bool_refs: Vec<u32>,
    /// Column of each value, in the order real, integer, boolean.
    columns: Vec<usize>,
}

/// Which variables of each FMU a run records.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Recording {
    /// The outputs (the default).
    Outputs,
    /// The outputs and the locals: what a container FMU, whose connected signals are
    /// all locals, has to show.
    OutputsAndLocals,
}

/// The recorded variables of every FMU, and the column names.
fn recording(fmus: &[Fmu], which: Recording) -> (Vec<Recorded>, Vec<String>) {
    let mut headers = Vec::new();
    let mut recorded = Vec::new();
    for (i, fmu) in fmus.iter().enumerate() {
        let variables: Vec<_> = fmu
            .variables()
            .into_iter()
            .filter(|v| {
                v.kind.is_some()
                    && (v.causality == Causality::Output
                        || (which == Recording::OutputsAndLocals
                            && v.causality == Causality::Local))
            })
            .collect();
        let mut r = Recorded {
            fmu: i,
            real_refs: Vec::new(),
            int_refs: Vec::new(),
            bool_refs: Vec::new(),
            columns: Vec::new(),
        };
        let first = headers.len();
        headers.extend(variables.iter().map(|v| format!("{}.{}", fmu.name, v.name)));
        for kind in [Kind::Real, Kind::Integer, Kind::Boolean] {
            for (j, v) in variables.iter().enumerate() {
                if v.kind == Some(kind) {
                    match kind {
                        Kind::Real => r.real_refs.push(v.value_reference),
                        Kind::Integer => r.int_refs.push(v.value_reference),
                        Kind::Boolean => r.bool_refs.push(v.value_reference),
                    }
                    r.columns.push(first + j);
                }
            }
        }
        recorded.push(r);
    }
    (recorded, headers)
}

/// What a run records: the variables of every FMU, their column names, and the buffers
/// one row is read through.
pub(crate) struct Recorder {
    recorded: Vec<Recorded>,
    /// "<component>.<variable>" of every column.
    pub columns: Vec<String>,
    reals: Vec<f64>,
    ints: Vec<i32>,
}

impl Recorder {
    pub(crate) fn new(fmus: &[Fmu], which: Recording) -> Recorder {
        let (recorded, columns) = recording(fmus, which);
        Recorder {
            recorded,
            columns,
            reals: Vec::new(),
            ints: Vec::new(),
        }
    }

    /// Reads every recorded variable of `fmus` at `time` into `row` (one value per
    /// column, Integers and Booleans as numbers).
    pub(crate) fn read(
        &mut self,
        fmus: &[Fmu],
        time: f64,
        row: &mut [f64],
    ) -> Result<(), MasterError> {
        let Recorder {
            recorded,
            reals,
            ints,
            ..
        } = self;
        for r in recorded.iter() {
            let fmu = &fmus[r.fmu];
            let mut column = r.columns.iter();
            reals.resize(r.real_refs.len(), 0.0);
            check(
                fmu,
                "fmi2GetReal",
                time,
                fmu.instance.getReal(&r.real_refs, reals),
            )?;
            for &x in reals.iter() {
                row[*column.next().expect("one column per value")] = x;
            }
            ints.resize(r.int_refs.len(), 0);
            check(
                fmu,
                "fmi2GetInteger",
                time,
                fmu.instance.getInteger(&r.int_refs, ints),
            )?;
            for &x in ints.iter() {
                row[*column.next().expect("one column per value")] = f64::from(x);
            }
            ints.resize(r.bool_refs.len(), 0);
            check(
                fmu,
                "fmi2GetBoolean",
                time,
                fmu.instance.getBoolean(&r.bool_refs, ints),
            )?;
            for &x in ints.iter() {
                row[*column.next().expect("one column per value")] = f64::from(i32::from(x != 0));
            }
        }
        Ok(())
    }
}
