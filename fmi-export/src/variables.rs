//! The one declaration of an FMU's variables, and the value store built from it.
//!
//! A model lists its variables once with [`declare_variables!`]; the value references, the
//! permission checks of the FMI layer, the modelDescription.xml, the documentation and the
//! master's connections are all derived from that list.

use std::ops::{Index, IndexMut};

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
pub use contact_system::Type as VarType;

/// The start value of a variable, in its own type: the project's one value type, shared
/// with the scenarios, the packer and the master.
pub use contact_system::Value as Start;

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
    pub min: Option<f64>,
    pub max: Option<f64>,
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
            max: None,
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
