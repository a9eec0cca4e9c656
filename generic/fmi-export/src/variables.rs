//! The one declaration of an FMU's variables, and the value store built from it.
//!
//! A model lists its variables once with [`declare_variables!`]; the value references, the
//! permission checks of the FMI layer, the modelDescription.xml, the documentation and the
//! master's connections are all derived from that list.

use std::ops::{Index, IndexMut};

use fmi_values::Choice;

use crate::ModelError;

/// FMI 2.0 causality of a variable.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Causality {
    Parameter,
    CalculatedParameter,
    Input,
    Output,
    Local,
    Independent,
}

impl Causality {
    pub fn as_str(self) -> &'static str {
        match self {
            Causality::Parameter => "parameter",
            Causality::CalculatedParameter => "calculatedParameter",
            Causality::Input => "input",
            Causality::Output => "output",
            Causality::Local => "local",
            Causality::Independent => "independent",
        }
    }
}

/// FMI 2.0 variability of a variable.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Variability {
    Constant,
    Fixed,
    Tunable,
    Discrete,
    Continuous,
}

impl Variability {
    pub fn as_str(self) -> &'static str {
        match self {
            Variability::Constant => "constant",
            Variability::Fixed => "fixed",
            Variability::Tunable => "tunable",
            Variability::Discrete => "discrete",
            Variability::Continuous => "continuous",
        }
    }
}

/// FMI 2.0 `initial` attribute.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Initial {
    Exact,
    Approx,
    Calculated,
}

impl Initial {
    pub fn as_str(self) -> &'static str {
        match self {
            Initial::Exact => "exact",
            Initial::Approx => "approx",
            Initial::Calculated => "calculated",
        }
    }
}

/// The FMI base type of a variable: the project's one type enum, shared with the packer
/// and the master.
pub use fmi_values::Type as VarType;

/// The start value of a variable, in its own type: the project's one value type, shared
/// with the scenarios, the packer and the master.
pub use fmi_values::Value as Start;

/// Index of a Real variable in the value store; its value reference is the same number.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Real(pub u32);
/// Index of an Integer variable in the value store; its value reference is the same number.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Integer(pub u32);
/// Index of a Boolean variable in the value store; its value reference is the same number.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Boolean(pub u32);

/// One scalar variable of an FMU, as declared by the model.
#[derive(Clone, Debug, PartialEq)]
pub struct Variable {
    pub name: &'static str,
    pub var_type: VarType,
    /// Value reference; unique within the variable's type, dense from 0.
    pub value_reference: u32,
    pub causality: Causality,
    pub variability: Variability,
    pub description: &'static str,
    pub start: Start,
    pub unit: Option<&'static str>,
    pub display_unit: Option<&'static str>,
    /// The declared lower bound; the export layer refuses a parameter below it (see
    /// [`Variable::refusal`]).
    pub min: Option<f64>,
    /// Whether `min` itself is excluded (`x > min`, declared with [`Variable::positive`]
    /// or [`Variable::greater_than`]); the XML can only say `min`, so the description
    /// says "> min".
    pub min_exclusive: bool,
    pub max: Option<f64>,
    /// Whether a Real parameter may be infinite (an unlimited stroke, for one); by
    /// default the layer refuses infinities as it refuses NaN.
    pub infinite_allowed: bool,
    /// Names of the inputs an output depends on directly (FMI `ModelStructure`); None
    /// means every input, FMI's own default, so a forgotten declaration can only show a
    /// master a loop that is not there, never hide one that is.
    pub dependencies: Option<&'static [&'static str]>,
    /// Meaning of each value of an enumeration-like Integer, documented in the XML.
    pub choices: &'static [(i32, &'static str)],
    /// Computed only when read (see [`Variable::on_demand`]).
    pub on_demand: bool,
}

