//! A counting global allocator: allocations and live bytes, per thread (so that a test's
//! harness threads are not counted). A test binary declares
//! `#[global_allocator] static A: fmu_host::Counting = fmu_host::Counting;`.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

/// The system allocator, counting what this thread allocates.
pub struct Counting;

thread_local! {
    static ALLOCATIONS: Cell<u64> = const { Cell::new(0) };
    static LIVE_BYTES: Cell<i64> = const { Cell::new(0) };
}

fn count(bytes: i64, allocation: bool) {
    // `try_with`: the allocator may run while the thread's locals are being destroyed.
    let _ = ALLOCATIONS.try_with(|a| a.set(a.get() + u64::from(allocation)));
    let _ = LIVE_BYTES.try_with(|l| l.set(l.get() + bytes));
}

fn size(bytes: usize) -> i64 {
    i64::try_from(bytes).unwrap_or(i64::MAX)
}

// SAFETY: forwards to the system allocator; only counts (`alloc_zeroed` is the trait's, on
// `alloc`).
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        count(size(layout.size()), true);
        // SAFETY: the caller's layout.
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        count(-size(layout.size()), false);
        // SAFETY: allocated above with this layout.
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        count(size(new_size) - size(layout.size()), true);
        // SAFETY: allocated above with this layout.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

impl Counting {
    /// Allocations (and reallocations) this thread made so far.
    #[must_use]
    pub fn allocations() -> u64 {
        ALLOCATIONS.with(Cell::get)
    }

    /// Bytes this thread allocated and did not free so far.
    #[must_use]
    pub fn live_bytes() -> i64 {
        LIVE_BYTES.with(Cell::get)
    }

    /// The allocations `f` made on this thread.
    pub fn allocations_in(f: impl FnOnce()) -> u64 {
        let before = Self::allocations();
        f();
        Self::allocations() - before
    }
}
