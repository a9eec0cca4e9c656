//! An SSP made runnable: its FMUs extracted (or replaced with `--fmu`), checked against
//! their modelDescriptions, its parameter bindings turned into assignments.

use super::units::in_variable_unit;
use super::{Ssp, read_set_from_disk};
use crate::MasterError;
use crate::fmu::{AnyType, Fmu, Kind, Loading};
use crate::loops::Loops;
use crate::system::System;
use crate::system::{Assignment, Connection, ParamValue, SystemSpec};
use fmi_rs::model_description::fmi2::Causality;
use fmi_values::AnyValue;
use fmu_archive::{Archive, Limits};
use ssp_format::ssd::ConnectorType;
use ssp_format::ssv::ParameterSet;
use std::path::{Path, PathBuf};

/// Which parameter set a run applies at the system level.
#[derive(Clone, Debug, PartialEq)]
pub enum ParameterSetChoice {
    /// What the SSD binds on the system (none if it binds nothing).
    Bound,
    /// A `.ssv` of the archive, by its file name without `.ssv` or its `name`.
    Named(String),
    /// A `.ssv` file on the disk, names `<component>.<variable>`.
    File(PathBuf),
}

impl ParameterSetChoice {
    /// `--parameter-set` as written: a path ending in `.ssv` is a file, else a name.
    pub fn parse(text: &str) -> ParameterSetChoice {
        if text.ends_with(".ssv") {
            ParameterSetChoice::File(PathBuf::from(text))
        } else {
            ParameterSetChoice::Named(text.to_owned())
        }
    }
}

/// How to make an SSP runnable.
#[derive(Clone, Debug)]
pub struct SspOptions {
    pub parameter_set: ParameterSetChoice,
    /// `--fmu COMPONENT=FILE.fmu`: a component's FMU taken from the disk instead of the
    /// archive.
    pub fmus: Vec<(String, PathBuf)>,
    /// Connections to leave out, as (component, input) of their destination.
    pub leave_out: Vec<(String, String)>,
    /// What to do with an algebraic loop.
    pub loops: Loops,
    /// How its FMUs are loaded.
    pub loading: Loading,
}

impl Default for SspOptions {
    fn default() -> Self {
        SspOptions {
            parameter_set: ParameterSetChoice::Bound,
            fmus: Vec::new(),
            leave_out: Vec::new(),
            loops: Loops::default(),
            loading: Loading::default(),
        }
    }
}

/// A loaded SSP: the system ready to run and the assignments its bindings make.
pub struct LoadedSsp {
    pub system: System,
    /// Component bindings first, then the system's (a higher level overrides a lower).
    pub assignments: Vec<Assignment>,
    pub ssp: Ssp,
    /// What the user should know: each parameter a set names twice.
    pub warnings: Vec<String>,
}

/// `--fmu COMPONENT=FILE.fmu` as written.
pub fn parse_fmu_override(text: &str) -> Result<(String, PathBuf), MasterError> {
    let (name, file) = text.split_once('=').ok_or_else(|| {
        MasterError(format!(
            "--fmu '{text}': expected COMPONENT=FILE.fmu, e.g. mass=other_mass.fmu"
        ))
    })?;
    if name.trim().is_empty() || file.trim().is_empty() {
        return Err(MasterError(format!(
            "--fmu '{text}': expected COMPONENT=FILE.fmu"
        )));
    }
    Ok((name.trim().to_owned(), PathBuf::from(file.trim())))
}