impl Variable {
    const fn new(
        name: &'static str,
        var_type: VarType,
        causality: Causality,
        variability: Variability,
        start: Start,
    ) -> Self {
        Variable {
            name,
            var_type,
            value_reference: 0,
            causality,
            variability,
            description: "",
            start,
            unit: None,
            display_unit: None,
            min: None,
            min_exclusive: false,
            max: None,
            infinite_allowed: false,
            dependencies: None,
            choices: &[],
            on_demand: false,
        }
    }

    /// A Real variable with start value `start`.
    pub const fn real(
        name: &'static str,
        causality: Causality,
        variability: Variability,
        start: f64,
    ) -> Self {
        Self::new(
            name,
            VarType::Real,
            causality,
            variability,
            Start::Real(start),
        )
    }

    /// An Integer variable with start value `start`.
    pub const fn integer(
        name: &'static str,
        causality: Causality,
        variability: Variability,
        start: i32,
    ) -> Self {
        Self::new(
            name,
            VarType::Integer,
            causality,
            variability,
            Start::Integer(start),
        )
    }

    /// A Boolean variable with start value `start`.
    pub const fn boolean(
        name: &'static str,
        causality: Causality,
        variability: Variability,
        start: bool,
    ) -> Self {
        Self::new(
            name,
            VarType::Boolean,
            causality,
            variability,
            Start::Boolean(start),
        )
    }

    pub const fn describe(mut self, description: &'static str) -> Self {
        self.description = description;
        self
    }

    pub const fn unit(mut self, unit: &'static str) -> Self {
        self.unit = Some(unit);
        self
    }

    pub const fn display_unit(mut self, display_unit: &'static str) -> Self {
        self.display_unit = Some(display_unit);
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

    /// A strict lower bound: the value must be > `bound`.
    pub const fn greater_than(mut self, bound: f64) -> Self {
        self.min = Some(bound);
        self.min_exclusive = true;
        self
    }

    /// The value must be > 0 (lengths, masses, time constants, tolerances).
    pub const fn positive(self) -> Self {
        self.greater_than(0.0)
    }

    /// A Real parameter for which an infinity means something (no limit): only NaN and
    /// the declared bounds are refused.
    pub const fn infinite_allowed(mut self) -> Self {
        self.infinite_allowed = true;
        self
    }

    /// An enumeration-like Integer whose allowed values, their names and the range are
    /// those of `C`'s one table.
    pub const fn choice<C: Choice>(mut self) -> Self {
        self.choices = C::TABLE;
        self.min = Some(C::MIN as f64);
        self.max = Some(C::MAX as f64);
        self
    }

    /// The inputs an output depends on directly.
    pub const fn depends_on(mut self, inputs: &'static [&'static str]) -> Self {
        self.dependencies = Some(inputs);
        self
    }

    /// An output that depends on no input (a state, a parameter's image), said so: an
    /// output declared without dependencies depends on every input.
    pub const fn depends_on_nothing(self) -> Self {
        self.depends_on(&[])
    }

