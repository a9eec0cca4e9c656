//! The system structure description (`SystemStructure.ssd`): one system of FMU
//! components, their connectors, the connections between them, parameter bindings, units
//! and the default experiment.

mod connections;
mod read;
mod write;

use crate::oms::SimulationInformation;
use crate::schema::{Tag, ssc};
use crate::ssc::Unit;
use crate::ssm::ParameterMapping;
use crate::ssv::ParameterSet;
use crate::{Affine, Document, Origin, SspError, xml};
use std::fmt;

/// `ssd:SystemStructureDescription`.
#[derive(Clone, Debug, PartialEq)]
pub struct SystemStructure {
    pub name: String,
    pub system: System,
    /// `ssd:Units`: the units connectors name.
    pub units: Vec<Unit>,
    pub default_experiment: Option<DefaultExperiment>,
    pub at: Origin,
}

/// `ssd:System`: the one system (nested systems are not supported).
#[derive(Clone, Debug, PartialEq)]
pub struct System {
    pub name: String,
    /// Names `<component>.<variable>` (SSP 1.0: a system's parameter source names the
    /// parameters hierarchically), applied in order (a later one overrides).
    pub parameter_bindings: Vec<ParameterBinding>,
    pub components: Vec<Component>,
    pub connections: Vec<Connection>,
    /// OMSimulator's annotation of the system: its fixed communication step.
    pub simulation_information: Option<SimulationInformation>,
    pub at: Origin,
}

/// `ssd:Component` of type `application/x-fmu-sharedlibrary` (other components are not
/// supported).
#[derive(Clone, Debug, PartialEq)]
pub struct Component {
    pub name: String,
    /// The FMU's path inside the archive, relative to the SSD at its root.
    pub source: String,
    pub connectors: Vec<Connector>,
    /// Names relative to the component.
    pub parameter_bindings: Vec<ParameterBinding>,
    pub at: Origin,
}

/// `ssd:Connector`.
#[derive(Clone, Debug, PartialEq)]
pub struct Connector {
    pub name: String,
    pub kind: ConnectorKind,
    /// The type the SSD gives it, if any (SSP 1.0 lets the component's FMU say).
    pub connector_type: Option<ConnectorType>,
    /// The unit of a Real connector (`ssc:Real/@unit`).
    pub unit: Option<String>,
    pub at: Origin,
}

/// The `kind` of a connector.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ConnectorKind {
    Input,
    Output,
    Parameter,
    CalculatedParameter,
    Inout,
}

impl ConnectorKind {
    pub const ALL: [ConnectorKind; 5] = [
        ConnectorKind::Input,
        ConnectorKind::Output,
        ConnectorKind::Parameter,
        ConnectorKind::CalculatedParameter,
        ConnectorKind::Inout,
    ];

    /// The kind as SSP writes it.
    pub fn as_str(self) -> &'static str {
        match self {
            ConnectorKind::Input => "input",
            ConnectorKind::Output => "output",
            ConnectorKind::Parameter => "parameter",
            ConnectorKind::CalculatedParameter => "calculatedParameter",
            ConnectorKind::Inout => "inout",
        }
    }
}

impl fmt::Display for ConnectorKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

/// The type an SSD gives a connector.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ConnectorType {
    Real,
    Integer,
    Boolean,
    String,
    /// The enumeration it names (`ssc:Enumeration/@name`) is not kept: a master runs such
    /// a connector as an Integer. So the writer writes it without the name SSP 1.0 requires;
    /// a writer that needs Enumeration connectors has to model the name first.
    Enumeration,
    Binary,
}

impl ConnectorType {
    pub const ALL: [ConnectorType; 6] = [
        ConnectorType::Real,
        ConnectorType::Integer,
        ConnectorType::Boolean,
        ConnectorType::String,
        ConnectorType::Enumeration,
        ConnectorType::Binary,
    ];

    /// The element that gives a connector this type.
    pub(crate) fn tag(self) -> Tag {
        match self {
            ConnectorType::Real => ssc::REAL,
            ConnectorType::Integer => ssc::INTEGER,
            ConnectorType::Boolean => ssc::BOOLEAN,
            ConnectorType::String => ssc::STRING,
            ConnectorType::Enumeration => ssc::ENUMERATION,
            ConnectorType::Binary => ssc::BINARY,
        }
    }
}

/// `ssd:Connection` between two components' connectors, as written (the connections a
/// co-simulation runs, with their conversions, are [`SystemStructure::connections`]).
#[derive(Clone, Debug, PartialEq)]
pub struct Connection {
    /// (component, connector) of `startElement`, `startConnector`.
    pub start: (String, String),
    /// (component, connector) of `endElement`, `endConnector`.
    pub end: (String, String),
    /// `ssc:LinearTransformation`.
    pub transformation: Option<Affine>,
    /// `suppressUnitConversion`.
    pub suppress_unit_conversion: bool,
    pub at: Origin,
}

/// `ssd:ParameterBinding` of type `application/x-ssp-parameter-set`, its source relative
/// to the SSD.
#[derive(Clone, Debug, PartialEq)]
pub struct ParameterBinding {
    /// Where the values are: a `.ssv` of the archive (`source`) or inline
    /// (`ssd:ParameterValues`).
    pub values: Source<ParameterSet>,
    /// `ssd:ParameterMapping`: how the set's names map onto the parameters.
    pub mapping: Option<Source<ParameterMapping>>,
    /// Put before every name of the set.
    pub prefix: Option<String>,
    pub at: Origin,
}

/// A document a binding refers to: a file of the archive or the document inline.
#[derive(Clone, Debug, PartialEq)]
pub enum Source<T> {
    /// Its path inside the archive, and where the reference is written.
    File {
        path: String,
        at: Origin,
    },
    Inline(T),
}

impl ParameterBinding {
    /// The parameters the binding sets, from `set` (its values, read from their source)
    /// through `mapping` (its mapping, read from its source) and the prefix.
    pub fn apply(
        &self,
        set: ParameterSet,
        mapping: Option<&ParameterMapping>,
    ) -> Result<ParameterSet, SspError> {
        let mut set = match mapping {
            Some(mapping) => mapping.apply(set)?,
            None => set,
        };
        if let Some(prefix) = &self.prefix {
            for p in &mut set.parameters {
                p.name = format!("{prefix}{}", p.name);
            }
        }
        Ok(set)
    }
}

/// `ssd:DefaultExperiment`.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct DefaultExperiment {
    pub start_time: Option<f64>,
    pub stop_time: Option<f64>,
    /// OMSimulator's annotation of the experiment: its result file settings.
    pub simulation_information: Option<SimulationInformation>,
}

impl SystemStructure {
    /// The communication step of OMSimulator's fixed-step annotation of the system, if
    /// any (SSP 1.0 itself has no step).
    pub fn step_size(&self) -> Option<f64> {
        self.system
            .simulation_information
            .as_ref()
            .and_then(|info| info.fixed_step_master.as_ref())
            .and_then(|master| master.step_size)
    }
}

impl Document for SystemStructure {
    fn from_xml(file: &str, text: &str) -> Result<SystemStructure, SspError> {
        xml::read_root(file, text, read::read_ssd)
    }

    fn to_xml(&self) -> String {
        xml::document(&write::ssd_node(self))
    }
}

#[cfg(test)]
mod tests;
