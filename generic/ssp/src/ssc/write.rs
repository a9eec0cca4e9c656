//! Writing units and linear transformations.

use super::Unit;
use crate::Affine;
use crate::schema::{Tag, attr, ssc};
use crate::xml::Node;

/// `wrapper` holding an `ssc:Unit` for each of `units` (nothing when there are none): the
/// exponents that are not 0, the factor unless 1 and the offset unless 0.
pub(crate) fn units_node(parent: Node, wrapper: Tag, units: &[Unit]) -> Node {
    parent.wrapped(
        wrapper,
        units.iter().map(|unit| {
            let mut base = Node::new(ssc::BASE_UNIT);
            for (symbol, exponent) in attr::BASE_UNITS.iter().zip(unit.exponents) {
                base = base.optional(symbol, (exponent != 0).then_some(exponent));
            }
            base = base
                .optional(attr::FACTOR, (unit.factor != 1.0).then_some(unit.factor))
                .optional(attr::OFFSET, (unit.offset != 0.0).then_some(unit.offset));
            Node::new(ssc::UNIT)
                .attribute(attr::NAME, &unit.name)
                .child(base)
        }),
    )
}

/// An `ssc:LinearTransformation`.
pub(crate) fn linear_node(transformation: &Affine) -> Node {
    Node::new(ssc::LINEAR_TRANSFORMATION)
        .attribute(attr::FACTOR, transformation.factor)
        .attribute(attr::OFFSET, transformation.offset)
}
