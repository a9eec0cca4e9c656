//! Panics turned into the FMI error state, in safe Rust.
//!
//! Every exported function runs its body through [`guarded`], so that no unwind crosses
//! the C boundary and a panic leaves the instance in the error state (from which
//! `fmi2Reset` or `fmi2SetFMUstate` recover it). It lives apart from `ffi` so that the
//! unit tests can drive this transition without a C pointer.

use crate::Model;
use crate::instance::{Instance, Phase};
use crate::logging::Status;
use std::panic::{AssertUnwindSafe, catch_unwind};

/// Runs `body` on `target`; a panic becomes `fmi2Error`, with the instance that
/// `instance` finds in `target` moved to the error state and the panic message logged.
pub(crate) fn guarded<T, M: Model>(
    target: &mut T,
    instance: impl FnOnce(&mut T) -> &mut Instance<M>,
    body: impl FnOnce(&mut T) -> Status,
) -> Status {
    match catch_unwind(AssertUnwindSafe(|| body(&mut *target))) {
        Ok(status) => status,
        Err(payload) => {
            let text = panic_text(&payload);
            // The logger is the importer's code: a panic while reporting is swallowed too.
            let _ = catch_unwind(AssertUnwindSafe(|| {
                let instance = instance(target);
                instance.core.phase = Phase::Error;
                instance.error(
                    "internal error",
                    format_args!("{text} (the instance is now in the error state; fmi2Reset or fmi2SetFMUstate recovers it)"),
                );
            }));
            Status::Error
        }
    }
}

fn panic_text(payload: &Box<dyn std::any::Any + Send>) -> String {
    payload
        .downcast_ref::<&str>()
        .map(|s| (*s).to_owned())
        .or_else(|| payload.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "panic".to_owned())
}

#[cfg(test)]
mod tests {
    use super::panic_text;

    #[test]
    fn the_panic_message_is_kept_whatever_its_type() {
        let text = |payload: Box<dyn std::any::Any + Send>| panic_text(&payload);
        assert_eq!(text(Box::new("static")), "static");
        assert_eq!(text(Box::new(String::from("formatted 1"))), "formatted 1");
        assert_eq!(text(Box::new(42u8)), "panic");
    }
}
