//! The FMI 3.0 functions have exactly the C types `fmi-sys` generates from the standard's
//! headers (`fmi3FunctionTypes.h`): each generic function of the layer's table is assigned to
//! the field of the same name of `fmi-sys`'s `Fmi3Binding`, which only compiles if every
//! argument and result type is identical; and the table has every function of the header.
mod common;

use common::Osc;
use fmi_sys::fmi3 as sys;
use fmu::fmi3;
use std::mem::size_of;

/// From the list of `export_fmu!` (`__fmi3_functions!`): `assign_every_function`, which
/// assigns each function to the field of its name of an `Fmi3Binding` (it compiles only if
/// every function has `fmi-sys`'s type; it is never called, as a binding is made by loading a
/// library), and `NAMES`, the list's functions.
macro_rules! standard_types {
    ([] $($group:ident {
        $($name:ident $(<$m:ident>)? ($($arg:ident: $t:ty),* $(,)?) $(-> $ret:ty)?;)*
    })*) => {
        #[allow(dead_code)]
        fn assign_every_function(binding: &mut sys::Fmi3Binding) {
            $($( binding.$name = Ok(fmi3::$name $(::<osc!($m)>)?); )*)*
        }

        const NAMES: &[&str] = &[$($(stringify!($name),)*)*];
    };
}

/// The model of a generic function (`$m` only marks it as generic).
macro_rules! osc {
    ($m:ident) => {
        Osc
    };
}

fmu::__fmi3_functions!(standard_types;);

#[test]
fn the_list_has_every_function_of_the_standard_once() {
    // fmi3FunctionTypes.h of FMI 3.0 declares 75 function types (`fmi3…TYPE`).
    assert_eq!(NAMES.len(), 75, "{NAMES:?}");
    let mut unique = NAMES.to_vec();
    unique.sort_unstable();
    unique.dedup();
    assert_eq!(unique.len(), NAMES.len());
    assert!(NAMES.iter().all(|n| n.starts_with("fmi3")));
}

/// The C scalar types are the headers' (`fmi3Boolean` is C's `bool`).
#[test]
fn scalar_types_match_the_standard() {
    assert_eq!(
        size_of::<fmi3::c::fmi3Boolean>(),
        size_of::<sys::fmi3Boolean>()
    );
    assert_eq!(
        size_of::<fmi3::c::fmi3Status>(),
        size_of::<sys::fmi3Status>()
    );
    assert_eq!(fmi3::c::fmi3Status_fmi3Fatal, sys::fmi3Status_fmi3Fatal);
    assert_eq!(
        fmi3::c::fmi3DependencyKind_fmi3Dependent,
        sys::fmi3DependencyKind_fmi3Dependent
    );
}
