//! Reading a system structure description. What SSP 1.0 allows and this model does not
//! hold (nested systems, signal dictionaries, components other than FMUs, Model Exchange,
//! connections to the system's own connectors, mapping transformations other than linear,
//! sources outside the archive) is refused with the element and its line.

use super::{
    Component, Connection, Connector, ConnectorKind, ConnectorType, DefaultExperiment,
    ParameterBinding, Source, System, SystemStructure,
};
use crate::names::{FMU_MIME_TYPE, PARAMETER_MAPPING_MIME_TYPE, PARAMETER_SET_MIME_TYPE};
use crate::schema::{MODEL_EXCHANGE, SOURCE_BASE_SSD, attr, ssc, ssd};
use crate::ssc::{read_linear, read_units};
use crate::xml::Element;
use crate::{SspError, oms, ssm, ssv};

pub(super) fn read_ssd(root: &Element) -> Result<SystemStructure, SspError> {
    root.check_root(ssd::SYSTEM_STRUCTURE_DESCRIPTION)?;
    let mut system = None;
    let mut units = Vec::new();
    let mut default_experiment = None;
    for child in root.children_among(&[
        ssd::SYSTEM,
        ssd::ENUMERATIONS,
        ssd::UNITS,
        ssc::ENUMERATIONS,
        ssc::UNITS,
        ssd::DEFAULT_EXPERIMENT,
        ssd::ANNOTATIONS,
        ssc::ANNOTATIONS,
    ])? {
        if child.is(ssd::SYSTEM) {
            system = Some(read_system(&child)?);
        } else if child.name() == ssd::UNITS.name {
            units = read_units(&child)?;
        } else if child.is(ssd::DEFAULT_EXPERIMENT) {
            default_experiment = Some(read_default_experiment(&child)?);
        }
    }
    Ok(SystemStructure {
        name: root.required(attr::NAME)?.to_owned(),
        system: system.ok_or_else(|| root.error("has no <System>"))?,
        units,
        default_experiment,
        at: root.origin(),
    })
}

fn read_default_experiment(element: &Element) -> Result<DefaultExperiment, SspError> {
    let mut simulation_information = None;
    for annotations in element.children().filter(|c| c.is(ssd::ANNOTATIONS)) {
        simulation_information = simulation_information.or(oms::read(&annotations)?);
    }
    Ok(DefaultExperiment {
        start_time: element.real(attr::START_TIME)?,
        stop_time: element.real(attr::STOP_TIME)?,
        simulation_information,
    })
}

fn read_system(element: &Element) -> Result<System, SspError> {
    let mut system = System {
        name: element.required(attr::NAME)?.to_owned(),
        parameter_bindings: Vec::new(),
        components: Vec::new(),
        connections: Vec::new(),
        simulation_information: None,
        at: element.origin(),
    };
    for child in element.children_among(&[
        ssd::CONNECTORS,
        ssd::ELEMENT_GEOMETRY,
        ssd::PARAMETER_BINDINGS,
        ssd::ELEMENTS,
        ssd::CONNECTIONS,
        ssd::SIGNAL_DICTIONARIES,
        ssd::SYSTEM_GEOMETRY,
        ssd::GRAPHICAL_ELEMENTS,
        ssd::ANNOTATIONS,
    ])? {
        if child.is(ssd::SIGNAL_DICTIONARIES) && child.children().next().is_some() {
            return Err(child.error("signal dictionaries are not supported"));
        } else if child.is(ssd::PARAMETER_BINDINGS) {
            system.parameter_bindings = read_bindings(&child)?;
        } else if child.is(ssd::ELEMENTS) {
            for element in child.children() {
                let component = read_element(&element)?;
                if system.components.iter().any(|c| c.name == component.name) {
                    return Err(
                        element.error(format!("component '{}' is declared twice", component.name))
                    );
                }
                system.components.push(component);
            }
        } else if child.is(ssd::CONNECTIONS) {
            for connection in child.children_among(&[ssd::CONNECTION])? {
                system.connections.push(read_connection(&connection)?);
            }
        } else if child.is(ssd::ANNOTATIONS) {
            system.simulation_information = system.simulation_information.or(oms::read(&child)?);
        }
    }
    Ok(system)
}

