//! Observers of a run, in the manner of libcosim's: each is handed the recorded row at
//! every output instant of whatever algorithm runs the system (fixed step or step
//! control), and a run feeds as many as it is given. A CSV file, a table in memory, a
//! progress bar, and a watch that ends the run a time after a condition are the four
//! here; any observer may end a run at an output instant.

mod csv_file;
mod in_memory;
mod interface;
mod progress;
mod stop_after;

pub use csv_file::CsvFile;
pub use in_memory::InMemory;
pub use interface::{Flow, Observer};
pub use progress::{Progress, bar};
pub use stop_after::{StopAfter, StopWatch};
