//! The elements and attributes of SSP 1.0 that the model maps, each named once: the writer
//! writes these names and the reader looks for them.

use crate::names::{
    OMS_NAMESPACE, SSB_NAMESPACE, SSC_NAMESPACE, SSD_NAMESPACE, SSM_NAMESPACE, SSV_NAMESPACE,
};

/// An XML namespace with the prefix the writer declares for it (SSP 1.0's own examples use
/// these prefixes; a reader goes by the namespace, whatever its prefix).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Namespace {
    pub prefix: &'static str,
    pub uri: &'static str,
}

const fn namespace(prefix: &'static str, uri: &'static str) -> Namespace {
    Namespace { prefix, uri }
}

pub const SSD: Namespace = namespace("ssd", SSD_NAMESPACE);
pub const SSC: Namespace = namespace("ssc", SSC_NAMESPACE);
pub const SSV: Namespace = namespace("ssv", SSV_NAMESPACE);
pub const SSM: Namespace = namespace("ssm", SSM_NAMESPACE);
pub const SSB: Namespace = namespace("ssb", SSB_NAMESPACE);
pub const OMS: Namespace = namespace("oms", OMS_NAMESPACE);

/// An element: its namespace and its local name.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Tag {
    pub namespace: Namespace,
    pub name: &'static str,
}

const fn tag(namespace: Namespace, name: &'static str) -> Tag {
    Tag { namespace, name }
}

/// The elements of the system structure description (`.ssd`).
pub mod ssd {
    use super::{SSD, Tag, tag};
    pub const SYSTEM_STRUCTURE_DESCRIPTION: Tag = tag(SSD, "SystemStructureDescription");
    pub const SYSTEM: Tag = tag(SSD, "System");
    pub const CONNECTORS: Tag = tag(SSD, "Connectors");
    pub const CONNECTOR: Tag = tag(SSD, "Connector");
    pub const ELEMENTS: Tag = tag(SSD, "Elements");
    pub const COMPONENT: Tag = tag(SSD, "Component");
    pub const SIGNAL_DICTIONARY_REFERENCE: Tag = tag(SSD, "SignalDictionaryReference");
    pub const CONNECTIONS: Tag = tag(SSD, "Connections");
    pub const CONNECTION: Tag = tag(SSD, "Connection");
    pub const PARAMETER_BINDINGS: Tag = tag(SSD, "ParameterBindings");
    pub const PARAMETER_BINDING: Tag = tag(SSD, "ParameterBinding");
    pub const PARAMETER_VALUES: Tag = tag(SSD, "ParameterValues");
    pub const PARAMETER_MAPPING: Tag = tag(SSD, "ParameterMapping");
    pub const SIGNAL_DICTIONARIES: Tag = tag(SSD, "SignalDictionaries");
    pub const UNITS: Tag = tag(SSD, "Units");
    pub const ENUMERATIONS: Tag = tag(SSD, "Enumerations");
    pub const DEFAULT_EXPERIMENT: Tag = tag(SSD, "DefaultExperiment");
    pub const ANNOTATIONS: Tag = tag(SSD, "Annotations");
    pub const ELEMENT_GEOMETRY: Tag = tag(SSD, "ElementGeometry");
    pub const SYSTEM_GEOMETRY: Tag = tag(SSD, "SystemGeometry");
    pub const GRAPHICAL_ELEMENTS: Tag = tag(SSD, "GraphicalElements");
    pub const CONNECTOR_GEOMETRY: Tag = tag(SSD, "ConnectorGeometry");
    pub const CONNECTION_GEOMETRY: Tag = tag(SSD, "ConnectionGeometry");
}

