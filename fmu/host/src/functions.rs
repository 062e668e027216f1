//! The tables of a model's FMI 2.0 and FMI 3.0 C functions, filled in process from the layer's
//! generic functions ([`Functions::in_process`], [`Functions3::in_process`]). The tables are
//! written from the layer's own list of its functions (`fmu::__fmi2_functions!`,
//! `fmu::__fmi3_functions!`), each field typed by the function's signature (the layer's
//! `tests/abi.rs` proves them the standard headers' types). Calls go straight through these
//! pointers: no wrapper, no dispatch, nothing allocated.

use bytemuck::Zeroable;
use fmu::state::State;
use fmu::Model;
use std::marker::PhantomData;
use std::os::raw::c_void;

/// A table of an FMU's functions of one FMI version: what [`crate::Handle`] needs of it.
pub trait Table {
    /// `fmi2FreeInstance` or `fmi3FreeInstance`.
    fn free_instance(&self) -> unsafe extern "C" fn(*mut c_void);
    /// The state of an instance (`fmu::fmi2::instance_state`, `fmu::fmi3::instance_state`).
    fn instance_state(&self) -> unsafe fn(*mut c_void) -> Option<State>;
}

/// A function taking an instance: called with every other argument NULL, zero or false.
trait CallWith {
    /// # Safety
    /// `c` is NULL or points to 8 readable bytes that the FMU must refuse by its tag.
    unsafe fn call_with(self, c: *mut c_void) -> u32;
}

/// [`CallWith`] for the functions with each number of arguments up to that of `$a`.
macro_rules! call_with {
    () => { call_with!(@); };
    ($a:ident $($b:ident)*) => { call_with!(@ $a $($b)*); call_with!($($b)*); };
    (@ $($a:ident)*) => {
        impl<$($a: Zeroable),*> CallWith for unsafe extern "C" fn(*mut c_void $(, $a)*) -> u32 {
            unsafe fn call_with(self, c: *mut c_void) -> u32 {
                // SAFETY: the caller's promise; every other argument is NULL, zero or false.
                unsafe { self(c $(, $a::zeroed())*) }
            }
        }
    };
}
call_with!(A B C D E F G H);

/// The table `$table` of `fmu::$v`'s functions, in the form of the layer's list: `plain` (not
/// generic), `raw` (generic, no status: instantiation and `FreeInstance`), `guarded` (generic,
/// a status: every function that takes an instance).
macro_rules! table {
    ([$table:ident $v:ident $free:ident $constant:ident]
     plain { $($p:ident($($pa:ident: $pt:ty),*) $(-> $pr:ty)?;)* }
     raw { $($r:ident<M>($($ra:ident: $rt:ty),*) $(-> $rr:ty)?;)* }
     guarded { $($g:ident<M>($($ga:ident: $gt:ty),*) -> $gr:ty;)* }) => {
        /// Every function of the version by its C name. Calling one is `unsafe`: the pointer
        /// rules of the standard apply. Not `Clone` and not constructible outside this crate:
        /// a table is `'static` (in process), so that the safe calls of the instances only
        /// ever go through valid pointers.
        #[allow(non_snake_case)]
        #[non_exhaustive]
        pub struct $table {
            $( pub $p: unsafe extern "C" fn($($pt),*) $(-> $pr)?, )*
            $( pub $r: unsafe extern "C" fn($($rt),*) $(-> $rr)?, )*
            $( pub $g: unsafe extern "C" fn($($gt),*) -> $gr, )*
            /// The state-machine state of an instance (`fmu::<version>::instance_state`).
            pub instance_state: unsafe fn(*mut c_void) -> Option<State>,
        }

        impl $table {
            pub(super) const fn of<M: Model>() -> Self {
                Self {
                    $( $p: fmu::$v::$p, )*
                    $( $r: fmu::$v::$r::<M>, )*
                    $( $g: fmu::$v::$g::<M>, )*
                    instance_state: fmu::$v::instance_state::<M>,
                }
            }

            /// The layer's generic functions for `M`, in this process: a `'static` table (a
            /// constant, nothing allocated).
            #[must_use]
            pub fn in_process<M: Model>() -> &'static Self {
                &InProcess::<M>::$constant
            }

            /// Calls every function that takes an instance with `c`, and every other argument
            /// NULL, zero or false, then the version's `FreeInstance(c)`: each C name with its
            /// status.
            ///
            /// # Safety
            /// `c` is NULL or no instance of this version at all, but points to 8 readable
            /// bytes (the FMU must refuse it by its tag without touching anything else).
            pub(crate) unsafe fn call_each(&self, c: *mut c_void) -> Vec<(&'static str, u32)> {
                // SAFETY (every call): the caller's promise.
                let calls = vec![$( (stringify!($g), unsafe { self.$g.call_with(c) }), )*];
                // SAFETY: as above.
                unsafe { (self.$free)(c) };
                calls
            }

            /// Every function that takes an instance, then the version's `FreeInstance`, with a
            /// NULL instance and every other argument NULL, zero or false: each C name with its
            /// status (every call must be refused).
            #[must_use]
            pub fn each_with_null_instance(&self) -> Vec<(&'static str, u32)> {
                // SAFETY: NULL.
                unsafe { self.call_each(std::ptr::null_mut()) }
            }
        }

        impl crate::Table for $table {
            fn free_instance(&self) -> unsafe extern "C" fn(*mut c_void) {
                self.$free
            }
            fn instance_state(&self) -> unsafe fn(*mut c_void) -> Option<State> {
                self.instance_state
            }
        }
    };
}

/// The FMI 2.0 table, its signatures read with the version's C types in scope.
mod fmi2 {
    use super::{CallWith, InProcess, Model, State};
    use fmu::fmi2::c::*;
    use std::os::raw::c_void;
    fmu::__fmi2_functions!(table; Functions fmi2 fmi2FreeInstance FUNCTIONS);
}

/// The FMI 3.0 table, the same way.
mod fmi3 {
    use super::{CallWith, InProcess, Model, State};
    use fmu::fmi3::c::*;
    use std::os::raw::c_void;
    fmu::__fmi3_functions!(table; Functions3 fmi3 fmi3FreeInstance FUNCTIONS3);
}

pub use fmi2::Functions;
pub use fmi3::Functions3;

/// Holds the in-process table of `M` as a constant, so that a reference to it is `'static`.
struct InProcess<M>(PhantomData<M>);

impl<M: Model> InProcess<M> {
    const FUNCTIONS: Functions = Functions::of::<M>();
    const FUNCTIONS3: Functions3 = Functions3::of::<M>();
}
