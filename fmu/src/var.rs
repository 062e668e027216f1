//! The one declaration of a model's variables.
//!
//! A model lists its variables once with [`variables!`](crate::variables); the value references,
//! the start values, the get/set dispatch, `modelDescription.xml`, the GUID and the generated
//! documentation all derive from that list. The value reference of a variable is its position in
//! the list (0-based), so `ModelVariables` index = value reference + 1.

/// FMI 2.0 `causality`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Causality {
    Parameter,
    CalculatedParameter,
    Input,
    Output,
    Local,
    Independent,
}

/// FMI 2.0 `variability`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Variability {
    Constant,
    Fixed,
    Tunable,
    Discrete,
    Continuous,
}

/// FMI 2.0 `initial`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Initial {
    Exact,
    Approx,
    Calculated,
}

/// The FMI type of a variable, with its start value where it has one; an enumeration's
/// `type_name` names an [`EnumType`] of the model.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Kind {
    Real { start: Option<f64> },
    Integer { start: Option<i32> },
    Boolean { start: Option<bool> },
    Enumeration { type_name: &'static str, start: Option<i32> },
}

/// An enumeration type (`TypeDefinitions/SimpleType/Enumeration`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EnumType {
    pub name: &'static str,
    pub description: &'static str,
    /// `(name, value, description)` of each item.
    pub items: &'static [(&'static str, i32, &'static str)],
}

/// Which knowns an unknown depends on, by variable name. `All` omits the `dependencies`
/// attribute, which the standard reads as "depends on every known".
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Dependencies {
    All,
    On(&'static [&'static str]),
}

/// One model variable, as `ScalarVariable` describes it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Variable {
    pub name: &'static str,
    pub description: &'static str,
    pub causality: Causality,
    pub variability: Variability,
    pub initial: Option<Initial>,
    pub kind: Kind,
    pub unit: Option<&'static str>,
    pub min: Option<f64>,
    pub max: Option<f64>,
    /// For outputs: dependencies at communication points (`ModelStructure/Outputs`).
    pub output_dependencies: Dependencies,
    /// For initial unknowns: dependencies in Initialization Mode
    /// (`ModelStructure/InitialUnknowns`).
    pub initial_dependencies: Dependencies,
    /// The name of the variable this one is the time derivative of (`derivative` attribute);
    /// such variables make up `ModelStructure/Derivatives`.
    pub derivative_of: Option<&'static str>,
}

impl Variable {
    const fn new(kind: Kind, causality: Causality, variability: Variability) -> Self {
        Self {
            name: "",
            description: "",
            causality,
            variability,
            initial: None,
            kind,
            unit: None,
            min: None,
            max: None,
            output_dependencies: Dependencies::All,
            initial_dependencies: Dependencies::All,
            derivative_of: None,
        }
    }

    /// A real variable computed by the model (`initial = calculated`, no start value).
    const fn calculated(causality: Causality, variability: Variability) -> Self {
        Self::new(Kind::Real { start: None }, causality, variability).initial(Initial::Calculated)
    }

    /// A fixed parameter with its start value (`initial = exact`).
    const fn parameter(kind: Kind) -> Self {
        Self::new(kind, Causality::Parameter, Variability::Fixed).initial(Initial::Exact)
    }

    /// A continuous real input with its start value.
    pub const fn real_input(start: f64) -> Self {
        Self::new(Kind::Real { start: Some(start) }, Causality::Input, Variability::Continuous)
    }

    /// A continuous real output; give it `initial` and, for exact/approx, a start.
    pub const fn real_output() -> Self {
        Self::calculated(Causality::Output, Variability::Continuous)
    }

    /// A continuous real local variable (a state derivative of Model Exchange, for one).
    pub const fn real_local() -> Self {
        Self::calculated(Causality::Local, Variability::Continuous)
    }

    /// A fixed real parameter (set before initialization only).
    pub const fn real_parameter(start: f64) -> Self {
        Self::parameter(Kind::Real { start: Some(start) })
    }

