//! What the operations and the oracle need to know of an FMI version: its instances' slots,
//! the names of its functions, and how to ask an instance for its time and take a step.

use super::{Host, Slot, SLOTS};
use fmu::state::State;
use fmu_host::{FmuStates, Instance, Instance3, Record};

/// The FMU-state functions' C names, in the order of [`FmuStates`]'s methods, and the
/// function that resets.
pub(super) struct Names {
    pub get: &'static str,
    pub set: &'static str,
    pub free: &'static str,
    pub size: &'static str,
    pub serialize: &'static str,
    pub deserialize: &'static str,
    pub reset: &'static str,
}

/// An FMI version of the harness: FMI 2.0 ([`V2`]) or FMI 3.0 ([`V3`]).
pub(super) trait Version {
    type Instance: FmuStates + 'static;
    const NAMES: Names;
    /// Whether it is FMI 3.0 (for the serialized states kept: a blob belongs to one version).
    const FMI3: bool;

    fn slots<'h>(host: &'h Host<'_>) -> &'h [Option<Slot<Self::Instance>>; SLOTS];
    fn slots_mut<'h>(host: &'h mut Host<'_>) -> &'h mut [Option<Slot<Self::Instance>>; SLOTS];
    /// The instance of the empty slots (every call with a NULL instance).
    fn null<'h>(host: &'h Host<'_>) -> &'h Self::Instance;
    /// Frees a NULL instance (which must do nothing).
    fn free_null(host: &Host<'_>);

    fn state(instance: &Self::Instance) -> Option<State>;
    fn take_records(instance: &Self::Instance) -> Vec<Record>;
    /// The instance name the logger is given with each message (FMI 3.0's has none).
    fn logged_name(slot_name: &str) -> &str;

    /// The last successful time of slot `s`, if the state allows asking.
    fn now(host: &mut Host<'_>, s: usize) -> Option<f64>;
    /// A step of slot `s` from `t` by `h`, with the checks of its outcome; its status.
    fn step(host: &mut Host<'_>, s: usize, t: f64, h: f64) -> u32;
    /// Every Float64 (Real) variable of slot `s`: the status and the bit patterns.
    fn reals(host: &mut Host<'_>, s: usize) -> (u32, Vec<u64>);
}

pub(super) struct V2;
pub(super) struct V3;

/// `Version` for `$v`: its instance type, FMI 3.0 or not, its slots and NULL instance, its
/// functions' names, how it checks the tag and names the logging instance, and the host's
/// functions that ask its time, step it and read its reals.
macro_rules! version {
    ($v:ident: $instance:ty, fmi3 $fmi3:literal, $slots:ident, $null:ident, $functions:ident,
     $names:expr, logged |$n:ident| $logged:expr,
     $now:ident, $step:ident, $reals:ident) => {
        impl Version for $v {
            type Instance = $instance;
            const NAMES: Names = $names;
            const FMI3: bool = $fmi3;

            fn slots<'h>(host: &'h Host<'_>) -> &'h [Option<Slot<Self::Instance>>; SLOTS] {
                &host.$slots
            }
            fn slots_mut<'h>(
                host: &'h mut Host<'_>,
            ) -> &'h mut [Option<Slot<Self::Instance>>; SLOTS] {
                &mut host.$slots
            }
            fn null<'h>(host: &'h Host<'_>) -> &'h Self::Instance {
                &host.$null
            }
            fn free_null(host: &Host<'_>) {
                drop(<$instance>::null(host.$functions));
            }
            fn state(instance: &Self::Instance) -> Option<State> {
                instance.state()
            }
            fn take_records(instance: &Self::Instance) -> Vec<Record> {
                instance.take_records()
            }
            fn logged_name($n: &str) -> &str {
                $logged
            }
            fn now(host: &mut Host<'_>, s: usize) -> Option<f64> {
                host.$now(s)
            }
            fn step(host: &mut Host<'_>, s: usize, t: f64, h: f64) -> u32 {
                host.$step(s, t, h)
            }
            fn reals(host: &mut Host<'_>, s: usize) -> (u32, Vec<u64>) {
                host.$reals(s)
            }
        }
    };
}

version! { V2: Instance<'static>, fmi3 false, slots, null, functions,
    Names {
        get: "fmi2GetFMUstate",
        set: "fmi2SetFMUstate",
        free: "fmi2FreeFMUstate",
        size: "fmi2SerializedFMUstateSize",
        serialize: "fmi2SerializeFMUstate",
        deserialize: "fmi2DeSerializeFMUstate",
        reset: "fmi2Reset",
    },
    logged |name| name,
    last_successful_time, step_at, all_reals
}

version! { V3: Instance3<'static>, fmi3 true, slots3, null3, functions3,
    Names {
        get: "fmi3GetFMUState",
        set: "fmi3SetFMUState",
        free: "fmi3FreeFMUState",
        size: "fmi3SerializedFMUStateSize",
        serialize: "fmi3SerializeFMUState",
        deserialize: "fmi3DeserializeFMUState",
        reset: "fmi3Reset",
    },
    logged |_name| "",
    time3, step_at3, all_float64
}
