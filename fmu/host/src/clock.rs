//! The CPU time of the calling thread, to bound one FMI call on CPU rather than wall-clock time
//! (so that a loaded machine does not make a bounded call look like a hang).

use std::time::Duration;

/// The CPU time this thread has used (zero where the clock is not available).
#[must_use]
pub fn thread_cpu_time() -> Duration {
    #[cfg(target_os = "linux")]
    {
        let mut t = libc::timespec { tv_sec: 0, tv_nsec: 0 };
        // SAFETY: a valid out-pointer.
        if unsafe { libc::clock_gettime(libc::CLOCK_THREAD_CPUTIME_ID, &mut t) } == 0 {
            let nanos = u32::try_from(t.tv_nsec).unwrap_or(0);
            return Duration::new(u64::try_from(t.tv_sec).unwrap_or(0), nanos);
        }
    }
    Duration::ZERO
}
