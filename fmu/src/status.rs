//! Outcomes inside the layer. Function bodies return `Result<Res, Fail>` so that `?` works;
//! only the boundary ([`crate::fmi2`]) turns them into an `fmi2Status`.

use crate::c::{
    fmi2Status, fmi2Status_fmi2Discard, fmi2Status_fmi2Error, fmi2Status_fmi2Fatal,
    fmi2Status_fmi2OK, fmi2Status_fmi2Warning,
};
use crate::model::ModelError;

/// A successful call: `fmi2OK`, or `fmi2Warning` (whose message was logged where it arose).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Res {
    Ok,
    Warning,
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
    pub const fn status(self) -> fmi2Status {
        match self {
            Self::Ok => fmi2Status_fmi2OK,
            Self::Warning => fmi2Status_fmi2Warning,
        }
    }
}

impl Fail {
    #[must_use]
    pub const fn status(&self) -> fmi2Status {
        match self {
            Self::Discard(_) => fmi2Status_fmi2Discard,
            Self::Error(_) => fmi2Status_fmi2Error,
            Self::Fatal(_) => fmi2Status_fmi2Fatal,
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
