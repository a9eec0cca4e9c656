//! The system as an SSP 1.0 package (System Structure and Parameterization, Modelica
//! Association): `SystemStructure.ssd` with the three FMU components, their connectors and
//! the connections of MODEL.md §6, the three FMUs under `resources/`, and one `.ssv`
//! parameter set per scenario of MODEL.md §7.
//!
//! Everything written comes from [`crate::system`] (components, connections, scenarios) and
//! from the FMUs' own variable declarations (connector types, units, causalities); the
//! writer refuses a name that the declarations do not have.
//!
//! Conventions, chosen so that FMPy (`fmpy.ssp`) and OMSimulator read the file:
//! - One `ssd:ParameterBinding` on the system, whose `.ssv` names parameters hierarchically
//!   as `<component>.<variable>` (SSP 1.0, ParameterBinding: "for systems the names in the
//!   parameter source must match the hierarchical names"), e.g. `robot.tool.kind`.
//! - Component connectors: the connected inputs only (FMPy's `get_connections` cannot
//!   handle an unconnected input connector), every output, and the parameters that some
//!   scenario sets.
//! - The communication step (1e-3 s, the FMUs' default) in the OMSimulator annotation
//!   `oms:FixedStepMaster` of the system: SSP 1.0 itself has no step size.

use crate::PackError;
use crate::system::{self, COMPONENTS, CONNECTIONS, Component, SCENARIOS, Scenario, Value};
use fmi_export::{Causality, Model, VarType, Variable};
use quick_xml::events::Event;
use quick_xml::name::ResolveResult;
use quick_xml::reader::NsReader;
use serde::de::IgnoredAny;
use serde::{Deserialize, Serialize};
use std::collections::BTreeSet;
use std::fs;
use std::io::{Read, Seek, Write};
use std::path::{Path, PathBuf};

pub const SSD_NAMESPACE: &str = "http://ssp-standard.org/SSP1/SystemStructureDescription";
pub const SSC_NAMESPACE: &str = "http://ssp-standard.org/SSP1/SystemStructureCommon";
pub const SSV_NAMESPACE: &str = "http://ssp-standard.org/SSP1/SystemStructureParameterValues";
pub const SSB_NAMESPACE: &str = "http://ssp-standard.org/SSP1/SystemStructureSignalDictionary";
/// The namespace OMSimulator uses for its annotations.
pub const OMS_NAMESPACE: &str =
    "https://raw.githubusercontent.com/OpenModelica/OMSimulator/master/schema/oms.xsd";
const OMS_ANNOTATION_TYPE: &str = "org.openmodelica";

/// The SSD every SSP must hold at its root.
pub const SSD_FILE: &str = "SystemStructure.ssd";
/// File name of the package `package()` writes.
pub const SSP_FILE: &str = "robot-contact.ssp";
/// Name of the system structure and of its system: a plain identifier, since tools take
/// it as one (OMSimulator refuses a model named `robot-contact`: "not a valid ident").
pub const SYSTEM_NAME: &str = "robot_contact";
/// The scenario the `.ssd` binds unless the caller chooses another.
pub const DEFAULT_SCENARIO: &str = "fixed-spring-damper";

const FMU_MIME_TYPE: &str = "application/x-fmu-sharedlibrary";
const PARAMETER_SET_MIME_TYPE: &str = "application/x-ssp-parameter-set";

// ---------------------------------------------------------------------------------------
// Public model of a read SSP
// ---------------------------------------------------------------------------------------

/// A system read from an `.ssp`: what a master needs to run it.
#[derive(Clone, Debug, PartialEq)]
pub struct SspSystem {
    /// The name of the SSD's system element.
    pub name: String,
    pub components: Vec<SspComponent>,
    pub connections: Vec<SspConnection>,
    /// Every parameter set of the archive: the one the system binds (inline or as a file)
    /// first, then every other `.ssv` file of the archive in archive order.
    pub parameter_sets: Vec<SspParameterSet>,
    /// Name of the parameter set the system's ParameterBinding applies.
    pub default_parameter_set: Option<String>,
    /// `DefaultExperiment/@stopTime`.
    pub stop_time: Option<f64>,
    /// Communication step size from the OMSimulator annotation (`oms:FixedStepMaster`), if
    /// any: SSP 1.0 itself has none.
    pub step_size: Option<f64>,
}

/// One FMU of the system.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct SspComponent {
    pub name: String,
    /// Path of the FMU inside the archive, e.g. `resources/robot.fmu`.
    pub source: String,
}

/// `from` = (component, output), `to` = (component, input).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct SspConnection {
    pub from: (String, String),
    pub to: (String, String),
}

/// One `.ssv` parameter set, its names resolved to components.
#[derive(Clone, Debug, PartialEq)]
pub struct SspParameterSet {
    pub name: String,
    pub values: Vec<SspParameter>,
}

#[derive(Clone, Debug, PartialEq)]
pub struct SspParameter {
    pub component: String,
    /// The FMU variable's name (without the component prefix).
    pub name: String,
    pub value: SspValue,
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub enum SspValue {
    Real(f64),
    Integer(i32),
    Boolean(bool),
}

impl From<Value> for SspValue {
    fn from(value: Value) -> Self {
        match value {
            Value::Real(x) => SspValue::Real(x),
            Value::Integer(x) => SspValue::Integer(x),
            Value::Boolean(x) => SspValue::Boolean(x),
        }
    }
}

// ---------------------------------------------------------------------------------------
// XML structures (serde + quick-xml)
//
// The serializer writes names as given, so each element is renamed to its prefixed name
// for writing; quick-xml's deserializer matches local names, so reading uses the bare name
// (the root's namespace is checked separately, see `check_root`).
// ---------------------------------------------------------------------------------------

#[derive(Debug, Serialize, Deserialize)]
struct Ssd {
    #[serde(
        rename = "@xmlns:ssd",
        skip_serializing_if = "Option::is_none",
        default
    )]
    xmlns_ssd: Option<String>,
    #[serde(
        rename = "@xmlns:ssc",
        skip_serializing_if = "Option::is_none",
        default
    )]
    xmlns_ssc: Option<String>,
    #[serde(
        rename = "@xmlns:ssv",
        skip_serializing_if = "Option::is_none",
        default
    )]
    xmlns_ssv: Option<String>,
    #[serde(
        rename = "@xmlns:ssb",
        skip_serializing_if = "Option::is_none",
        default
    )]
    xmlns_ssb: Option<String>,
    #[serde(
        rename = "@xmlns:oms",
        skip_serializing_if = "Option::is_none",
        default
    )]
    xmlns_oms: Option<String>,
    #[serde(rename = "@version")]
    version: String,
    #[serde(rename = "@name")]
    name: String,
    #[serde(rename(serialize = "ssd:System", deserialize = "System"))]
    system: SsdSystem,
    #[serde(
        rename(serialize = "ssd:Units", deserialize = "Units"),
        skip_serializing_if = "Option::is_none",
        default
    )]
    units: Option<Units>,
    #[serde(
        rename(serialize = "ssd:DefaultExperiment", deserialize = "DefaultExperiment"),
        skip_serializing_if = "Option::is_none",
        default
    )]
    default_experiment: Option<DefaultExperiment>,
}

#[derive(Debug, Serialize, Deserialize)]
struct SsdSystem {
    #[serde(rename = "@name")]
    name: String,
    #[serde(
        rename(serialize = "ssd:Connectors", deserialize = "Connectors"),
        skip_serializing_if = "Option::is_none",
        default
    )]
    connectors: Option<Connectors>,
    #[serde(
        rename(serialize = "ssd:ParameterBindings", deserialize = "ParameterBindings"),
        skip_serializing_if = "Option::is_none",
        default
    )]
    parameter_bindings: Option<ParameterBindings>,
    #[serde(
        rename(serialize = "ssd:Elements", deserialize = "Elements"),
        skip_serializing_if = "Option::is_none",
        default
    )]
    elements: Option<Elements>,
    #[serde(
        rename(serialize = "ssd:Connections", deserialize = "Connections"),
        skip_serializing_if = "Option::is_none",
        default
    )]
    connections: Option<Connections>,
    #[serde(
        rename(serialize = "ssd:Annotations", deserialize = "Annotations"),
        skip_serializing_if = "Option::is_none",
        default
    )]
    annotations: Option<Annotations>,
}

