//! One FMU loaded through the fmi-rs importer: unzipped, its modelDescription read as
//! untrusted (`description`), its shared library found and checked before it is loaded
//! (`binary`), instantiated for Co-Simulation, its log messages captured.

pub mod binary;
mod description;

pub use description::MAX_MODEL_DESCRIPTION_BYTES;

use crate::MasterError;
use fmi_rs::fmi2::log::Logger;
use fmi_rs::fmi2::types::{fmi2Status, fmi2StatusKind};
use fmi_rs::fmi2::{CS, FMU2};
use fmi_rs::model_description::fmi2::{
    Causality, ModelDescription, ScalarVariable, Variability, VariableType,
};
use fmi_rs::sim::SimulationError;
use fmu_archive::{Archive, Limits};
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};

/// Keeps every message an FMU logs, so a failure can be reported with them; with
/// logging asked for ([`Loading::log`]), also prints those of the categories asked for as
/// they come, with the instance name.
#[derive(Default)]
pub struct CapturingLogger {
    messages: Mutex<Vec<String>>,
    /// The instance name and the categories printed, when logging is asked for.
    echo: Option<(String, LogCategories)>,
}

impl CapturingLogger {
    pub fn messages(&self) -> Vec<String> {
        self.messages.lock().map(|m| m.clone()).unwrap_or_default()
    }
}

impl Logger for CapturingLogger {
    fn log_call(&self, _status: fmi2Status, _message: &str) {}

    fn log_message(&self, status: fmi2Status, category: &str, message: &str) {
        if let Some((instance, categories)) = &self.echo
            && categories.includes(category)
        {
            eprintln!(
                "{instance}: [{status:?}] [{category}] {}",
                message.trim_end()
            );
        }
        if let Ok(mut messages) = self.messages.lock() {
            // Bounded, so a chatty FMU cannot exhaust memory over a long run.
            if messages.len() < 1000 {
                messages.push(format!("[{status:?}] [{category}] {}", message.trim_end()));
            }
        }
    }
}

/// The type of any variable, String included.
pub use fmi_values::AnyType;
/// The FMI base type of a Real, Integer or Boolean variable: the project's one type enum
/// (the FMUs declare theirs with it, the parser of values reads by it).
pub use fmi_values::Type as Kind;

/// What the master needs of one variable.
#[derive(Clone, Debug)]
pub struct VarInfo {
    pub name: String,
    pub value_reference: u32,
    /// Its type (an Enumeration is moved as its Integer).
    pub kind: AnyType,
    /// Whether it is an Enumeration (moved and written as its Integer).
    pub enumeration: bool,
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
        enumeration: matches!(v.variableType, VariableType::Enumeration { .. }),
        causality: v.causality,
        variability: v.variability,
    }
}

fn kind_of(v: &ScalarVariable) -> AnyType {
    match v.variableType {
        VariableType::Real { .. } => AnyType::Scalar(Kind::Real),
        VariableType::Integer { .. } | VariableType::Enumeration { .. } => {
            AnyType::Scalar(Kind::Integer)
        }
        VariableType::Boolean { .. } => AnyType::Scalar(Kind::Boolean),
        VariableType::String { .. } => AnyType::String,
    }
}

/// The log categories `--log` asks for.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum LogCategories {
    /// Every category.
    All,
    /// These (as the FMU's LogCategories name them).
    Only(Vec<String>),
}

impl LogCategories {
    /// `all`, or a comma-separated list of categories.
    pub fn parse(text: &str) -> Result<LogCategories, MasterError> {
        if text.trim() == "all" {
            return Ok(LogCategories::All);
        }
        let names: Vec<String> = text
            .split(',')
            .map(str::trim)
            .filter(|c| !c.is_empty())
            .map(str::to_owned)
            .collect();
        if names.is_empty() {
            return Err(MasterError(format!(
                "--log '{text}': expected all or CATEGORY[,CATEGORY...], e.g. logStatusError"
            )));
        }
        Ok(LogCategories::Only(names))
    }

    fn includes(&self, category: &str) -> bool {
        match self {
            LogCategories::All => true,
            LogCategories::Only(names) => names.iter().any(|n| n == category),
        }
    }
}

/// How the FMUs of a system are loaded.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Loading {
    /// The FMUs' log categories to print (None: none; the FMUs' errors are kept for the
    /// message of a failure all the same).
    pub log: Option<LogCategories>,
    /// The Python interpreter whose shared library a PythonFMU binary is given (None:
    /// `python3` on the PATH).
    pub python: Option<PathBuf>,
}

/// FMI platform folder of the machine the master runs on.
pub const PLATFORM: &str = fmi_rs::fmi2::PLATFORM;

