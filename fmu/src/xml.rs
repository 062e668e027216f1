//! `modelDescription.xml`, generated from a model's declaration (FMI 2.0.5, chapters 2.2 and 4.3).
//!
//! The declaration is checked while it is described: every rule of the standard that a
//! declaration can break (section 2.2.7's table of causality, variability and initial, which
//! variables need a start value, dependencies on knowns only, enumeration starts that are items,
//! units this layer knows) is a [`DeclarationError`] that names the variable. This runs when the
//! model description is written or packaged, and in tests, never silently.
//!
//! Dependencies come from the declaration: a variable's `output_dependencies` are its entry in
//! `Outputs` (and, for a state derivative, in `Derivatives`); its `initial_dependencies` its
//! entry in `InitialUnknowns`. Which variables are listed is not declared but follows from the
//! standard's rules; giving dependencies to a variable that is not listed is an error.
//!
//! The output is byte-deterministic (no date, no random GUID), so the committed
//! `modelDescription/*.xml` can be compared with what the declaration generates.

use crate::model::{DefaultExperiment, ModelInfo};
use crate::var::{Causality, Dependencies, EnumType, Initial, Kind, Variability, Variable};
use crate::Model;
use std::collections::{BTreeSet, HashMap};
use std::fmt::{self, Write as _};

/// The `generationTool` attribute. It carries no version on purpose: the GUID hashes the whole
/// description, and a new release of the tool alone must not change a model's GUID.
pub const GENERATION_TOOL: &str = "fmu (the FMI 2.0 layer of this workspace)";

/// The log categories every FMU of this layer declares, as `(name, description)`: the ones
/// the FFI layer logs with.
pub use crate::logging::LOG_CATEGORIES;

/// A unit's SI base-unit exponents, factor and offset (`UnitDefinitions/Unit/BaseUnit`):
/// a value `v` in this unit is `factor * v + offset` in `kg^kg * m^m * ... * rad^rad`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BaseUnit {
    pub kg: i8,
    pub m: i8,
    pub s: i8,
    pub a: i8,
    pub k: i8,
    pub mol: i8,
    pub cd: i8,
    pub rad: i8,
    pub factor: f64,
    pub offset: f64,
}

impl BaseUnit {
    const ONE: Self = Self {
        kg: 0,
        m: 0,
        s: 0,
        a: 0,
        k: 0,
        mol: 0,
        cd: 0,
        rad: 0,
        factor: 1.0,
        offset: 0.0,
    };

    /// `kg^kg m^m s^s rad^rad`, the only base units this project's mechanics needs.
    const fn si(kg: i8, m: i8, s: i8, rad: i8) -> Self {
        Self {
            kg,
            m,
            s,
            rad,
            ..Self::ONE
        }
    }
}

/// Every unit a declaration may use, by its Modelica-style name. A unit not in this table is a
/// [`DeclarationError`]: add it here, with its exponents, rather than have it silently dropped.
pub const UNITS: &[(&str, BaseUnit)] = &[
    ("1", BaseUnit::ONE),
    ("1/s", BaseUnit::si(0, 0, -1, 0)),
    ("1/s2", BaseUnit::si(0, 0, -2, 0)),
    (
        "deg",
        BaseUnit {
            factor: std::f64::consts::PI / 180.0,
            ..BaseUnit::si(0, 0, 0, 1)
        },
    ),
    ("kg", BaseUnit::si(1, 0, 0, 0)),
    ("kg.m2", BaseUnit::si(1, 2, 0, 0)),
    ("kg/s", BaseUnit::si(1, 0, -1, 0)),
    ("m", BaseUnit::si(0, 1, 0, 0)),
    ("m/s", BaseUnit::si(0, 1, -1, 0)),
    ("m/s2", BaseUnit::si(0, 1, -2, 0)),
    ("N", BaseUnit::si(1, 1, -2, 0)),
    ("N.m", BaseUnit::si(1, 2, -2, 0)),
    ("N.m.s/rad", BaseUnit::si(1, 2, -1, -1)),
    ("N.m/rad", BaseUnit::si(1, 2, -2, -1)),
    ("N.s/m", BaseUnit::si(1, 0, -1, 0)),
    ("N/m", BaseUnit::si(1, 0, -2, 0)),
    ("rad", BaseUnit::si(0, 0, 0, 1)),
    ("rad/s", BaseUnit::si(0, 0, -1, 1)),
    ("rad/s2", BaseUnit::si(0, 0, -2, 1)),
    ("s", BaseUnit::si(0, 0, 1, 0)),
];