#[derive(Debug, Default, Serialize, Deserialize)]
struct Elements {
    #[serde(
        rename(serialize = "ssd:Component", deserialize = "Component"),
        default
    )]
    components: Vec<SsdComponent>,
    /// Nested systems: read only to refuse them.
    #[serde(rename = "System", skip_serializing, default)]
    systems: Vec<IgnoredAny>,
    /// Signal dictionary references: read only to refuse them.
    #[serde(rename = "SignalDictionaryReference", skip_serializing, default)]
    signal_dictionary_references: Vec<IgnoredAny>,
}

#[derive(Debug, Serialize, Deserialize)]
struct SsdComponent {
    #[serde(rename = "@name")]
    name: String,
    #[serde(rename = "@type", skip_serializing_if = "Option::is_none", default)]
    mime_type: Option<String>,
    #[serde(rename = "@source", default)]
    source: Option<String>,
    #[serde(
        rename(serialize = "ssd:Connectors", deserialize = "Connectors"),
        skip_serializing_if = "Option::is_none",
        default
    )]
    connectors: Option<Connectors>,
    #[serde(
        rename(serialize = "ssd:ParameterBindings", deserialize = "ParameterBindings"),
        skip_serializing_if = "Option::is_none",
        default
    )]
    parameter_bindings: Option<ParameterBindings>,
}

#[derive(Debug, Default, Serialize, Deserialize)]
struct Connectors {
    #[serde(
        rename(serialize = "ssd:Connector", deserialize = "Connector"),
        default
    )]
    connectors: Vec<Connector>,
}

#[derive(Debug, Serialize, Deserialize)]
struct Connector {
    #[serde(rename = "@name")]
    name: String,
    #[serde(rename = "@kind")]
    kind: String,
    #[serde(
        rename(serialize = "ssc:Real", deserialize = "Real"),
        skip_serializing_if = "Option::is_none",
        default
    )]
    real: Option<RealType>,
    #[serde(
        rename(serialize = "ssc:Integer", deserialize = "Integer"),
        skip_serializing_if = "Option::is_none",
        default
    )]
    integer: Option<Empty>,
    #[serde(
        rename(serialize = "ssc:Boolean", deserialize = "Boolean"),
        skip_serializing_if = "Option::is_none",
        default
    )]
    boolean: Option<Empty>,
}

#[derive(Debug, Default, Serialize, Deserialize)]
struct RealType {
    #[serde(rename = "@unit", skip_serializing_if = "Option::is_none", default)]
    unit: Option<String>,
}

#[derive(Debug, Default, Serialize, Deserialize)]
struct Empty {}

#[derive(Debug, Default, Serialize, Deserialize)]
struct ParameterBindings {
    #[serde(
        rename(serialize = "ssd:ParameterBinding", deserialize = "ParameterBinding"),
        default
    )]
    bindings: Vec<ParameterBinding>,
}

#[derive(Debug, Default, Serialize, Deserialize)]
struct ParameterBinding {
    #[serde(rename = "@type", skip_serializing_if = "Option::is_none", default)]
    mime_type: Option<String>,
    #[serde(rename = "@source", skip_serializing_if = "Option::is_none", default)]
    source: Option<String>,
    #[serde(
        rename = "@sourceBase",
        skip_serializing_if = "Option::is_none",
        default
    )]
    source_base: Option<String>,
    #[serde(rename = "@prefix", skip_serializing_if = "Option::is_none", default)]
    prefix: Option<String>,
    /// Inline parameter values (read only).
    #[serde(rename = "ParameterValues", skip_serializing, default)]
    values: Option<ParameterValues>,
    /// A parameter mapping: read only to refuse it.
    #[serde(rename = "ParameterMapping", skip_serializing, default)]
    mapping: Option<IgnoredAny>,
}

#[derive(Debug, Default, Deserialize)]
struct ParameterValues {
    #[serde(rename = "ParameterSet", default)]
    set: Option<ParameterSet>,
}

#[derive(Debug, Default, Serialize, Deserialize)]
struct Connections {
    #[serde(
        rename(serialize = "ssd:Connection", deserialize = "Connection"),
        default
    )]
    connections: Vec<SsdConnection>,
}

#[derive(Debug, Serialize, Deserialize)]
struct SsdConnection {
    #[serde(
        rename = "@startElement",
        skip_serializing_if = "Option::is_none",
        default
    )]
    start_element: Option<String>,
    #[serde(rename = "@startConnector")]
    start_connector: String,
    #[serde(
        rename = "@endElement",
        skip_serializing_if = "Option::is_none",
        default
    )]
    end_element: Option<String>,
    #[serde(rename = "@endConnector")]
    end_connector: String,
    /// Transformations: read only to refuse them.
    #[serde(rename = "LinearTransformation", skip_serializing, default)]
    linear: Option<IgnoredAny>,
    #[serde(rename = "BooleanMappingTransformation", skip_serializing, default)]
    boolean_mapping: Option<IgnoredAny>,
    #[serde(rename = "IntegerMappingTransformation", skip_serializing, default)]
    integer_mapping: Option<IgnoredAny>,
    #[serde(rename = "EnumerationMappingTransformation", skip_serializing, default)]
    enumeration_mapping: Option<IgnoredAny>,
}

#[derive(Debug, Default, Serialize, Deserialize)]
struct Units {
    #[serde(rename(serialize = "ssc:Unit", deserialize = "Unit"), default)]
    units: Vec<Unit>,
}

#[derive(Debug, Serialize, Deserialize)]
struct Unit {
    #[serde(rename = "@name")]
    name: String,
    #[serde(rename(serialize = "ssc:BaseUnit", deserialize = "BaseUnit"))]
    base: BaseUnit,
}

#[derive(Debug, Default, Serialize, Deserialize)]
struct BaseUnit {
    #[serde(rename = "@kg", skip_serializing_if = "is_zero", default)]
    kg: i32,
    #[serde(rename = "@m", skip_serializing_if = "is_zero", default)]
    m: i32,
    #[serde(rename = "@s", skip_serializing_if = "is_zero", default)]
    s: i32,
    #[serde(rename = "@rad", skip_serializing_if = "is_zero", default)]
    rad: i32,
}

fn is_zero(x: &i32) -> bool {
    *x == 0
}

#[derive(Debug, Default, Serialize, Deserialize)]
struct DefaultExperiment {
    #[serde(
        rename = "@startTime",
        skip_serializing_if = "Option::is_none",
        default
    )]
    start_time: Option<f64>,
    #[serde(rename = "@stopTime", skip_serializing_if = "Option::is_none", default)]
    stop_time: Option<f64>,
    #[serde(
        rename(serialize = "ssd:Annotations", deserialize = "Annotations"),
        skip_serializing_if = "Option::is_none",
        default
    )]
    annotations: Option<Annotations>,
}

#[derive(Debug, Default, Serialize, Deserialize)]
struct Annotations {
    #[serde(
        rename(serialize = "ssc:Annotation", deserialize = "Annotation"),
        default
    )]
    annotations: Vec<Annotation>,
}

#[derive(Debug, Default, Serialize, Deserialize)]
struct Annotation {
    #[serde(rename = "@type")]
    annotation_type: String,
    #[serde(
        rename(serialize = "oms:Annotations", deserialize = "Annotations"),
        skip_serializing_if = "Option::is_none",
        default
    )]
    oms: Option<OmsAnnotations>,
}

#[derive(Debug, Default, Serialize, Deserialize)]
struct OmsAnnotations {
    #[serde(
        rename(
            serialize = "oms:SimulationInformation",
            deserialize = "SimulationInformation"
        ),
        skip_serializing_if = "Option::is_none",
        default
    )]
    simulation_information: Option<OmsSimulationInformation>,
}

