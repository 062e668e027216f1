//! The safe misuse arguments (the module documentation of `instance`) as the C pointers the FMU
//! is given.

use fmu::c::fmi2String;
use std::ffi::CStr;
use std::ptr::{null, null_mut};

/// `Some(a)` as a pointer to its first element, after checking that it has `n` of them.
#[track_caller]
pub(crate) fn array<T>(a: Option<&[T]>, n: usize) -> *const T {
    a.map_or(null(), |a| {
        assert!(n <= a.len(), "an array of {} elements, told {n}", a.len());
        a.as_ptr()
    })
}

#[track_caller]
pub(crate) fn array_mut<T>(a: Option<&mut [T]>, n: usize) -> *mut T {
    a.map_or(null_mut(), |a| {
        assert!(n <= a.len(), "an array of {} elements, told {n}", a.len());
        a.as_mut_ptr()
    })
}

pub(crate) fn out<T>(p: Option<&mut T>) -> *mut T {
    p.map_or(null_mut(), std::ptr::from_mut)
}

pub(crate) fn strings(a: Option<&[Option<&CStr>]>) -> Option<Vec<fmi2String>> {
    a.map(|a| a.iter().map(|s| s.map_or(null(), CStr::as_ptr)).collect())
}
