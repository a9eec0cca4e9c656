//! The commands' answers on standard output. `println!` panics when the reader has gone
//! (`cosim list --json | head -c 10`); here a closed pipe ends the command quietly, as the
//! reader asked, and any other failure to write is an error naming standard output.

use cosim_engine::MasterError;
use std::fmt::Arguments;
use std::io::{ErrorKind, Write};

/// Writes one line of an answer.
pub fn line(text: Arguments) -> Result<(), MasterError> {
    let mut out = std::io::stdout().lock();
    match writeln!(out, "{text}").and_then(|()| out.flush()) {
        Ok(()) => Ok(()),
        // Nothing this command says can reach anyone any more, and every file it writes
        // is complete before it answers: ending here loses nothing.
        Err(e) if e.kind() == ErrorKind::BrokenPipe => std::process::exit(0),
        Err(e) => Err(MasterError(format!("cannot write to standard output: {e}"))),
    }
}
