//! Reading any SSP 1.0 system (`.ssp`: System Structure and Parameterization, Modelica
//! Association) into what the master runs. The archive is read through `fmu-archive`, each
//! document through `ssp_format`'s reader (which refuses, with the file, element and line,
//! what SSP allows and the master does not support: nested systems, signal dictionaries,
//! non-FMU components, connections to the system's own connectors, String, Enumeration
//! and Binary parameter values, mapping transformations other than linear); here the
//! files the SSD refers to are found in the archive and the parameter bindings applied.

pub mod load;
mod units;

use crate::MasterError;
use crate::system::Connection;
use fmu_archive::{Archive, Limits};
use ssp_format::names::SSD_FILE;
use ssp_format::ssd::{Component, ParameterBinding, Source, SystemStructure};
use ssp_format::ssm::ParameterMapping;
use ssp_format::ssv::ParameterSet;
use ssp_format::{Document, MAX_DOCUMENT_BYTES, SspError};
use std::path::{Path, PathBuf};

impl From<SspError> for MasterError {
    fn from(e: SspError) -> MasterError {
        MasterError(e.0)
    }
}

/// A system read from an `.ssp`.
#[derive(Clone, Debug)]
pub struct Ssp {
    pub path: PathBuf,
    /// The name of the SSD's system element.
    pub name: String,
    pub components: Vec<Component>,
    /// The parameter sets each component's bindings apply (the i-th those of
    /// `components[i]`), names relative to the component, mappings and prefixes applied.
    pub component_bindings: Vec<Vec<ParameterSet>>,
    pub connections: Vec<Connection>,
    /// The parameter sets the system's bindings apply, names `<component>.<variable>`.
    pub system_bindings: Vec<ParameterSet>,
    /// Every `.ssv` file of the archive, for `--parameter-set NAME`.
    pub parameter_set_files: Vec<String>,
    pub start_time: Option<f64>,
    pub stop_time: Option<f64>,
    /// The communication step of OMSimulator's fixed-step annotation, if any (SSP 1.0
    /// itself has no step).
    pub step_size: Option<f64>,
}

impl Ssp {
    /// Reads the system of the `.ssp` at `path`.
    pub fn read(path: &Path) -> Result<Ssp, MasterError> {
        let in_file = |e: SspError| MasterError(format!("{}: {e}", path.display()));
        let mut archive = open(path)?;
        let text = archive
            .read_text(SSD_FILE, MAX_DOCUMENT_BYTES)
            .map_err(|e| MasterError(e.to_string()))?
            .ok_or_else(|| {
                MasterError(format!(
                    "{}: no {SSD_FILE} in the archive (not an SSP?)",
                    path.display()
                ))
            })?;
        let structure = SystemStructure::from_xml(SSD_FILE, &text).map_err(in_file)?;
        runnable(path, &mut archive, structure).map_err(in_file)
    }

    /// The parameter set named `name`: a `.ssv` of the archive whose file name (without
    /// `.ssv`) or `ParameterSet/@name` is `name`.
    pub fn parameter_set(&self, name: &str) -> Result<ParameterSet, MasterError> {
        let mut archive = open(&self.path)?;
        let by_file = self
            .parameter_set_files
            .iter()
            .find(|f| Path::new(f).file_stem().and_then(|s| s.to_str()) == Some(name));
        let candidates: Vec<&String> = match by_file {
            Some(f) => vec![f],
            None => self.parameter_set_files.iter().collect(),
        };
        for file in candidates {
            let set = read_document::<ParameterSet>(&mut archive, file)
                .map_err(|e| MasterError(format!("{}: {e}", self.path.display())))?;
            if by_file.is_some() || set.name == name {
                return Ok(set);
            }
        }
        let names: Vec<&str> = self
            .parameter_set_files
            .iter()
            .filter_map(|f| Path::new(f).file_stem().and_then(|s| s.to_str()))
            .collect();
        Err(MasterError(format!(
            "{}: no parameter set '{name}' (the archive has: {})",
            self.path.display(),
            if names.is_empty() {
                "none".to_owned()
            } else {
                names.join(", ")
            }
        )))
    }
}

