//! Archives from someone else, through the master: an `.fmu` or `.ssp` that would write
//! outside its extraction folder, holds an entry twice, or a modelDescription that is huge
//! or not XML, is refused with a clear error (the rules themselves are fmu-archive's, each
//! tested there).

mod common;

use common::fmu_dir;
use cosim_engine::ssp::load::{SspOptions, load};
use cosim_engine::system::System;
use cosim_engine::system::SystemSpec;
use std::fs;
use std::io::{Read, Write};
use std::path::{Path, PathBuf};
use zip::write::SimpleFileOptions;

/// A copy of `fmu` in `dir` with `extra` entries added and `replace` ones replaced.
fn fmu_with(fmu: &Path, dir: &Path, entries: &[(&str, &[u8], SimpleFileOptions)]) -> PathBuf {
    let out = dir.join(fmu.file_name().unwrap());
    let mut from = zip::ZipArchive::new(fs::File::open(fmu).unwrap()).unwrap();
    let mut zip = zip::ZipWriter::new(fs::File::create(&out).unwrap());
    for i in 0..from.len() {
        let e = from.by_index(i).unwrap();
        let name: String = e.name().unwrap().to_string();
        if !entries.iter().any(|(n, _, _)| *n == name) {
            zip.raw_copy_file(e).unwrap();
        }
    }
    for (name, bytes, options) in entries {
        zip.start_file(*name, *options).unwrap();
        zip.write_all(bytes).unwrap();
    }
    zip.finish().unwrap();
    out
}

fn load_error(fmu: &Path) -> String {
    let mut spec = cosim::paper::system(&fmu_dir());
    spec.components[2].1 = fmu.to_path_buf();
    match System::load(&spec) {
        Ok(_) => panic!("{} was accepted", fmu.display()),
        Err(e) => e.0,
    }
}

#[test]
fn an_fmu_entry_that_climbs_out_is_refused_and_nothing_is_written_outside() {
    let dir = tempfile::tempdir().unwrap();
    // Unique, so that its absence in the temporary directory means something.
    let escapee = format!("escapee-{}-{}.txt", std::process::id(), line!());
    let name = format!("../{escapee}");
    let fmu = fmu_with(
        &fmu_dir().join("controller.fmu"),
        dir.path(),
        &[(&name, b"out", SimpleFileOptions::default())],
    );
    let e = load_error(&fmu);
    assert!(e.contains("not a valid FMU archive"), "{e}");
    assert!(e.contains(&name) && e.contains("'..'"), "{e}");
    assert!(!std::env::temp_dir().join(&escapee).exists());
    assert!(!dir.path().parent().unwrap().join(&escapee).exists());
}

#[test]
fn an_ssp_holding_an_entry_twice_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let ssp = fmu_dir().join(fmu_packer::ssp::SSP_FILE);
    let mut text = String::new();
    zip::ZipArchive::new(fs::File::open(&ssp).unwrap())
        .unwrap()
        .by_name(ssp_format::names::SSD_FILE)
        .unwrap()
        .read_to_string(&mut text)
        .unwrap();
    // A second SSD under a name of the same length, then renamed in the bytes: the zip
    // crate cannot write a duplicate entry itself.
    let decoy = "SystemStructure.ssX";
    let copy = fmu_with(
        &ssp,
        dir.path(),
        &[(decoy, b"<not-the-system/>", SimpleFileOptions::default())],
    );
    let mut bytes = fs::read(&copy).unwrap();
    let (from, to) = (decoy.as_bytes(), ssp_format::names::SSD_FILE.as_bytes());
    let mut i = 0;
    while i + from.len() <= bytes.len() {
        if &bytes[i..i + from.len()] == from {
            bytes[i..i + from.len()].copy_from_slice(to);
        }
        i += 1;
    }
    fs::write(&copy, bytes).unwrap();
    let e = match load(&copy, &SspOptions::default()) {
        Ok(_) => panic!("accepted"),
        Err(e) => e.0,
    };
    assert!(
        e.contains("SystemStructure.ssd") && e.contains("twice"),
        "{e}"
    );
}

#[test]
fn a_huge_model_description_is_refused_unparsed() {
    let dir = tempfile::tempdir().unwrap();
    let fmu = fmu_dir().join("controller.fmu");
    let mut md = String::new();
    zip::ZipArchive::new(fs::File::open(&fmu).unwrap())
        .unwrap()
        .by_name("modelDescription.xml")
        .unwrap()
        .read_to_string(&mut md)
        .unwrap();
    // Valid XML padded past the master's 64 MiB, stored so that no ratio rule is the
    // reason.
    let at = md.find("<ModelVariables>").unwrap();
    md.insert_str(at, &" ".repeat(65 << 20));
    let stored = SimpleFileOptions::default().compression_method(zip::CompressionMethod::Stored);
    let big = fmu_with(
        &fmu,
        dir.path(),
        &[("modelDescription.xml", md.as_bytes(), stored)],
    );
    let e = load_error(&big);
    assert!(
        e.contains("modelDescription.xml has 68") && e.contains("more than the 67108864"),
        "{e}"
    );
}

#[test]
fn a_model_description_that_is_not_xml_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let fmu = fmu_with(
        &fmu_dir().join("controller.fmu"),
        dir.path(),
        &[(
            "modelDescription.xml",
            b"\x00\x01 this is not XML",
            SimpleFileOptions::default(),
        )],
    );
    let e = load_error(&fmu);
    assert!(e.contains("invalid modelDescription.xml"), "{e}");
}

/// The capability flags and the version the master relies on are read, not assumed.
#[test]
fn an_fmu_of_another_version_or_twice_against_its_flags_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let fmu = fmu_dir().join("controller.fmu");
    let mut md = String::new();
    zip::ZipArchive::new(fs::File::open(&fmu).unwrap())
        .unwrap()
        .by_name("modelDescription.xml")
        .unwrap()
        .read_to_string(&mut md)
        .unwrap();
    let v3 = fmu_with(
        &fmu,
        dir.path(),
        &[(
            "modelDescription.xml",
            md.replacen("fmiVersion=\"2.0\"", "fmiVersion=\"3.0\"", 1)
                .as_bytes(),
            SimpleFileOptions::default(),
        )],
    );
    let e = load_error(&v3);
    assert!(
        e.contains("fmiVersion \"3.0\": the master runs FMI 2.0 Co-Simulation FMUs"),
        "{e}"
    );
    let sub = dir.path().join("once");
    fs::create_dir(&sub).unwrap();
    assert!(md.contains("canBeInstantiatedOnlyOncePerProcess=\"false\""));
    let once = fmu_with(
        &fmu,
        &sub,
        &[(
            "modelDescription.xml",
            md.replacen(
                "canBeInstantiatedOnlyOncePerProcess=\"false\"",
                "canBeInstantiatedOnlyOncePerProcess=\"true\"",
                1,
            )
            .as_bytes(),
            SimpleFileOptions::default(),
        )],
    );
    let spec = SystemSpec {
        components: vec![("first".into(), once.clone()), ("second".into(), once)],
        connections: Vec::new(),
    };
    let e = match System::load(&spec) {
        Ok(_) => panic!("accepted"),
        Err(e) => e.0,
    };
    assert!(
        e.contains("components 'first' and 'second' are the same FMU")
            && e.contains("canBeInstantiatedOnlyOncePerProcess"),
        "{e}"
    );
}
