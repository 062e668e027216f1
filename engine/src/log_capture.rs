//! The FMUs' log messages. rust-fmi hands every message of every instance to the `log` crate's
//! one logger; this logger keeps the FMU messages (those of rust-fmi's logger callbacks) in a
//! buffer of the calling thread, from which the master takes them after each call of an
//! instance (FMI calls are synchronous: a message logged during a call is that instance's).

use std::cell::RefCell;
use std::sync::atomic::{AtomicUsize, Ordering};

/// The module paths under which rust-fmi's FMI 2.0 (fmi-sys) and FMI 3.0 logger callbacks log.
const FMU_MODULES: [&str; 2] = ["logger", "fmu"];

thread_local! {
    static BUFFER: RefCell<Vec<String>> = const { RefCell::new(Vec::new()) };
}

/// The messages waiting in all threads' buffers: checked after every FMI call, where a
/// thread-local flag would cost a `__tls_get_addr` call in the extension module (a shared
/// library); a thread reads its own buffer only once this is not 0.
static WAITING: AtomicUsize = AtomicUsize::new(0);

struct Capture;

impl log::Log for Capture {
    fn enabled(&self, metadata: &log::Metadata) -> bool {
        metadata.level() <= log::Level::Trace
    }

    fn log(&self, record: &log::Record) {
        if !record
            .module_path()
            .is_some_and(|m| FMU_MODULES.contains(&m))
        {
            return;
        }
        let text = record.args().to_string();
        BUFFER.with(|b| b.borrow_mut().push(text));
        WAITING.fetch_add(1, Ordering::Relaxed);
    }

    fn flush(&self) {}
}

static CAPTURE: Capture = Capture;

/// Installs the logger once per process (a process that has another `log` logger keeps it:
/// then the messages go there and the master reports none).
pub fn install() {
    if log::set_logger(&CAPTURE).is_ok() {
        // FMI 2.0's fmi2Discard messages arrive at the Trace level
        log::set_max_level(log::LevelFilter::Trace);
    }
}

/// Whether this thread may have messages waiting (some thread has).
#[inline]
pub fn pending() -> bool {
    WAITING.load(Ordering::Relaxed) != 0
}

/// This thread's waiting messages, oldest first.
pub fn take() -> Vec<String> {
    let taken = BUFFER.with(|b| std::mem::take(&mut *b.borrow_mut()));
    WAITING.fetch_sub(taken.len(), Ordering::Relaxed);
    taken
}