#[derive(Debug, Default, Serialize, Deserialize)]
struct OmsSimulationInformation {
    /// The result file OMSimulator writes (in the DefaultExperiment's annotation).
    #[serde(
        rename = "@resultFile",
        skip_serializing_if = "Option::is_none",
        default
    )]
    result_file: Option<String>,
    /// Spacing of the result file's rows (s).
    #[serde(
        rename = "@loggingInterval",
        skip_serializing_if = "Option::is_none",
        default
    )]
    logging_interval: Option<f64>,
    #[serde(
        rename(serialize = "oms:FixedStepMaster", deserialize = "FixedStepMaster"),
        skip_serializing_if = "Option::is_none",
        default
    )]
    fixed_step_master: Option<OmsFixedStepMaster>,
}

#[derive(Debug, Default, Serialize, Deserialize)]
struct OmsFixedStepMaster {
    #[serde(
        rename = "@description",
        skip_serializing_if = "Option::is_none",
        default
    )]
    description: Option<String>,
    #[serde(rename = "@stepSize", skip_serializing_if = "Option::is_none", default)]
    step_size: Option<f64>,
}

/// `ssv:ParameterSet`, the root of an `.ssv` (also found inline in an SSD).
#[derive(Debug, Default, Serialize, Deserialize)]
struct ParameterSet {
    #[serde(
        rename = "@xmlns:ssv",
        skip_serializing_if = "Option::is_none",
        default
    )]
    xmlns_ssv: Option<String>,
    #[serde(
        rename = "@xmlns:ssc",
        skip_serializing_if = "Option::is_none",
        default
    )]
    xmlns_ssc: Option<String>,
    #[serde(rename = "@version")]
    version: String,
    #[serde(rename = "@name")]
    name: String,
    #[serde(
        rename = "@description",
        skip_serializing_if = "Option::is_none",
        default
    )]
    description: Option<String>,
    #[serde(rename(serialize = "ssv:Parameters", deserialize = "Parameters"))]
    parameters: Parameters,
    #[serde(
        rename(serialize = "ssv:Units", deserialize = "Units"),
        skip_serializing_if = "Option::is_none",
        default
    )]
    units: Option<Units>,
}

#[derive(Debug, Default, Serialize, Deserialize)]
struct Parameters {
    #[serde(
        rename(serialize = "ssv:Parameter", deserialize = "Parameter"),
        default
    )]
    parameters: Vec<Parameter>,
}

#[derive(Debug, Default, Serialize, Deserialize)]
struct Parameter {
    #[serde(rename = "@name")]
    name: String,
    #[serde(
        rename(serialize = "ssv:Real", deserialize = "Real"),
        skip_serializing_if = "Option::is_none",
        default
    )]
    real: Option<RealValue>,
    #[serde(
        rename(serialize = "ssv:Integer", deserialize = "Integer"),
        skip_serializing_if = "Option::is_none",
        default
    )]
    integer: Option<IntegerValue>,
    #[serde(
        rename(serialize = "ssv:Boolean", deserialize = "Boolean"),
        skip_serializing_if = "Option::is_none",
        default
    )]
    boolean: Option<BooleanValue>,
    /// The other SSP value types: read only to refuse them.
    #[serde(rename = "String", skip_serializing, default)]
    string: Option<IgnoredAny>,
    #[serde(rename = "Enumeration", skip_serializing, default)]
    enumeration: Option<IgnoredAny>,
    #[serde(rename = "Binary", skip_serializing, default)]
    binary: Option<IgnoredAny>,
}

#[derive(Debug, Serialize, Deserialize)]
struct RealValue {
    #[serde(rename = "@value")]
    value: f64,
    #[serde(rename = "@unit", skip_serializing_if = "Option::is_none", default)]
    unit: Option<String>,
}

#[derive(Debug, Serialize, Deserialize)]
struct IntegerValue {
    #[serde(rename = "@value")]
    value: i32,
}

#[derive(Debug, Serialize, Deserialize)]
struct BooleanValue {
    #[serde(rename = "@value")]
    value: bool,
}

// ---------------------------------------------------------------------------------------
// The FMUs' declarations
// ---------------------------------------------------------------------------------------

/// A model's `variables()` function.
type Declare = fn() -> Vec<Variable>;

/// The variable declarations of the FMU whose modelIdentifier is `model_identifier`.
pub fn declarations(model_identifier: &str) -> Result<Vec<Variable>, PackError> {
    let models: [(&str, Declare); 3] = [
        (
            robot::Robot::INFO.model_identifier,
            <robot::Robot as Model>::variables,
        ),
        (
            controller::Controller::INFO.model_identifier,
            <controller::Controller as Model>::variables,
        ),
        (
            environment::Environment::INFO.model_identifier,
            <environment::Environment as Model>::variables,
        ),
    ];
    models
        .iter()
        .find(|(id, _)| *id == model_identifier)
        .map(|(_, variables)| variables())
        .ok_or_else(|| {
            PackError(format!(
                "no FMU has the modelIdentifier '{model_identifier}'"
            ))
        })
}

/// The default communication step of the system: the smallest default step of its FMUs.
fn default_step_size() -> f64 {
    [
        robot::Robot::INFO.default_step_size,
        controller::Controller::INFO.default_step_size,
        environment::Environment::INFO.default_step_size,
    ]
    .into_iter()
    .fold(f64::INFINITY, f64::min)
}

fn component(name: &str) -> Result<&'static Component, PackError> {
    COMPONENTS
        .iter()
        .find(|c| c.name == name)
        .ok_or_else(|| PackError(format!("no component of the system is named '{name}'")))
}

fn find<'v>(
    declarations: &'v [Variable],
    component: &str,
    name: &str,
) -> Result<&'v Variable, PackError> {
    declarations
        .iter()
        .find(|v| v.name == name)
        .ok_or_else(|| PackError(format!("{component} declares no variable '{name}'")))
}

fn value_type(value: &Value) -> VarType {
    match value {
        Value::Real(_) => VarType::Real,
        Value::Integer(_) => VarType::Integer,
        Value::Boolean(_) => VarType::Boolean,
    }
}

/// Checks `system`'s tables against the FMUs' declarations: every connection goes from an
/// output to an input of the same type, every scenario setting names a parameter of its
/// value's type, and every value is finite.
pub fn check_system() -> Result<(), PackError> {
    for connection in CONNECTIONS {
        let (from, output) = connection.from;
        let (to, input) = connection.to;
        let from_declarations = declarations(component(from)?.model_identifier)?;
        let to_declarations = declarations(component(to)?.model_identifier)?;
        let source = find(&from_declarations, from, output)?;
        let target = find(&to_declarations, to, input)?;
        if source.causality != Causality::Output || target.causality != Causality::Input {
            return Err(PackError(format!(
                "connection {from}.{output} -> {to}.{input}: goes from a {} to a {} \
                 (must be output -> input)",
                source.causality.as_str(),
                target.causality.as_str()
            )));
        }
        if source.var_type != target.var_type {
            return Err(PackError(format!(
                "connection {from}.{output} -> {to}.{input}: connects a {} to a {}",
                source.var_type.as_str(),
                target.var_type.as_str()
            )));
        }
    }
    for scenario in SCENARIOS {
        for setting in scenario.settings {
            let declarations = declarations(component(setting.component)?.model_identifier)?;
            let variable = find(&declarations, setting.component, setting.name)?;
            let at = || {
                format!(
                    "scenario {}: {}.{}",
                    scenario.name, setting.component, setting.name
                )
            };
            if variable.causality != Causality::Parameter {
                return Err(PackError(format!(
                    "{}: is a {}, not a parameter",
                    at(),
                    variable.causality.as_str()
                )));
            }
            if variable.var_type != value_type(&setting.value) {
                return Err(PackError(format!(
                    "{}: is a {}, the scenario gives a {}",
                    at(),
                    variable.var_type.as_str(),
                    value_type(&setting.value).as_str()
                )));
            }
            if let Value::Real(x) = setting.value
                && !x.is_finite()
            {
                return Err(PackError(format!("{}: value {x} is not finite", at())));
            }
        }
    }
    Ok(())
}

// ---------------------------------------------------------------------------------------
// Writing
// ---------------------------------------------------------------------------------------

fn kind(causality: Causality) -> &'static str {
    causality.as_str()
}