/// The base unit of `name`, if [`UNITS`] has it.
#[must_use]
pub fn base_unit(name: &str) -> Option<&'static BaseUnit> {
    UNITS.iter().find(|(n, _)| *n == name).map(|(_, b)| b)
}

/// Why a declaration cannot be described: every problem found, each naming what it concerns.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct DeclarationError {
    pub model: String,
    pub problems: Vec<String>,
}

impl fmt::Display for DeclarationError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "the declaration of model {} is invalid:", self.model)?;
        for p in &self.problems {
            write!(f, "\n  - {p}")?;
        }
        Ok(())
    }
}

impl std::error::Error for DeclarationError {}

/// The `modelDescription.xml` of `M`.
///
/// # Panics
/// If the declaration breaks a rule of the standard (see [`describe`]); this runs when the XML
/// is written or packaged, so a broken declaration never ships.
#[must_use]
pub fn model_description<M: Model>() -> String {
    try_model_description::<M>().unwrap_or_else(|e| panic!("{e}"))
}

/// The `modelDescription.xml` of `M`, or every problem of its declaration.
pub fn try_model_description<M: Model>() -> Result<String, DeclarationError> {
    describe(&M::INFO, M::variables())
}

/// The `modelDescription.xml` of the model `info` with `variables` (in value-reference order).
pub fn describe(info: &ModelInfo, variables: &[Variable]) -> Result<String, DeclarationError> {
    let structure = Structure::check(info, variables)?;
    let guid = guid_of_text(&render(&structure, ""));
    Ok(render(&structure, &guid))
}

/// The GUID of the model `info` with `variables`: see [`guid`].
pub fn describe_guid(info: &ModelInfo, variables: &[Variable]) -> Result<String, DeclarationError> {
    let structure = Structure::check(info, variables)?;
    Ok(guid_of_text(&render(&structure, "")))
}

/// The GUID of `M`: a 128-bit FNV-1a hash of its whole model description (rendered with an
/// empty GUID), formatted as a UUID (version 8, "custom") in braces. The same interface gives
/// the same GUID on every build and Rust version; any change of the description changes it.
///
/// `fmi2Instantiate` calls this once per instance (about 70 us in a release build). It is not
/// memoized: a process-wide cache would be heap that unloading the library orphans.
///
/// # Panics
/// If the declaration is invalid (as [`model_description`]); packaging refuses such a model
/// first, so a shipped FMU never panics here.
#[must_use]
pub fn guid<M: Model>() -> String {
    describe_guid(&M::INFO, M::variables()).unwrap_or_else(|e| panic!("{e}"))
}

/// 128-bit FNV-1a: stable by definition, unlike `std`'s `DefaultHasher`.
fn fnv1a_128(bytes: &[u8]) -> u128 {
    const OFFSET: u128 = 0x6c62_272e_07bb_0142_62b8_2175_6295_c58d;
    const PRIME: u128 = 0x0000_0000_0100_0000_0000_0000_0000_013b;
    bytes
        .iter()
        .fold(OFFSET, |h, &b| (h ^ u128::from(b)).wrapping_mul(PRIME))
}

fn guid_of_text(text: &str) -> String {
    let mut h = fnv1a_128(text.as_bytes());
    // RFC 9562 version 8 and variant bits, so the GUID is a well-formed UUID.
    h = (h & !(0xf << 76)) | (0x8 << 76);
    h = (h & !(0x3 << 62)) | (0x2 << 62);
    let hex = format!("{h:032x}");
    format!(
        "{{{}-{}-{}-{}-{}}}",
        &hex[0..8],
        &hex[8..12],
        &hex[12..16],
        &hex[16..20],
        &hex[20..32]
    )
}

/// The `initial` the standard assumes when none is given (FMI 2.0.5 section 2.2.7, table 1),
/// or `None` where `initial` is not allowed (inputs, the independent variable) or the
/// combination itself is not.
#[must_use]
pub const fn default_initial(causality: Causality, variability: Variability) -> Option<Initial> {
    use Causality as C;
    use Variability as V;
    match (causality, variability) {
        (C::Output | C::Local, V::Constant) | (C::Parameter, V::Fixed | V::Tunable) => {
            Some(Initial::Exact)
        }
        (C::CalculatedParameter | C::Local, V::Fixed | V::Tunable)
        | (C::Output | C::Local, V::Discrete | V::Continuous) => Some(Initial::Calculated),
        _ => None,
    }
}

