//! Result files in the manner of the FMI cross-check: a quoted header, time first, one
//! row per output instant; written as a run goes ([`CsvWriter`]) and read back
//! ([`read`], [`Table`]). Every file is written in whole or not at all ([`Staged`]).

mod staged;
mod table;
mod writer;

pub use staged::{STDOUT, Staged, refuse_input_as_output, same_file};
pub use table::{Table, read};
pub use writer::{CsvWriter, Format};
