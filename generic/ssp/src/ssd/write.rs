//! Writing a system structure description. The root declares the namespaces an SSD's
//! elements use (`ssm:` excepted: an inline mapping declares it itself).

use super::{
    Component, Connection, Connector, ConnectorType, ParameterBinding, Source, SystemStructure,
};
use crate::names::{FMU_MIME_TYPE, PARAMETER_MAPPING_MIME_TYPE, PARAMETER_SET_MIME_TYPE};
use crate::schema::{OMS, SSB, SSC, SSD, SSV, VERSION, attr, ssd};
use crate::ssc::{linear_node, units_node};
use crate::xml::Node;
use crate::{oms, ssm, ssv};

pub(super) fn ssd_node(structure: &SystemStructure) -> Node {
    let system = &structure.system;
    let system_node = oms::node(
        Node::new(ssd::SYSTEM)
            .attribute(attr::NAME, &system.name)
            .wrapped(
                ssd::PARAMETER_BINDINGS,
                system.parameter_bindings.iter().map(binding_node),
            )
            .wrapped(ssd::ELEMENTS, system.components.iter().map(component_node))
            .wrapped(
                ssd::CONNECTIONS,
                system.connections.iter().map(connection_node),
            ),
        ssd::ANNOTATIONS,
        system.simulation_information.as_ref(),
    );
    let root = Node::new(ssd::SYSTEM_STRUCTURE_DESCRIPTION)
        .declaring(SSD)
        .declaring(SSC)
        .declaring(SSV)
        .declaring(SSB)
        .declaring(OMS)
        .attribute(attr::VERSION, VERSION)
        .attribute(attr::NAME, &structure.name)
        .child(system_node);
    let root = units_node(root, ssd::UNITS, &structure.units);
    root.children(structure.default_experiment.as_ref().map(|experiment| {
        oms::node(
            Node::new(ssd::DEFAULT_EXPERIMENT)
                .optional(attr::START_TIME, experiment.start_time)
                .optional(attr::STOP_TIME, experiment.stop_time),
            ssd::ANNOTATIONS,
            experiment.simulation_information.as_ref(),
        )
    }))
}

fn component_node(component: &Component) -> Node {
    Node::new(ssd::COMPONENT)
        .attribute(attr::NAME, &component.name)
        .attribute(attr::TYPE, FMU_MIME_TYPE)
        .attribute(attr::SOURCE, &component.source)
        .wrapped(
            ssd::CONNECTORS,
            component.connectors.iter().map(connector_node),
        )
        .wrapped(
            ssd::PARAMETER_BINDINGS,
            component.parameter_bindings.iter().map(binding_node),
        )
}

fn connector_node(connector: &Connector) -> Node {
    Node::new(ssd::CONNECTOR)
        .attribute(attr::NAME, &connector.name)
        .attribute(attr::KIND, connector.kind)
        .children(connector.connector_type.map(|ty| {
            Node::new(ty.tag()).optional(
                attr::UNIT,
                connector
                    .unit
                    .as_ref()
                    .filter(|_| ty == ConnectorType::Real),
            )
        }))
}

fn connection_node(connection: &Connection) -> Node {
    Node::new(ssd::CONNECTION)
        .attribute(attr::START_ELEMENT, &connection.start.0)
        .attribute(attr::START_CONNECTOR, &connection.start.1)
        .attribute(attr::END_ELEMENT, &connection.end.0)
        .attribute(attr::END_CONNECTOR, &connection.end.1)
        .optional(
            attr::SUPPRESS_UNIT_CONVERSION,
            connection.suppress_unit_conversion.then_some(true),
        )
        .children(connection.transformation.as_ref().map(linear_node))
}

fn binding_node(binding: &ParameterBinding) -> Node {
    let node = Node::new(ssd::PARAMETER_BINDING).attribute(attr::TYPE, PARAMETER_SET_MIME_TYPE);
    let node = match &binding.values {
        Source::File { path, .. } => node.attribute(attr::SOURCE, path),
        Source::Inline(_) => node,
    };
    let node = node.optional(attr::PREFIX, binding.prefix.as_ref());
    let node = match &binding.values {
        Source::File { .. } => node,
        Source::Inline(set) => {
            node.child(Node::new(ssd::PARAMETER_VALUES).child(ssv::set_node(set, false)))
        }
    };
    node.children(binding.mapping.as_ref().map(|mapping| {
        let reference =
            Node::new(ssd::PARAMETER_MAPPING).attribute(attr::TYPE, PARAMETER_MAPPING_MIME_TYPE);
        match mapping {
            Source::File { path, .. } => reference.attribute(attr::SOURCE, path),
            Source::Inline(mapping) => reference.child(ssm::mapping_node(mapping, false)),
        }
    }))
}
