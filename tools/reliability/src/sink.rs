//! What an instance logs, as the host sees it: the C logger `reliability_logger`
//! (`src/logger.c`) formats the message and calls [`reliability_record`], which appends it to the
//! [`Sink`] passed as `componentEnvironment`.

use fmu::c::{fmi2ComponentEnvironment, fmi2Status, fmi2String};
use std::ffi::CStr;
use std::os::raw::{c_char, c_uint, c_void};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;

extern "C" {
    /// `src/logger.c`: the variadic `fmi2CallbackLogger`.
    pub fn reliability_logger(
        env: fmi2ComponentEnvironment,
        instance: fmi2String,
        status: fmi2Status,
        category: fmi2String,
        message: fmi2String,
        ...
    );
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
    pub count: AtomicUsize,
    pub records: Mutex<Vec<Record>>,
}

impl Sink {
    #[must_use]
    pub fn recording() -> Self {
        Self {
            keep: true,
            ..Self::default()
        }
    }

    #[must_use]
    pub fn counting() -> Self {
        Self::default()
    }

    /// The `componentEnvironment` that sends messages here. The sink must outlive the instance.
    #[must_use]
    pub fn env(&self) -> fmi2ComponentEnvironment {
        std::ptr::from_ref(self).cast_mut().cast::<c_void>()
    }

    #[must_use]
    pub fn count(&self) -> usize {
        self.count.load(Ordering::Relaxed)
    }

    /// Takes the records received so far.
    pub fn take(&self) -> Vec<Record> {
        self.records
            .lock()
            .map(|mut r| std::mem::take(&mut *r))
            .unwrap_or_default()
    }
}

fn text(p: *const c_char) -> String {
    if p.is_null() {
        "<NULL>".into()
    } else {
        // SAFETY: the FMU passes NUL-terminated strings (checked by the tests that read them).
        unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
    }
}

/// Called by the C logger with the formatted message; `env` is a live [`Sink`] or NULL.
#[no_mangle]
pub unsafe extern "C" fn reliability_record(
    env: *mut c_void,
    instance: *const c_char,
    status: c_uint,
    category: *const c_char,
    message: *const c_char,
) {
    if env.is_null() {
        return;
    }
    // SAFETY: every user of this logger passes a live `Sink` as componentEnvironment.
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
