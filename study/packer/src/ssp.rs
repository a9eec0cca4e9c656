//! The system as an SSP 1.0 package (System Structure and Parameterization, Modelica
//! Association): `SystemStructure.ssd` with the three FMU components, their connectors and
//! the connections of MODEL.md §6, the three FMUs under `resources/`, and one `.ssv`
//! parameter set per scenario of MODEL.md §7.
//!
//! Everything written comes from [`contact_system`] (components, connections, scenarios) and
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
use contact_system::{self as system, COMPONENTS, Component, SCENARIOS, Scenario, connections};
use fmi_export::{Causality, VarType, Variable};
use fmi_values::Value;
use serde::{Deserialize, Serialize};
use std::collections::BTreeSet;
use std::fs;
use std::io::Write;
use std::path::Path;

use ssp_format::names::{FMU_MIME_TYPE, OMS_ANNOTATION_TYPE, PARAMETER_SET_MIME_TYPE};
pub use ssp_format::names::{
    OMS_NAMESPACE, SSB_NAMESPACE, SSC_NAMESPACE, SSD_FILE, SSD_NAMESPACE, SSV_NAMESPACE,
};
/// File name of the package `package()` writes.
pub const SSP_FILE: &str = "robot-contact.ssp";
/// Name of the system structure and of its system: a plain identifier, since tools take
/// it as one (OMSimulator refuses a model named `robot-contact`: "not a valid ident").
pub const SYSTEM_NAME: &str = "robot_contact";
/// The scenario the `.ssd` binds unless the caller chooses another.
pub const DEFAULT_SCENARIO: &str = "fixed-spring-damper";

// ---------------------------------------------------------------------------------------
// XML structures (serde + quick-xml)
//
// The serializer writes names as given, so each element is renamed to its prefixed name
// for writing; quick-xml's deserializer matches local names, so reading uses the bare name
// (the tests read what was written this way; the master's reader is `cosim_engine::ssp`).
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

/// The variable declarations of the FMU whose modelIdentifier is `model_identifier`: any
/// FMU of the registry, test-only ones included (a system may put one in a component's
/// place).
pub fn declarations(model_identifier: &str) -> Result<Vec<Variable>, PackError> {
    crate::model(model_identifier)
        .map(|m| (m.variables)())
        .ok_or_else(|| {
            PackError(format!(
                "no FMU has the modelIdentifier '{model_identifier}'"
            ))
        })
}

