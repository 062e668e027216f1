//! What an instance logs, as the host sees it: the C logger `fmu_host_logger` (`src/logger.c`)
//! formats the message and calls [`fmu_host_record`], which appends it to the [`Sink`] passed as
//! the instance's `componentEnvironment`.

use fmu::c::{fmi2CallbackLogger, fmi2ComponentEnvironment, fmi2Status, fmi2String};
use std::os::raw::{c_char, c_uint, c_void};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;

extern "C" {
    /// `src/logger.c`: the variadic `fmi2CallbackLogger`.
    fn fmu_host_logger(
        env: fmi2ComponentEnvironment, instance: fmi2String, status: fmi2Status,
        category: fmi2String, message: fmi2String, ...
    );
}

/// The host's logger, for `fmi2CallbackFunctions::logger`; its environment must be a live
/// [`Sink`] (see [`Sink::env`]) or NULL.
pub const LOGGER: fmi2CallbackLogger = Some(fmu_host_logger);

/// The host's FMI 3.0 `fmi3LogMessageCallback` (not variadic, so in Rust), for
/// `fmi3Instantiate*`; its environment must be a live [`Sink`] or NULL. FMI 3.0 passes no
/// instance name: the records' `instance` is empty (the environment, one sink per instance,
/// says whose a message is).
///
/// # Safety
/// `env` is NULL or a live [`Sink`]; the strings are NULL or NUL-terminated.
pub unsafe extern "C" fn log_message(
    env: fmu::fmi3::c::fmi3InstanceEnvironment, status: c_uint, category: *const c_char,
    message: *const c_char,
) {
    // SAFETY: the caller's promise, passed on.
    unsafe { fmu_host_record(env, c"".as_ptr(), status, category, message) }
}

/// One message, as the host received it.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Record {
    pub instance: String,
    pub status: fmi2Status,
    pub category: String,
    pub message: String,
}

/// The messages of one instance (its address is the instance's `componentEnvironment`). With
/// `keep` false it only counts them.
#[derive(Debug, Default)]
pub struct Sink {
    pub keep: bool,
    count: AtomicUsize,
    records: Mutex<Vec<Record>>,
}

impl Sink {
    /// Keeps every message.
    #[must_use]
    pub fn recording() -> Self {
        Self { keep: true, ..Self::default() }
    }

    /// Only counts the messages (nothing allocated per message).
    #[must_use]
    pub fn counting() -> Self {
        Self::default()
    }

    /// The `componentEnvironment` that sends messages here. The sink must outlive the instance.
    #[must_use]
    pub fn env(&self) -> fmi2ComponentEnvironment {
        std::ptr::from_ref(self).cast_mut().cast::<c_void>()
    }

    /// Messages received so far (kept or not).
    #[must_use]
    pub fn count(&self) -> usize {
        self.count.load(Ordering::Relaxed)
    }

    /// The records received so far.
    #[must_use]
    pub fn records(&self) -> Vec<Record> {
        self.records.lock().map(|r| r.clone()).unwrap_or_default()
    }

    /// Takes the records received so far.
    pub fn take(&self) -> Vec<Record> {
        self.records.lock().map(|mut r| std::mem::take(&mut *r)).unwrap_or_default()
    }
}

/// A string the FMU passed ("<NULL>" for NULL).
fn text(p: *const c_char) -> String {
    // SAFETY: the FMU passes NUL-terminated strings (the tests that read them check it).
    unsafe { crate::args::text(p) }.unwrap_or_else(|| "<NULL>".into())
}

/// Called by the C logger with the formatted message.
///
/// # Safety
/// `env` is NULL or a live [`Sink`]; the strings are NULL or NUL-terminated.
#[no_mangle]
pub unsafe extern "C" fn fmu_host_record(
    env: *mut c_void, instance: *const c_char, status: c_uint, category: *const c_char,
    message: *const c_char,
) {
    if env.is_null() {
        return;
    }
    // SAFETY: the caller's promise; every instance of this host passes its own sink.
    let sink = unsafe { &*(env as *const Sink) };
    sink.count.fetch_add(1, Ordering::Relaxed);
    if !sink.keep {
        return;
    }
    let record = Record {
        instance: text(instance),
        status,
        category: text(category),
        message: text(message),
    };
    if let Ok(mut records) = sink.records.lock() {
        records.push(record);
    }
}