fn connector_of(variable: &Variable) -> Connector {
    let mut connector = Connector {
        name: variable.name.to_owned(),
        kind: kind(variable.causality).to_owned(),
        real: None,
        integer: None,
        boolean: None,
    };
    match variable.var_type {
        VarType::Real => {
            connector.real = Some(RealType {
                unit: variable.unit.map(str::to_owned),
            })
        }
        VarType::Integer => connector.integer = Some(Empty {}),
        VarType::Boolean => connector.boolean = Some(Empty {}),
    }
    connector
}

/// The connectors of `component`: its connected inputs, all its outputs and the parameters
/// some scenario sets, in the FMU's declaration order.
fn connectors_of(component: &Component) -> Result<Vec<Connector>, PackError> {
    let declarations = declarations(component.model_identifier)?;
    let inputs: BTreeSet<&str> = CONNECTIONS
        .iter()
        .filter(|c| c.to.0 == component.name)
        .map(|c| c.to.1)
        .collect();
    let parameters: BTreeSet<&str> = SCENARIOS
        .iter()
        .flat_map(|s| s.settings)
        .filter(|s| s.component == component.name)
        .map(|s| s.name)
        .collect();
    Ok(declarations
        .iter()
        .filter(|v| match v.causality {
            Causality::Input => inputs.contains(v.name),
            Causality::Output => true,
            Causality::Parameter => parameters.contains(v.name),
            _ => false,
        })
        .map(connector_of)
        .collect())
}

/// The `ssc:Unit` definitions of `names`, from the FMUs' unit table.
fn unit_definitions<'a>(names: impl IntoIterator<Item = &'a str>) -> Result<Units, PackError> {
    let names: BTreeSet<&str> = names.into_iter().collect();
    let mut units = Vec::new();
    for name in names {
        let unit = fmi_export::units::find(name)
            .ok_or_else(|| PackError(format!("unit '{name}' is not in the FMUs' unit table")))?;
        units.push(Unit {
            name: unit.name.to_owned(),
            base: BaseUnit {
                kg: unit.kg,
                m: unit.m,
                s: unit.s,
                rad: unit.rad,
            },
        });
    }
    Ok(Units { units })
}

fn to_xml<T: Serialize>(root: &str, value: &T) -> Result<String, PackError> {
    let mut text = String::from("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    let mut serializer = quick_xml::se::Serializer::with_root(&mut text, Some(root))
        .map_err(|e| PackError(format!("{root}: {e}")))?;
    serializer.indent(' ', 2);
    value
        .serialize(serializer)
        .map_err(|e| PackError(format!("{root}: {e}")))?;
    text.push('\n');
    Ok(text)
}

/// Path of the `.ssv` of `scenario` inside the archive.
pub fn parameter_set_path(scenario: &str) -> String {
    format!("resources/{scenario}.ssv")
}

/// Path of the FMU of `component` inside the archive.
pub fn component_source(component: &Component) -> String {
    format!("resources/{}.fmu", component.model_identifier)
}

/// Spacing of the rows OMSimulator writes (s): the 1 ms grid of MODEL.md §8.
const RESULT_INTERVAL: f64 = 1e-3;

/// An OMSimulator vendor annotation (`ssc:Annotation type="org.openmodelica"`).
fn oms_annotations(information: OmsSimulationInformation) -> Annotations {
    Annotations {
        annotations: vec![Annotation {
            annotation_type: OMS_ANNOTATION_TYPE.to_owned(),
            oms: Some(OmsAnnotations {
                simulation_information: Some(information),
            }),
        }],
    }
}

/// The `SystemStructure.ssd` text, binding the parameter set of `default_scenario`.
pub fn system_structure(default_scenario: &str) -> Result<String, PackError> {
    check_system()?;
    let default = system::scenario(default_scenario).ok_or_else(|| {
        PackError(format!(
            "unknown scenario '{default_scenario}' (one of: {})",
            SCENARIOS
                .iter()
                .map(|s| s.name)
                .collect::<Vec<_>>()
                .join(", ")
        ))
    })?;
    let mut components = Vec::new();
    let mut unit_names = Vec::new();
    for component in COMPONENTS {
        let connectors = connectors_of(component)?;
        unit_names.extend(
            connectors
                .iter()
                .filter_map(|c| c.real.as_ref().and_then(|r| r.unit.clone())),
        );
        components.push(SsdComponent {
            name: component.name.to_owned(),
            mime_type: Some(FMU_MIME_TYPE.to_owned()),
            source: Some(component_source(component)),
            connectors: Some(Connectors { connectors }),
            parameter_bindings: None,
        });
    }
    let connections = CONNECTIONS
        .iter()
        .map(|c| SsdConnection {
            start_element: Some(c.from.0.to_owned()),
            start_connector: c.from.1.to_owned(),
            end_element: Some(c.to.0.to_owned()),
            end_connector: c.to.1.to_owned(),
            linear: None,
            boolean_mapping: None,
            integer_mapping: None,
            enumeration_mapping: None,
        })
        .collect();
    let ssd = Ssd {
        xmlns_ssd: Some(SSD_NAMESPACE.to_owned()),
        xmlns_ssc: Some(SSC_NAMESPACE.to_owned()),
        xmlns_ssv: Some(SSV_NAMESPACE.to_owned()),
        xmlns_ssb: Some(SSB_NAMESPACE.to_owned()),
        xmlns_oms: Some(OMS_NAMESPACE.to_owned()),
        version: "1.0".to_owned(),
        name: SYSTEM_NAME.to_owned(),
        system: SsdSystem {
            name: SYSTEM_NAME.to_owned(),
            connectors: None,
            parameter_bindings: Some(ParameterBindings {
                bindings: vec![ParameterBinding {
                    mime_type: Some(PARAMETER_SET_MIME_TYPE.to_owned()),
                    source: Some(parameter_set_path(default.name)),
                    ..ParameterBinding::default()
                }],
            }),
            elements: Some(Elements {
                components,
                ..Elements::default()
            }),
            connections: Some(Connections { connections }),
            annotations: Some(oms_annotations(OmsSimulationInformation {
                fixed_step_master: Some(OmsFixedStepMaster {
                    description: Some("oms-ma".to_owned()),
                    step_size: Some(default_step_size()),
                }),
                ..OmsSimulationInformation::default()
            })),
        },
        units: Some(unit_definitions(unit_names.iter().map(String::as_str))?),
        default_experiment: Some(DefaultExperiment {
            start_time: Some(0.0),
            stop_time: Some(default.stop_time),
            // OMSimulator reads its result settings here and warns of "wrong/deprecated
            // content" when the annotation is missing.
            annotations: Some(oms_annotations(OmsSimulationInformation {
                result_file: Some(format!("{SYSTEM_NAME}_res.mat")),
                logging_interval: Some(RESULT_INTERVAL),
                ..OmsSimulationInformation::default()
            })),
        }),
    };
    to_xml("ssd:SystemStructureDescription", &ssd)
}

/// The `.ssv` text of `scenario`: its settings with hierarchical `<component>.<variable>`
/// names, for a binding on the system.
pub fn parameter_set(scenario: &Scenario) -> Result<String, PackError> {
    let mut parameters = Vec::new();
    let mut unit_names = Vec::new();
    for setting in scenario.settings {
        let declarations = declarations(component(setting.component)?.model_identifier)?;
        let variable = find(&declarations, setting.component, setting.name)?;
        let mut parameter = Parameter {
            name: format!("{}.{}", setting.component, setting.name),
            ..Parameter::default()
        };
        match setting.value {
            Value::Real(value) => {
                if let Some(unit) = variable.unit {
                    unit_names.push(unit);
                }
                parameter.real = Some(RealValue {
                    value,
                    unit: variable.unit.map(str::to_owned),
                });
            }
            Value::Integer(value) => parameter.integer = Some(IntegerValue { value }),
            Value::Boolean(value) => parameter.boolean = Some(BooleanValue { value }),
        }
        parameters.push(parameter);
    }
    let units = unit_definitions(unit_names)?;
    let set = ParameterSet {
        xmlns_ssv: Some(SSV_NAMESPACE.to_owned()),
        xmlns_ssc: Some(SSC_NAMESPACE.to_owned()),
        version: "1.0".to_owned(),
        name: scenario.name.to_owned(),
        description: Some(format!(
            "MODEL.md section 7: {:?} family, tool kind {}, stop time {} s",
            scenario.family, scenario.tool_kind, scenario.stop_time
        )),
        parameters: Parameters { parameters },
        units: (!units.units.is_empty()).then_some(units),
    };
    to_xml("ssv:ParameterSet", &set)
}

/// Writes the system as an SSP: `SystemStructure.ssd` binding `default_scenario`'s
/// parameter set, `resources/<id>.fmu` copied from `fmu_dir`, and `resources/<scenario>.ssv`
/// for every scenario.
pub fn write_ssp(path: &Path, fmu_dir: &Path, default_scenario: &str) -> Result<(), PackError> {
    let ssd = system_structure(default_scenario)?;
    let mut fmus = Vec::new();
    for component in COMPONENTS {
        let source = component_source(component);
        if fmus.iter().any(|(s, _)| *s == source) {
            continue;
        }
        let file = fmu_dir.join(format!("{}.fmu", component.model_identifier));
        let bytes = fs::read(&file).map_err(|e| PackError(format!("{}: {e}", file.display())))?;
        fmus.push((source, bytes));
    }
    let mut sets = Vec::new();
    for scenario in SCENARIOS {
        sets.push((parameter_set_path(scenario.name), parameter_set(scenario)?));
    }

    let partial = path.with_extension("ssp.partial");
    let file =
        fs::File::create(&partial).map_err(|e| PackError(format!("{}: {e}", partial.display())))?;
    let mut zip = zip::ZipWriter::new(file);
    let deflated = zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated)
        .unix_permissions(0o644);
    // The FMUs are zip archives already.
    let stored = deflated.compression_method(zip::CompressionMethod::Stored);
    zip.start_file(SSD_FILE, deflated)?;
    zip.write_all(ssd.as_bytes())?;
    for (source, bytes) in &fmus {
        zip.start_file(source.as_str(), stored)?;
        zip.write_all(bytes)?;
    }
    for (name, text) in &sets {
        zip.start_file(name.as_str(), deflated)?;
        zip.write_all(text.as_bytes())?;
    }
    zip.finish()?;
    fs::rename(&partial, path)?;
    Ok(())
}

