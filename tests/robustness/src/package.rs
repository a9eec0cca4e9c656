//! FMU archives made by the tests: the fault FMU (built and packaged by the packer) and
//! copies of a packaged FMU with one defect.

use std::io::{Read, Write};
use std::path::{Path, PathBuf};

/// The fault FMU, a test-only FMU of the registry: built and packaged by the packer like
/// the paper's (`fmu_tests::fmu_file`), once per test process.
pub fn fault_fmu() -> PathBuf {
    fmu_tests::fmu_file("fault")
}

/// Every entry (name, content) of a zip archive.
pub fn read_archive(path: &Path) -> Vec<(String, Vec<u8>)> {
    let file = std::fs::File::open(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut zip = zip::ZipArchive::new(file).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    (0..zip.len())
        .map(|i| {
            let mut entry = zip.by_index(i).expect("zip entry");
            let mut bytes = Vec::new();
            entry.read_to_end(&mut bytes).expect("zip entry content");
            (
                entry.name().expect("a UTF-8 entry name").into_owned(),
                bytes,
            )
        })
        .collect()
}

/// Writes a zip archive of `entries`, atomically (several test processes may write the
/// same file).
pub fn write_archive(path: &Path, entries: &[(String, Vec<u8>)]) {
    let partial = path.with_extension(format!("partial.{}", std::process::id()));
    let file = std::fs::File::create(&partial).expect("archive file");
    let mut zip = zip::ZipWriter::new(file);
    let options = zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated)
        .unix_permissions(0o755);
    for (name, bytes) in entries {
        zip.start_file(name.as_str(), options).expect("zip entry");
        zip.write_all(bytes).expect("zip write");
    }
    zip.finish().expect("zip finish");
    std::fs::rename(&partial, path).expect("rename archive");
}

/// A copy of the FMU `src` at `dst` with each entry passed through `edit` (None drops it).
pub fn repackage(src: &Path, dst: &Path, edit: impl Fn(&str, Vec<u8>) -> Option<Vec<u8>>) {
    let entries: Vec<(String, Vec<u8>)> = read_archive(src)
        .into_iter()
        .filter_map(|(name, bytes)| edit(&name, bytes).map(|b| (name, b)))
        .collect();
    write_archive(dst, &entries);
}

/// The `guid="..."` attribute of a modelDescription.xml.
pub fn guid_of_xml(xml: &str) -> String {
    let start = xml.find("guid=\"").expect("a guid attribute") + 6;
    let end = start + xml[start..].find('"').expect("closing quote");
    xml[start..end].to_owned()
}