fn open(path: &Path) -> Result<Archive, MasterError> {
    Archive::open(path, Limits::default()).map_err(|e| MasterError(e.to_string()))
}

/// Reads the document `file` of the archive, refusing it if absent.
fn read_document<D: Document>(archive: &mut Archive, file: &str) -> Result<D, SspError> {
    let text = archive
        .read_text(file, MAX_DOCUMENT_BYTES)
        .map_err(|e| SspError(e.to_string()))?
        .ok_or_else(|| SspError(format!("'{file}' is not in the archive")))?;
    D::from_xml(file, &text)
}

/// Reads a `.ssv` file from the disk (`--parameter-set FILE.ssv`).
pub fn read_set_from_disk(path: &Path) -> Result<ParameterSet, MasterError> {
    let text = std::fs::read(path)
        .map_err(|e| MasterError(format!("{}: {e}", path.display())))
        .and_then(|bytes| {
            if bytes.len() as u64 > MAX_DOCUMENT_BYTES {
                return Err(MasterError(format!(
                    "{}: {} bytes, more than the {MAX_DOCUMENT_BYTES} a parameter set may have",
                    path.display(),
                    bytes.len(),
                )));
            }
            String::from_utf8(bytes)
                .map_err(|_| MasterError(format!("{}: not UTF-8 text", path.display())))
        })?;
    Ok(ParameterSet::from_xml(&path.display().to_string(), &text)?)
}

/// The system of `structure` with what it refers to found in `archive`: every
/// component's FMU there, the connections resolved, the bindings' sets read and applied.
fn runnable(
    path: &Path,
    archive: &mut Archive,
    structure: SystemStructure,
) -> Result<Ssp, SspError> {
    for c in &structure.system.components {
        if !archive.contains(&c.source) {
            return Err(c.at.error(format!(
                "component '{}': its source '{}' is not in the archive",
                c.name, c.source
            )));
        }
    }
    let connections = structure.connections()?;
    let component_bindings = structure
        .system
        .components
        .iter()
        .map(|c| bound_sets(archive, &c.parameter_bindings))
        .collect::<Result<Vec<_>, _>>()?;
    let system_bindings = bound_sets(archive, &structure.system.parameter_bindings)?;
    let parameter_set_files = archive
        .names()
        .filter(|n| n.ends_with(".ssv"))
        .map(str::to_owned)
        .collect();
    let step_size = structure.step_size();
    let experiment = structure.default_experiment.unwrap_or_default();
    Ok(Ssp {
        path: path.to_path_buf(),
        name: structure.system.name,
        components: structure.system.components,
        component_bindings,
        connections,
        system_bindings,
        parameter_set_files,
        start_time: experiment.start_time,
        stop_time: experiment.stop_time,
        step_size,
    })
}

/// The parameter sets `bindings` apply, each read from its source with its mapping and
/// prefix applied, in document order (a later one overrides an earlier one).
fn bound_sets(
    archive: &mut Archive,
    bindings: &[ParameterBinding],
) -> Result<Vec<ParameterSet>, SspError> {
    let mut sets = Vec::new();
    for binding in bindings {
        let set = match &binding.values {
            Source::File { path, at } => {
                if !archive.contains(path) {
                    return Err(
                        at.error(format!("the parameter set '{path}' is not in the archive"))
                    );
                }
                read_document::<ParameterSet>(archive, path)?
            }
            Source::Inline(set) => set.clone(),
        };
        let mapping = match &binding.mapping {
            None => None,
            Some(Source::Inline(mapping)) => Some(mapping.clone()),
            Some(Source::File { path, at }) => {
                if !archive.contains(path) {
                    return Err(at.error(format!(
                        "the parameter mapping '{path}' is not in the archive"
                    )));
                }
                Some(read_document::<ParameterMapping>(archive, path)?)
            }
        };
        sets.push(binding.apply(set, mapping.as_ref())?);
    }
    Ok(sets)
}
