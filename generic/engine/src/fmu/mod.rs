//! One FMU loaded through the fmi-rs importer: unzipped, its modelDescription parsed, its
//! shared library instantiated for Co-Simulation, its log messages captured.

use crate::MasterError;
use fmi_rs::fmi2::log::Logger;
use fmi_rs::fmi2::types::{fmi2Status, fmi2StatusKind};
use fmi_rs::fmi2::{CS, FMU2};
use fmi_rs::model_description::fmi2::{
    Causality, ModelDescription, ScalarVariable, Variability, VariableType,
};
use fmu_archive::{Archive, Limits};
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};

/// Keeps every message an FMU logs, so a failure can be reported with them.
#[derive(Default)]
pub struct CapturingLogger {
    messages: Mutex<Vec<String>>,
}

impl CapturingLogger {
    pub fn messages(&self) -> Vec<String> {
        self.messages.lock().map(|m| m.clone()).unwrap_or_default()
    }
}

impl Logger for CapturingLogger {
    fn log_call(&self, _status: fmi2Status, _message: &str) {}

    fn log_message(&self, status: fmi2Status, category: &str, message: &str) {
        if let Ok(mut messages) = self.messages.lock() {
            // Bounded, so a chatty FMU cannot exhaust memory over a long run.
            if messages.len() < 1000 {
                messages.push(format!("[{status:?}] [{category}] {}", message.trim_end()));
            }
        }
    }
}

/// The FMI base type of a variable as the master moves it: the project's one type enum
/// (the FMUs declare theirs with it, the parser of values reads by it).
pub use fmi_values::Type as Kind;

/// What the master needs of one variable.
#[derive(Clone, Debug)]
pub struct VarInfo {
    pub name: String,
    pub value_reference: u32,
    pub kind: Option<Kind>,
    pub causality: Causality,
    pub variability: Variability,
}

pub struct Fmu {
    /// Instance name in the system.
    pub name: String,
    pub path: PathBuf,
    pub model_description: ModelDescription,
    pub instance: Arc<FMU2<CS>>,
    pub logger: Arc<CapturingLogger>,
    _unzipped: tempfile::TempDir,
}

fn info(v: &ScalarVariable) -> VarInfo {
    VarInfo {
        name: v.name.clone(),
        value_reference: v.valueReference,
        kind: kind_of(v),
        causality: v.causality,
        variability: v.variability,
    }
}

fn kind_of(v: &ScalarVariable) -> Option<Kind> {
    match v.variableType {
        VariableType::Real { .. } => Some(Kind::Real),
        VariableType::Integer { .. } | VariableType::Enumeration { .. } => Some(Kind::Integer),
        VariableType::Boolean { .. } => Some(Kind::Boolean),
        VariableType::String { .. } => None,
    }
}

/// The largest modelDescription.xml the master parses: one of ten thousand variables is
/// a few MB, and the whole file is held in memory while it is parsed.
pub const MAX_MODEL_DESCRIPTION_BYTES: u64 = 64 << 20;

/// FMI platform folder of the machine the master runs on.
pub const PLATFORM: &str = fmi_rs::fmi2::PLATFORM;