    /// A fixed real parameter computed from other parameters.
    pub const fn real_calculated_parameter() -> Self {
        Self::calculated(Causality::CalculatedParameter, Variability::Fixed)
    }

    /// A fixed integer parameter.
    pub const fn integer_parameter(start: i32) -> Self {
        Self::parameter(Kind::Integer { start: Some(start) })
    }

    /// A fixed enumeration parameter of the model's enumeration type `type_name`.
    pub const fn enum_parameter(type_name: &'static str, start: i32) -> Self {
        Self::parameter(Kind::Enumeration { type_name, start: Some(start) })
    }

    /// Makes a parameter tunable (a master may change it between steps).
    pub const fn tunable(mut self) -> Self {
        self.variability = Variability::Tunable;
        self
    }

    pub const fn initial(mut self, initial: Initial) -> Self {
        self.initial = Some(initial);
        self
    }

    /// Sets the start value of a real (for outputs with `initial` exact or approx).
    pub const fn start(mut self, start: f64) -> Self {
        self.kind = Kind::Real { start: Some(start) };
        self
    }

    pub const fn unit(mut self, unit: &'static str) -> Self {
        self.unit = Some(unit);
        self
    }

    pub const fn min(mut self, min: f64) -> Self {
        self.min = Some(min);
        self
    }

    pub const fn max(mut self, max: f64) -> Self {
        self.max = Some(max);
        self
    }

    pub const fn describe(mut self, description: &'static str) -> Self {
        self.description = description;
        self
    }

    pub const fn output_depends_on(mut self, names: &'static [&'static str]) -> Self {
        self.output_dependencies = Dependencies::On(names);
        self
    }

    pub const fn initial_depends_on(mut self, names: &'static [&'static str]) -> Self {
        self.initial_dependencies = Dependencies::On(names);
        self
    }

    pub const fn derivative_of(mut self, name: &'static str) -> Self {
        self.derivative_of = Some(name);
        self
    }

    /// Used by [`variables!`](crate::variables): the name is the identifier in the list.
    #[doc(hidden)]
    pub const fn named(mut self, name: &'static str) -> Self {
        self.name = name;
        self
    }

    /// The real start value, if this is a real with one.
    #[must_use]
    pub const fn real_start(&self) -> Option<f64> {
        match self.kind {
            Kind::Real { start } => start,
            _ => None,
        }
    }
}

/// Declares a model's variables once.
///
/// ```
/// fmu::variables! {
///     /// Value references of the example model.
///     pub mod vr {
///         /// The input.
///         u = fmu::Variable::real_input(0.0).unit("N.m").describe("Torque"),
///         y = fmu::Variable::real_output().unit("rad").describe("Angle"),
///     }
/// }
/// assert_eq!(vr::u, 0);
/// assert_eq!(vr::y, 1);
/// assert_eq!(vr::VARIABLES[1].name, "y");
/// ```
///
/// Expands to a module with one `pub const NAME: u32` value reference per variable (its
/// position in the list) and `pub static VARIABLES: [Variable; N]`.
#[macro_export]
macro_rules! variables {
    (
        $(#[$meta:meta])*
        $vis:vis mod $module:ident {
            $( $(#[$vmeta:meta])* $name:ident = $decl:expr ),* $(,)?
        }
    ) => {
        $(#[$meta])*
        #[allow(non_upper_case_globals)]
        $vis mod $module {
            #[allow(unused_imports)]
            use super::*;
            #[allow(non_camel_case_types, dead_code)]
            #[repr(u32)]
            enum Position { $($name),* }
            $( $(#[$vmeta])* pub const $name: u32 = Position::$name as u32; )*
            /// Every variable, in value-reference order.
            pub static VARIABLES: [$crate::Variable; [$(stringify!($name)),*].len()] =
                [$( ($decl).named(stringify!($name)) ),*];
        }
    };
}
