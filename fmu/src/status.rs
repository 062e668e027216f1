//! Outcomes inside the layer. Function bodies return `Result<Res, Fail>` so that `?` works;
//! only the guard turns them into a [`Status`].

use crate::model::ModelError;

/// A status as the C functions of both versions return it: `fmi2Status` and `fmi3Status` are
/// the same C enumeration values (`fmi2::c`, `fmi3::c` assert it).
pub type Status = std::os::raw::c_uint;
pub const OK: Status = 0;
pub const WARNING: Status = 1;
pub const DISCARD: Status = 2;
pub const ERROR: Status = 3;
pub const FATAL: Status = 4;

/// A successful call: `fmi2OK`, or `fmi2Warning` (whose message was logged where it arose).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Res {
    Ok = OK as isize,
    Warning = WARNING as isize,
}

/// A failed call, with the message the boundary logs (without the function name, which the
/// boundary puts in front).
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Fail {
    /// `fmi2Discard`: the call could not do what was asked, the instance is still usable.
    Discard(String),
    /// `fmi2Error`: the instance moves to the error state.
    Error(String),
    /// `fmi2Fatal`: the instance moves to the fatal state.
    Fatal(String),
}

pub type FmiResult<T = Res> = Result<T, Fail>;

impl Res {
    #[must_use]
    pub const fn status(self) -> Status {
        self as Status
    }
}

impl Fail {
    #[must_use]
    pub const fn status(&self) -> Status {
        match self {
            Self::Discard(_) => DISCARD,
            Self::Error(_) => ERROR,
            Self::Fatal(_) => FATAL,
        }
    }

    #[must_use]
    pub fn message(&self) -> &str {
        match self {
            Self::Discard(m) | Self::Error(m) | Self::Fatal(m) => m,
        }
    }
}

/// Shorthand for `Err(Fail::Error(..))` with a formatted message.
macro_rules! error {
    ($($arg:tt)*) => {
        Err($crate::status::Fail::Error(format!($($arg)*)))
    };
}
pub(crate) use error;

impl From<ModelError> for Fail {
    fn from(e: ModelError) -> Self {
        match e {
            ModelError::Discard { message, .. } => Self::Discard(message),
            ModelError::Error(message) => Self::Error(message),
        }
    }
}
