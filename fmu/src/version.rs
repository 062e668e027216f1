//! The FMI version an archive is of, for the model-description and documentation writers
//! (the C functions' words are each version's [`Api`](crate::core::Api)).

/// An FMI version this layer implements.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Fmi {
    V2,
    V3,
}

impl Fmi {
    /// `fmiVersion` of the model description.
    #[must_use]
    pub const fn number(self) -> &'static str {
        ["2.0", "3.0"][self as usize]
    }

    /// The prefix of this version's names (`fmi2Warning`, `fmi3Warning`, ...).
    #[must_use]
    pub const fn prefix(self) -> &'static str {
        ["fmi2", "fmi3"][self as usize]
    }
}