// ---------------------------------------------------------------------------------------
// Reading
// ---------------------------------------------------------------------------------------

fn open(path: &Path) -> Result<zip::ZipArchive<fs::File>, PackError> {
    let file = fs::File::open(path).map_err(|e| PackError(format!("{}: {e}", path.display())))?;
    zip::ZipArchive::new(file)
        .map_err(|e| PackError(format!("{}: not a zip archive ({e})", path.display())))
}

fn read_entry<R: Read + Seek>(
    archive: &mut zip::ZipArchive<R>,
    name: &str,
) -> Result<Option<Vec<u8>>, PackError> {
    let mut entry = match archive.by_name(name) {
        Ok(entry) => entry,
        Err(zip::result::ZipError::FileNotFound) => return Ok(None),
        Err(e) => return Err(PackError(format!("{name}: {e}"))),
    };
    let mut bytes = Vec::new();
    entry
        .read_to_end(&mut bytes)
        .map_err(|e| PackError(format!("{name}: {e}")))?;
    Ok(Some(bytes))
}

fn entry_text<R: Read + Seek>(
    archive: &mut zip::ZipArchive<R>,
    name: &str,
) -> Result<Option<String>, PackError> {
    read_entry(archive, name)?
        .map(|bytes| String::from_utf8(bytes).map_err(|e| PackError(format!("{name}: {e}"))))
        .transpose()
}

/// A URI relative to the SSD (at the archive's root) as a path inside the archive.
fn archive_path(uri: &str) -> String {
    uri.trim_start_matches("./").to_owned()
}

/// Checks that the document's root element is `local` in namespace `namespace`.
fn check_root(file: &str, text: &str, namespace: &str, local: &str) -> Result<(), PackError> {
    let mut reader = NsReader::from_str(text);
    loop {
        let (resolved, event) = reader
            .read_resolved_event()
            .map_err(|e| PackError(format!("{file}: {e}")))?;
        match event {
            Event::Start(ref start) | Event::Empty(ref start) => {
                let local_name = start.local_name();
                let name: &str = local_name.as_ref();
                let bound = match resolved {
                    ResolveResult::Bound(ns) => AsRef::<str>::as_ref(&ns).to_owned(),
                    _ => String::new(),
                };
                if name != local || bound != namespace {
                    return Err(PackError(format!(
                        "{file}: the root element is {{{bound}}}{name}, expected {{{namespace}}}{local}"
                    )));
                }
                return Ok(());
            }
            Event::Eof => return Err(PackError(format!("{file}: no root element"))),
            _ => {}
        }
    }
}

fn check_version(file: &str, version: &str) -> Result<(), PackError> {
    let minor = version.strip_prefix("1.").unwrap_or("");
    let digits = minor.split('-').next().unwrap_or("");
    if digits.is_empty() || !digits.bytes().all(|b| b.is_ascii_digit()) {
        return Err(PackError(format!(
            "{file}: version '{version}' is not supported (SSP 1.x expected)"
        )));
    }
    Ok(())
}

/// Resolves the names of `set` (with `prefix` prepended, SSP ParameterBinding/@prefix) to
/// components: the longest component name followed by a dot.
fn resolve_set(
    file: &str,
    set: ParameterSet,
    prefix: &str,
    components: &[SspComponent],
) -> Result<SspParameterSet, PackError> {
    let mut values = Vec::new();
    for parameter in set.parameters.parameters {
        let full = format!("{prefix}{}", parameter.name);
        let component = components
            .iter()
            .filter(|c| {
                full.len() > c.name.len() + 1
                    && full.starts_with(c.name.as_str())
                    && full.as_bytes()[c.name.len()] == b'.'
            })
            .max_by_key(|c| c.name.len())
            .ok_or_else(|| {
                PackError(format!(
                    "{file}: parameter '{full}' names no component of the system \
                     (expected <component>.<variable>)"
                ))
            })?;
        let value = match (parameter.real, parameter.integer, parameter.boolean) {
            (Some(real), None, None) => SspValue::Real(real.value),
            (None, Some(integer), None) => SspValue::Integer(integer.value),
            (None, None, Some(boolean)) => SspValue::Boolean(boolean.value),
            (None, None, None)
                if parameter.string.is_some()
                    || parameter.enumeration.is_some()
                    || parameter.binary.is_some() =>
            {
                return Err(PackError(format!(
                    "{file}: parameter '{full}': only Real, Integer and Boolean values are supported"
                )));
            }
            _ => {
                return Err(PackError(format!(
                    "{file}: parameter '{full}' needs exactly one value"
                )));
            }
        };
        values.push(SspParameter {
            component: component.name.clone(),
            name: full[component.name.len() + 1..].to_owned(),
            value,
        });
    }
    Ok(SspParameterSet {
        name: set.name,
        values,
    })
}

fn parse_parameter_set(file: &str, text: &str) -> Result<ParameterSet, PackError> {
    check_root(file, text, SSV_NAMESPACE, "ParameterSet")?;
    let set: ParameterSet =
        quick_xml::de::from_str(text).map_err(|e| PackError(format!("{file}: {e}")))?;
    check_version(file, &set.version)?;
    Ok(set)
}

