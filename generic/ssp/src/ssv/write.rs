//! Writing a parameter set.

use super::{ParameterSet, value_tag};
use crate::schema::{SSC, SSV, VERSION, attr, ssv};
use crate::ssc::units_node;
use crate::xml::Node;
use fmi_values::{AnyValue, Value};

/// The `ssv:ParameterSet` element of `set`; `root` declares the namespaces it uses (a set
/// inline in an SSD has them from the SSD's root).
pub(crate) fn set_node(set: &ParameterSet, root: bool) -> Node {
    let mut node = Node::new(ssv::PARAMETER_SET);
    if root {
        node = node.declaring(SSV).declaring(SSC);
    }
    let parameters = set.parameters.iter().map(|p| {
        let value = Node::new(value_tag(p.value.ty()));
        let value = match &p.value {
            AnyValue::Scalar(Value::Real(x)) => value
                .attribute(attr::VALUE, x)
                .optional(attr::UNIT, p.unit.as_ref()),
            AnyValue::Scalar(Value::Integer(i)) => value.attribute(attr::VALUE, i),
            AnyValue::Scalar(Value::Boolean(b)) => value.attribute(attr::VALUE, b),
            AnyValue::String(text) => value.attribute(attr::VALUE, text),
        };
        Node::new(ssv::PARAMETER)
            .attribute(attr::NAME, &p.name)
            .child(value)
    });
    let node = node
        .attribute(attr::VERSION, VERSION)
        .attribute(attr::NAME, &set.name)
        .optional(attr::DESCRIPTION, set.description.as_ref())
        // ssv:Parameters is written even when it is empty.
        .child(Node::new(ssv::PARAMETERS).children(parameters));
    units_node(node, ssv::UNITS, &set.units)
}
