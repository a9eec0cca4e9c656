//! Reading units and linear transformations.

use super::Unit;
use crate::schema::{attr, ssc};
use crate::xml::Element;
use crate::{Affine, SspError};

/// The `ssc:Unit` children of a `Units` element.
pub(crate) fn read_units(units: &Element) -> Result<Vec<Unit>, SspError> {
    units
        .children_among(&[ssc::UNIT])?
        .iter()
        .map(read_unit)
        .collect()
}

fn read_unit(element: &Element) -> Result<Unit, SspError> {
    let mut unit = Unit {
        at: element.origin(),
        ..Unit::si(element.required(attr::NAME)?, [0; 8])
    };
    for base in element.children() {
        if base.name() != ssc::BASE_UNIT.name {
            return Err(base.unsupported());
        }
        for (i, symbol) in attr::BASE_UNITS.iter().enumerate() {
            unit.exponents[i] = base.integer(symbol)?.unwrap_or(0);
        }
        unit.factor = base.real(attr::FACTOR)?.unwrap_or(1.0);
        unit.offset = base.real(attr::OFFSET)?.unwrap_or(0.0);
        if unit.factor == 0.0 {
            return Err(base.error("factor=\"0\": a unit's factor must not be zero"));
        }
    }
    Ok(unit)
}

/// An `ssc:LinearTransformation` (a connection's or a mapping entry's): factor 1 and
/// offset 0 where an attribute is absent.
pub(crate) fn read_linear(element: &Element) -> Result<Affine, SspError> {
    Ok(Affine {
        factor: element.real(attr::FACTOR)?.unwrap_or(1.0),
        offset: element.real(attr::OFFSET)?.unwrap_or(0.0),
    })
}
