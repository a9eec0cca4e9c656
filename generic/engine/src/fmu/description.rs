//! An FMU's modelDescription.xml read as a file from someone else: its size, then the
//! bounds of `xml-bounds` (no DTD, no entity but XML's own; elements, attributes and
//! depth), and only then fmi-rs's parser, which allows DTDs and builds a whole tree (so a
//! DTD's entities would be expanded and a document of 64 MiB of empty elements would take
//! over a gigabyte).

use fmi_rs::model_description::fmi2::ModelDescription;
use std::path::Path;

/// The largest modelDescription.xml the master parses: one of ten thousand variables is
/// a few MB, and the whole file is held in memory while it is parsed.
pub const MAX_MODEL_DESCRIPTION_BYTES: u64 = xml_bounds::UNTRUSTED.bytes;

/// Reads and parses `path`, the modelDescription.xml of an extracted FMU; the reason it
/// is refused otherwise (without the file's name, which the caller adds).
pub fn read(path: &Path) -> Result<ModelDescription, String> {
    let bytes = std::fs::metadata(path).map(|m| m.len()).unwrap_or(0);
    if bytes > MAX_MODEL_DESCRIPTION_BYTES {
        return Err(format!(
            "modelDescription.xml has {bytes} bytes, more than the {MAX_MODEL_DESCRIPTION_BYTES} the master reads"
        ));
    }
    let text =
        std::fs::read_to_string(path).map_err(|e| format!("invalid modelDescription.xml: {e}"))?;
    xml_bounds::check(&text, &xml_bounds::UNTRUSTED)
        .map_err(|e| format!("modelDescription.xml refused unparsed: {e}"))?;
    // Within the bounds: fmi-rs's own parse (DTD allowed there, but there is none now).
    match fmi_rs::model_description::peek_fmi_version(path) {
        Ok(version) if version == "2.0" => {}
        Ok(version) => {
            return Err(format!(
                "fmiVersion \"{version}\": the master runs FMI 2.0 Co-Simulation FMUs"
            ));
        }
        Err(e) => return Err(format!("invalid modelDescription.xml: {e}")),
    }
    // fmi-rs 0.3.4 looks for the unit definitions under `UnitDefintions` (sic) and so
    // never finds FMI 2.0's `UnitDefinitions`; renamed for its parser, the units a
    // parameter set's values are converted to are there.
    let text = text
        .replace("<UnitDefinitions", "<UnitDefintions")
        .replace("</UnitDefinitions", "</UnitDefintions");
    ModelDescription::from_string(&text).map_err(|e| format!("invalid modelDescription.xml: {e}"))
}
