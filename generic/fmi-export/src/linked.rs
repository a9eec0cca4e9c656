//! A model reached through function pointers instead of its type, so that a table can hold
//! several models: what a packager (the XML, the documentation) and a test suite (the
//! declaration, the parameter checks) need of each, without linking its C symbols.

use crate::{Model, ModelInfo, Values, Variable};

/// What a table of models holds of one [`Model`].
#[derive(Clone, Copy, Debug)]
pub struct LinkedModel {
    pub info: ModelInfo,
    /// The Rust path of the model's type (`crate::Type`), naming the crate that defines it.
    pub type_name: fn() -> &'static str,
    pub variables: fn() -> Vec<Variable>,
    /// The layer's checks of the declared rules, then `Model::configure` ([`crate::configure`]):
    /// the largest step the configured model takes, or its refusal (the rules the FMU
    /// applies, for tests that predict what it accepts).
    pub configure: fn(&Values) -> Result<f64, String>,
    /// `Model::configure` alone, without the layer's checks: for the test that no model
    /// refuses a declared bound a second time.
    pub configure_alone: fn(&Values) -> Result<f64, String>,
    /// The generated `documentation/index.html`.
    pub documentation: fn() -> String,
}

impl LinkedModel {
    pub const fn of<M: Model>() -> LinkedModel {
        LinkedModel {
            info: M::INFO,
            type_name: std::any::type_name::<M>,
            variables: M::variables,
            configure: configure_checked::<M>,
            configure_alone: configure_alone::<M>,
            documentation: crate::documentation::index_html::<M>,
        }
    }

    /// The crate that defines the model (the first segment of its type's path).
    pub fn crate_name(&self) -> &'static str {
        let path = (self.type_name)();
        path.split("::").next().unwrap_or(path)
    }
}

fn configure_checked<M: Model>(values: &Values) -> Result<f64, String> {
    crate::configure::<M>(values)
        .map(|m| m.max_step_size())
        .map_err(|e| e.0)
}

fn configure_alone<M: Model>(values: &Values) -> Result<f64, String> {
    M::configure(values)
        .map(|m| m.max_step_size())
        .map_err(|e| e.0)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_model::Tiny;

    #[test]
    fn a_linked_model_is_its_types() {
        let linked = LinkedModel::of::<Tiny>();
        assert_eq!(linked.info.model_identifier, "tiny");
        assert_eq!(linked.crate_name(), "fmi_export");
        assert_eq!((linked.variables)(), Tiny::variables());
        let starts = Values::from_starts(&Tiny::variables());
        assert!((linked.configure)(&starts).is_ok());
    }
}