/// Reads `path`, extracts its FMUs, loads them and checks the SSD against them.
pub fn load(path: &Path, options: &SspOptions) -> Result<LoadedSsp, MasterError> {
    let ssp = Ssp::read(path)?;
    for (name, file) in &options.fmus {
        if !ssp.components.iter().any(|c| &c.name == name) {
            let names: Vec<&str> = ssp.components.iter().map(|c| c.name.as_str()).collect();
            return Err(MasterError(format!(
                "--fmu {name}={}: {} has no component '{name}' (components: {})",
                file.display(),
                path.display(),
                names.join(", ")
            )));
        }
    }
    // The archive's FMUs are copied out only for loading: each FMU is unzipped again into
    // its own folder by `Fmu::load`, so this one can go once the system is loaded.
    let extracted = tempfile::TempDir::new()?;
    let mut archive =
        Archive::open(path, Limits::default()).map_err(|e| MasterError(e.to_string()))?;
    let mut components = Vec::new();
    for (i, c) in ssp.components.iter().enumerate() {
        let file = match options.fmus.iter().find(|(name, _)| name == &c.name) {
            Some((_, file)) => file.clone(),
            None => {
                let file = extracted.path().join(format!("{i}.fmu"));
                archive
                    .extract_entry(&c.source, &file)
                    .map_err(|e| MasterError(format!("component '{}' ({}): {e}", c.name, c.at)))?;
                file
            }
        };
        components.push((c.name.clone(), file));
    }
    let connections: Vec<Connection> = ssp
        .connections
        .iter()
        .filter(|c| {
            !options
                .leave_out
                .iter()
                .any(|(to, input)| c.is_to(to, input))
        })
        .cloned()
        .collect();
    // A component replaced with --fmu need not have the connectors the run leaves
    // unconnected (an environment without the interface models, run with held inputs).
    let unused = |component: &str, connector: &str| {
        options.fmus.iter().any(|(name, _)| name == component)
            && !connections.iter().any(|c| {
                (c.from.0 == component && c.from.1 == connector)
                    || (c.to.0 == component && c.to.1 == connector)
            })
    };
    let system = System::load_as(
        &SystemSpec {
            components,
            connections: connections.clone(),
        },
        options.loops,
        &options.loading,
    )
    .map_err(|e| MasterError(format!("{}: {e}", path.display())))?;
    check_connectors(&ssp, &system.fmus, &unused)
        .map_err(|e| MasterError(format!("{}: {e}", path.display())))?;
    let mut assignments = Vec::new();
    let mut warnings = Vec::new();
    let at_path = |e: MasterError| MasterError(format!("{}: {e}", path.display()));
    for ((c, sets), fmu) in ssp
        .components
        .iter()
        .zip(&ssp.component_bindings)
        .zip(&system.fmus)
    {
        for set in sets {
            warnings.extend(repeated(set));
            for p in &set.parameters {
                assignments.push(Assignment {
                    component: c.name.clone(),
                    variable: p.name.clone(),
                    value: param_value(
                        &in_variable_unit(fmu, &p.name, p, &set.units).map_err(at_path)?,
                    ),
                });
            }
        }
    }
    let system_sets: Vec<ParameterSet> = match &options.parameter_set {
        ParameterSetChoice::Bound => ssp.system_bindings.clone(),
        ParameterSetChoice::Named(name) => vec![ssp.parameter_set(name)?],
        ParameterSetChoice::File(file) => vec![read_set_from_disk(file)?],
    };
    for set in &system_sets {
        warnings.extend(repeated(set));
        for p in &set.parameters {
            let component = ssp
                .components
                .iter()
                .filter(|c| {
                    p.name.len() > c.name.len() + 1
                        && p.name.starts_with(c.name.as_str())
                        && p.name.as_bytes()[c.name.len()] == b'.'
                })
                .max_by_key(|c| c.name.len())
                .ok_or_else(|| {
                    MasterError(format!(
                        "{}: {}: parameter '{}' of set '{}' names no component of the system (expected <component>.<variable>)",
                        path.display(),
                        p.at,
                        p.name,
                        set.name
                    ))
                })?;
            let variable = &p.name[component.name.len() + 1..];
            let fmu = system
                .fmus
                .iter()
                .find(|f| f.name == component.name)
                .expect("one FMU per component");
            assignments.push(Assignment {
                component: component.name.clone(),
                variable: variable.to_owned(),
                value: param_value(
                    &in_variable_unit(fmu, variable, p, &set.units).map_err(at_path)?,
                ),
            });
        }
    }
    check_assignments(&system.fmus, &assignments)
        .map_err(|e| MasterError(format!("{}: {e}", path.display())))?;
    Ok(LoadedSsp {
        system,
        assignments,
        ssp,
        warnings,
    })
}

/// Every parameter a set names exists in its FMU, so a typo in a `.ssv` is refused when
/// the system is loaded, not silently ignored.
fn check_assignments(fmus: &[Fmu], assignments: &[Assignment]) -> Result<(), MasterError> {
    for a in assignments {
        let fmu = fmus
            .iter()
            .find(|f| f.name == a.component)
            .expect("resolved against the components");
        fmu.variable(&a.variable).map_err(|_| {
            MasterError(format!(
                "unknown parameter `{}.{}`: the FMU of component '{}' ({}) has no variable '{}'",
                a.component, a.variable, a.component, fmu.model_description.modelName, a.variable
            ))
        })?;
    }
    Ok(())
}