    /// The inputs the output is declared to depend on (empty if every input: see
    /// [`Variable::dependencies`]).
    pub fn declared_dependencies(&self) -> &'static [&'static str] {
        self.dependencies.unwrap_or(&[])
    }

    pub const fn choices(mut self, choices: &'static [(i32, &'static str)]) -> Self {
        self.choices = choices;
        self
    }

    /// An output computed only when a get reads it, by
    /// [`crate::Model::update_on_demand_outputs`]: for outputs that cost far more than the
    /// others and that only some masters connect (the controller's torque model), so that a
    /// master reading the rest does not pay for them.
    pub const fn on_demand(mut self) -> Self {
        self.on_demand = true;
        self
    }

    /// The description as the XML and the documentation give it: the declared text, the
    /// strict bound the XML's `min` cannot state, and the meaning of each choice.
    pub fn full_description(&self) -> String {
        let mut text = self.description.to_owned();
        if self.min_exclusive
            && let Some(lo) = self.min
        {
            text.push_str(&format!(" (> {})", crate::real_text::format_real(lo)));
        }
        if !self.choices.is_empty() {
            let choices: Vec<String> = self
                .choices
                .iter()
                .map(|(k, n)| format!("{k} = {n}"))
                .collect();
            text.push_str(&format!(" ({})", choices.join(", ")));
        }
        text
    }

    /// The declared rule a Real value breaks, if it breaks one: the bounds, and
    /// finiteness unless [`Variable::infinite_allowed`].
    pub fn real_rule(&self, x: f64) -> Option<String> {
        if x.is_nan() || (x.is_infinite() && !self.infinite_allowed) {
            return Some(if self.infinite_allowed {
                "must be a number".to_owned()
            } else {
                "must be finite".to_owned()
            });
        }
        if let Some(lo) = self.min {
            if self.min_exclusive && x <= lo {
                return Some(format!("must be > {lo}"));
            }
            if x < lo {
                return Some(format!("must be >= {lo}"));
            }
        }
        match self.max {
            Some(hi) if x > hi => Some(format!("must be <= {hi}")),
            _ => None,
        }
    }

    /// The declared rule an Integer value breaks, if it breaks one: its choices if it has
    /// any, else its bounds.
    pub fn integer_rule(&self, x: i32) -> Option<String> {
        if !self.choices.is_empty() {
            return (!self.choices.iter().any(|&(k, _)| k == x))
                .then(|| fmi_values::rule(self.choices));
        }
        let x = f64::from(x);
        if let Some(lo) = self.min
            && (x < lo || (self.min_exclusive && x <= lo))
        {
            let relation = if self.min_exclusive { ">" } else { ">=" };
            return Some(format!("must be {relation} {lo}"));
        }
        match self.max {
            Some(hi) if x > hi => Some(format!("must be <= {hi}")),
            _ => None,
        }
    }

    /// The one message of a value that breaks its declaration, for parameters and inputs
    /// alike: `parameter `wall.n` = -1: must be > 0 (declared bound)`.
    pub fn refusal(&self, value: impl std::fmt::Display, rule: &str) -> String {
        let role = if self.causality == Causality::Input {
            "input"
        } else {
            "parameter"
        };
        format!("{role} `{}` = {value}: {rule} (declared bound)", self.name)
    }

    /// The FMI `initial` attribute implied by causality and variability (FMI 2.0 table of
    /// combinations): parameters are exact, outputs and calculated parameters calculated,
    /// inputs and the independent variable carry none.
    pub fn initial(&self) -> Option<Initial> {
        match self.causality {
            Causality::Parameter => Some(Initial::Exact),
            Causality::CalculatedParameter | Causality::Output => Some(Initial::Calculated),
            Causality::Local => Some(Initial::Calculated),
            Causality::Input | Causality::Independent => None,
        }
    }

    /// Whether the XML carries a start value (FMI 2.0: required for inputs and exact or
    /// approx variables, forbidden for calculated ones).
    pub fn has_start(&self) -> bool {
        !matches!(self.initial(), Some(Initial::Calculated))
            && self.causality != Causality::Independent
    }
}

/// Checks every parameter against its declaration (bounds, choices, finiteness of Reals),
/// in declaration order, and gives the message of the first that breaks it. The layer
/// calls it before every [`crate::Model::configure`], so a model never repeats a
/// declared rule.
pub fn check_parameters(variables: &[Variable], values: &Values) -> Result<(), ModelError> {
    for v in variables
        .iter()
        .filter(|v| v.causality == Causality::Parameter)
    {
        let slot = v.value_reference as usize;
        let refusal = match v.var_type {
            VarType::Real => {
                let x = values.reals[slot];
                v.real_rule(x).map(|rule| v.refusal(x, &rule))
            }
            VarType::Integer => {
                let x = values.integers[slot];
                v.integer_rule(x).map(|rule| v.refusal(x, &rule))
            }
            VarType::Boolean => None,
        };
        if let Some(message) = refusal {
            return Err(ModelError(message));
        }
    }
    Ok(())
}

