//! A request from outside a run to stop it: SIGINT (Ctrl-C) or SIGTERM. The algorithms
//! look at it after every communication step, so a run stops at the end of the step it
//! is in, with whole rows written, its FMUs freed and its extracted files removed as the
//! run's values are dropped; a sweep takes no new run once it is set.
//!
//! The flag is an atomic the caller owns ([`Interrupt`], shared by cloning); signal-hook
//! keeps the process-wide table of handlers that a signal needs (its handler may only
//! store to an atomic), and nothing else of ours is global.

use std::sync::Arc;
use std::sync::atomic::{AtomicUsize, Ordering};

/// Whether (and by which signal) a stop was asked for; clones share one flag.
#[derive(Clone, Debug, Default)]
pub struct Interrupt(Arc<AtomicUsize>);

/// The signals that ask a run to stop, with their names.
#[cfg(any(unix, windows))]
const SIGNALS: [(i32, &str); 2] = [
    (signal_hook::consts::SIGINT, "SIGINT"),
    (signal_hook::consts::SIGTERM, "SIGTERM"),
];

impl Interrupt {
    /// A flag no signal sets ([`Interrupt::request`] does).
    pub fn new() -> Interrupt {
        Interrupt::default()
    }

    /// A flag that SIGINT and SIGTERM set from now on, for as long as the process lives
    /// (their default action, ending the process at once, is replaced).
    pub fn on_termination_signals() -> std::io::Result<Interrupt> {
        let interrupt = Interrupt::new();
        #[cfg(any(unix, windows))]
        for (signal, _) in SIGNALS {
            signal_hook::flag::register_usize(signal, interrupt.0.clone(), signal as usize)?;
        }
        Ok(interrupt)
    }

    /// Asks for a stop as signal `signal` would.
    pub fn request(&self, signal: i32) {
        self.0.store(signal as usize, Ordering::Relaxed);
    }

    /// The signal that asked for a stop, if one did.
    #[inline]
    pub fn signal(&self) -> Option<i32> {
        match self.0.load(Ordering::Relaxed) {
            0 => None,
            n => Some(n as i32),
        }
    }

    /// The name of the signal that asked for a stop ("SIGINT"), if one did.
    pub fn requested(&self) -> Option<String> {
        self.signal().map(name)
    }

    /// The exit status of a process ended by the signal, as a shell reports it (128 +
    /// the signal's number), for a normal exit that says which signal stopped it.
    pub fn exit_status(&self) -> Option<u8> {
        self.signal().map(|n| (128 + n).clamp(1, 255) as u8)
    }
}

/// The name of signal `signal`.
fn name(signal: i32) -> String {
    #[cfg(any(unix, windows))]
    if let Some((_, name)) = SIGNALS.iter().find(|(n, _)| *n == signal) {
        return (*name).to_owned();
    }
    format!("signal {signal}")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_request_is_seen_by_every_clone_with_its_name_and_status() {
        let a = Interrupt::new();
        let b = a.clone();
        assert_eq!(b.requested(), None);
        a.request(signal_hook::consts::SIGTERM);
        assert_eq!(b.requested().as_deref(), Some("SIGTERM"));
        assert_eq!(b.exit_status(), Some(143));
    }
}
