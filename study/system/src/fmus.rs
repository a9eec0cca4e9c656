//! The registry of the project's FMUs: the one list that the packer, the master, the Rust
//! test suites and the Python tests read to know which FMUs there are.
//!
//! Adding an FMU is one entry here plus its crates: the model (an rlib, a dependency of
//! this crate, which links it here) and its shared library (a cdylib named by the
//! modelIdentifier that exports the model, `fmi_export::export_fmu!`), both workspace
//! members. The packer reads the entry's package to build the library; a test checks the
//! entry against cargo's view of the workspace (study/packer/src/cargo.rs).

use fmi_export::{LinkedModel, Model};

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
#[derive(Clone, Copy, Debug)]
pub struct FmuEntry {
    /// The cargo package of its shared library: a cdylib whose library is named by the
    /// modelIdentifier and exports [`FmuEntry::model`].
    pub package: &'static str,
    /// The model, linked: its `ModelInfo` (modelIdentifier, modelName), declaration and
    /// checks.
    pub model: LinkedModel,
    pub role: Role,
    /// Parameters that make the FMU fail on purpose (the fault FMU's `fault.kind`): the
    /// call-sequence fuzzer leaves them at their start values, since no model of FMI 2.0
    /// predicts a failure the FMU was asked for.
    pub failure_switches: &'static [&'static str],
}

impl FmuEntry {
    const fn of<M: Model>(
        package: &'static str,
        role: Role,
        failure_switches: &'static [&'static str],
    ) -> FmuEntry {
        FmuEntry {
            package,
            model: LinkedModel::of::<M>(),
            role,
            failure_switches,
        }
    }

    /// Its modelIdentifier: the name of its `.fmu` and of its shared library.
    pub const fn model_identifier(&self) -> &'static str {
        self.model.info.model_identifier
    }

    /// Its modelName.
    pub const fn name(&self) -> &'static str {
        self.model.info.model_name
    }

    pub fn is_paper(&self) -> bool {
        self.role == Role::Paper
    }
}

/// Every FMU of the project, the paper's first (in the packer's build order), then the
/// test-only ones.
pub static FMUS: &[FmuEntry] = &[
    FmuEntry::of::<fmu_robot::Robot>("fmu-robot-export", Role::Paper, &[]),
    FmuEntry::of::<fmu_controller::Controller>("fmu-controller-export", Role::Paper, &[]),
    FmuEntry::of::<fmu_environment::Environment>("fmu-environment-export", Role::Paper, &[]),
    FmuEntry::of::<fmu_fault::Fault>("fmu-fault-export", Role::TestOnly, &["fault.kind"]),
];

/// The paper's FMUs, in registry order.
pub fn paper_fmus() -> impl Iterator<Item = &'static FmuEntry> {
    FMUS.iter().filter(|f| f.is_paper())
}

/// The FMU whose modelIdentifier is `model_identifier`.
pub fn fmu(model_identifier: &str) -> Option<&'static FmuEntry> {
    FMUS.iter()
        .find(|f| f.model_identifier() == model_identifier)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::BTreeSet;

    #[test]
    fn identifiers_and_packages_are_unique_and_every_component_is_a_paper_fmu() {
        let ids: BTreeSet<&str> = FMUS.iter().map(|f| f.model_identifier()).collect();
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
        let paper: BTreeSet<&str> = paper_fmus().map(|f| f.model_identifier()).collect();
        assert_eq!(components, paper);
    }

    /// Each entry's model is the one its modelIdentifier names, and the lookup finds it.
    #[test]
    fn entries_are_found_by_their_model_identifier() {
        for f in FMUS {
            assert!(std::ptr::eq(fmu(f.model_identifier()).unwrap(), f));
            assert!(!f.name().is_empty());
        }
        assert_eq!(fmu("fault").map(|f| f.role), Some(Role::TestOnly));
        assert!(fmu("nonesuch").is_none());
    }
}