/// Reads the system of the `.ssp` at `path`. Supported: one system of FMU components (no
/// nested systems, no signal dictionaries), connections between component connectors
/// without transformations, at most one parameter binding, on the system, with a
/// parameter set (file or inline) and no parameter mapping. Anything else is an error
/// naming what is unsupported.
pub fn read_ssp(path: &Path) -> Result<SspSystem, PackError> {
    let at = |message: String| PackError(format!("{}: {message}", path.display()));
    let mut archive = open(path)?;
    let text = entry_text(&mut archive, SSD_FILE)?
        .ok_or_else(|| at(format!("no {SSD_FILE} in the archive (not an SSP?)")))?;
    check_root(SSD_FILE, &text, SSD_NAMESPACE, "SystemStructureDescription")
        .map_err(|e| at(e.0))?;
    let ssd: Ssd = quick_xml::de::from_str(&text).map_err(|e| at(format!("{SSD_FILE}: {e}")))?;
    check_version(SSD_FILE, &ssd.version).map_err(|e| at(e.0))?;
    let system = ssd.system;

    let elements = system.elements.unwrap_or_default();
    if !elements.systems.is_empty() {
        return Err(at(format!(
            "{SSD_FILE}: system '{}' holds nested systems, which are not supported",
            system.name
        )));
    }
    if !elements.signal_dictionary_references.is_empty() {
        return Err(at(format!(
            "{SSD_FILE}: signal dictionaries are not supported"
        )));
    }

    let mut components = Vec::new();
    let mut connectors: Vec<Vec<Connector>> = Vec::new();
    for c in elements.components {
        let what = format!("{SSD_FILE}: component '{}'", c.name);
        if components.iter().any(|k: &SspComponent| k.name == c.name) {
            return Err(at(format!("{what} is declared twice")));
        }
        if let Some(mime) = &c.mime_type
            && mime != FMU_MIME_TYPE
        {
            return Err(at(format!(
                "{what} has type '{mime}': only FMUs ({FMU_MIME_TYPE}) are supported"
            )));
        }
        let source = c
            .source
            .as_deref()
            .map(archive_path)
            .ok_or_else(|| at(format!("{what} has no source")))?;
        if archive.index_for_name(&source).is_none() {
            return Err(at(format!(
                "{what}: its source '{source}' is not in the archive"
            )));
        }
        if c.parameter_bindings
            .as_ref()
            .is_some_and(|b| !b.bindings.is_empty())
        {
            return Err(at(format!(
                "{what}: parameter bindings on components are not supported (bind on the system)"
            )));
        }
        components.push(SspComponent {
            name: c.name,
            source,
        });
        connectors.push(c.connectors.unwrap_or_default().connectors);
    }

    let mut connections = Vec::new();
    for c in system.connections.unwrap_or_default().connections {
        let what = format!(
            "{SSD_FILE}: connection {}.{} -> {}.{}",
            c.start_element.as_deref().unwrap_or(""),
            c.start_connector,
            c.end_element.as_deref().unwrap_or(""),
            c.end_connector
        );
        if c.linear.is_some()
            || c.boolean_mapping.is_some()
            || c.integer_mapping.is_some()
            || c.enumeration_mapping.is_some()
        {
            return Err(at(format!("{what}: transformations are not supported")));
        }
        let end = |element: Option<String>, connector: String| {
            let element = element.ok_or_else(|| {
                at(format!(
                    "{what}: connections to the system's own connectors are not supported"
                ))
            })?;
            let index = components
                .iter()
                .position(|k| k.name == element)
                .ok_or_else(|| at(format!("{what}: no component named '{element}'")))?;
            if !connectors[index].iter().any(|k| k.name == connector) {
                return Err(at(format!(
                    "{what}: component '{element}' has no connector '{connector}'"
                )));
            }
            Ok::<_, PackError>((element, connector))
        };
        let from = end(c.start_element, c.start_connector)?;
        let to = end(c.end_element, c.end_connector)?;
        connections.push(SspConnection { from, to });
    }

    let mut parameter_sets = Vec::new();
    let mut default_parameter_set = None;
    let mut bound_file = None;
    let bindings = system.parameter_bindings.unwrap_or_default().bindings;
    if bindings.len() > 1 {
        return Err(at(format!(
            "{SSD_FILE}: {} parameter bindings on the system; only one is supported",
            bindings.len()
        )));
    }
    if let Some(binding) = bindings.into_iter().next() {
        let what = format!("{SSD_FILE}: parameter binding");
        if let Some(mime) = &binding.mime_type
            && mime != PARAMETER_SET_MIME_TYPE
        {
            return Err(at(format!(
                "{what} has type '{mime}': only {PARAMETER_SET_MIME_TYPE} is supported"
            )));
        }
        if binding.mapping.is_some() {
            return Err(at(format!("{what}: parameter mappings are not supported")));
        }
        if binding.source_base.as_deref().is_some_and(|b| b != "SSD") {
            return Err(at(format!(
                "{what}: sourceBase '{}' is not supported",
                binding.source_base.unwrap_or_default()
            )));
        }
        let prefix = binding.prefix.unwrap_or_default();
        let (file, set) = match (binding.source, binding.values.and_then(|v| v.set)) {
            (Some(source), None) => {
                let file = archive_path(&source);
                let text = entry_text(&mut archive, &file)?.ok_or_else(|| {
                    at(format!(
                        "{what}: the parameter set '{source}' is not in the archive"
                    ))
                })?;
                let set = parse_parameter_set(&file, &text).map_err(|e| at(e.0))?;
                bound_file = Some(file.clone());
                (file, set)
            }
            (None, Some(set)) => {
                check_version(&what, &set.version).map_err(|e| at(e.0))?;
                (what.clone(), set)
            }
            (Some(_), Some(_)) => {
                return Err(at(format!("{what} has both a source and inline values")));
            }
            (None, None) => return Err(at(format!("{what} has neither a source nor values"))),
        };
        let set = resolve_set(&file, set, &prefix, &components).map_err(|e| at(e.0))?;
        default_parameter_set = Some(set.name.clone());
        parameter_sets.push(set);
    }

    let others: Vec<String> = archive
        .file_names()
        .filter_map(Result::ok)
        .map(|n| n.into_owned())
        .filter(|n| n.ends_with(".ssv") && Some(n) != bound_file.as_ref())
        .collect();
    for file in others {
        let text = entry_text(&mut archive, &file)?.unwrap_or_default();
        let set = parse_parameter_set(&file, &text).map_err(|e| at(e.0))?;
        let set = resolve_set(&file, set, "", &components).map_err(|e| at(e.0))?;
        parameter_sets.push(set);
    }
    for (i, set) in parameter_sets.iter().enumerate() {
        if parameter_sets[..i].iter().any(|s| s.name == set.name) {
            return Err(at(format!("two parameter sets are named '{}'", set.name)));
        }
    }

    let step_size = system
        .annotations
        .unwrap_or_default()
        .annotations
        .into_iter()
        .filter(|a| a.annotation_type == OMS_ANNOTATION_TYPE)
        .find_map(|a| a.oms?.simulation_information?.fixed_step_master?.step_size);

    Ok(SspSystem {
        name: system.name,
        components,
        connections,
        parameter_sets,
        default_parameter_set,
        stop_time: ssd.default_experiment.and_then(|d| d.stop_time),
        step_size,
    })
}