/// Whether FMI 2.0.5 section 2.2.7 allows `causality` with `variability`.
#[must_use]
pub const fn combination_allowed(causality: Causality, variability: Variability) -> bool {
    use Causality as C;
    use Variability as V;
    matches!(
        (causality, variability),
        (C::Output | C::Local, V::Constant)
            | (
                C::Parameter | C::CalculatedParameter | C::Local,
                V::Fixed | V::Tunable
            )
            | (C::Input | C::Output | C::Local, V::Discrete | V::Continuous)
            | (C::Independent, V::Continuous)
    )
}

/// The `initial` values section 2.2.7 allows for a valid combination (the default first).
#[must_use]
pub const fn allowed_initials(
    causality: Causality,
    variability: Variability,
) -> &'static [Initial] {
    use Causality as C;
    use Initial as I;
    use Variability as V;
    match (causality, variability) {
        (C::Output | C::Local, V::Constant) | (C::Parameter, V::Fixed | V::Tunable) => &[I::Exact],
        (C::CalculatedParameter | C::Local, V::Fixed | V::Tunable) => &[I::Calculated, I::Approx],
        (C::Output | C::Local, V::Discrete | V::Continuous) => {
            &[I::Calculated, I::Exact, I::Approx]
        }
        _ => &[],
    }
}

/// The `initial` that holds for `v`: the declared one, else the standard's default.
#[must_use]
pub fn effective_initial(v: &Variable) -> Option<Initial> {
    v.initial.or(default_initial(v.causality, v.variability))
}

/// The FMI name of a causality.
#[must_use]
pub const fn causality_name(c: Causality) -> &'static str {
    match c {
        Causality::Parameter => "parameter",
        Causality::CalculatedParameter => "calculatedParameter",
        Causality::Input => "input",
        Causality::Output => "output",
        Causality::Local => "local",
        Causality::Independent => "independent",
    }
}

/// The FMI name of a variability.
#[must_use]
pub const fn variability_name(v: Variability) -> &'static str {
    match v {
        Variability::Constant => "constant",
        Variability::Fixed => "fixed",
        Variability::Tunable => "tunable",
        Variability::Discrete => "discrete",
        Variability::Continuous => "continuous",
    }
}

/// The FMI name of an initial.
#[must_use]
pub const fn initial_name(i: Initial) -> &'static str {
    match i {
        Initial::Exact => "exact",
        Initial::Approx => "approx",
        Initial::Calculated => "calculated",
    }
}

/// The element name of a variable's type.
#[must_use]
pub const fn type_name(k: &Kind) -> &'static str {
    match k {
        Kind::Real { .. } => "Real",
        Kind::Integer { .. } => "Integer",
        Kind::Boolean { .. } => "Boolean",
        Kind::Enumeration { .. } => "Enumeration",
    }
}

/// Whether `k` has a start value.
#[must_use]
pub const fn has_start(k: &Kind) -> bool {
    match *k {
        Kind::Real { start } => start.is_some(),
        Kind::Integer { start } | Kind::Enumeration { start, .. } => start.is_some(),
        Kind::Boolean { start } => start.is_some(),
    }
}

/// The start value of `k` as the XML writes it.
#[must_use]
pub fn start_text(k: &Kind) -> Option<String> {
    match *k {
        Kind::Real { start } => start.map(real),
        Kind::Integer { start } | Kind::Enumeration { start, .. } => start.map(|s| s.to_string()),
        Kind::Boolean { start } => start.map(|s| s.to_string()),
    }
}

/// A real as `xs:double` in its shortest form that parses back to the same bits: Rust's
/// shortest round-trip digits, in plain notation for moderate magnitudes and in exponent
/// notation otherwise (so 1e-9 is not written with nine zeros).
#[must_use]
pub fn real(x: f64) -> String {
    if x.is_nan() {
        "NaN".into()
    } else if x.is_infinite() {
        if x > 0.0 { "INF" } else { "-INF" }.into()
    } else if x == 0.0 || (1e-4..1e15).contains(&x.abs()) {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
}

/// `s` escaped for an XML attribute value or text: markup characters as entities, and the
/// whitespace characters an attribute would otherwise normalize to spaces as references.
#[must_use]
pub fn escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            '\n' => out.push_str("&#10;"),
            '\r' => out.push_str("&#13;"),
            '\t' => out.push_str("&#9;"),
            c => out.push(c),
        }
    }
    out
}

/// The first character of `s` that XML 1.0 cannot carry at all, even escaped.
fn illegal_xml_char(s: &str) -> Option<char> {
    s.chars().find(|&c| {
        (c < '\u{20}' && !matches!(c, '\t' | '\n' | '\r')) || matches!(c, '\u{fffe}' | '\u{ffff}')
    })
}

/// One `Unknown` of `ModelStructure`: its index and, unless it depends on all knowns, the
/// indices of its dependencies.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Unknown {
    pub index: usize,
    pub dependencies: Option<Vec<usize>>,
}

