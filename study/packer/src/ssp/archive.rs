//! The `.ssp` zip: the SSD at its root, the FMUs and the parameter sets under
//! `resources/`, written beside the target and renamed into place only when complete.

use super::{component_source, parameter_set, parameter_set_path, system_structure};
use crate::PackError;
use contact_system::{COMPONENTS, SCENARIOS};
use ssp_format::Document;
use ssp_format::names::SSD_FILE;
use std::fs;
use std::io::Write;
use std::path::Path;

/// Writes the system as an SSP: `SystemStructure.ssd` binding `default_scenario`'s
/// parameter set, `resources/<id>.fmu` copied from `fmu_dir`, and `resources/<scenario>.ssv`
/// for every scenario.
pub fn write_ssp(path: &Path, fmu_dir: &Path, default_scenario: &str) -> Result<(), PackError> {
    let ssd = system_structure(default_scenario)?.to_xml();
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
        sets.push((
            parameter_set_path(scenario.name),
            parameter_set(scenario)?.to_xml(),
        ));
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