/// Writes the archive entry `source` (a component's FMU) into the directory `into` and
/// returns the file's path (`into/<file name of source>`).
pub fn extract_component(path: &Path, source: &str, into: &Path) -> Result<PathBuf, PackError> {
    let file_name = Path::new(source)
        .file_name()
        .ok_or_else(|| PackError(format!("'{source}' names no file")))?;
    let mut archive = open(path)?;
    let bytes = read_entry(&mut archive, &archive_path(source))?.ok_or_else(|| {
        PackError(format!(
            "{}: '{source}' is not in the archive",
            path.display()
        ))
    })?;
    fs::create_dir_all(into).map_err(|e| PackError(format!("{}: {e}", into.display())))?;
    let target = into.join(file_name);
    fs::write(&target, bytes).map_err(|e| PackError(format!("{}: {e}", target.display())))?;
    Ok(target)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A fresh directory for one test.
    fn scratch(test: &str) -> PathBuf {
        let dir =
            std::env::temp_dir().join(format!("fmu-packer-ssp-{}-{test}", std::process::id()));
        let _ = fs::remove_dir_all(&dir);
        fs::create_dir_all(&dir).unwrap();
        dir
    }

    /// Stand-ins for the FMUs: write_ssp only copies their bytes.
    fn fake_fmus(dir: &Path) -> PathBuf {
        let fmus = dir.join("fmus");
        fs::create_dir_all(&fmus).unwrap();
        for c in COMPONENTS {
            fs::write(
                fmus.join(format!("{}.fmu", c.model_identifier)),
                format!("fake {}", c.model_identifier),
            )
            .unwrap();
        }
        fmus
    }

    fn written(test: &str) -> (PathBuf, PathBuf) {
        let dir = scratch(test);
        let fmus = fake_fmus(&dir);
        let ssp = dir.join(SSP_FILE);
        write_ssp(&ssp, &fmus, DEFAULT_SCENARIO).unwrap();
        (dir, ssp)
    }

    /// A copy of `ssp` with the entry `name` replaced by `text` (or removed if `None`).
    fn rewrite(ssp: &Path, name: &str, text: Option<&str>, out: &Path) {
        let mut archive = zip::ZipArchive::new(fs::File::open(ssp).unwrap()).unwrap();
        let mut zip = zip::ZipWriter::new(fs::File::create(out).unwrap());
        for i in 0..archive.len() {
            let entry = archive.by_index(i).unwrap();
            if entry.name().unwrap() != name {
                zip.raw_copy_file(entry).unwrap();
            }
        }
        if let Some(text) = text {
            zip.start_file(name, zip::write::SimpleFileOptions::default())
                .unwrap();
            zip.write_all(text.as_bytes()).unwrap();
        }
        zip.finish().unwrap();
    }

    fn ssd_text(ssp: &Path) -> String {
        let mut archive = open(ssp).unwrap();
        entry_text(&mut archive, SSD_FILE).unwrap().unwrap()
    }

    #[test]
    fn round_trip_gives_the_declared_system() {
        let (dir, ssp) = written("round-trip");
        let system = read_ssp(&ssp).unwrap();
        assert_eq!(system.name, SYSTEM_NAME);
        let components: Vec<_> = COMPONENTS
            .iter()
            .map(|c| SspComponent {
                name: c.name.to_owned(),
                source: component_source(c),
            })
            .collect();
        assert_eq!(system.components, components);
        let connections: Vec<_> = CONNECTIONS
            .iter()
            .map(|c| SspConnection {
                from: (c.from.0.to_owned(), c.from.1.to_owned()),
                to: (c.to.0.to_owned(), c.to.1.to_owned()),
            })
            .collect();
        assert_eq!(system.connections, connections);
        assert_eq!(
            system.default_parameter_set.as_deref(),
            Some(DEFAULT_SCENARIO)
        );
        assert_eq!(
            system.stop_time,
            Some(system::scenario(DEFAULT_SCENARIO).unwrap().stop_time)
        );
        assert_eq!(system.step_size, Some(crate::system::COMMUNICATION_STEP));

        // The bound set first, then the others in the order of SCENARIOS.
        assert_eq!(system.parameter_sets.len(), SCENARIOS.len());
        assert_eq!(system.parameter_sets[0].name, DEFAULT_SCENARIO);
        for scenario in SCENARIOS {
            let set = system
                .parameter_sets
                .iter()
                .find(|s| s.name == scenario.name)
                .unwrap_or_else(|| panic!("no parameter set {}", scenario.name));
            let expected: Vec<_> = scenario
                .settings
                .iter()
                .map(|s| SspParameter {
                    component: s.component.to_owned(),
                    name: s.name.to_owned(),
                    value: s.value.into(),
                })
                .collect();
            assert_eq!(set.values, expected, "scenario {}", scenario.name);
        }
        let others: Vec<_> = system.parameter_sets[1..].iter().map(|s| &s.name).collect();
        let expected: Vec<_> = SCENARIOS
            .iter()
            .map(|s| s.name)
            .filter(|n| *n != DEFAULT_SCENARIO)
            .collect();
        assert_eq!(others, expected);

        // The FMUs are stored as given.
        for c in &system.components {
            let out = extract_component(&ssp, &c.source, &dir.join("out")).unwrap();
            assert_eq!(out, dir.join("out").join(format!("{}.fmu", c.name)));
            assert_eq!(fs::read_to_string(out).unwrap(), format!("fake {}", c.name));
        }
        fs::remove_dir_all(dir).unwrap();
    }

    #[test]
    fn another_default_scenario_is_bound() {
        let dir = scratch("other-default");
        let fmus = fake_fmus(&dir);
        let ssp = dir.join(SSP_FILE);
        write_ssp(&ssp, &fmus, "variable-rigid").unwrap();
        let system = read_ssp(&ssp).unwrap();
        assert_eq!(
            system.default_parameter_set.as_deref(),
            Some("variable-rigid")
        );
        assert_eq!(system.stop_time, Some(22.5));
        assert!(
            write_ssp(&ssp, &fmus, "no-such-scenario")
                .unwrap_err()
                .0
                .contains("unknown scenario 'no-such-scenario'")
        );
        fs::remove_dir_all(dir).unwrap();
    }

    #[test]
    fn connectors_and_parameters_match_the_fmu_declarations() {
        let (dir, ssp) = written("declarations");
        let ssd: Ssd = quick_xml::de::from_str(&ssd_text(&ssp)).unwrap();
        assert_eq!(ssd.version, "1.0");
        let mut kinds = std::collections::HashMap::new();
        for c in ssd.system.elements.unwrap().components {
            let declarations = declarations(component(&c.name).unwrap().model_identifier).unwrap();
            let connectors = c.connectors.unwrap().connectors;
            assert!(!connectors.is_empty());
            for k in connectors {
                let v = find(&declarations, &c.name, &k.name).unwrap();
                assert_eq!(k.kind, v.causality.as_str(), "{}.{}", c.name, k.name);
                assert!(matches!(
                    v.causality,
                    Causality::Input | Causality::Output | Causality::Parameter
                ));
                let (ty, unit) = match (&k.real, &k.integer, &k.boolean) {
                    (Some(r), None, None) => (VarType::Real, r.unit.as_deref()),
                    (None, Some(_), None) => (VarType::Integer, None),
                    (None, None, Some(_)) => (VarType::Boolean, None),
                    _ => panic!("{}.{}: not exactly one type", c.name, k.name),
                };
                assert_eq!(ty, v.var_type, "{}.{}", c.name, k.name);
                if ty == VarType::Real {
                    assert_eq!(unit, v.unit, "{}.{}", c.name, k.name);
                }
                kinds.insert((c.name.clone(), k.name.clone()), v.causality);
            }
        }
        let system = read_ssp(&ssp).unwrap();
        for c in &system.connections {
            assert_eq!(kinds[&c.from], Causality::Output, "{:?}", c);
            assert_eq!(kinds[&c.to], Causality::Input, "{:?}", c);
        }
        // Every connected input is a connector, and no unconnected input is (FMPy needs a
        // connection for each input connector).
        let inputs = kinds.values().filter(|k| **k == Causality::Input).count();
        assert_eq!(inputs, CONNECTIONS.len());
        for set in &system.parameter_sets {
            for p in &set.values {
                let id = component(&p.component).unwrap().model_identifier;
                let declarations = declarations(id).unwrap();
                let v = find(&declarations, &p.component, &p.name).unwrap();
                assert_eq!(
                    v.causality,
                    Causality::Parameter,
                    "{}.{}",
                    p.component,
                    p.name
                );
                let ty = match p.value {
                    SspValue::Real(_) => VarType::Real,
                    SspValue::Integer(_) => VarType::Integer,
                    SspValue::Boolean(_) => VarType::Boolean,
                };
                assert_eq!(ty, v.var_type, "{}.{}", p.component, p.name);
                assert_eq!(
                    kinds.get(&(p.component.clone(), p.name.clone())),
                    Some(&Causality::Parameter),
                    "{}.{} is not a parameter connector",
                    p.component,
                    p.name
                );
            }
        }
        fs::remove_dir_all(dir).unwrap();
    }

    #[test]
    fn the_ssd_has_the_ssp_namespaces_and_units() {
        let (dir, ssp) = written("namespaces");
        let text = ssd_text(&ssp);
        check_root(SSD_FILE, &text, SSD_NAMESPACE, "SystemStructureDescription").unwrap();
        for (prefix, ns) in [
            ("ssd", SSD_NAMESPACE),
            ("ssc", SSC_NAMESPACE),
            ("ssv", SSV_NAMESPACE),
            ("ssb", SSB_NAMESPACE),
        ] {
            assert!(
                text.contains(&format!("xmlns:{prefix}=\"{ns}\"")),
                "{prefix}"
            );
        }
        assert!(text.contains("<ssc:Unit name=\"N.m\">"));
        assert!(text.contains(
            "<ssd:ParameterBinding type=\"application/x-ssp-parameter-set\" \
             source=\"resources/fixed-spring-damper.ssv\"/>"
        ));
        let ssd: Ssd = quick_xml::de::from_str(&text).unwrap();
        let defined: BTreeSet<String> = ssd
            .units
            .unwrap()
            .units
            .into_iter()
            .map(|u| u.name)
            .collect();
        for c in ssd.system.elements.unwrap().components {
            for k in c.connectors.unwrap().connectors {
                if let Some(unit) = k.real.and_then(|r| r.unit) {
                    assert!(defined.contains(&unit), "unit {unit} is not defined");
                }
            }
        }
        fs::remove_dir_all(dir).unwrap();
    }

    /// `^[a-zA-Z][a-zA-Z0-9_]*$`, the identifiers OMSimulator accepts as model, system
    /// and component names.
    fn is_plain_identifier(name: &str) -> bool {
        let mut chars = name.chars();
        chars.next().is_some_and(|c| c.is_ascii_alphabetic())
            && chars.all(|c| c.is_ascii_alphanumeric() || c == '_')
    }

    #[test]
    fn every_name_a_tool_takes_as_an_identifier_is_plain() {
        assert!(is_plain_identifier("robot_contact") && is_plain_identifier("a1"));
        for bad in ["robot-contact", "1robot", "", "_x", "a.b", "a b"] {
            assert!(!is_plain_identifier(bad), "{bad}");
        }
        for scenario in SCENARIOS {
            let text = system_structure(scenario.name).unwrap();
            let ssd: Ssd = quick_xml::de::from_str(&text).unwrap();
            let mut names = vec![ssd.name.clone(), ssd.system.name.clone()];
            let system = ssd.system;
            names.extend(
                system
                    .elements
                    .unwrap()
                    .components
                    .into_iter()
                    .map(|c| c.name),
            );
            for c in system.connections.unwrap().connections {
                names.extend(c.start_element);
                names.extend(c.end_element);
            }
            assert!(names.len() > 2 + COMPONENTS.len());
            for name in names {
                assert!(
                    is_plain_identifier(&name),
                    "'{name}' in the .ssd binding {} is not a plain identifier",
                    scenario.name
                );
            }
        }
    }

    #[test]
    fn the_default_experiment_carries_the_omsimulator_annotation() {
        let text = system_structure(DEFAULT_SCENARIO).unwrap();
        let ssd: Ssd = quick_xml::de::from_str(&text).unwrap();
        let experiment = ssd.default_experiment.expect("a DefaultExperiment");
        let annotation = &experiment.annotations.expect("annotated").annotations[0];
        assert_eq!(annotation.annotation_type, "org.openmodelica");
        let info = annotation
            .oms
            .as_ref()
            .and_then(|o| o.simulation_information.as_ref())
            .expect("oms:SimulationInformation");
        assert_eq!(info.result_file.as_deref(), Some("robot_contact_res.mat"));
        assert_eq!(info.logging_interval, Some(1e-3));
        assert!(
            text.contains("<ssd:DefaultExperiment startTime=\"0\" stopTime=\"2\">"),
            "{text}"
        );
    }

    #[test]
    fn a_missing_ssd_is_an_error() {
        let (dir, ssp) = written("missing-ssd");
        let broken = dir.join("broken.ssp");
        rewrite(&ssp, SSD_FILE, None, &broken);
        let e = read_ssp(&broken).unwrap_err().0;
        assert!(e.contains("no SystemStructure.ssd"), "{e}");
        fs::remove_dir_all(dir).unwrap();
    }

    #[test]
    fn a_connection_to_an_unknown_component_is_an_error() {
        let (dir, ssp) = written("unknown-component");
        let text = ssd_text(&ssp).replacen("endElement=\"environment\"", "endElement=\"wall\"", 1);
        let broken = dir.join("broken.ssp");
        rewrite(&ssp, SSD_FILE, Some(&text), &broken);
        let e = read_ssp(&broken).unwrap_err().0;
        assert!(
            e.contains("connection robot.tip.x -> wall.tip.x: no component named 'wall'"),
            "{e}"
        );
        fs::remove_dir_all(dir).unwrap();
    }

    #[test]
    fn a_connection_to_an_undeclared_connector_is_an_error() {
        let (dir, ssp) = written("unknown-connector");
        let text = ssd_text(&ssp).replacen("endConnector=\"tip.x\"", "endConnector=\"tip.z\"", 1);
        let broken = dir.join("broken.ssp");
        rewrite(&ssp, SSD_FILE, Some(&text), &broken);
        let e = read_ssp(&broken).unwrap_err().0;
        assert!(
            e.contains("component 'environment' has no connector 'tip.z'"),
            "{e}"
        );
        fs::remove_dir_all(dir).unwrap();
    }

    #[test]
    fn a_bad_version_is_an_error() {
        let (dir, ssp) = written("bad-version");
        let text = ssd_text(&ssp).replacen("version=\"1.0\" name=", "version=\"2.0\" name=", 1);
        let broken = dir.join("broken.ssp");
        rewrite(&ssp, SSD_FILE, Some(&text), &broken);
        let e = read_ssp(&broken).unwrap_err().0;
        assert!(e.contains("version '2.0' is not supported"), "{e}");
        fs::remove_dir_all(dir).unwrap();
    }

    #[test]
    fn a_wrong_namespace_is_an_error() {
        let (dir, ssp) = written("bad-namespace");
        let text = ssd_text(&ssp).replacen(SSD_NAMESPACE, "http://example.org/not-ssp", 1);
        let broken = dir.join("broken.ssp");
        rewrite(&ssp, SSD_FILE, Some(&text), &broken);
        let e = read_ssp(&broken).unwrap_err().0;
        assert!(e.contains("expected {http://ssp-standard.org/SSP1/"), "{e}");
        fs::remove_dir_all(dir).unwrap();
    }

    #[test]
    fn an_unknown_parameter_set_file_is_an_error() {
        let (dir, ssp) = written("unknown-ssv");
        let text = ssd_text(&ssp).replacen(
            "source=\"resources/fixed-spring-damper.ssv\"",
            "source=\"resources/nope.ssv\"",
            1,
        );
        let broken = dir.join("broken.ssp");
        rewrite(&ssp, SSD_FILE, Some(&text), &broken);
        let e = read_ssp(&broken).unwrap_err().0;
        assert!(
            e.contains("the parameter set 'resources/nope.ssv' is not in the archive"),
            "{e}"
        );
        fs::remove_dir_all(dir).unwrap();
    }

    #[test]
    fn a_parameter_of_an_unknown_component_is_an_error() {
        let (dir, ssp) = written("unknown-parameter");
        let file = parameter_set_path("fixed-rigid");
        let mut archive = open(&ssp).unwrap();
        let text = entry_text(&mut archive, &file).unwrap().unwrap().replacen(
            "name=\"robot.tool.kind\"",
            "name=\"arm.tool.kind\"",
            1,
        );
        let broken = dir.join("broken.ssp");
        rewrite(&ssp, &file, Some(&text), &broken);
        let e = read_ssp(&broken).unwrap_err().0;
        assert!(
            e.contains("resources/fixed-rigid.ssv: parameter 'arm.tool.kind' names no component"),
            "{e}"
        );
        fs::remove_dir_all(dir).unwrap();
    }

    #[test]
    fn extracting_a_missing_component_is_an_error() {
        let (dir, ssp) = written("extract-missing");
        let e = extract_component(&ssp, "resources/nope.fmu", &dir)
            .unwrap_err()
            .0;
        assert!(
            e.contains("'resources/nope.fmu' is not in the archive"),
            "{e}"
        );
        fs::remove_dir_all(dir).unwrap();
    }

    #[test]
    fn the_system_tables_match_the_declarations() {
        check_system().unwrap();
    }
}
