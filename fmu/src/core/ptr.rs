//! The pointer helpers of the C functions: the arrays and out-pointers a host passes, each
//! refused with a message when the standard's pointer rules do not allow it.

use crate::status::{Fail, FmiResult};

/// The longest array of `T` and `V` elements that fits in memory.
pub(crate) const fn max_len<T, V>() -> usize {
    let (t, v) = (std::mem::size_of::<T>(), std::mem::size_of::<V>());
    let size = if t > v { t } else { v };
    isize::MAX as usize / if size == 0 { 1 } else { size }
}

/// The array `ptr[0..n]`; NULL is fine for `n == 0` and refused otherwise. The cheap accept
/// test first, the message only for a refused array.
#[inline(always)]
pub(crate) unsafe fn slice<'a, T>(ptr: *const T, n: usize, what: &str) -> FmiResult<&'a [T]> {
    if n != 0 && !ptr.is_null() && n <= max_len::<T, T>() {
        // SAFETY: non-null; the host promises `n` valid elements (module pointer rules).
        return Ok(unsafe { std::slice::from_raw_parts(ptr, n) });
    }
    if n == 0 {
        return Ok(&[]);
    }
    Err(bad_array(what, n, ptr.is_null()))
}

/// The writable array `ptr[0..n]`, with the rules of [`slice`].
#[inline(always)]
pub(crate) unsafe fn slice_mut<'a, T>(ptr: *mut T, n: usize, what: &str) -> FmiResult<&'a mut [T]> {
    if n != 0 && !ptr.is_null() && n <= max_len::<T, T>() {
        // SAFETY: non-null; the host promises `n` valid, writable elements it does not alias.
        return Ok(unsafe { std::slice::from_raw_parts_mut(ptr, n) });
    }
    if n == 0 {
        return Ok(&mut []);
    }
    Err(bad_array(what, n, ptr.is_null()))
}

/// Why the array `what` of length `n > 0` is refused.
#[cold]
#[inline(never)]
fn bad_array(what: &str, n: usize, null: bool) -> Fail {
    Fail::Error(if null {
        format!("{what} is NULL but its length is {n}")
    } else {
        format!("{what} has an impossible length {n}")
    })
}

/// The value behind an out-pointer, refused when NULL.
#[inline(always)]
pub(crate) unsafe fn out<'a, T>(ptr: *mut T, what: &str) -> FmiResult<&'a mut T> {
    // SAFETY: the host promises a valid pointer when it is non-null.
    match unsafe { ptr.as_mut() } {
        Some(r) => Ok(r),
        None => Err(null_pointer(what)),
    }
}

#[cold]
#[inline(never)]
fn null_pointer(what: &str) -> Fail {
    Fail::Error(format!("{what} is NULL"))
}