/// A checked declaration, with everything `ModelStructure` needs resolved to indices.
struct Structure<'a> {
    info: &'a ModelInfo,
    variables: &'a [Variable],
    /// The `derivative` attribute (1-based index of the state) of each variable.
    derivative: Vec<Option<usize>>,
    units: BTreeSet<&'static str>,
    outputs: Vec<Unknown>,
    derivatives: Vec<Unknown>,
    initial_unknowns: Vec<Unknown>,
}

/// Which knowns an unknown's dependencies may name.
#[derive(Clone, Copy)]
enum Knowns {
    /// `Outputs`, `Derivatives`: inputs, continuous states and the independent variable.
    AtCommunicationPoint,
    /// `InitialUnknowns`: inputs, variables with initial exact and the independent variable.
    InInitializationMode,
}

/// The `ModelStructure` as the standard fixes it, for a declaration that is otherwise valid.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ModelStructure {
    pub outputs: Vec<Unknown>,
    pub derivatives: Vec<Unknown>,
    pub initial_unknowns: Vec<Unknown>,
}

/// The `ModelStructure` of `M` (indices 1-based), for tools and tests that need it as data.
pub fn model_structure<M: Model>() -> Result<ModelStructure, DeclarationError> {
    let s = Structure::check(&M::INFO, M::variables())?;
    Ok(ModelStructure {
        outputs: s.outputs,
        derivatives: s.derivatives,
        initial_unknowns: s.initial_unknowns,
    })
}

