//! Reading a parameter mapping.

use super::{MappingEntry, ParameterMapping};
use crate::SspError;
use crate::schema::{attr, ssc, ssm};
use crate::ssc::read_linear;
use crate::xml::Element;

/// Reads an `ssm:ParameterMapping` element (the root of a `.ssm`, or inline in a
/// binding).
pub(crate) fn read_mapping(mapping: &Element) -> Result<ParameterMapping, SspError> {
    mapping.check_root(ssm::PARAMETER_MAPPING)?;
    let mut entries = Vec::new();
    for entry in
        mapping.children_among(&[ssm::MAPPING_ENTRY, ssc::ANNOTATIONS, ssm::ANNOTATIONS])?
    {
        if !entry.is(ssm::MAPPING_ENTRY) {
            continue;
        }
        let mut transformation = None;
        for t in entry.children() {
            if t.name() == ssc::LINEAR_TRANSFORMATION.name {
                transformation = Some(read_linear(&t)?);
            } else if t.name() != ssc::ANNOTATIONS.name {
                return Err(t.error(
                    "is not supported in a parameter mapping (only ssc:LinearTransformation is)",
                ));
            }
        }
        entries.push(MappingEntry {
            source: entry.required(attr::SOURCE)?.to_owned(),
            target: entry.required(attr::TARGET)?.to_owned(),
            transformation,
            at: entry.origin(),
        });
    }
    Ok(ParameterMapping {
        entries,
        at: mapping.origin(),
    })
}
