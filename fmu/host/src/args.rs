//! The safe misuse arguments (`calls`) as the C pointers the FMU is given, and the strings it
//! returns as Rust strings.

use std::ffi::CStr;
use std::os::raw::c_char;
use std::ptr::{null, null_mut};

/// An input array: NULL for `None`.
pub type In<'a, T> = Option<&'a [T]>;
/// An output array: NULL for `None`.
pub type Mut<'a, T> = Option<&'a mut [T]>;
/// An out-argument: NULL for `None`.
pub type Out<'a, T> = Option<&'a mut T>;

/// `Some(a)` as a pointer to its first element, after checking that it has `n` of them.
#[track_caller]
pub(crate) fn ptr<T>(a: In<T>, n: usize) -> *const T {
    a.map_or(null(), |a| {
        assert!(n <= a.len(), "an array of {} elements, told {n}", a.len());
        a.as_ptr()
    })
}

#[track_caller]
pub(crate) fn ptr_mut<T>(a: Mut<T>, n: usize) -> *mut T {
    a.map_or(null_mut(), |a| {
        assert!(n <= a.len(), "an array of {} elements, told {n}", a.len());
        a.as_mut_ptr()
    })
}

pub(crate) fn out<T>(p: Out<T>) -> *mut T {
    p.map_or(null_mut(), std::ptr::from_mut)
}

/// A C string argument: NULL for `None`.
pub(crate) fn c_str(s: Option<&CStr>) -> *const c_char {
    s.map_or(null(), CStr::as_ptr)
}

/// C strings as the array of pointers the FMU is given (NULL for `None`).
pub(crate) fn strings(a: In<Option<&CStr>>) -> Option<Vec<*const c_char>> {
    a.map(|a| a.iter().copied().map(c_str).collect())
}

/// A string the FMU returned or passed, copied (NULL as `None`).
///
/// # Safety
/// `p` is NULL or a NUL-terminated string.
pub(crate) unsafe fn text(p: *const c_char) -> Option<String> {
    // SAFETY: the caller's promise.
    (!p.is_null()).then(|| unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned())
}