impl<'a> Structure<'a> {
    fn check(info: &'a ModelInfo, variables: &'a [Variable]) -> Result<Self, DeclarationError> {
        let mut p = Vec::new();
        check_info(info, &mut p);
        check_types(info.types, &mut p);

        let mut index: HashMap<&str, usize> = HashMap::new();
        for (i, v) in variables.iter().enumerate() {
            if index.insert(v.name, i + 1).is_some() {
                p.push(format!("variable name {:?} is declared twice", v.name));
            }
        }

        let mut units = BTreeSet::new();
        let mut derivative = vec![None; variables.len()];
        for (i, v) in variables.iter().enumerate() {
            check_variable(v, info.types, &mut p);
            if let Some(u) = v.unit {
                match UNITS.iter().find(|(n, _)| *n == u) {
                    Some((n, _)) => {
                        units.insert(*n);
                    }
                    None => p.push(format!(
                        "variable {}: unit {u:?} is not in fmu::xml::UNITS (add it there with its SI exponents)",
                        v.name
                    )),
                }
            }
            if let Some(target) = v.derivative_of {
                match index.get(target) {
                    None => p.push(format!(
                        "variable {}: derivative_of names {target:?}, which is not declared",
                        v.name
                    )),
                    Some(&t) if t == i + 1 => {
                        p.push(format!(
                            "variable {}: is declared its own derivative",
                            v.name
                        ));
                    }
                    Some(&t) => {
                        let state = &variables[t - 1];
                        if !matches!(v.kind, Kind::Real { .. })
                            || !matches!(state.kind, Kind::Real { .. })
                        {
                            p.push(format!(
                                "variable {}: a derivative and its state {target} must both be Real",
                                v.name
                            ));
                        }
                        if v.variability != Variability::Continuous
                            || state.variability != Variability::Continuous
                        {
                            p.push(format!(
                                "variable {}: a derivative and its state {target} must both be continuous",
                                v.name
                            ));
                        }
                        derivative[i] = Some(t);
                    }
                }
            }
        }

        let is_state: Vec<bool> = (1..=variables.len())
            .map(|i| derivative.contains(&Some(i)))
            .collect();
        let is_known = |j: usize, knowns: Knowns| {
            let v = &variables[j - 1];
            matches!(v.causality, Causality::Input | Causality::Independent)
                || match knowns {
                    Knowns::AtCommunicationPoint => is_state[j - 1],
                    Knowns::InInitializationMode => effective_initial(v) == Some(Initial::Exact),
                }
        };
        let resolve = |v: &Variable, deps: Dependencies, knowns: Knowns, p: &mut Vec<String>| {
            let names = match deps {
                Dependencies::All => return None,
                Dependencies::On(names) => names,
            };
            let what = match knowns {
                Knowns::AtCommunicationPoint => "output_dependencies",
                Knowns::InInitializationMode => "initial_dependencies",
            };
            let mut out = Vec::with_capacity(names.len());
            for name in names {
                match index.get(name) {
                    None => p.push(format!(
                        "variable {}: {what} names {name:?}, which is not declared",
                        v.name
                    )),
                    Some(&j) if !is_known(j, knowns) => p.push(format!(
                        "variable {}: {what} names {name}, which is not a known there ({})",
                        v.name,
                        match knowns {
                            Knowns::AtCommunicationPoint =>
                                "only inputs, continuous states and the independent variable are",
                            Knowns::InInitializationMode =>
                                "only inputs, variables with initial exact and the independent variable are",
                        }
                    )),
                    Some(&j) if out.contains(&j) => p.push(format!(
                        "variable {}: {what} names {name} twice",
                        v.name
                    )),
                    Some(&j) => out.push(j),
                }
            }
            out.sort_unstable();
            Some(out)
        };

        let mut outputs = Vec::new();
        let mut derivatives = Vec::new();
        let mut initial = BTreeSet::new();
        for (i, v) in variables.iter().enumerate() {
            let approx_or_calculated = matches!(
                effective_initial(v),
                Some(Initial::Approx | Initial::Calculated)
            );
            let is_output = v.causality == Causality::Output;
            if is_output && approx_or_calculated || v.causality == Causality::CalculatedParameter {
                initial.insert(i + 1);
            }
            if let Some(t) = derivative[i] {
                // A state and its derivative are initial unknowns when they are computed in
                // Initialization Mode (section 3.1.3 of the standard, as fmpy checks it).
                if approx_or_calculated {
                    initial.insert(i + 1);
                }
                if matches!(
                    effective_initial(&variables[t - 1]),
                    Some(Initial::Approx | Initial::Calculated)
                ) {
                    initial.insert(t);
                }
            }
            let at_points = is_output || derivative[i].is_some();
            if at_points {
                let dependencies = resolve(
                    v,
                    v.output_dependencies,
                    Knowns::AtCommunicationPoint,
                    &mut p,
                );
                let u = Unknown {
                    index: i + 1,
                    dependencies: dependencies.clone(),
                };
                if is_output {
                    outputs.push(u.clone());
                }
                if derivative[i].is_some() {
                    derivatives.push(u);
                }
            } else if v.output_dependencies != Dependencies::All {
                p.push(format!(
                    "variable {}: output_dependencies apply only to outputs and state derivatives",
                    v.name
                ));
            }
        }
        let mut initial_unknowns = Vec::with_capacity(initial.len());
        for (i, v) in variables.iter().enumerate() {
            if initial.contains(&(i + 1)) {
                initial_unknowns.push(Unknown {
                    index: i + 1,
                    dependencies: resolve(
                        v,
                        v.initial_dependencies,
                        Knowns::InInitializationMode,
                        &mut p,
                    ),
                });
            } else if v.initial_dependencies != Dependencies::All {
                p.push(format!(
                    "variable {}: initial_dependencies apply only to initial unknowns (outputs \
                     with initial approx or calculated, calculated parameters, states and \
                     derivatives computed in Initialization Mode)",
                    v.name
                ));
            }
        }

        if p.is_empty() {
            Ok(Self {
                info,
                variables,
                derivative,
                units,
                outputs,
                derivatives,
                initial_unknowns,
            })
        } else {
            Err(DeclarationError {
                model: info.model_identifier.to_owned(),
                problems: p,
            })
        }
    }
}

fn check_string(what: &str, s: &str, p: &mut Vec<String>) {
    if let Some(c) = illegal_xml_char(s) {
        p.push(format!("{what} contains {c:?}, which XML cannot carry"));
    }
}

fn check_info(info: &ModelInfo, p: &mut Vec<String>) {
    let id = info.model_identifier;
    let mut chars = id.chars();
    let c_identifier = chars
        .next()
        .is_some_and(|c| c.is_ascii_alphabetic() || c == '_')
        && chars.all(|c| c.is_ascii_alphanumeric() || c == '_');
    if !c_identifier {
        p.push(format!(
            "model_identifier {id:?} is not a C identifier (it names the shared library and the FMU)"
        ));
    }
    for (what, s) in [
        ("description", info.description),
        ("author", info.author),
        ("version", info.version),
        ("license", info.license),
    ] {
        check_string(&format!("model {what}"), s, p);
    }
    let DefaultExperiment {
        start_time,
        stop_time,
        step_size,
        tolerance,
    } = info.default_experiment;
    if !(start_time.is_finite() && stop_time.is_finite() && start_time < stop_time) {
        p.push(format!(
            "default experiment: expected finite start time < stop time but was {start_time} and {stop_time}"
        ));
    }
    if !(step_size.is_finite() && step_size > 0.0 && step_size <= stop_time - start_time) {
        p.push(format!(
            "default experiment: expected 0 < step size <= stop - start but was {step_size}"
        ));
    }
    if let Some(t) = tolerance {
        if !(t.is_finite() && t > 0.0) {
            p.push(format!(
                "default experiment: expected a positive tolerance but was {t}"
            ));
        }
    }
}