/// The default communication step of the system: the smallest default step of its
/// components' FMUs.
fn default_step_size() -> Result<f64, PackError> {
    COMPONENTS.iter().try_fold(f64::INFINITY, |step, c| {
        let m = crate::model(c.model_identifier).ok_or_else(|| {
            PackError(format!(
                "component {}: no FMU has the modelIdentifier '{}'",
                c.name, c.model_identifier
            ))
        })?;
        Ok(step.min(m.info.default_step_size))
    })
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

/// Checks `system`'s tables against the FMUs' declarations: every connection goes from an
/// output to an input of the same type, every scenario setting names a parameter of its
/// value's type, and every value is finite.
pub fn check_system() -> Result<(), PackError> {
    for connection in connections() {
        let (from, output) = (&*connection.from.0, &*connection.from.1);
        let (to, input) = (&*connection.to.0, &*connection.to.1);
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
        for setting in &scenario.settings() {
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
            if variable.var_type != setting.value.ty() {
                return Err(PackError(format!(
                    "{}: is a {}, the scenario gives a {}",
                    at(),
                    variable.var_type.as_str(),
                    setting.value.ty().as_str()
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
    let inputs: BTreeSet<&str> = connections()
        .filter(|c| c.to.0 == component.name)
        .map(|c| &*c.to.1)
        .collect();
    let parameters: BTreeSet<&str> = SCENARIOS
        .iter()
        .flat_map(|s| s.settings())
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
    let connections = connections()
        .map(|c| SsdConnection {
            start_element: Some(c.from.0.to_string()),
            start_connector: c.from.1.to_string(),
            end_element: Some(c.to.0.to_string()),
            end_connector: c.to.1.to_string(),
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
            elements: Some(Elements { components }),
            connections: Some(Connections { connections }),
            annotations: Some(oms_annotations(OmsSimulationInformation {
                fixed_step_master: Some(OmsFixedStepMaster {
                    description: Some("oms-ma".to_owned()),
                    step_size: Some(default_step_size()?),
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
    for setting in &scenario.settings() {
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
            scenario.family,
            scenario.tool_kind(),
            scenario.stop_time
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

#[cfg(test)]
mod tests {
    use super::*;
    use std::io::Read;
    use std::path::PathBuf;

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

    fn ssd_text(ssp: &Path) -> String {
        let mut text = String::new();
        zip::ZipArchive::new(fs::File::open(ssp).unwrap())
            .unwrap()
            .by_name(SSD_FILE)
            .unwrap()
            .read_to_string(&mut text)
            .unwrap();
        text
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
        let ssd: Ssd = quick_xml::de::from_str(&ssd_text(&ssp)).unwrap();
        for c in ssd.system.connections.unwrap().connections {
            let from = (c.start_element.clone().unwrap(), c.start_connector.clone());
            let to = (c.end_element.clone().unwrap(), c.end_connector.clone());
            assert_eq!(kinds[&from], Causality::Output, "{from:?}");
            assert_eq!(kinds[&to], Causality::Input, "{to:?}");
        }
        // Every connected input is a connector, and no unconnected input is (FMPy needs a
        // connection for each input connector).
        let inputs = kinds.values().filter(|k| **k == Causality::Input).count();
        assert_eq!(inputs, connections().count());
        // Every parameter a scenario's set writes is a parameter of its FMU, of its type,
        // and a parameter connector.
        for p in SCENARIOS.iter().flat_map(|s| s.settings()) {
            let id = component(p.component).unwrap().model_identifier;
            let declarations = declarations(id).unwrap();
            let v = find(&declarations, p.component, p.name).unwrap();
            assert_eq!(
                v.causality,
                Causality::Parameter,
                "{}.{}",
                p.component,
                p.name
            );
            assert_eq!(p.value.ty(), v.var_type, "{}.{}", p.component, p.name);
            assert_eq!(
                kinds.get(&(p.component.to_owned(), p.name.to_owned())),
                Some(&Causality::Parameter),
                "{}.{} is not a parameter connector",
                p.component,
                p.name
            );
        }
        fs::remove_dir_all(dir).unwrap();
    }

    #[test]
    fn the_ssd_has_the_ssp_namespaces_and_units() {
        let (dir, ssp) = written("namespaces");
        let text = ssd_text(&ssp);
        assert!(text.contains(&format!(
            "<ssd:SystemStructureDescription xmlns:ssd=\"{SSD_NAMESPACE}\""
        )));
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

    /// The SSD writer describes a component from any FMU of the registry: the test-only
    /// fault FMU in the environment's place has the environment's tip inputs and force
    /// outputs as connectors; an FMU the registry lacks is refused.
    #[test]
    fn a_test_only_fmu_can_take_a_components_place() {
        let stand_in = Component {
            name: "environment",
            model_identifier: "fault",
        };
        let names: Vec<String> = connectors_of(&stand_in)
            .unwrap()
            .into_iter()
            .map(|c| format!("{} {}", c.kind, c.name))
            .collect();
        assert_eq!(
            names,
            [
                "input tip.x",
                "input tip.y",
                "input tip.vx",
                "input tip.vy",
                "output force.fx",
                "output force.fy",
                "output steps",
                "output armed",
            ]
        );
        let unknown = Component {
            name: "environment",
            model_identifier: "nonesuch",
        };
        assert!(connectors_of(&unknown).is_err());
    }

    #[test]
    fn the_system_tables_match_the_declarations() {
        check_system().unwrap();
    }
}