/// An archive path from a URI relative to the SSD at the archive's root.
fn archive_path(element: &Element, uri: &str) -> Result<String, SspError> {
    if uri.contains("://") || uri.starts_with('/') {
        return Err(element.error(format!(
            "source=\"{uri}\": only paths inside the archive are supported"
        )));
    }
    Ok(uri.trim_start_matches("./").to_owned())
}

/// An element of `ssd:Elements`: an FMU component, or a refusal of what else it can be.
fn read_element(element: &Element) -> Result<Component, SspError> {
    if element.is(ssd::SYSTEM) {
        return Err(element.error(format!(
            "nested system '{}' is not supported (flatten it into one system of FMUs)",
            element.attribute(attr::NAME).unwrap_or("")
        )));
    }
    if element.is(ssd::SIGNAL_DICTIONARY_REFERENCE) {
        return Err(element.error("signal dictionaries are not supported"));
    }
    if !element.is(ssd::COMPONENT) {
        return Err(element.unsupported());
    }
    let name = element.required(attr::NAME)?.to_owned();
    let what = |m: String| element.error(format!("component '{name}': {m}"));
    let mime = element.attribute(attr::TYPE).unwrap_or(FMU_MIME_TYPE);
    if mime != FMU_MIME_TYPE {
        return Err(what(format!(
            "type '{mime}' is not supported (only FMUs, {FMU_MIME_TYPE})"
        )));
    }
    if element.attribute(attr::IMPLEMENTATION) == Some(MODEL_EXCHANGE) {
        return Err(what(format!(
            "implementation '{MODEL_EXCHANGE}' is not supported (the master runs Co-Simulation FMUs)"
        )));
    }
    let mut component = Component {
        source: archive_path(element, element.required(attr::SOURCE)?)?,
        name,
        connectors: Vec::new(),
        parameter_bindings: Vec::new(),
        at: element.origin(),
    };
    for child in element.children_among(&[
        ssd::CONNECTORS,
        ssd::ELEMENT_GEOMETRY,
        ssd::PARAMETER_BINDINGS,
        ssd::ANNOTATIONS,
    ])? {
        if child.is(ssd::CONNECTORS) {
            for c in child.children_among(&[ssd::CONNECTOR])? {
                let connector = read_connector(&c)?;
                if component
                    .connectors
                    .iter()
                    .any(|k| k.name == connector.name)
                {
                    return Err(
                        c.error(format!("connector '{}' is declared twice", connector.name))
                    );
                }
                component.connectors.push(connector);
            }
        } else if child.is(ssd::PARAMETER_BINDINGS) {
            component.parameter_bindings = read_bindings(&child)?;
        }
    }
    Ok(component)
}

fn read_connector(element: &Element) -> Result<Connector, SspError> {
    let name = element.required(attr::NAME)?.to_owned();
    let kind = element.required(attr::KIND)?;
    let kind = ConnectorKind::ALL
        .into_iter()
        .find(|k| k.as_str() == kind)
        .ok_or_else(|| {
            element.error(format!(
                "connector '{name}': kind '{kind}' is not SSP 1.0's"
            ))
        })?;
    let mut connector = Connector {
        name,
        kind,
        connector_type: None,
        unit: None,
        at: element.origin(),
    };
    for child in element.children() {
        if [ssd::CONNECTOR_GEOMETRY.name, ssd::ANNOTATIONS.name].contains(&child.name()) {
            continue;
        }
        let ty = ConnectorType::ALL
            .into_iter()
            .find(|t| t.tag().name == child.name())
            .ok_or_else(|| child.unsupported())?;
        if ty == ConnectorType::Real {
            connector.unit = child.attribute(attr::UNIT).map(str::to_owned);
        }
        connector.connector_type = Some(ty);
    }
    Ok(connector)
}