fn check_types(types: &[EnumType], p: &mut Vec<String>) {
    for (i, t) in types.iter().enumerate() {
        if t.name.is_empty() {
            p.push("an enumeration type has an empty name".into());
        }
        if types[..i].iter().any(|o| o.name == t.name) {
            p.push(format!("enumeration type {} is declared twice", t.name));
        }
        check_string(&format!("enumeration type {}", t.name), t.name, p);
        check_string(
            &format!("description of enumeration type {}", t.name),
            t.description,
            p,
        );
        if t.items.is_empty() {
            p.push(format!("enumeration type {} has no items", t.name));
        }
        for (j, (name, value, description)) in t.items.iter().enumerate() {
            if name.is_empty() {
                p.push(format!("enumeration type {}: an item has no name", t.name));
            }
            if t.items[..j].iter().any(|o| o.0 == *name) {
                p.push(format!(
                    "enumeration type {}: item name {name} is declared twice",
                    t.name
                ));
            }
            if t.items[..j].iter().any(|o| o.1 == *value) {
                p.push(format!(
                    "enumeration type {}: item value {value} is declared twice",
                    t.name
                ));
            }
            check_string(&format!("enumeration type {}: item", t.name), name, p);
            check_string(
                &format!("enumeration type {}: item {name}", t.name),
                description,
                p,
            );
        }
    }
}

fn check_variable(v: &Variable, types: &[EnumType], p: &mut Vec<String>) {
    let name = v.name;
    if name.is_empty() {
        p.push("a variable has an empty name".into());
    }
    if name.contains(['\r', '\n', '\t']) {
        p.push(format!(
            "variable {name:?}: flat names cannot contain CR, LF or TAB"
        ));
    }
    check_string(&format!("variable name {name:?}"), name, p);
    check_string(&format!("description of variable {name}"), v.description, p);

    let (c, var) = (v.causality, v.variability);
    let combination = format!(
        "causality {} with variability {}",
        causality_name(c),
        variability_name(var)
    );
    if !combination_allowed(c, var) {
        p.push(format!(
            "variable {name}: {combination} is not allowed (FMI 2.0.5 section 2.2.7)"
        ));
    } else if let Some(i) = v.initial {
        let allowed = allowed_initials(c, var);
        if allowed.is_empty() {
            p.push(format!(
                "variable {name}: {combination} takes no initial, but initial {} is declared",
                initial_name(i)
            ));
        } else if !allowed.contains(&i) {
            let names: Vec<&str> = allowed.iter().map(|&a| initial_name(a)).collect();
            p.push(format!(
                "variable {name}: {combination} allows initial {} but not {}",
                names.join(" or "),
                initial_name(i)
            ));
        }
    }
    if !matches!(v.kind, Kind::Real { .. }) && var == Variability::Continuous {
        p.push(format!(
            "variable {name}: only Real variables can be continuous, this is {}",
            type_name(&v.kind)
        ));
    }

    let needs_start = c == Causality::Input
        || matches!(effective_initial(v), Some(Initial::Exact | Initial::Approx));
    let forbids_start = c == Causality::Independent
        || (combination_allowed(c, var) && effective_initial(v) == Some(Initial::Calculated));
    if needs_start && !has_start(&v.kind) {
        p.push(format!(
            "variable {name}: {} needs a start value",
            match effective_initial(v) {
                Some(i) => format!("initial {}", initial_name(i)),
                None => format!("causality {}", causality_name(c)),
            }
        ));
    }
    if forbids_start && has_start(&v.kind) {
        p.push(format!(
            "variable {name}: {} cannot have a start value",
            if c == Causality::Independent {
                "the independent variable".to_owned()
            } else {
                "initial calculated".to_owned()
            }
        ));
    }

    for (what, x) in [("min", v.min), ("max", v.max)] {
        match (x, &v.kind) {
            (None, _) => {}
            (Some(x), _) if x.is_nan() => p.push(format!("variable {name}: {what} is NaN")),
            (Some(_), Kind::Boolean { .. }) => {
                p.push(format!("variable {name}: a Boolean has no {what}"));
            }
            (Some(x), Kind::Integer { .. } | Kind::Enumeration { .. })
                if x.fract() != 0.0 || x < f64::from(i32::MIN) || x > f64::from(i32::MAX) =>
            {
                p.push(format!(
                    "variable {name}: {what} {x} is not a 32-bit integer"
                ));
            }
            _ => {}
        }
    }
    let lo = v.min.unwrap_or(f64::NEG_INFINITY);
    let hi = v.max.unwrap_or(f64::INFINITY);
    if lo > hi {
        p.push(format!("variable {name}: min {lo} > max {hi}"));
    }
    let start = match v.kind {
        Kind::Real { start } => {
            if let Some(s) = start {
                if !s.is_finite() {
                    p.push(format!(
                        "variable {name}: expected a finite start value but was {s}"
                    ));
                }
            }
            start
        }
        Kind::Integer { start } | Kind::Enumeration { start, .. } => start.map(f64::from),
        Kind::Boolean { .. } => None,
    };
    if let Some(s) = start {
        if s < lo || s > hi {
            p.push(format!(
                "variable {name}: start {s} is outside [{}, {}]",
                real(lo),
                real(hi)
            ));
        }
    }
    if v.unit.is_some() && !matches!(v.kind, Kind::Real { .. }) {
        p.push(format!(
            "variable {name}: only Real variables have a unit in FMI 2.0"
        ));
    }
    if let Kind::Enumeration { type_name, start } = v.kind {
        match types.iter().find(|t| t.name == type_name) {
            None => p.push(format!(
                "variable {name}: enumeration type {type_name:?} is not in the model's types"
            )),
            Some(t) => {
                if let Some(s) = start {
                    if !t.items.iter().any(|i| i.1 == s) {
                        let values: Vec<String> = t
                            .items
                            .iter()
                            .map(|i| format!("{} ({})", i.1, i.0))
                            .collect();
                        p.push(format!(
                            "variable {name}: start {s} is not an item of {type_name}, expected one of {}",
                            values.join(", ")
                        ));
                    }
                }
            }
        }
    }
}