/// The values of all variables of one instance, indexed by value reference per type.
#[derive(Clone, Debug, PartialEq)]
pub struct Values {
    pub reals: Vec<f64>,
    pub integers: Vec<i32>,
    pub booleans: Vec<bool>,
    /// The first time derivative of each Real input the importer set for the next step
    /// (`fmi2SetRealInputDerivatives`), by value reference; 0 where none was set. The
    /// layer clears them when a step completes.
    pub input_rates: Vec<f64>,
}

impl Values {
    /// The start values of `variables`, which must have dense value references per type.
    pub fn from_starts(variables: &[Variable]) -> Self {
        let mut values = Values {
            reals: Vec::new(),
            integers: Vec::new(),
            booleans: Vec::new(),
            input_rates: Vec::new(),
        };
        for variable in variables {
            let slot = variable.value_reference as usize;
            match variable.start {
                Start::Real(x) => place(&mut values.reals, slot, x),
                Start::Integer(x) => place(&mut values.integers, slot, x),
                Start::Boolean(x) => place(&mut values.booleans, slot, x),
            }
        }
        values.input_rates = vec![0.0; values.reals.len()];
        values
    }

    /// The enumeration-like Integer `index` as the variant of `C` it holds. The layer has
    /// already refused a value outside the declared choices (see [`check_parameters`]),
    /// so the error is only reached when the declaration does not take its choices
    /// from `C` ([`Variable::choice`]).
    pub fn choice<C: Choice>(&self, index: Integer) -> Result<C, ModelError> {
        let x = self[index];
        C::from_value(x).ok_or_else(|| {
            ModelError(format!(
                "Integer value reference {} = {x}: {} (the choices of {})",
                index.0,
                fmi_values::rule(C::TABLE),
                std::any::type_name::<C>()
            ))
        })
    }

    /// The time derivative of the Real input `input` set for this step (0 if none).
    #[inline]
    pub fn rate(&self, input: Real) -> f64 {
        self.input_rates[input.0 as usize]
    }
}

fn place<T: Copy + Default>(store: &mut Vec<T>, slot: usize, value: T) {
    if store.len() <= slot {
        store.resize(slot + 1, T::default());
    }
    store[slot] = value;
}

impl Index<Real> for Values {
    type Output = f64;
    #[inline]
    fn index(&self, index: Real) -> &f64 {
        &self.reals[index.0 as usize]
    }
}

impl IndexMut<Real> for Values {
    #[inline]
    fn index_mut(&mut self, index: Real) -> &mut f64 {
        &mut self.reals[index.0 as usize]
    }
}

impl Index<Integer> for Values {
    type Output = i32;
    #[inline]
    fn index(&self, index: Integer) -> &i32 {
        &self.integers[index.0 as usize]
    }
}

impl IndexMut<Integer> for Values {
    #[inline]
    fn index_mut(&mut self, index: Integer) -> &mut i32 {
        &mut self.integers[index.0 as usize]
    }
}

impl Index<Boolean> for Values {
    type Output = bool;
    #[inline]
    fn index(&self, index: Boolean) -> &bool {
        &self.booleans[index.0 as usize]
    }
}

impl IndexMut<Boolean> for Values {
    #[inline]
    fn index_mut(&mut self, index: Boolean) -> &mut bool {
        &mut self.booleans[index.0 as usize]
    }
}