fn read_connection(element: &Element) -> Result<Connection, SspError> {
    let end = |element_attr: &str, connector_attr: &str| {
        let connector = element.required(connector_attr)?.to_owned();
        let Some(component) = element.attribute(element_attr) else {
            return Err(element.error(format!(
                "connects the system's own connector '{connector}', which is not supported (connect components directly)"
            )));
        };
        Ok((component.to_owned(), connector))
    };
    let start = end(attr::START_ELEMENT, attr::START_CONNECTOR)?;
    let end = end(attr::END_ELEMENT, attr::END_CONNECTOR)?;
    let mut transformation = None;
    for child in element.children() {
        let name = child.name();
        if name == ssc::LINEAR_TRANSFORMATION.name {
            transformation = Some(read_linear(&child)?);
        } else if [
            ssc::BOOLEAN_MAPPING_TRANSFORMATION.name,
            ssc::INTEGER_MAPPING_TRANSFORMATION.name,
            ssc::ENUMERATION_MAPPING_TRANSFORMATION.name,
        ]
        .contains(&name)
        {
            return Err(child.error(format!(
                "{}.{} -> {}.{}: only linear transformations are supported on a connection",
                start.0, start.1, end.0, end.1
            )));
        } else if ![ssd::CONNECTION_GEOMETRY.name, ssd::ANNOTATIONS.name].contains(&name) {
            return Err(child.unsupported());
        }
    }
    Ok(Connection {
        start,
        end,
        transformation,
        suppress_unit_conversion: element
            .boolean(attr::SUPPRESS_UNIT_CONVERSION)?
            .unwrap_or(false),
        at: element.origin(),
    })
}

/// The bindings of a `ParameterBindings` element, in document order.
fn read_bindings(bindings: &Element) -> Result<Vec<ParameterBinding>, SspError> {
    bindings
        .children_among(&[ssd::PARAMETER_BINDING])?
        .iter()
        .map(read_binding)
        .collect()
}

fn read_binding(binding: &Element) -> Result<ParameterBinding, SspError> {
    let mime = binding
        .attribute(attr::TYPE)
        .unwrap_or(PARAMETER_SET_MIME_TYPE);
    if mime != PARAMETER_SET_MIME_TYPE {
        return Err(binding.error(format!(
            "type '{mime}' is not supported (only {PARAMETER_SET_MIME_TYPE})"
        )));
    }
    if let Some(base) = binding.attribute(attr::SOURCE_BASE)
        && base != SOURCE_BASE_SSD
    {
        return Err(binding.error(format!(
            "sourceBase=\"{base}\" is not supported (only sources relative to the SSD)"
        )));
    }
    let mut inline = None;
    let mut mapping = None;
    for child in binding.children_among(&[
        ssd::PARAMETER_VALUES,
        ssd::PARAMETER_MAPPING,
        ssd::ANNOTATIONS,
    ])? {
        if child.is(ssd::PARAMETER_VALUES) {
            let set = child
                .children()
                .next()
                .ok_or_else(|| child.error("holds no ssv:ParameterSet"))?;
            inline = Some(ssv::read_set(&set)?);
        } else if child.is(ssd::PARAMETER_MAPPING) {
            mapping = Some(read_mapping_reference(&child)?);
        }
    }
    let values = match (binding.attribute(attr::SOURCE), inline) {
        (Some(source), None) => Source::File {
            path: archive_path(binding, source)?,
            at: binding.origin(),
        },
        (None, Some(set)) => Source::Inline(set),
        (Some(_), Some(_)) => return Err(binding.error("has both a source and inline values")),
        (None, None) => return Err(binding.error("has neither a source nor inline values")),
    };
    Ok(ParameterBinding {
        values,
        mapping,
        prefix: binding.attribute(attr::PREFIX).map(str::to_owned),
        at: binding.origin(),
    })
}

/// An `ssd:ParameterMapping`: its source, or the `ssm:ParameterMapping` inside it.
fn read_mapping_reference(element: &Element) -> Result<Source<ssm::ParameterMapping>, SspError> {
    let mime = element
        .attribute(attr::TYPE)
        .unwrap_or(PARAMETER_MAPPING_MIME_TYPE);
    if mime != PARAMETER_MAPPING_MIME_TYPE {
        return Err(element.error(format!(
            "type '{mime}' is not supported (only {PARAMETER_MAPPING_MIME_TYPE})"
        )));
    }
    match element.attribute(attr::SOURCE) {
        Some(source) => Ok(Source::File {
            path: archive_path(element, source)?,
            at: element.origin(),
        }),
        None => {
            let inline = element
                .children()
                .next()
                .ok_or_else(|| element.error("has neither a source nor an inline mapping"))?;
            Ok(Source::Inline(ssm::read_mapping(&inline)?))
        }
    }
}