impl Fmu {
    /// Loads `path` and instantiates it as `name`. Debug logging stays off (a message
    /// per call would cost more than the call); FMI errors and warnings are still logged by
    /// these FMUs and captured, so a failure explains itself.
    pub fn load(name: &str, path: &Path) -> Result<Fmu, MasterError> {
        let fail = |why: String| MasterError(format!("{name} ({}): {why}", path.display()));
        if !path.is_file() {
            return Err(fail("no such FMU file".to_owned()));
        }
        let unzipped = tempfile::TempDir::new().map_err(|e| fail(e.to_string()))?;
        // An FMU is a zip from someone else: entries that would leave the folder, links,
        // duplicates and sizes beyond the limits are refused before anything is written.
        Archive::open(path, Limits::default())
            .and_then(|mut archive| archive.extract_all(unzipped.path()))
            .map_err(|e| fail(format!("not a valid FMU archive: {e}")))?;
        let md_path = unzipped.path().join("modelDescription.xml");
        if !md_path.is_file() {
            return Err(fail("the archive has no modelDescription.xml".to_owned()));
        }
        let md_bytes = std::fs::metadata(&md_path).map(|m| m.len()).unwrap_or(0);
        if md_bytes > MAX_MODEL_DESCRIPTION_BYTES {
            return Err(fail(format!(
                "modelDescription.xml has {md_bytes} bytes, more than the {MAX_MODEL_DESCRIPTION_BYTES} the master reads"
            )));
        }
        match fmi_rs::model_description::peek_fmi_version(&md_path) {
            Ok(version) if version == "2.0" => {}
            Ok(version) => {
                return Err(fail(format!(
                    "fmiVersion \"{version}\": the master runs FMI 2.0 Co-Simulation FMUs"
                )));
            }
            Err(e) => return Err(fail(format!("invalid modelDescription.xml: {e}"))),
        }
        let model_description = ModelDescription::from_path(&md_path)
            .map_err(|e| fail(format!("invalid modelDescription.xml: {e}")))?;
        let co_simulation = model_description
            .coSimulation
            .as_ref()
            .ok_or_else(|| fail("the FMU does not support Co-Simulation".to_owned()))?;
        let identifier = co_simulation.modelIdentifier.clone();
        let binaries = unzipped.path().join("binaries");
        let binary = binaries
            .join(PLATFORM)
            .join(format!("{identifier}{}", fmi_rs::SHARED_LIBRARY_EXTENSION));
        if !binary.is_file() {
            let available: Vec<String> = std::fs::read_dir(&binaries)
                .map(|d| {
                    d.filter_map(|e| e.ok())
                        .map(|e| e.file_name().to_string_lossy().into_owned())
                        .collect()
                })
                .unwrap_or_default();
            return Err(fail(format!(
                "no binary for platform {PLATFORM} (binaries/{PLATFORM}/{identifier}{}); the FMU has: {}",
                fmi_rs::SHARED_LIBRARY_EXTENSION,
                if available.is_empty() {
                    "none".to_owned()
                } else {
                    available.join(", ")
                }
            )));
        }
        let logger = Arc::new(CapturingLogger::default());
        let instance = FMU2::<CS>::new(
            unzipped.path(),
            &identifier,
            name,
            &model_description.guid,
            false,
            false,
            false,
            logger.clone(),
            !co_simulation.canNotUseMemoryManagementFunctions,
        )
        .map_err(|e| {
            fail(format!(
                "fmi2Instantiate failed ({e}); the FMU said: {}",
                logger.messages().join(" | ")
            ))
        })?;
        Ok(Fmu {
            name: name.to_owned(),
            path: path.to_path_buf(),
            model_description,
            instance,
            logger,
            _unzipped: unzipped,
        })
    }

    /// The variable called `variable`, or an error naming the FMU and the variable.
    pub fn variable(&self, variable: &str) -> Result<VarInfo, MasterError> {
        self.model_description
            .modelVariables
            .iter()
            .find(|v| v.name == variable)
            .map(info)
            .ok_or_else(|| MasterError(format!("{} has no variable `{variable}`", self.name)))
    }

    /// Every output variable, in modelDescription order.
    pub fn outputs(&self) -> Vec<VarInfo> {
        self.variables()
            .into_iter()
            .filter(|v| v.causality == Causality::Output)
            .collect()
    }

    /// Every variable, in modelDescription order.
    pub fn variables(&self) -> Vec<VarInfo> {
        self.model_description
            .modelVariables
            .iter()
            .map(info)
            .collect()
    }

    /// Names of the inputs output `output` depends on directly, from `ModelStructure`
    /// (all inputs when the FMU does not say, as FMI 2.0 prescribes).
    pub fn dependencies(&self, output: &str) -> Vec<String> {
        let vars = &self.model_description.modelVariables;
        let index = vars.iter().position(|v| v.name == output);
        let unknown = index.and_then(|i| {
            self.model_description
                .outputs
                .iter()
                .find(|u| u.index as usize == i + 1)
        });
        let all_inputs = || {
            vars.iter()
                .filter(|v| v.causality == Causality::Input)
                .map(|v| v.name.clone())
                .collect()
        };
        match unknown.and_then(|u| u.dependencies.as_ref()) {
            Some(deps) => deps
                .iter()
                .filter_map(|&d| vars.get((d as usize).wrapping_sub(1)))
                .filter(|v| v.causality == Causality::Input)
                .map(|v| v.name.clone())
                .collect(),
            None => all_inputs(),
        }
    }

    /// The messages the FMU logged so far.
    pub fn messages(&self) -> Vec<String> {
        self.logger.messages()
    }

    /// `fmi2LastSuccessfulTime`, for reports after a failed step.
    pub fn last_successful_time(&self) -> Option<f64> {
        let mut t = 0.0;
        (self
            .instance
            .getRealStatus(&fmi2StatusKind::LastSuccessfulTime, &mut t)
            == fmi2Status::Ok)
            .then_some(t)
    }
}

/// Whether a status lets the run go on.
pub fn ok(status: fmi2Status) -> bool {
    matches!(status, fmi2Status::Ok | fmi2Status::Warning)
}
