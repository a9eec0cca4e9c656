//! Result files in the manner of the FMI cross-check: a quoted header, time first, one
//! row per output instant; written as a run goes ([`CsvWriter`]) and read back
//! ([`read`], [`Table`]).

mod table;
mod writer;

pub use table::{Table, read};
pub use writer::{CsvWriter, Format};