fn attr(out: &mut String, name: &str, value: &str) {
    let _ = write!(out, " {name}=\"{}\"", escape(value));
}

fn attr_opt(out: &mut String, name: &str, value: &str) {
    if !value.is_empty() {
        attr(out, name, value);
    }
}

fn indices(list: &[usize]) -> String {
    let v: Vec<String> = list.iter().map(usize::to_string).collect();
    v.join(" ")
}

fn render(s: &Structure, guid: &str) -> String {
    let info = s.info;
    let caps = &info.capabilities;
    let mut o = String::with_capacity(4096 + 512 * s.variables.len());
    o.push_str("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    o.push_str(
        "<!-- Generated from the model's variables! declaration by the fmu-packager write \
         command; edit the declaration, not this file. -->\n",
    );
    o.push_str("<fmiModelDescription");
    for (name, value) in [
        ("fmiVersion", "2.0"),
        ("modelName", info.model_identifier),
        ("guid", guid),
    ] {
        o.push_str("\n ");
        attr(&mut o, name, value);
    }
    for (name, value) in [
        ("description", info.description),
        ("author", info.author),
        ("version", info.version),
        ("license", info.license),
    ] {
        if !value.is_empty() {
            o.push_str("\n ");
            attr(&mut o, name, value);
        }
    }
    for (name, value) in [
        ("generationTool", GENERATION_TOOL),
        ("variableNamingConvention", "flat"),
        ("numberOfEventIndicators", "0"),
    ] {
        o.push_str("\n ");
        attr(&mut o, name, value);
    }
    o.push_str(">\n");

    o.push_str("  <CoSimulation");
    let flag = |b: bool| if b { "true" } else { "false" };
    let order = caps.max_output_derivative_order.to_string();
    for (name, value) in [
        ("modelIdentifier", info.model_identifier),
        ("needsExecutionTool", "false"),
        ("canHandleVariableCommunicationStepSize", "true"),
        ("canInterpolateInputs", flag(caps.can_interpolate_inputs)),
        ("maxOutputDerivativeOrder", &order),
        ("canRunAsynchronuously", "false"),
        ("canBeInstantiatedOnlyOncePerProcess", "false"),
        ("canNotUseMemoryManagementFunctions", "true"),
        ("canGetAndSetFMUstate", "true"),
        ("canSerializeFMUstate", "true"),
        (
            "providesDirectionalDerivative",
            flag(caps.provides_directional_derivative),
        ),
    ] {
        o.push_str("\n   ");
        attr(&mut o, name, value);
    }
    o.push_str("/>\n");

    if !s.units.is_empty() {
        o.push_str("  <UnitDefinitions>\n");
        for &name in &s.units {
            let Some(b) = base_unit(name) else { continue };
            o.push_str("    <Unit");
            attr(&mut o, "name", name);
            o.push_str(">\n      <BaseUnit");
            for (n, e) in [
                ("kg", b.kg),
                ("m", b.m),
                ("s", b.s),
                ("A", b.a),
                ("K", b.k),
                ("mol", b.mol),
                ("cd", b.cd),
                ("rad", b.rad),
            ] {
                if e != 0 {
                    attr(&mut o, n, &e.to_string());
                }
            }
            if b.factor != 1.0 {
                attr(&mut o, "factor", &real(b.factor));
            }
            if b.offset != 0.0 {
                attr(&mut o, "offset", &real(b.offset));
            }
            o.push_str("/>\n    </Unit>\n");
        }
        o.push_str("  </UnitDefinitions>\n");
    }

    if !info.types.is_empty() {
        o.push_str("  <TypeDefinitions>\n");
        for t in info.types {
            o.push_str("    <SimpleType");
            attr(&mut o, "name", t.name);
            attr_opt(&mut o, "description", t.description);
            o.push_str(">\n      <Enumeration>\n");
            for (name, value, description) in t.items {
                o.push_str("        <Item");
                attr(&mut o, "name", name);
                attr(&mut o, "value", &value.to_string());
                attr_opt(&mut o, "description", description);
                o.push_str("/>\n");
            }
            o.push_str("      </Enumeration>\n    </SimpleType>\n");
        }
        o.push_str("  </TypeDefinitions>\n");
    }

    o.push_str("  <LogCategories>\n");
    for (name, description) in LOG_CATEGORIES {
        o.push_str("    <Category");
        attr(&mut o, "name", name);
        attr_opt(&mut o, "description", description);
        o.push_str("/>\n");
    }
    o.push_str("  </LogCategories>\n");

    let e = &info.default_experiment;
    o.push_str("  <DefaultExperiment");
    attr(&mut o, "startTime", &real(e.start_time));
    attr(&mut o, "stopTime", &real(e.stop_time));
    if let Some(t) = e.tolerance {
        attr(&mut o, "tolerance", &real(t));
    }
    attr(&mut o, "stepSize", &real(e.step_size));
    o.push_str("/>\n");

    o.push_str("  <ModelVariables>\n");
    for (i, v) in s.variables.iter().enumerate() {
        let _ = writeln!(o, "    <!-- {} -->", i + 1);
        o.push_str("    <ScalarVariable");
        attr(&mut o, "name", v.name);
        attr(&mut o, "valueReference", &i.to_string());
        attr_opt(&mut o, "description", v.description);
        attr(&mut o, "causality", causality_name(v.causality));
        attr(&mut o, "variability", variability_name(v.variability));
        if !allowed_initials(v.causality, v.variability).is_empty() {
            if let Some(init) = effective_initial(v) {
                attr(&mut o, "initial", initial_name(init));
            }
        }
        o.push_str(">\n      <");
        o.push_str(type_name(&v.kind));
        if let Kind::Enumeration { type_name, .. } = v.kind {
            attr(&mut o, "declaredType", type_name);
        }
        if let Some(u) = v.unit {
            attr(&mut o, "unit", u);
        }
        let bound = |x: f64| match v.kind {
            Kind::Real { .. } => real(x),
            // Checked to be integral and in range.
            _ => format!("{}", x as i32),
        };
        if let Some(m) = v.min {
            attr(&mut o, "min", &bound(m));
        }
        if let Some(m) = v.max {
            attr(&mut o, "max", &bound(m));
        }
        if let Some(st) = start_text(&v.kind) {
            attr(&mut o, "start", &st);
        }
        if let Some(d) = s.derivative[i] {
            attr(&mut o, "derivative", &d.to_string());
        }
        o.push_str("/>\n    </ScalarVariable>\n");
    }
    o.push_str("  </ModelVariables>\n");

    o.push_str("  <ModelStructure>\n");
    for (element, list) in [
        ("Outputs", &s.outputs),
        ("Derivatives", &s.derivatives),
        ("InitialUnknowns", &s.initial_unknowns),
    ] {
        if list.is_empty() {
            continue; // the schema wants at least one Unknown in each element present
        }
        let _ = writeln!(o, "    <{element}>");
        for u in list {
            o.push_str("      <Unknown");
            attr(&mut o, "index", &u.index.to_string());
            if let Some(d) = &u.dependencies {
                attr(&mut o, "dependencies", &indices(d));
            }
            o.push_str("/>\n");
        }
        let _ = writeln!(o, "    </{element}>");
    }
    o.push_str("  </ModelStructure>\n");
    o.push_str("</fmiModelDescription>\n");
    o
}