/// Declares a model's variables once: one constant per variable (its index and value
/// reference) and a `variables()` function returning the full declarations in order.
///
/// ```ignore
/// declare_variables! {
///     real {
///         TIP_X = Variable::real("tip.x", Causality::Input, Variability::Continuous, 0.4).unit("m"),
///     }
///     integer { WALL_MODEL = Variable::integer("wall.model", Causality::Parameter, Variability::Fixed, 2) }
///     boolean { IN_CONTACT = Variable::boolean("inContact", Causality::Output, Variability::Discrete, false) }
/// }
/// ```
#[macro_export]
macro_rules! declare_variables {
    (
        real { $($rname:ident = $rdecl:expr),* $(,)? }
        integer { $($iname:ident = $idecl:expr),* $(,)? }
        boolean { $($bname:ident = $bdecl:expr),* $(,)? }
    ) => {
        #[allow(non_camel_case_types, clippy::upper_case_acronyms, dead_code)]
        #[repr(u32)]
        enum __RealIndex { $($rname),* }
        #[allow(non_camel_case_types, clippy::upper_case_acronyms, dead_code)]
        #[repr(u32)]
        enum __IntegerIndex { $($iname),* }
        #[allow(non_camel_case_types, clippy::upper_case_acronyms, dead_code)]
        #[repr(u32)]
        enum __BooleanIndex { $($bname),* }
        $( pub const $rname: $crate::Real = $crate::Real(__RealIndex::$rname as u32); )*
        $( pub const $iname: $crate::Integer = $crate::Integer(__IntegerIndex::$iname as u32); )*
        $( pub const $bname: $crate::Boolean = $crate::Boolean(__BooleanIndex::$bname as u32); )*

        /// Every variable of this FMU, in modelDescription order, with its value reference.
        pub fn variables() -> ::std::vec::Vec<$crate::Variable> {
            let mut all = ::std::vec::Vec::new();
            $( let mut v: $crate::Variable = $rdecl; v.value_reference = $rname.0; all.push(v); )*
            $( let mut v: $crate::Variable = $idecl; v.value_reference = $iname.0; all.push(v); )*
            $( let mut v: $crate::Variable = $bdecl; v.value_reference = $bname.0; all.push(v); )*
            all
        }
    };
}

#[cfg(test)]
mod tests {
    use super::*;
    use Causality::*;
    use Variability::*;

    crate::choice_enum! {
        enum Law {
            Off = 0 => "off",
            Spring = 1 => "spring",
            Damper = 3 => "damper",
        }
    }

    /// The variables with dense value references per type, and their start values.
    fn declared(variables: &[Variable]) -> (Vec<Variable>, Values) {
        let mut variables = variables.to_vec();
        let mut next = [0u32; 3];
        for v in &mut variables {
            let slot = &mut next[v.var_type as usize];
            v.value_reference = *slot;
            *slot += 1;
        }
        let values = Values::from_starts(&variables);
        (variables, values)
    }

