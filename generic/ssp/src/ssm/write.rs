//! Writing a parameter mapping.

use super::ParameterMapping;
use crate::schema::{SSC, SSM, VERSION, attr, ssm};
use crate::ssc::linear_node;
use crate::xml::Node;

/// The `ssm:ParameterMapping` element of `mapping`; `root` declares `ssc:` too (an SSD,
/// where an inline mapping sits, declares `ssc:` but not `ssm:`).
pub(crate) fn mapping_node(mapping: &ParameterMapping, root: bool) -> Node {
    let mut node = Node::new(ssm::PARAMETER_MAPPING).declaring(SSM);
    if root {
        node = node.declaring(SSC);
    }
    node.attribute(attr::VERSION, VERSION)
        .children(mapping.entries.iter().map(|entry| {
            Node::new(ssm::MAPPING_ENTRY)
                .attribute(attr::SOURCE, &entry.source)
                .attribute(attr::TARGET, &entry.target)
                .children(entry.transformation.as_ref().map(linear_node))
        }))
}