impl Fmu {
    /// Loads `path` and instantiates it as `name`. Debug logging stays off (a message
    /// per call would cost more than the call); FMI errors and warnings are still logged by
    /// these FMUs and captured, so a failure explains itself.
    pub fn load(name: &str, path: &Path) -> Result<Fmu, MasterError> {
        Fmu::load_as(name, path, &Loading::default())
    }

    /// [`Fmu::load`] as `loading` says: with logging on (fmi2Instantiate's loggingOn,
    /// which FMI 2.0 §2.1.5 makes debug logging of every category; the categories not
    /// asked for are not printed, fmi-rs 0.3.4 having no fmi2SetDebugLogging to narrow
    /// them), and a binary that needs a Python runtime given one first.
    pub fn load_as(name: &str, path: &Path, loading: &Loading) -> Result<Fmu, MasterError> {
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
        let model_description = description::read(&md_path).map_err(fail)?;
        let co_simulation = model_description
            .coSimulation
            .as_ref()
            .ok_or_else(|| fail("the FMU does not support Co-Simulation".to_owned()))?;
        let identifier = co_simulation.modelIdentifier.clone();
        let binaries = unzipped.path().join("binaries");
        let Some(binary) = binary::locate(unzipped.path(), &identifier).map_err(fail)? else {
            let available: Vec<String> = std::fs::read_dir(&binaries)
                .map(|d| {
                    d.filter_map(|e| e.ok())
                        .map(|e| e.file_name().to_string_lossy().into_owned())
                        .collect()
                })
                .unwrap_or_default();
            return Err(fail(format!(
                "no binary for platform {PLATFORM} ({}); the FMU has: {}",
                binary::relative_path(&identifier),
                if available.is_empty() {
                    "none".to_owned()
                } else {
                    available.join(", ")
                }
            )));
        };
        binary::check_library(&binary).map_err(|e| fail(binary::cannot_load(&identifier, e)))?;
        // After the checks, before the loader: a PythonFMU binary's runtime first.
        if let Some(symbol) = crate::python::missing_runtime(&binary) {
            crate::python::preload(loading.python.as_deref()).map_err(|why| {
                fail(binary::cannot_load(
                    &identifier,
                    format!(
                        "it needs a Python runtime it does not link (it leaves `{symbol}` \
                         undefined and needs no libpython: a PythonFMU FMU), and none could \
                         be loaded: {why}"
                    ),
                ))
            })?;
        }
        let logger = Arc::new(CapturingLogger {
            echo: loading.log.clone().map(|c| (name.to_owned(), c)),
            ..CapturingLogger::default()
        });
        let instance = FMU2::<CS>::new(
            unzipped.path(),
            &identifier,
            name,
            &model_description.guid,
            false,
            loading.log.is_some(),
            false,
            logger.clone(),
            !co_simulation.canNotUseMemoryManagementFunctions,
        )
        .map_err(|e| fail(load_failure(&identifier, &e, &logger.messages())))?;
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

    /// Whether output `output` declares its direct dependencies (a `dependencies`
    /// attribute in ModelStructure, empty or not); one that does not depends on every
    /// input by FMI 2.0's rule ([`Fmu::dependencies`]).
    pub fn declares_dependencies(&self, output: &str) -> bool {
        let vars = &self.model_description.modelVariables;
        vars.iter().position(|v| v.name == output).is_some_and(|i| {
            self.model_description
                .outputs
                .iter()
                .any(|u| u.index as usize == i + 1 && u.dependencies.is_some())
        })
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

/// The message of a failed `FMU2::new`: the loader's own reason when the library or one
/// of its functions could not be loaded, else the instantiation's failure with what the
/// FMU logged.
fn load_failure(identifier: &str, e: &SimulationError, messages: &[String]) -> String {
    match e {
        SimulationError::Library { .. } => binary::cannot_load(
            identifier,
            format!("the loader said: {}", binary::loader_reason(e)),
        ),
        SimulationError::Symbol { name, .. } => binary::cannot_load(
            identifier,
            format!(
                "it does not export {name} (the loader said: {})",
                binary::loader_reason(e)
            ),
        ),
        _ if messages.is_empty() => {
            format!("fmi2Instantiate failed ({e}) (the FMU logged nothing)")
        }
        _ => format!(
            "fmi2Instantiate failed ({e}); the FMU said: {}",
            messages.join(" | ")
        ),
    }
}

/// Whether a status lets the run go on.
pub fn ok(status: fmi2Status) -> bool {
    matches!(status, fmi2Status::Ok | fmi2Status::Warning)
}
