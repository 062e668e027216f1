//! What a version adapter tells the core: its tags and magic, the words its text uses, and the
//! rules in which the versions differ. Each adapter implements [`Api`] once (`fmi2::Fmi2`,
//! `fmi3::Fmi3`); the core is generic over it, so the choice is made at compile time.

use super::state::{Call, Interface, State};
use crate::model::Model;
use crate::status::Fail;
use crate::var::Kind;

/// One FMI version, as the core needs to know it.
pub trait Api: 'static {
    /// Mixed into the instance tag (see [`instance_tag`]).
    const TAG: u64;
    /// The first bytes of a serialized FMU state this version writes and reads.
    const STATE_MAGIC: [u8; 8];
    /// The states an instance of this version can be in, in the order messages list them.
    const STATES: &'static [State];
    /// Whether `SetTime` may go back to the start time and over the last
    /// `CompletedIntegratorStep` to the second last (FMI 3.0.2 section 3.2.1), or not over the
    /// last (FMI 2.0.5 section 3.2.2).
    const SET_TIME_TO_SECOND_LAST_STEP: bool;
    /// The instantiation argument that names the model description, and what it holds
    /// (`fmuGUID`, the GUID).
    const IDENTITY: (&'static str, &'static str);
    /// FMI 3.0: the value reference after the model's variables is the independent variable
    /// `time` (a Float64 that Get reads and Set refuses), and Set of a Float64 sets continuous
    /// states too in Continuous-Time Mode.
    const TIME: bool;

    /// What this version's model description of `M` identifies it by (the GUID, the
    /// instantiation token).
    fn identity<M: Model>() -> String;

    /// What this version calls `name`.
    fn name(name: Name) -> &'static str;

    /// This version's name of the type of a variable of `kind` (`None`: `time`).
    fn kind_name(kind: Option<&Kind>) -> &'static str;

    /// This version's name of what a Get or Set function of `ty` handles.
    fn type_name(ty: Type) -> &'static str;

    /// `state` as this version's text writes it.
    fn state_name(state: State) -> &'static str;

    /// How this version names an instance of `interface` in messages.
    fn instance_of(interface: Interface) -> &'static str;

    /// Why `call` is refused in `state` of an instance of `interface`.
    fn refusal(state: State, interface: Interface, call: &Call) -> Fail;

    /// The states of `mask`, by [`Api::state_name`].
    #[must_use]
    fn state_names(mask: u16) -> String {
        let names: Vec<&str> = Self::STATES
            .iter()
            .filter(|s| mask & s.bit() != 0)
            .map(|s| Self::state_name(*s))
            .collect();
        names.join(", ")
    }
}

/// Something a message names that the two versions call differently.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Name {
    /// `fmi2SetupExperiment`; FMI 3.0 passes the experiment to `fmi3EnterInitializationMode`.
    SetupExperiment,
    GetFmuState,
    DeserializeFmuState,
    SerializedFmuStateSize,
    CompletedIntegratorStep,
    EnterEventMode,
    /// The FMU-state argument.
    FmuState,
    /// The continuous-state vector argument of `Set/GetContinuousStates`.
    States,
    /// The number of continuous states, as the Model Exchange functions' argument.
    StateCount,
    /// The number of event indicators, as `GetEventIndicators`' argument.
    IndicatorCount,
    /// The arrays of the Get and Set functions.
    ValueReferences,
    Values,
    /// The bytes of `DeSerializeFMUstate`.
    SerializedState,
    /// The arrays of `Get/SetContinuousStates` and `GetNominalsOfContinuousStates`.
    StatesArray,
    Nominals,
    /// The array of `SetDebugLogging`.
    Categories,
    /// The orders of `GetRealOutputDerivatives`.
    Orders,
}

/// Tag at the start of every instance of `M` made by version `V`, checked on every call so that
/// a stale or foreign pointer is refused rather than used (a cheap check, not a proof): the
/// version's tag mixed with the model identifier and version, so that an instance of another
/// FMU of this layer in the same process (whose functions have the same names), or of the
/// other version, is refused too.
#[must_use]
pub const fn instance_tag<M: Model, V: Api>() -> u64 {
    V::TAG
        ^ fnv1a(M::INFO.model_identifier.as_bytes())
        ^ fnv1a(M::INFO.version.as_bytes()).rotate_left(32)
}

/// FNV-1a, 64 bit: a checksum, and the tags that tell instances and FMU states of different
/// models apart.
#[must_use]
pub const fn fnv1a(bytes: &[u8]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    let mut i = 0;
    while i < bytes.len() {
        h ^= bytes[i] as u64;
        h = h.wrapping_mul(0x0100_0000_01b3);
        i += 1;
    }
    h
}

/// What a Get or Set function handles.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Type {
    /// Reals (FMI 2.0's Real, FMI 3.0's Float64, with `time`).
    Real,
    /// FMI 2.0's Integer: integers and enumerations (section 2.1.7).
    Integer,
    /// FMI 3.0's Int32: integers only.
    Int32,
    /// FMI 3.0's Int64: enumerations (section 2.4.7.5).
    Enumeration,
    Boolean,
    /// A type no variable of the layer has (String, Int8, ...), by the function's name.
    Other(&'static str),
}

impl Type {
    /// Whether a variable of `kind` (`None`: FMI 3.0's `time`) is of this type.
    pub(crate) const fn accepts(self, kind: Option<&Kind>) -> bool {
        matches!(
            (self, kind),
            (Self::Real, None | Some(Kind::Real { .. }))
                | (Self::Integer, Some(Kind::Integer { .. } | Kind::Enumeration { .. }))
                | (Self::Int32, Some(Kind::Integer { .. }))
                | (Self::Enumeration, Some(Kind::Enumeration { .. }))
                | (Self::Boolean, Some(Kind::Boolean { .. }))
        )
    }
}
