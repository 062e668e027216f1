//! Logging through the host's `fmi2CallbackLogger` (FMI 2.0.5 section 2.1.5).
//!
//! Policy:
//! - Messages of status `fmi2Error` and `fmi2Fatal` are always sent to the logger (when the host
//!   gave one), whatever `loggingOn` and `fmi2SetDebugLogging` say: they explain a failed call,
//!   and a master that switched debug logging off still needs to know why.
//! - Everything else (warnings, discards, events, call traces) is debug logging: sent only when
//!   debug logging is on and its category enabled. `logAll` enables every category. (FMI 2.0.5
//!   section 2.1.3 asks the same of discards: shown "if the FMU was called in debug mode".)
//! - A message is only formatted when it will be sent (it is built by a closure).
//! - The logger always receives the FMU's own copy of the instance name, the host's
//!   `componentEnvironment`, a category of [`LOG_CATEGORIES`], and the format `"%s"` with the
//!   message as its argument, so that a `%` in a message is never read as a conversion.
//! - A null logger means no logging at all.

use crate::c::{fmi2CallbackLogger, fmi2ComponentEnvironment};
use crate::status::{DISCARD, ERROR, FATAL, OK, WARNING};
use std::ffi::{c_void, CStr, CString};
use std::os::raw::c_char;

/// The log categories of every FMU of this layer, `(name, description)`, in the order of
/// `modelDescription.xml`'s `LogCategories`. `{fmi}` in a description is the prefix of the
/// version's statuses (`fmi2`, `fmi3`: [`crate::Fmi::prefix`]), which each version's model
/// description writes out.
pub const LOG_CATEGORIES: &[(&str, &str)] = &[
    ("logStatusWarning", "Messages of calls that return {fmi}Warning"),
    ("logStatusDiscard", "Messages of calls that return {fmi}Discard"),
    ("logStatusError", "Messages of calls that return {fmi}Error (always reported)"),
    ("logStatusFatal", "Messages of calls that return {fmi}Fatal (always reported)"),
    (
        "logEvents",
        "State-machine transitions: initialization, steps, termination, reset, FMU states",
    ),
    ("logAll", "A trace of every FMI function call; enabling it enables every category"),
];

/// A category of [`LOG_CATEGORIES`], by position.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Category {
    StatusWarning,
    StatusDiscard,
    StatusError,
    StatusFatal,
    Events,
    All,
}

/// The categories that are sent whatever the settings.
const ALWAYS: u8 = 1 << Category::StatusError as u8 | 1 << Category::StatusFatal as u8;

/// Which categories debug logging currently sends.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct LogSettings {
    pub logging_on: bool,
    /// Bit `c` is set when category `c` is sent, so that the call trace every FMI function
    /// checks is one test of one byte (only `new` and `set` change the fields).
    sent: u8,
}

impl LogSettings {
    /// `loggingOn` of `fmi2Instantiate`: every category, on or off.
    #[must_use]
    pub const fn new(logging_on: bool) -> Self {
        Self { logging_on, sent: if logging_on { u8::MAX } else { ALWAYS } }
    }

    /// `fmi2SetDebugLogging(loggingOn, categories)`: an empty list means every category.
    /// Refuses (changing nothing) a name that is not in [`LOG_CATEGORIES`].
    pub fn set(&mut self, logging_on: bool, categories: &[&[u8]]) -> Result<(), String> {
        let mut enabled = if categories.is_empty() { u8::MAX } else { 0 };
        for name in categories {
            let Some(i) = LOG_CATEGORIES.iter().position(|(n, _)| n.as_bytes() == *name) else {
                let known: Vec<&str> = LOG_CATEGORIES.iter().map(|(n, _)| *n).collect();
                return Err(format!(
                    "unknown log category '{}' (expected one of {})",
                    String::from_utf8_lossy(name),
                    known.join(", ")
                ));
            };
            enabled |= 1 << i;
        }
        if enabled & 1 << Category::All as u8 != 0 {
            enabled = u8::MAX;
        }
        *self = Self { logging_on, sent: if logging_on { enabled | ALWAYS } else { ALWAYS } };
        Ok(())
    }

