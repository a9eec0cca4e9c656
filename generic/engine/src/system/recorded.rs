//! The variables a run records of each FMU (its outputs, and the locals if asked), and
//! the reading of one row of them at an output instant: the numbers (Reals, Integers,
//! Booleans, each column with its type) and the String columns apart, so that a run
//! without Strings reads nothing more.

use crate::MasterError;
use crate::call::check;
use crate::fmu::{AnyType, Fmu, Kind};
use fmi_rs::model_description::fmi2::Causality;

/// The recorded variables of one FMU.
struct Recorded {
    fmu: usize,
    real_refs: Vec<u32>,
    int_refs: Vec<u32>,
    bool_refs: Vec<u32>,
    /// Column of each value, in the order real, integer, boolean.
    columns: Vec<usize>,
    string_refs: Vec<u32>,
    /// The String column of each String value.
    string_columns: Vec<usize>,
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

/// A recorded numeric column: its name and the type of its variable.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Column {
    /// "<component>.<variable>".
    pub name: String,
    /// Real, Integer (an Enumeration too) or Boolean.
    pub kind: Kind,
    /// Whether the variable is an Enumeration (written as its Integer).
    pub enumeration: bool,
}

/// The columns of a run: the numbers of every FMU in modelDescription order, then its
/// String columns (which the row of numbers does not hold).
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Columns {
    pub numbers: Vec<Column>,
    /// "<component>.<variable>" of each String column.
    pub strings: Vec<String>,
}

/// The recorded variables of every FMU, and the columns.
fn recording(fmus: &[Fmu], which: Recording) -> (Vec<Recorded>, Columns) {
    let mut columns = Columns::default();
    let mut recorded = Vec::new();
    for (i, fmu) in fmus.iter().enumerate() {
        let variables: Vec<_> = fmu
            .variables()
            .into_iter()
            .filter(|v| {
                v.causality == Causality::Output
                    || (which == Recording::OutputsAndLocals && v.causality == Causality::Local)
            })
            .collect();
        let mut r = Recorded {
            fmu: i,
            real_refs: Vec::new(),
            int_refs: Vec::new(),
            bool_refs: Vec::new(),
            columns: Vec::new(),
            string_refs: Vec::new(),
            string_columns: Vec::new(),
        };
        let first = columns.numbers.len();
        let name = |v: &crate::fmu::VarInfo| format!("{}.{}", fmu.name, v.name);
        let numbers: Vec<_> = variables
            .iter()
            .filter_map(|v| v.kind.scalar().map(|kind| (v, kind)))
            .collect();
        columns
            .numbers
            .extend(numbers.iter().map(|(v, kind)| Column {
                name: name(v),
                kind: *kind,
                enumeration: v.enumeration,
            }));
        for kind in [Kind::Real, Kind::Integer, Kind::Boolean] {
            for (j, (v, k)) in numbers.iter().enumerate() {
                if *k == kind {
                    match kind {
                        Kind::Real => r.real_refs.push(v.value_reference),
                        Kind::Integer => r.int_refs.push(v.value_reference),
                        Kind::Boolean => r.bool_refs.push(v.value_reference),
                    }
                    r.columns.push(first + j);
                }
            }
        }
        for v in variables.iter().filter(|v| v.kind == AnyType::String) {
            r.string_refs.push(v.value_reference);
            r.string_columns.push(columns.strings.len());
            columns.strings.push(name(v));
        }
        recorded.push(r);
    }
    (recorded, columns)
}

/// What a run records: the variables of every FMU, their columns, and the buffers one
/// row is read through.
pub(crate) struct Recorder {
    recorded: Vec<Recorded>,
    pub columns: Columns,
    /// "<component>.<variable>" of every numeric column.
    pub headers: Vec<String>,
    reals: Vec<f64>,
    ints: Vec<i32>,
    strings: Vec<String>,
}

impl Recorder {
    pub(crate) fn new(fmus: &[Fmu], which: Recording) -> Recorder {
        let (recorded, columns) = recording(fmus, which);
        Recorder {
            recorded,
            headers: columns.numbers.iter().map(|c| c.name.clone()).collect(),
            columns,
            reals: Vec::new(),
            ints: Vec::new(),
            strings: Vec::new(),
        }
    }

    /// Reads every recorded number of `fmus` at `time` into `row` (one value per numeric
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

    /// Reads every recorded String of `fmus` at `time` into `texts` (one per String
    /// column).
    pub(crate) fn read_strings(
        &mut self,
        fmus: &[Fmu],
        time: f64,
        texts: &mut [String],
    ) -> Result<(), MasterError> {
        for r in self.recorded.iter().filter(|r| !r.string_refs.is_empty()) {
            let fmu = &fmus[r.fmu];
            self.strings.resize(r.string_refs.len(), String::new());
            check(
                fmu,
                "fmi2GetString",
                time,
                fmu.instance.getString(&r.string_refs, &mut self.strings),
            )?;
            for (&column, text) in r.string_columns.iter().zip(self.strings.iter_mut()) {
                std::mem::swap(&mut texts[column], text);
            }
        }
        Ok(())
    }
}