/// The elements common to all SSP files (`ssc:`).
pub mod ssc {
    use super::{SSC, Tag, tag};
    pub const REAL: Tag = tag(SSC, "Real");
    pub const INTEGER: Tag = tag(SSC, "Integer");
    pub const BOOLEAN: Tag = tag(SSC, "Boolean");
    pub const STRING: Tag = tag(SSC, "String");
    pub const ENUMERATION: Tag = tag(SSC, "Enumeration");
    pub const BINARY: Tag = tag(SSC, "Binary");
    pub const UNITS: Tag = tag(SSC, "Units");
    pub const UNIT: Tag = tag(SSC, "Unit");
    pub const BASE_UNIT: Tag = tag(SSC, "BaseUnit");
    pub const ENUMERATIONS: Tag = tag(SSC, "Enumerations");
    pub const ANNOTATIONS: Tag = tag(SSC, "Annotations");
    pub const ANNOTATION: Tag = tag(SSC, "Annotation");
    pub const LINEAR_TRANSFORMATION: Tag = tag(SSC, "LinearTransformation");
    pub const BOOLEAN_MAPPING_TRANSFORMATION: Tag = tag(SSC, "BooleanMappingTransformation");
    pub const INTEGER_MAPPING_TRANSFORMATION: Tag = tag(SSC, "IntegerMappingTransformation");
    pub const ENUMERATION_MAPPING_TRANSFORMATION: Tag =
        tag(SSC, "EnumerationMappingTransformation");
}

/// The elements of a parameter set (`.ssv`).
pub mod ssv {
    use super::{SSV, Tag, tag};
    pub const PARAMETER_SET: Tag = tag(SSV, "ParameterSet");
    pub const PARAMETERS: Tag = tag(SSV, "Parameters");
    pub const PARAMETER: Tag = tag(SSV, "Parameter");
    pub const REAL: Tag = tag(SSV, "Real");
    pub const INTEGER: Tag = tag(SSV, "Integer");
    pub const BOOLEAN: Tag = tag(SSV, "Boolean");
    pub const STRING: Tag = tag(SSV, "String");
    pub const UNITS: Tag = tag(SSV, "Units");
    pub const ENUMERATIONS: Tag = tag(SSV, "Enumerations");
    pub const ANNOTATIONS: Tag = tag(SSV, "Annotations");
}

/// The elements of a parameter mapping (`.ssm`).
pub mod ssm {
    use super::{SSM, Tag, tag};
    pub const PARAMETER_MAPPING: Tag = tag(SSM, "ParameterMapping");
    pub const MAPPING_ENTRY: Tag = tag(SSM, "MappingEntry");
    pub const ANNOTATIONS: Tag = tag(SSM, "Annotations");
}

/// The elements of OMSimulator's annotation (`ssc:Annotation type="org.openmodelica"`).
pub mod oms {
    use super::{OMS, Tag, tag};
    pub const ANNOTATIONS: Tag = tag(OMS, "Annotations");
    pub const SIMULATION_INFORMATION: Tag = tag(OMS, "SimulationInformation");
    pub const FIXED_STEP_MASTER: Tag = tag(OMS, "FixedStepMaster");
}

/// The attributes.
pub mod attr {
    pub const VERSION: &str = "version";
    pub const NAME: &str = "name";
    pub const DESCRIPTION: &str = "description";
    pub const KIND: &str = "kind";
    pub const TYPE: &str = "type";
    pub const SOURCE: &str = "source";
    pub const SOURCE_BASE: &str = "sourceBase";
    pub const PREFIX: &str = "prefix";
    pub const IMPLEMENTATION: &str = "implementation";
    pub const UNIT: &str = "unit";
    pub const VALUE: &str = "value";
    pub const START_ELEMENT: &str = "startElement";
    pub const START_CONNECTOR: &str = "startConnector";
    pub const END_ELEMENT: &str = "endElement";
    pub const END_CONNECTOR: &str = "endConnector";
    pub const SUPPRESS_UNIT_CONVERSION: &str = "suppressUnitConversion";
    pub const FACTOR: &str = "factor";
    pub const OFFSET: &str = "offset";
    pub const TARGET: &str = "target";
    pub const START_TIME: &str = "startTime";
    pub const STOP_TIME: &str = "stopTime";
    pub const RESULT_FILE: &str = "resultFile";
    pub const LOGGING_INTERVAL: &str = "loggingInterval";
    pub const STEP_SIZE: &str = "stepSize";
    /// The exponents of `ssc:BaseUnit`, in the order of FMI 2.0's `BaseUnit`.
    pub const BASE_UNITS: [&str; 8] = ["kg", "m", "s", "A", "K", "mol", "cd", "rad"];
}

/// The version the writer writes (the reader takes any 1.x).
pub const VERSION: &str = "1.0";
/// `sourceBase` of a binding whose source is relative to the SSD, the only one supported.
pub const SOURCE_BASE_SSD: &str = "SSD";
/// `implementation` of a component that SSP runs as Model Exchange, which is refused.
pub const MODEL_EXCHANGE: &str = "ModelExchange";
