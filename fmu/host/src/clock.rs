//! The CPU time of the calling thread, to bound one FMI call on CPU rather than wall-clock time
//! (so that a loaded machine does not make a bounded call look like a hang).

use std::time::Duration;

/// The CPU time this thread has used (zero where the clock is not available).
#[cfg(target_os = "linux")]
#[must_use]
pub fn thread_cpu_time() -> Duration {
    #[repr(C)]
    struct Timespec {
        tv_sec: i64,
        tv_nsec: i64,
    }
    extern "C" {
        fn clock_gettime(clock: i32, tp: *mut Timespec) -> i32;
    }
    const CLOCK_THREAD_CPUTIME_ID: i32 = 3;
    let mut t = Timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // SAFETY: a valid out-pointer; the clock exists on Linux.
    if unsafe { clock_gettime(CLOCK_THREAD_CPUTIME_ID, &mut t) } != 0 {
        return Duration::ZERO;
    }
    Duration::new(
        u64::try_from(t.tv_sec).unwrap_or(0),
        u32::try_from(t.tv_nsec).unwrap_or(0),
    )
}

/// The CPU time this thread has used (zero where the clock is not available).
#[cfg(not(target_os = "linux"))]
#[must_use]
pub fn thread_cpu_time() -> Duration {
    Duration::ZERO
}
