//! What a version adapter tells the core: its tags and magic, the words its text uses, and the
//! rules in which the versions differ. Each adapter implements [`Api`] once (`fmi2::Fmi2`,
//! `fmi3::Fmi3`); the core is generic over it, so the choice is made at compile time.

use super::state::State;
use crate::model::Model;
use crate::var::Kind;

/// One FMI version, as the core needs to know it.
pub trait Api: 'static {
    /// Mixed into the instance tag (see [`instance_tag`]).
    const TAG: u64;
    /// The first bytes of a serialized FMU state this version writes and reads.
    const STATE_MAGIC: [u8; 8];
    /// Whether `SetTime` may go back to the start time and over the last
    /// `CompletedIntegratorStep` to the second last (FMI 3.0.2 section 3.2.1), or not over the
    /// last (FMI 2.0.5 section 3.2.2).
    const SET_TIME_TO_SECOND_LAST_STEP: bool;
    /// FMI 3.0: the value reference after the model's variables is the independent variable
    /// `time` (a Float64 that Get reads and Set refuses), and Set of a Float64 sets continuous
    /// states too in Continuous-Time Mode.
    const TIME: bool;
    /// What this version's text calls things.
    const WORDS: Words;

    /// What this version's model description of `M` identifies it by (the GUID, the
    /// instantiation token).
    fn identity<M: Model>() -> String;

    /// `state` as this version's text writes it.
    #[must_use]
    fn state_name(state: State) -> &'static str {
        Self::WORDS.states.iter().find(|(s, _)| *s == state).map_or("", |(_, name)| name)
    }

    /// The states of `mask`, by [`Api::state_name`], in the order of [`Words::states`].
    #[must_use]
    fn state_names(mask: u16) -> String {
        let names: Vec<&str> =
            Self::WORDS.states.iter().filter(|(s, _)| mask & s.bit() != 0).map(|s| s.1).collect();
        names.join(", ")
    }
}

/// The words of one version's messages: names of functions, arguments, types and states.
pub struct Words {
    /// The states an instance of this version can be in, with their names, in the order
    /// messages list them.
    pub states: [(State, &'static str); 9],
    /// How an instance of Model Exchange and of Co-Simulation is named (`fmuType`, the
    /// instantiation function).
    pub instance_of: [&'static str; 2],
    /// The refusal of a function of the other interface (`{as}`: the instance's
    /// [`Words::instance_of`], `{why}`: the entry's reason) and of one allowed nowhere.
    pub not_served: &'static str,
    pub absent: &'static str,
    /// By [`Type`]: what a Get or Set function of it handles.
    pub types: [&'static str; 5],
    /// The types of variables, Real, Integer, Boolean and Enumeration.
    pub kinds: [&'static str; 4],
    /// The instantiation argument that names the model description, and what it holds.
    pub identity: (&'static str, &'static str),
    pub free_instance: &'static str,
    pub setup_experiment: &'static str,
    pub get_fmu_state: &'static str,
    pub deserialize_fmu_state: &'static str,
    pub serialized_fmu_state_size: &'static str,
    pub completed_integrator_step: &'static str,
    pub enter_event_mode: &'static str,
    /// The arguments: the FMU state, the continuous-state vector (as a whole and as an array),
    /// the numbers of states and event indicators, the arrays of the Get and Set functions,
    /// serialized states, nominals, categories, orders and partial derivatives.
    pub fmu_state: &'static str,
    pub states_vector: &'static str,
    pub states_array: &'static str,
    pub state_count: &'static str,
    pub indicator_count: &'static str,
    pub value_references: &'static str,
    pub values: &'static str,
    pub serialized_state: &'static str,
    pub nominals: &'static str,
    pub categories: &'static str,
    pub orders: &'static str,
    /// Unknowns, knowns, seed and sensitivity of `GetDirectionalDerivative`.
    pub partials: [&'static str; 4],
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

    /// Its name in version `V`'s words.
    pub(crate) fn name<V: Api>(self) -> &'static str {
        let [real, integer, int32, enumeration, boolean] = V::WORDS.types;
        match self {
            Self::Real => real,
            Self::Integer => integer,
            Self::Int32 => int32,
            Self::Enumeration => enumeration,
            Self::Boolean => boolean,
            Self::Other(name) => name,
        }
    }
}

/// Version `V`'s name of the type of a variable of `kind` (`None`: `time`).
pub(crate) fn kind_name<V: Api>(kind: Option<&Kind>) -> &'static str {
    V::WORDS.kinds[match kind {
        None | Some(Kind::Real { .. }) => 0,
        Some(Kind::Integer { .. }) => 1,
        Some(Kind::Boolean { .. }) => 2,
        Some(Kind::Enumeration { .. }) => 3,
    }]
}
