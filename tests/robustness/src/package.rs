//! FMU archives made by the tests: the fault FMU (built and packaged like the packer does
//! it for the real FMUs) and copies of a packaged FMU with one defect.

use crate::{target_dir, workspace_root};
use fmi_export::Model;
use std::io::{Read, Write};
use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::OnceLock;

/// Builds the fault FMU's shared library (`cargo build --release -p fmu-fault --features
/// export`) and packages it as `<target>/robustness/fault.fmu` with the modelDescription.xml
/// the layer's generator writes for it. Once per test process.
pub fn fault_fmu() -> PathBuf {
    static BUILT: OnceLock<PathBuf> = OnceLock::new();
    BUILT.get_or_init(build_fault_fmu).clone()
}

fn build_fault_fmu() -> PathBuf {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".to_owned());
    let output = Command::new(cargo)
        .current_dir(workspace_root())
        .args([
            "build",
            "--release",
            "--locked",
            "-q",
            "-p",
            "fmu-fault",
            "--features",
            "export",
        ])
        .output()
        .expect("running cargo");
    assert!(
        output.status.success(),
        "cargo build -p fmu-fault failed:\n{}",
        String::from_utf8_lossy(&output.stderr)
    );
    let library = target_dir().join("release").join("libfault.so");
    let library = std::fs::read(&library).unwrap_or_else(|e| panic!("{}: {e}", library.display()));
    let (xml, _guid) =
        fmi_export::model_description::generate(&fault::Fault::INFO, &fault::Fault::variables())
            .expect("the fault FMU's modelDescription.xml");
    let dir = target_dir().join("robustness");
    std::fs::create_dir_all(&dir).expect("target/robustness");
    let path = dir.join("fault.fmu");
    write_archive(
        &path,
        &[
            ("modelDescription.xml".to_owned(), xml.into_bytes()),
            ("binaries/linux64/fault.so".to_owned(), library),
        ],
    );
    path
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