    #[test]
    fn real_rules_follow_the_declaration() {
        let positive = Variable::real("n", Parameter, Fixed, 1.0).positive();
        let ranged = Variable::real("r", Parameter, Fixed, 0.5).min(0.0).max(1.0);
        let free = Variable::real("x", Parameter, Fixed, 0.0);
        let unlimited = Variable::real("s", Parameter, Fixed, 0.0)
            .min(0.0)
            .infinite_allowed();
        assert_eq!(positive.real_rule(0.0).as_deref(), Some("must be > 0"));
        assert_eq!(positive.real_rule(-1.0).as_deref(), Some("must be > 0"));
        assert_eq!(positive.real_rule(f64::MIN_POSITIVE), None);
        assert_eq!(ranged.real_rule(0.0), None);
        assert_eq!(ranged.real_rule(1.0), None);
        assert_eq!(ranged.real_rule(-1e-300).as_deref(), Some("must be >= 0"));
        assert_eq!(ranged.real_rule(1.000001).as_deref(), Some("must be <= 1"));
        for x in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            assert_eq!(free.real_rule(x).as_deref(), Some("must be finite"));
            assert_eq!(positive.real_rule(x).as_deref(), Some("must be finite"));
        }
        assert_eq!(free.real_rule(-1e300), None);
        assert_eq!(unlimited.real_rule(f64::INFINITY), None);
        assert_eq!(
            unlimited.real_rule(f64::NEG_INFINITY).as_deref(),
            Some("must be >= 0")
        );
        assert_eq!(
            unlimited.real_rule(f64::NAN).as_deref(),
            Some("must be a number")
        );
    }

    #[test]
    fn integer_rules_follow_the_bounds_or_the_choices() {
        let ranged = Variable::integer("i", Parameter, Fixed, 1)
            .min(1.0)
            .max(4.0);
        assert_eq!(ranged.integer_rule(0).as_deref(), Some("must be >= 1"));
        assert_eq!(ranged.integer_rule(5).as_deref(), Some("must be <= 4"));
        assert_eq!(ranged.integer_rule(1), None);
        assert_eq!(ranged.integer_rule(4), None);
        let strict = Variable::integer("j", Parameter, Fixed, 1).positive();
        assert_eq!(strict.integer_rule(0).as_deref(), Some("must be > 0"));
        assert_eq!(strict.integer_rule(1), None);
        // A choice table with a gap: 2 lies inside [min, max] but is no choice.
        let law = Variable::integer("law", Parameter, Fixed, 0).choice::<Law>();
        assert_eq!((law.min, law.max), (Some(0.0), Some(3.0)));
        assert_eq!(law.choices, Law::TABLE);
        for ok in [0, 1, 3] {
            assert_eq!(law.integer_rule(ok), None);
        }
        for bad in [-1, 2, 4] {
            assert_eq!(
                law.integer_rule(bad).as_deref(),
                Some("must be 0 (off), 1 (spring) or 3 (damper)")
            );
        }
    }

    #[test]
    fn one_message_for_parameters_and_inputs() {
        let n = Variable::real("wall.n", Parameter, Fixed, 1.5).positive();
        assert_eq!(
            n.refusal(-1.0, &n.real_rule(-1.0).unwrap()),
            "parameter `wall.n` = -1: must be > 0 (declared bound)"
        );
        let k = Variable::real("law.k", Input, Continuous, 0.0).min(0.0);
        assert_eq!(
            k.refusal(-2.0, &k.real_rule(-2.0).unwrap()),
            "input `law.k` = -2: must be >= 0 (declared bound)"
        );
    }

    #[test]
    fn check_parameters_names_the_first_declared_breach() {
        let (variables, mut values) = declared(&[
            Variable::real("a", Parameter, Fixed, 1.0).positive(),
            Variable::real("b", Parameter, Fixed, 1.0).min(0.0),
            // Inputs and outputs are not parameters: their values are not checked here.
            Variable::real("u", Input, Continuous, -5.0).min(0.0),
            Variable::integer("law", Parameter, Fixed, 1).choice::<Law>(),
        ]);
        assert_eq!(check_parameters(&variables, &values), Ok(()));
        values.integers[0] = 2;
        assert_eq!(
            check_parameters(&variables, &values),
            Err(ModelError(
                "parameter `law` = 2: must be 0 (off), 1 (spring) or 3 (damper) (declared bound)"
                    .to_owned()
            ))
        );
        values.reals[1] = -0.5;
        assert_eq!(
            check_parameters(&variables, &values).unwrap_err().0,
            "parameter `b` = -0.5: must be >= 0 (declared bound)"
        );
        values.reals[0] = 0.0;
        assert_eq!(
            check_parameters(&variables, &values).unwrap_err().0,
            "parameter `a` = 0: must be > 0 (declared bound)"
        );
    }

    #[test]
    fn a_choice_is_read_through_its_table() {
        let (_, mut values) =
            declared(&[Variable::integer("law", Parameter, Fixed, 3).choice::<Law>()]);
        assert_eq!(values.choice::<Law>(Integer(0)), Ok(Law::Damper));
        values.integers[0] = 2;
        let e = values.choice::<Law>(Integer(0)).unwrap_err().0;
        assert!(
            e.starts_with(
                "Integer value reference 0 = 2: must be 0 (off), 1 (spring) or 3 (damper)"
            ),
            "{e}"
        );
    }

    #[test]
    fn a_strict_bound_is_said_in_the_description() {
        let n = Variable::real("n", Parameter, Fixed, 1.5)
            .positive()
            .describe("Exponent");
        assert_eq!(n.min, Some(0.0), "the XML can only say min = 0");
        assert_eq!(n.full_description(), "Exponent (> 0)");
        let law = Variable::integer("law", Parameter, Fixed, 0)
            .choice::<Law>()
            .describe("Law");
        assert_eq!(
            law.full_description(),
            "Law (0 = off, 1 = spring, 3 = damper)"
        );
    }
}
