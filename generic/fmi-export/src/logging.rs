//! Messages to the importer through its variadic logger, filtered by log category.

use std::ffi::{CString, c_char, c_int, c_void};
use std::fmt;

/// The importer's `fmi2CallbackLogger`: C-variadic, the message is a printf format.
pub type LoggerFn = unsafe extern "C" fn(
    component_environment: *mut c_void,
    instance_name: *const c_char,
    status: c_int,
    category: *const c_char,
    message: *const c_char,
    ...
);

/// FMI 2.0 status codes.
#[repr(i32)]
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Status {
    Ok = 0,
    Warning = 1,
    Discard = 2,
    Error = 3,
    Fatal = 4,
}

impl Status {
    fn category(self) -> usize {
        match self {
            Status::Warning => 0,
            Status::Discard => 1,
            Status::Error => 2,
            Status::Fatal => 3,
            Status::Ok => 4,
        }
    }
}

const LOG_ALL: usize = 4;

/// Where the messages go.
enum Sink {
    /// The importer's callback and the environment pointer it gets back.
    Importer {
        callback: LoggerFn,
        environment: *mut c_void,
    },
    /// Kept in memory, for the crate's unit tests: stable Rust cannot define the
    /// C-variadic callback an importer passes, so they read the messages here instead.
    #[cfg(test)]
    Capture(std::cell::RefCell<Vec<(Status, String)>>),
}

/// The importer's logger as copied at instantiation, and which categories are on.
pub(crate) struct Logger {
    sink: Sink,
    instance_name: CString,
    enabled: [bool; crate::LOG_CATEGORIES.len()],
}

// SAFETY: the logger holds the importer's function pointer and opaque environment pointer,
// which FMI 2.0 lets the FMU call from whichever thread the importer calls the FMU on; the
// layer never calls it concurrently for one instance (each instance is used by one thread
// at a time, as the standard requires).
unsafe impl Send for Logger {}

impl Logger {
    pub(crate) fn new(
        callback: LoggerFn,
        environment: *mut c_void,
        instance_name: CString,
        logging_on: bool,
    ) -> Self {
        let mut logger = Logger {
            sink: Sink::Importer {
                callback,
                environment,
            },
            instance_name,
            enabled: [false; crate::LOG_CATEGORIES.len()],
        };
        logger.set_all(logging_on);
        logger
    }

    /// A logger that keeps its messages for [`Logger::take_messages`] (unit tests).
    #[cfg(test)]
    pub(crate) fn capture(logging_on: bool) -> Self {
        let mut logger = Logger {
            sink: Sink::Capture(Default::default()),
            instance_name: c"test".to_owned(),
            enabled: [false; crate::LOG_CATEGORIES.len()],
        };
        logger.set_all(logging_on);
        logger
    }

    /// The messages sent since the last call, oldest first (a capturing logger only).
    #[cfg(test)]
    pub(crate) fn take_messages(&self) -> Vec<(Status, String)> {
        match &self.sink {
            Sink::Capture(messages) => messages.take(),
            Sink::Importer { .. } => panic!("not a capturing logger"),
        }
    }

    /// `loggingOn = false` keeps discards, errors and fatal errors reported: they are not
    /// debug logging but the reason for a status other than OK, which an importer that
    /// did not ask for debug logging still needs to learn (warnings, which can repeat
    /// every step, stay off).
    pub(crate) fn set_all(&mut self, on: bool) {
        self.enabled = [on; crate::LOG_CATEGORIES.len()];
        if !on {
            self.enabled[Status::Discard.category()] = true;
            self.enabled[Status::Error.category()] = true;
            self.enabled[Status::Fatal.category()] = true;
        }
    }

    /// Turns the named category on or off; false when the name is unknown.
    pub(crate) fn set_category(&mut self, name: &[u8], on: bool) -> bool {
        match crate::LOG_CATEGORIES
            .iter()
            .position(|(n, _)| n.as_bytes() == name)
        {
            Some(index) if index == LOG_ALL => {
                self.enabled = [on; crate::LOG_CATEGORIES.len()];
                true
            }
            Some(index) => {
                self.enabled[index] = on;
                true
            }
            None => false,
        }
    }

    /// Whether messages of `status` are sent. `logAll` switches every category at once
    /// (see `set_category`); a category turned off afterwards stays off.
    pub(crate) fn is_enabled(&self, status: Status) -> bool {
        self.enabled[status.category()]
    }

    /// Sends one message; the message travels as the argument of a `"%s"` format so that
    /// a `%` in it never reaches the importer's printf.
    pub(crate) fn log(&self, status: Status, message: fmt::Arguments<'_>) {
        if !self.is_enabled(status) {
            return;
        }
        let text = fmt::format(message).replace('\0', "\\0");
        let (callback, environment) = match &self.sink {
            Sink::Importer {
                callback,
                environment,
            } => (*callback, *environment),
            #[cfg(test)]
            Sink::Capture(messages) => {
                messages.borrow_mut().push((status, text));
                return;
            }
        };
        let text = CString::new(text).unwrap_or_default();
        let category = CString::new(crate::LOG_CATEGORIES[status.category()].0)
            .expect("category names have no NUL");
        // SAFETY: the callback was checked non-null at instantiation and is the importer's
        // logger; every pointer passed is a valid NUL-terminated string that outlives the
        // call, and the format "%s" consumes exactly the one string argument given.
        unsafe {
            callback(
                environment,
                self.instance_name.as_ptr(),
                status as c_int,
                category.as_ptr(),
                c"%s".as_ptr(),
                text.as_ptr(),
            );
        }
    }
}

/// The model's view of the logger during one call: it can report warnings and
/// information, and the layer returns `fmi2Warning` when a warning was reported.
pub struct Log<'a> {
    logger: &'a Logger,
    warned: bool,
}

impl<'a> Log<'a> {
    pub(crate) fn new(logger: &'a Logger) -> Self {
        Log {
            logger,
            warned: false,
        }
    }

    /// Reports a warning; the call that reported it returns `fmi2Warning`.
    pub fn warning(&mut self, message: fmt::Arguments<'_>) {
        self.warned = true;
        self.logger.log(Status::Warning, message);
    }

    /// Reports information (shown with the `logAll` category).
    pub fn info(&mut self, message: fmt::Arguments<'_>) {
        self.logger.log(Status::Ok, message);
    }

    /// Whether information messages would be shown, so a model can skip preparing them.
    pub fn info_enabled(&self) -> bool {
        self.logger.is_enabled(Status::Ok)
    }

    pub(crate) fn warned(&self) -> bool {
        self.warned
    }
}