/// Each connector of the SSD is a variable of its FMU with the causality its kind says
/// and the type it declares.
fn check_connectors(
    ssp: &Ssp,
    fmus: &[Fmu],
    unused: &dyn Fn(&str, &str) -> bool,
) -> Result<(), MasterError> {
    for (c, fmu) in ssp.components.iter().zip(fmus) {
        for k in c.connectors.iter().filter(|k| !unused(&c.name, &k.name)) {
            let v = fmu.variable(&k.name).map_err(|_| {
                MasterError(format!(
                    "{}: connector '{}' of component '{}': its FMU ({}) has no variable of that name",
                    k.at, k.name, c.name, fmu.model_description.modelName
                ))
            })?;
            let causality = match k.kind.as_str() {
                "input" => Some(Causality::Input),
                "output" => Some(Causality::Output),
                "parameter" => Some(Causality::Parameter),
                "calculatedParameter" => Some(Causality::CalculatedParameter),
                _ => None,
            };
            if causality != Some(v.causality) {
                return Err(MasterError(format!(
                    "{}: connector '{}' of component '{}' is of kind {}, but the FMU's variable has causality {:?}",
                    k.at, k.name, c.name, k.kind, v.causality
                )));
            }
            let fits = matches!(
                (k.connector_type, v.kind),
                (None, _)
                    | (Some(ConnectorType::Real), AnyType::Scalar(Kind::Real))
                    | (
                        Some(ConnectorType::Integer | ConnectorType::Enumeration),
                        AnyType::Scalar(Kind::Integer)
                    )
                    | (Some(ConnectorType::Boolean), AnyType::Scalar(Kind::Boolean))
                    | (Some(ConnectorType::String), AnyType::String)
            );
            if !fits {
                return Err(MasterError(format!(
                    "{}: connector '{}' of component '{}' is declared {:?}, but the FMU's variable is {}",
                    k.at,
                    k.name,
                    c.name,
                    k.connector_type.expect("a type"),
                    v.kind.as_str()
                )));
            }
        }
    }
    Ok(())
}

/// One FMU run on its own (`cosim run model.fmu`): a system of one component named after
/// the file, with the FMU's DefaultExperiment for start, stop and step.
pub struct LoadedFmu {
    pub system: System,
    pub start_time: Option<f64>,
    pub stop_time: Option<f64>,
    pub step_size: Option<f64>,
    /// The DefaultExperiment's tolerance, for `fmi2SetupExperiment`.
    pub tolerance: Option<f64>,
}

pub fn load_fmu(path: &Path, loops: Loops, loading: &Loading) -> Result<LoadedFmu, MasterError> {
    let name = path
        .file_stem()
        .map_or("fmu".to_owned(), |s| s.to_string_lossy().into_owned());
    let system = System::load_as(
        &SystemSpec {
            components: vec![(name, path.to_path_buf())],
            connections: Vec::new(),
        },
        loops,
        loading,
    )?;
    let experiment = system.fmus[0].model_description.defaultExperiment.as_ref();
    let read = |what: &str, text: Option<&String>| {
        text.map(|t| {
            t.trim()
                .parse::<f64>()
                .ok()
                .filter(|x| x.is_finite())
                .ok_or_else(|| {
                    MasterError(format!(
                        "{}: DefaultExperiment {what}=\"{t}\" is not a finite number",
                        path.display()
                    ))
                })
        })
        .transpose()
    };
    let (start_time, stop_time, step_size, tolerance) = match experiment {
        Some(e) => (
            read("startTime", e.startTime.as_ref())?,
            read("stopTime", e.stopTime.as_ref())?,
            read("stepSize", e.stepSize.as_ref())?,
            read("tolerance", e.tolerance.as_ref())?,
        ),
        None => (None, None, None, None),
    };
    Ok(LoadedFmu {
        system,
        start_time,
        stop_time,
        step_size,
        tolerance,
    })
}

/// A warning for each parameter `set` names twice, with both places (the later value is
/// the one set, the assignments being made in order).
fn repeated(set: &ParameterSet) -> Vec<String> {
    set.repeated()
        .into_iter()
        .map(|(first, later)| {
            format!(
                "parameter '{}' of set '{}' is given twice, at {} and at {}: the later \
                 value ({}) is the one set",
                later.name,
                set.name,
                first.at,
                later.at,
                match &later.value {
                    AnyValue::Scalar(v) => format!("{v:?}"),
                    AnyValue::String(s) => format!("{s:?}"),
                }
            )
        })
        .collect()
}

/// A parameter set's value as an assignment's.
fn param_value(value: &AnyValue) -> ParamValue {
    match value {
        AnyValue::Scalar(v) => ParamValue::Typed(*v),
        AnyValue::String(text) => ParamValue::String(text.clone()),
    }
}
