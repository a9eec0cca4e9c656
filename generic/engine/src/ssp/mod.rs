//! Reading any SSP 1.0 system (`.ssp`: System Structure and Parameterization, Modelica
//! Association) into what the master runs: FMU components, their connectors, the
//! connections with their unit conversions and linear transformations, the parameter
//! bindings of the system and of each component (inline or `.ssv`, with `.ssm`
//! mappings), the DefaultExperiment and the fixed-step annotation.
//!
//! What SSP allows and the master does not support (nested systems, signal dictionaries,
//! non-FMU components, connections to the system's own connectors, String, Enumeration
//! and Binary parameter values, mapping transformations other than linear) is refused
//! with the file, element and line.

pub mod load;
pub mod parameters;
pub mod units;
pub mod xml;

use crate::MasterError;
use crate::system::Connection;
use fmu_archive::{Archive, Limits};
use parameters::{RawSet, apply_mapping, read_mapping, read_set};
use std::path::{Path, PathBuf};
use units::{Affine, Unit};
use xml::{Element, XmlFile, check_root};

use ssp_format::names::{
    FMU_MIME_TYPE, OMS_ANNOTATION_TYPE, PARAMETER_MAPPING_MIME_TYPE, PARAMETER_SET_MIME_TYPE,
};
pub use ssp_format::names::{SSC_NAMESPACE, SSD_FILE, SSD_NAMESPACE};

/// A system read from an `.ssp`.
#[derive(Clone, Debug)]
pub struct Ssp {
    pub path: PathBuf,
    /// The name of the SSD's system element.
    pub name: String,
    pub components: Vec<Component>,
    pub connections: Vec<Connection>,
    /// The parameter set the system's bindings apply, names `<component>.<variable>`.
    pub system_bindings: Vec<RawSet>,
    /// Every `.ssv` file of the archive, for `--parameter-set NAME`.
    pub parameter_set_files: Vec<String>,
    pub start_time: Option<f64>,
    pub stop_time: Option<f64>,
    /// The communication step of OMSimulator's fixed-step annotation, if any (SSP 1.0
    /// itself has no step).
    pub step_size: Option<f64>,
}

/// One FMU of the system.
#[derive(Clone, Debug)]
pub struct Component {
    pub name: String,
    /// Path of the FMU inside the archive.
    pub source: String,
    pub connectors: Vec<Connector>,
    /// The component's own parameter bindings, names relative to the component.
    pub bindings: Vec<RawSet>,
    /// `file line N`.
    pub at: String,
}

/// The type an SSD gives a connector.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ConnectorType {
    Real,
    Integer,
    Boolean,
    String,
    Enumeration,
    Binary,
}

#[derive(Clone, Debug)]
pub struct Connector {
    pub name: String,
    /// `input`, `output`, `parameter`, `calculatedParameter` or `inout`.
    pub kind: String,
    pub connector_type: Option<ConnectorType>,
    pub unit: Option<String>,
    pub at: String,
}

impl Ssp {
    /// Reads the system of the `.ssp` at `path`.
    pub fn read(path: &Path) -> Result<Ssp, MasterError> {
        let in_file = |e: MasterError| MasterError(format!("{}: {e}", path.display()));
        let mut archive =
            Archive::open(path, Limits::default()).map_err(|e| MasterError(e.to_string()))?;
        let text = archive
            .read_text(SSD_FILE, xml::MAX_XML_BYTES)
            .map_err(|e| MasterError(e.to_string()))?
            .ok_or_else(|| {
                MasterError(format!(
                    "{}: no {SSD_FILE} in the archive (not an SSP?)",
                    path.display()
                ))
            })?;
        let file = XmlFile::new(SSD_FILE, text);
        let document = file.parse().map_err(in_file)?;
        let root = Element::root(&document, &file.file);
        read_ssd(path, &mut archive, &root).map_err(in_file)
    }

