//! The registry of the project's FMUs: the one list that the packer, the master, the Rust
//! test suites and the Python tests read to know which FMUs there are.
//!
//! Adding an FMU is one entry here plus its crate (a workspace member, and a dependency of
//! the crates that link the models: `study/packer/Cargo.toml`, which generates its table of
//! linked models from this list at build time, see `study/packer/build.rs`).

/// What an FMU is for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Role {
    /// One of the paper's system: packaged into `dist/` and the SSP.
    Paper,
    /// A test double: never shipped; the test suites package it where they need it.
    TestOnly,
}

impl Role {
    /// The role as `cosim list --fmus` and the generated `fmus.json` write it.
    pub fn as_str(self) -> &'static str {
        match self {
            Role::Paper => "paper",
            Role::TestOnly => "test-only",
        }
    }
}

/// One FMU the project builds.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct FmuEntry {
    /// Its modelName (a test checks it against the model's own `ModelInfo`).
    pub name: &'static str,
    /// Its modelIdentifier: the name of its `.fmu` and of its shared library.
    pub model_identifier: &'static str,
    /// The cargo package that builds it.
    pub package: &'static str,
    /// The Rust path of the type implementing `fmi_export::Model` (`<lib>::<Type>`), from
    /// which the packer's build script generates the table of linked models.
    pub model: &'static str,
    pub role: Role,
    /// Parameters that make the FMU fail on purpose (the fault FMU's `fault.kind`): the
    /// call-sequence fuzzer leaves them at their start values, since no model of FMI 2.0
    /// predicts a failure the FMU was asked for.
    pub failure_switches: &'static [&'static str],
}

impl FmuEntry {
    pub fn is_paper(&self) -> bool {
        self.role == Role::Paper
    }
}

/// Every FMU of the project, the paper's first (in the packer's build order), then the
/// test-only ones.
pub const FMUS: &[FmuEntry] = &[
    FmuEntry {
        name: "Two-link robot arm with passive compliant tool",
        model_identifier: "robot",
        package: "fmu-robot",
        model: "robot::Robot",
        role: Role::Paper,
        failure_switches: &[],
    },
    FmuEntry {
        name: "Hybrid force/position controller",
        model_identifier: "controller",
        package: "fmu-controller",
        model: "controller::Controller",
        role: Role::Paper,
        failure_switches: &[],
    },
    FmuEntry {
        name: "Contact environment",
        model_identifier: "environment",
        package: "fmu-environment",
        model: "environment::Environment",
        role: Role::Paper,
        failure_switches: &[],
    },
    FmuEntry {
        name: "Fault injection (test only)",
        model_identifier: "fault",
        package: "fmu-fault",
        model: "fault::Fault",
        role: Role::TestOnly,
        failure_switches: &["fault.kind"],
    },
];

/// The paper's FMUs, in registry order.
pub fn paper_fmus() -> impl Iterator<Item = &'static FmuEntry> {
    FMUS.iter().filter(|f| f.is_paper())
}

/// The FMU whose modelIdentifier is `model_identifier`.
pub fn fmu(model_identifier: &str) -> Option<&'static FmuEntry> {
    FMUS.iter().find(|f| f.model_identifier == model_identifier)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::BTreeSet;

    #[test]
    fn identifiers_and_packages_are_unique_and_every_component_is_a_paper_fmu() {
        let ids: BTreeSet<&str> = FMUS.iter().map(|f| f.model_identifier).collect();
        let packages: BTreeSet<&str> = FMUS.iter().map(|f| f.package).collect();
        assert_eq!(ids.len(), FMUS.len());
        assert_eq!(packages.len(), FMUS.len());
        for c in crate::COMPONENTS {
            let entry = fmu(c.model_identifier)
                .unwrap_or_else(|| panic!("component {} has no registry entry", c.name));
            assert_eq!(entry.role, Role::Paper, "{}", c.name);
        }
        // The paper's FMUs are exactly the components' (nothing shipped that the system
        // does not use).
        let components: BTreeSet<&str> = crate::COMPONENTS
            .iter()
            .map(|c| c.model_identifier)
            .collect();
        let paper: BTreeSet<&str> = paper_fmus().map(|f| f.model_identifier).collect();
        assert_eq!(components, paper);
    }

    #[test]
    fn model_paths_name_a_type_of_a_crate() {
        for f in FMUS {
            let (lib, ty) = f.model.split_once("::").expect("<lib>::<Type>");
            assert!(
                !lib.is_empty() && ty.starts_with(char::is_uppercase),
                "{}",
                f.model
            );
        }
    }
}
