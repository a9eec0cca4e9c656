//! The SSP's documents as `ssp_format`'s model, built from the study's tables and the
//! FMUs' declarations: the system structure binding one scenario, and each scenario's
//! parameter set.

use super::declarations::{check_system, component, declarations, find};
use super::{SYSTEM_NAME, component_source, parameter_set_path};
use crate::PackError;
use contact_system::{self as system, COMPONENTS, Component, SCENARIOS, Scenario, connections};
use fmi_export::{Causality, VarType, Variable};
use fmi_values::Value;
use ssp_format::Origin;
use ssp_format::oms::{FixedStepMaster, SimulationInformation};
use ssp_format::ssc::Unit;
use ssp_format::ssd::{
    self, ConnectorKind, ConnectorType, DefaultExperiment, ParameterBinding, Source,
    SystemStructure,
};
use ssp_format::ssv::{Parameter, ParameterSet};
use std::collections::BTreeSet;

/// Spacing of the rows OMSimulator writes (s): the grid of the statistics.
const RESULT_INTERVAL: f64 = contact_system::SAMPLE_INTERVAL;

/// The description OMSimulator gives its fixed-step master algorithm.
const OMS_FIXED_STEP_DESCRIPTION: &str = "oms-ma";

/// The system structure, binding the parameter set of `default_scenario`.
pub fn system_structure(default_scenario: &str) -> Result<SystemStructure, PackError> {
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
    let components = COMPONENTS
        .iter()
        .map(|component| {
            Ok(ssd::Component {
                name: component.name.to_owned(),
                source: component_source(component),
                connectors: connectors_of(component)?,
                parameter_bindings: Vec::new(),
                at: Origin::default(),
            })
        })
        .collect::<Result<Vec<_>, PackError>>()?;
    let unit_names = components
        .iter()
        .flat_map(|c| &c.connectors)
        .filter_map(|c| c.unit.as_deref());
    let units = unit_definitions(unit_names)?;
    let connections = connections()
        .map(|c| ssd::Connection {
            start: (c.from.0.to_string(), c.from.1.to_string()),
            end: (c.to.0.to_string(), c.to.1.to_string()),
            transformation: None,
            suppress_unit_conversion: false,
            at: Origin::default(),
        })
        .collect();
    Ok(SystemStructure {
        name: SYSTEM_NAME.to_owned(),
        system: ssd::System {
            name: SYSTEM_NAME.to_owned(),
            parameter_bindings: vec![ParameterBinding {
                values: Source::File {
                    path: parameter_set_path(default.name),
                    at: Origin::default(),
                },
                mapping: None,
                prefix: None,
                at: Origin::default(),
            }],
            components,
            connections,
            simulation_information: Some(SimulationInformation {
                fixed_step_master: Some(FixedStepMaster {
                    description: Some(OMS_FIXED_STEP_DESCRIPTION.to_owned()),
                    step_size: Some(default_step_size()?),
                }),
                ..SimulationInformation::default()
            }),
            at: Origin::default(),
        },
        units,
        default_experiment: Some(DefaultExperiment {
            start_time: Some(0.0),
            stop_time: Some(default.stop_time),
            // OMSimulator reads its result settings here and warns of "wrong/deprecated
            // content" when the annotation is missing.
            simulation_information: Some(SimulationInformation {
                result_file: Some(format!("{SYSTEM_NAME}_res.mat")),
                logging_interval: Some(RESULT_INTERVAL),
                fixed_step_master: None,
            }),
        }),
        at: Origin::default(),
    })
}

/// The parameter set of `scenario`: its settings with hierarchical
/// `<component>.<variable>` names, for a binding on the system, each Real in the unit its
/// FMU declares.
pub fn parameter_set(scenario: &Scenario) -> Result<ParameterSet, PackError> {
    let mut parameters = Vec::new();
    for setting in &scenario.settings() {
        let declarations = declarations(component(setting.component)?.model_identifier)?;
        let variable = find(&declarations, setting.component, setting.name)?;
        parameters.push(Parameter {
            name: format!("{}.{}", setting.component, setting.name),
            value: setting.value.into(),
            unit: match setting.value {
                Value::Real(_) => variable.unit.map(str::to_owned),
                Value::Integer(_) | Value::Boolean(_) => None,
            },
            at: Origin::default(),
        });
    }
    let units = unit_definitions(parameters.iter().filter_map(|p| p.unit.as_deref()))?;
    Ok(ParameterSet {
        name: scenario.name.to_owned(),
        description: Some(format!(
            "docs/model.md §7: {:?} family, tool kind {}, stop time {} s",
            scenario.family,
            scenario.tool_kind(),
            scenario.stop_time
        )),
        parameters,
        units,
        at: Origin::default(),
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

/// The connector of a declared input, output or parameter.
fn connector_of(variable: &Variable) -> Option<ssd::Connector> {
    let kind = match variable.causality {
        Causality::Input => ConnectorKind::Input,
        Causality::Output => ConnectorKind::Output,
        Causality::Parameter => ConnectorKind::Parameter,
        _ => return None,
    };
    let (connector_type, unit) = match variable.var_type {
        VarType::Real => (ConnectorType::Real, variable.unit.map(str::to_owned)),
        VarType::Integer => (ConnectorType::Integer, None),
        VarType::Boolean => (ConnectorType::Boolean, None),
    };
    Some(ssd::Connector {
        name: variable.name.to_owned(),
        kind,
        connector_type: Some(connector_type),
        unit,
        at: Origin::default(),
    })
}

/// The connectors of `component`: its connected inputs, all its outputs and the parameters
/// some scenario sets, in the FMU's declaration order.
pub(super) fn connectors_of(component: &Component) -> Result<Vec<ssd::Connector>, PackError> {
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
        .filter_map(connector_of)
        .collect())
}

/// The definitions of the units `names`, from the FMUs' unit table, sorted by name.
fn unit_definitions<'a>(names: impl IntoIterator<Item = &'a str>) -> Result<Vec<Unit>, PackError> {
    let names: BTreeSet<&str> = names.into_iter().collect();
    names
        .into_iter()
        .map(|name| {
            let unit = fmi_export::units::find(name).ok_or_else(|| {
                PackError(format!("unit '{name}' is not in the FMUs' unit table"))
            })?;
            Ok(Unit::si(
                unit.name,
                [unit.kg, unit.m, unit.s, 0, 0, 0, 0, unit.rad],
            ))
        })
        .collect()
}
