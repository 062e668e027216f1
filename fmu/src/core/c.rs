//! The macros that write out the C headers' types with the headers' names (`fmi2::c`,
//! `fmi3::c`).

/// The headers' type aliases, `name = type`.
macro_rules! c_types {
    ($($(#[$meta:meta])* $name:ident = $t:ty),* $(,)?) => {$(
        $(#[$meta])*
        pub type $name = $t;
    )*};
}
pub(crate) use c_types;

/// C enumerations as bindgen names them: the type (`c_uint`) and a constant per value, from 0.
macro_rules! c_enums {
    ($($type:ident { $($name:ident)* })*) => {$(
        pub type $type = c_uint;
        c_enums!(@values $type, 0, $($name)*);
    )*};
    (@values $type:ident, $value:expr, $name:ident $($rest:ident)*) => {
        pub const $name: $type = $value;
        c_enums!(@values $type, $value + 1, $($rest)*);
    };
    (@values $type:ident, $value:expr,) => {};
}
pub(crate) use c_enums;