    /// The parameter set named `name`: a `.ssv` of the archive whose file name (without
    /// `.ssv`) or `ParameterSet/@name` is `name`.
    pub fn parameter_set(&self, name: &str) -> Result<RawSet, MasterError> {
        let mut archive =
            Archive::open(&self.path, Limits::default()).map_err(|e| MasterError(e.to_string()))?;
        let by_file = self
            .parameter_set_files
            .iter()
            .find(|f| Path::new(f).file_stem().and_then(|s| s.to_str()) == Some(name));
        let candidates: Vec<&String> = match by_file {
            Some(f) => vec![f],
            None => self.parameter_set_files.iter().collect(),
        };
        for file in candidates {
            let set = read_set_file(&mut archive, file)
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

/// Reads a `.ssv` entry of the archive.
fn read_set_file(archive: &mut Archive, file: &str) -> Result<RawSet, MasterError> {
    let text = archive
        .read_text(file, xml::MAX_XML_BYTES)
        .map_err(|e| MasterError(e.to_string()))?
        .ok_or_else(|| MasterError(format!("'{file}' is not in the archive")))?;
    let xml = XmlFile::new(file, text);
    let document = xml.parse()?;
    read_set(&Element::root(&document, &xml.file))
}

/// Reads a `.ssv` file from the disk (`--parameter-set FILE.ssv`).
pub fn read_set_from_disk(path: &Path) -> Result<RawSet, MasterError> {
    let text = std::fs::read(path)
        .map_err(|e| MasterError(format!("{}: {e}", path.display())))
        .and_then(|bytes| {
            if bytes.len() as u64 > xml::MAX_XML_BYTES {
                return Err(MasterError(format!(
                    "{}: {} bytes, more than the {} a parameter set may have",
                    path.display(),
                    bytes.len(),
                    xml::MAX_XML_BYTES
                )));
            }
            String::from_utf8(bytes)
                .map_err(|_| MasterError(format!("{}: not UTF-8 text", path.display())))
        })?;
    let xml = XmlFile::new(&path.display().to_string(), text);
    let document = xml.parse()?;
    read_set(&Element::root(&document, &xml.file))
}

/// An archive path from a URI relative to the SSD at the archive's root.
fn archive_path(element: &Element, uri: &str) -> Result<String, MasterError> {
    if uri.contains("://") || uri.starts_with('/') {
        return Err(element.error(format!(
            "source=\"{uri}\": only paths inside the archive are supported"
        )));
    }
    Ok(uri.trim_start_matches("./").to_owned())
}

fn read_ssd(path: &Path, archive: &mut Archive, root: &Element) -> Result<Ssp, MasterError> {
    check_root(root, SSD_NAMESPACE, "SystemStructureDescription")?;
    let mut system = None;
    let mut units = Vec::new();
    let (mut start_time, mut stop_time) = (None, None);
    for child in root.children_among(&[
        (SSD_NAMESPACE, "System"),
        (SSD_NAMESPACE, "Enumerations"),
        (SSD_NAMESPACE, "Units"),
        (SSC_NAMESPACE, "Enumerations"),
        (SSC_NAMESPACE, "Units"),
        (SSD_NAMESPACE, "DefaultExperiment"),
        (SSD_NAMESPACE, "Annotations"),
        (SSC_NAMESPACE, "Annotations"),
    ])? {
        match child.name() {
            "System" => system = Some(child),
            "Units" => {
                for unit in child.children_among(&[(SSC_NAMESPACE, "Unit")])? {
                    units.push(Unit::read(&unit)?);
                }
            }
            "DefaultExperiment" => {
                start_time = child.real("startTime")?;
                stop_time = child.real("stopTime")?;
            }
            _ => {}
        }
    }
    let system = system.ok_or_else(|| root.error("has no <System>"))?;
    let name = system.required("name")?.to_owned();
    let mut components = Vec::new();
    let mut connection_elements = Vec::new();
    let mut system_bindings = Vec::new();
    let mut step_size = None;
    for child in system.children_among(&[
        (SSD_NAMESPACE, "Connectors"),
        (SSD_NAMESPACE, "ElementGeometry"),
        (SSD_NAMESPACE, "ParameterBindings"),
        (SSD_NAMESPACE, "Elements"),
        (SSD_NAMESPACE, "Connections"),
        (SSD_NAMESPACE, "SignalDictionaries"),
        (SSD_NAMESPACE, "SystemGeometry"),
        (SSD_NAMESPACE, "GraphicalElements"),
        (SSD_NAMESPACE, "Annotations"),
    ])? {
        match child.name() {
            "SignalDictionaries" if child.children().next().is_some() => {
                return Err(child.error("signal dictionaries are not supported"));
            }
            "ParameterBindings" => system_bindings = read_bindings(archive, &child)?,
            "Elements" => {
                for element in child.children() {
                    if element.is(SSD_NAMESPACE, "Component") {
                        let component = read_component(archive, &element)?;
                        if components
                            .iter()
                            .any(|c: &Component| c.name == component.name)
                        {
                            return Err(element.error(format!(
                                "component '{}' is declared twice",
                                component.name
                            )));
                        }
                        components.push(component);
                    } else if element.is(SSD_NAMESPACE, "System") {
                        return Err(element.error(format!(
                            "nested system '{}' is not supported (flatten it into one system of FMUs)",
                            element.attribute("name").unwrap_or("")
                        )));
                    } else if element.is(SSD_NAMESPACE, "SignalDictionaryReference") {
                        return Err(element.error("signal dictionaries are not supported"));
                    } else {
                        return Err(element.unsupported());
                    }
                }
            }
            "Connections" => {
                connection_elements = child.children_among(&[(SSD_NAMESPACE, "Connection")])?
            }
            "Annotations" => {
                for annotation in child.children() {
                    if annotation.attribute("type") == Some(OMS_ANNOTATION_TYPE) {
                        step_size = step_size.or(oms_fixed_step(&annotation)?);
                    }
                }
            }
            _ => {}
        }
    }
    let connections = connection_elements
        .iter()
        .map(|c| read_connection(c, &components, &units))
        .collect::<Result<Vec<_>, _>>()?;
    let parameter_set_files = archive
        .names()
        .filter(|n| n.ends_with(".ssv"))
        .map(str::to_owned)
        .collect();
    Ok(Ssp {
        path: path.to_path_buf(),
        name,
        components,
        connections,
        system_bindings,
        parameter_set_files,
        start_time,
        stop_time,
        step_size,
    })
}

/// `oms:FixedStepMaster/@stepSize` inside an OpenModelica annotation.
fn oms_fixed_step(annotation: &Element) -> Result<Option<f64>, MasterError> {
    for node in annotation.node.descendants() {
        if node.is_element() && node.tag_name().name() == "FixedStepMaster" {
            let element = Element {
                node,
                file: annotation.file,
            };
            return element.real("stepSize");
        }
    }
    Ok(None)
}

fn read_component(archive: &mut Archive, element: &Element) -> Result<Component, MasterError> {
    let name = element.required("name")?.to_owned();
    let what = |m: String| element.error(format!("component '{name}': {m}"));
    let mime = element.attribute("type").unwrap_or(FMU_MIME_TYPE);
    if mime != FMU_MIME_TYPE {
        return Err(what(format!(
            "type '{mime}' is not supported (only FMUs, {FMU_MIME_TYPE})"
        )));
    }
    if element.attribute("implementation") == Some("ModelExchange") {
        return Err(what(
            "implementation 'ModelExchange' is not supported (the master runs Co-Simulation FMUs)"
                .to_owned(),
        ));
    }
    let source = archive_path(element, element.required("source")?)?;
    if !archive.contains(&source) {
        return Err(what(format!("its source '{source}' is not in the archive")));
    }
    let mut connectors = Vec::new();
    let mut bindings = Vec::new();
    for child in element.children_among(&[
        (SSD_NAMESPACE, "Connectors"),
        (SSD_NAMESPACE, "ElementGeometry"),
        (SSD_NAMESPACE, "ParameterBindings"),
        (SSD_NAMESPACE, "Annotations"),
    ])? {
        match child.name() {
            "Connectors" => {
                for c in child.children_among(&[(SSD_NAMESPACE, "Connector")])? {
                    let connector = read_connector(&c)?;
                    if connectors
                        .iter()
                        .any(|k: &Connector| k.name == connector.name)
                    {
                        return Err(
                            c.error(format!("connector '{}' is declared twice", connector.name))
                        );
                    }
                    connectors.push(connector);
                }
            }
            "ParameterBindings" => bindings = read_bindings(archive, &child)?,
            _ => {}
        }
    }
    Ok(Component {
        name,
        source,
        connectors,
        bindings,
        at: format!("{} line {}", element.file, element.line()),
    })
}

fn read_connector(element: &Element) -> Result<Connector, MasterError> {
    let name = element.required("name")?.to_owned();
    let kind = element.required("kind")?.to_owned();
    if ![
        "input",
        "output",
        "parameter",
        "calculatedParameter",
        "inout",
    ]
    .contains(&kind.as_str())
    {
        return Err(element.error(format!(
            "connector '{name}': kind '{kind}' is not SSP 1.0's"
        )));
    }
    let mut connector_type = None;
    let mut unit = None;
    for child in element.children() {
        let t = match child.name() {
            "Real" => {
                unit = child.attribute("unit").map(str::to_owned);
                ConnectorType::Real
            }
            "Integer" => ConnectorType::Integer,
            "Boolean" => ConnectorType::Boolean,
            "String" => ConnectorType::String,
            "Enumeration" => ConnectorType::Enumeration,
            "Binary" => ConnectorType::Binary,
            "ConnectorGeometry" | "Annotations" => continue,
            _ => return Err(child.unsupported()),
        };
        connector_type = Some(t);
    }
    Ok(Connector {
        name,
        kind,
        connector_type,
        unit,
        at: format!("{} line {}", element.file, element.line()),
    })
}

fn read_connection(
    element: &Element,
    components: &[Component],
    units: &[Unit],
) -> Result<Connection, MasterError> {
    let end = |element_attr: &str, connector_attr: &str| {
        let connector = element.required(connector_attr)?.to_owned();
        let Some(component) = element.attribute(element_attr) else {
            return Err(element.error(format!(
                "connects the system's own connector '{connector}', which is not supported (connect components directly)"
            )));
        };
        let c = components
            .iter()
            .find(|c| c.name == component)
            .ok_or_else(|| {
                element.error(format!(
                    "{element_attr}=\"{component}\": no component of that name"
                ))
            })?;
        let k = c
            .connectors
            .iter()
            .find(|k| k.name == connector)
            .ok_or_else(|| {
                element.error(format!(
                    "{connector_attr}=\"{connector}\": component '{component}' declares no connector of that name"
                ))
            })?;
        Ok::<_, MasterError>(((component.to_owned(), connector), k))
    };
    let (from, start) = end("startElement", "startConnector")?;
    let (to, finish) = end("endElement", "endConnector")?;
    let described = format!("{}.{} -> {}.{}", from.0, from.1, to.0, to.1);
    if let (Some(a), Some(b)) = (start.connector_type, finish.connector_type)
        && a != b
    {
        return Err(element.error(format!("{described}: type mismatch ({a:?} to {b:?})")));
    }
    let mut transformation = None;
    for child in element.children() {
        match child.name() {
            "LinearTransformation" => transformation = Some(units::read_linear(&child)?),
            "ConnectionGeometry" | "Annotations" => {}
            "BooleanMappingTransformation"
            | "IntegerMappingTransformation"
            | "EnumerationMappingTransformation" => {
                return Err(child.error(format!(
                    "{described}: only linear transformations are supported on a connection"
                )));
            }
            _ => return Err(child.unsupported()),
        }
    }
    let suppress = element.boolean("suppressUnitConversion")?.unwrap_or(false);
    let unit = |name: &str, at: &str| {
        units.iter().find(|u| u.name == name).ok_or_else(|| {
            element.error(format!(
                "{described}: unit '{name}' (of the connector at {at}) is not declared in the SSD's Units"
            ))
        })
    };
    let unit_conversion = match (&start.unit, &finish.unit) {
        (Some(a), Some(b)) if a != b && !suppress => Some(
            unit(a, &start.at)?
                .conversion_to(unit(b, &finish.at)?)
                .map_err(|e| element.error(format!("{described}: {e}")))?,
        ),
        _ => None,
    };
    let conversion = match (transformation, unit_conversion) {
        (Some(_), Some(_)) => {
            return Err(element.error(format!(
                "{described}: a linear transformation between connectors of different units \
                 ('{}' and '{}'): SSP 1.0 does not say clearly whether the unit conversion \
                 applies too; set suppressUnitConversion=\"true\" (the transformation alone) \
                 or remove the transformation (the unit conversion alone)",
                start.unit.as_deref().unwrap_or(""),
                finish.unit.as_deref().unwrap_or("")
            )));
        }
        (Some(t), None) | (None, Some(t)) => t,
        (None, None) => Affine::IDENTITY,
    };
    if !conversion.is_identity() && start.connector_type != Some(ConnectorType::Real) {
        return Err(element.error(format!(
            "{described}: a conversion applies only to Real connectors"
        )));
    }
    Ok(Connection {
        from: (from.0.into(), from.1.into()),
        to: (to.0.into(), to.1.into()),
        conversion,
        origin: Some(format!("{} line {}", element.file, element.line())),
    })
}

/// The parameter sets of a `ParameterBindings` element, each with its mapping and prefix
/// applied, in document order (a later one overrides an earlier one).
fn read_bindings(archive: &mut Archive, bindings: &Element) -> Result<Vec<RawSet>, MasterError> {
    let mut sets = Vec::new();
    for binding in bindings.children_among(&[(SSD_NAMESPACE, "ParameterBinding")])? {
        let mime = binding.attribute("type").unwrap_or(PARAMETER_SET_MIME_TYPE);
        if mime != PARAMETER_SET_MIME_TYPE {
            return Err(binding.error(format!(
                "type '{mime}' is not supported (only {PARAMETER_SET_MIME_TYPE})"
            )));
        }
        if let Some(base) = binding.attribute("sourceBase")
            && base != "SSD"
        {
            return Err(binding.error(format!(
                "sourceBase=\"{base}\" is not supported (only sources relative to the SSD)"
            )));
        }
        let mut inline = None;
        let mut mapping = Vec::new();
        for child in binding.children_among(&[
            (SSD_NAMESPACE, "ParameterValues"),
            (SSD_NAMESPACE, "ParameterMapping"),
            (SSD_NAMESPACE, "Annotations"),
        ])? {
            match child.name() {
                "ParameterValues" => {
                    let set = child
                        .children()
                        .next()
                        .ok_or_else(|| child.error("holds no ssv:ParameterSet"))?;
                    inline = Some(read_set(&set)?);
                }
                "ParameterMapping" => mapping = read_mapping_element(archive, &child)?,
                _ => {}
            }
        }
        let set = match (binding.attribute("source"), inline) {
            (Some(source), None) => {
                let file = archive_path(&binding, source)?;
                if !archive.contains(&file) {
                    return Err(binding.error(format!(
                        "the parameter set '{source}' is not in the archive"
                    )));
                }
                read_set_file(archive, &file)?
            }
            (None, Some(set)) => set,
            (Some(_), Some(_)) => {
                return Err(binding.error("has both a source and inline values"));
            }
            (None, None) => return Err(binding.error("has neither a source nor inline values")),
        };
        let mut set = apply_mapping(set, &mapping)?;
        if let Some(prefix) = binding.attribute("prefix") {
            for p in &mut set.parameters {
                p.name = format!("{prefix}{}", p.name);
            }
        }
        sets.push(set);
    }
    Ok(sets)
}

fn read_mapping_element(
    archive: &mut Archive,
    element: &Element,
) -> Result<Vec<parameters::MappingEntry>, MasterError> {
    let mime = element
        .attribute("type")
        .unwrap_or(PARAMETER_MAPPING_MIME_TYPE);
    if mime != PARAMETER_MAPPING_MIME_TYPE {
        return Err(element.error(format!(
            "type '{mime}' is not supported (only {PARAMETER_MAPPING_MIME_TYPE})"
        )));
    }
    match element.attribute("source") {
        Some(source) => {
            let file = archive_path(element, source)?;
            let text = archive
                .read_text(&file, xml::MAX_XML_BYTES)
                .map_err(|e| MasterError(e.to_string()))?
                .ok_or_else(|| {
                    element.error(format!(
                        "the parameter mapping '{source}' is not in the archive"
                    ))
                })?;
            let xml = XmlFile::new(&file, text);
            let document = xml.parse()?;
            read_mapping(&Element::root(&document, &xml.file))
        }
        None => {
            let inline = element
                .children()
                .next()
                .ok_or_else(|| element.error("has neither a source nor an inline mapping"))?;
            read_mapping(&inline)
        }
    }
}