    /// Whether the `logAll` call trace is sent (if there is a logger): one test.
    #[must_use]
    #[inline(always)]
    pub const fn traces_calls(&self) -> bool {
        self.sends(Category::All)
    }

    #[must_use]
    #[inline]
    pub const fn sends(&self, category: Category) -> bool {
        self.sent & 1 << category as u8 != 0
    }
}

/// The host's logger, with the instance's own name.
#[derive(Clone, Debug)]
pub struct Logger {
    callback: Callback,
    environment: fmi2ComponentEnvironment,
    instance_name: CString,
    pub settings: LogSettings,
}

/// The host's logger, of the FMI version the instance was made by.
#[derive(Clone, Copy, Debug)]
pub(crate) enum Callback {
    Fmi2(fmi2CallbackLogger),
    Fmi3(crate::fmi3::c::fmi3LogMessageCallback),
}

// SAFETY: the environment pointer is the host's opaque value, only ever handed back to the
// host's logger. The standard lets a host call an instance from any thread (one call at a
// time), so the host's logger must accept being called from the thread that calls the FMU.
unsafe impl Send for Logger {}

impl Logger {
    /// A new instance's logger, with the FMU's own copy of the host's instance name (NULL:
    /// `(null)`), and whether the host gave one.
    ///
    /// # Safety
    /// `name` is NULL or NUL-terminated.
    pub(crate) unsafe fn new(
        callback: Callback, environment: *mut c_void, name: *const c_char, logging_on: bool,
    ) -> (Self, bool) {
        // SAFETY: non-null, NUL-terminated by the host; copied here.
        let name = (!name.is_null()).then(|| unsafe { CStr::from_ptr(name) }.to_owned());
        let named = name.is_some();
        let instance_name = name.unwrap_or_else(|| c"(null)".to_owned());
        let settings = LogSettings::new(logging_on);
        (Self { callback, environment, instance_name, settings }, named)
    }

    /// Sends the message `message()` builds, if `category` is sent; `message` is not called
    /// otherwise.
    #[inline]
    pub fn log(&self, category: Category, message: impl FnOnce() -> String) {
        if !matches!(self.callback, Callback::Fmi2(None) | Callback::Fmi3(None))
            && self.settings.sends(category)
        {
            self.send(category, message());
        }
    }

    /// Calls the host's logger with `message`: an FMI 2.0 one with format `"%s"` and the
    /// message as its one argument. The status numbers of both versions are the same (FMI 3.0
    /// has no fmi2Pending).
    fn send(&self, category: Category, message: String) {
        // The status of each category, in the order of `Category`.
        let status = [WARNING, DISCARD, ERROR, FATAL, OK, OK][category as usize];
        // A NUL inside the message would cut it short in C; show it instead.
        let message = CString::new(message.replace('\0', "\\0")).unwrap_or_default();
        let category = CString::new(LOG_CATEGORIES[category as usize].0).unwrap_or_default();
        let category = category.as_ptr();
        match self.callback {
            // SAFETY: every pointer is a valid NUL-terminated string that outlives the call,
            // and the format "%s" consumes exactly the one `char *` argument passed.
            Callback::Fmi2(Some(callback)) => unsafe {
                let (name, format) = (self.instance_name.as_ptr(), c"%s".as_ptr());
                callback(self.environment, name, status, category, format, message.as_ptr());
            },
            // SAFETY: both strings are valid, NUL-terminated and outlive the call.
            Callback::Fmi3(Some(callback)) => unsafe {
                callback(self.environment, status, category, message.as_ptr());
            },
            Callback::Fmi2(None) | Callback::Fmi3(None) => {}
        }
    }
}
