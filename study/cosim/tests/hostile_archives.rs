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

/// The modelDescription.xml of the packaged FMU `name`.
fn model_description(name: &str) -> String {
    let mut md = String::new();
    zip::ZipArchive::new(fs::File::open(fmu_dir().join(name)).unwrap())
        .unwrap()
        .by_name("modelDescription.xml")
        .unwrap()
        .read_to_string(&mut md)
        .unwrap();
    md
}

/// The controller FMU with its modelDescription.xml replaced by `md`, in `dir`.
fn controller_with_description(dir: &Path, md: &str) -> PathBuf {
    fmu_with(
        &fmu_dir().join("controller.fmu"),
        dir,
        &[(
            "modelDescription.xml",
            md.as_bytes(),
            SimpleFileOptions::default(),
        )],
    )
}

/// The temporary folders the master extracts into: none may be left by a refusal.
fn extraction_folders() -> Vec<PathBuf> {
    fs::read_dir(std::env::temp_dir())
        .unwrap()
        .filter_map(|e| e.ok())
        .map(|e| e.path())
        .filter(|p| {
            p.is_dir()
                && p.file_name()
                    .is_some_and(|n| n.to_string_lossy().starts_with(".tmp"))
        })
        .collect()
}

#[test]
fn a_model_identifier_that_is_a_path_is_refused_and_nothing_outside_is_loaded() {
    let dir = tempfile::tempdir().unwrap();
    // A library outside the FMU that the identifier points at: it must never be loaded.
    let evil = dir.path().join("evil");
    fs::create_dir(&evil).unwrap();
    fs::copy(fmu_dir().join("controller.fmu"), evil.join("unused.fmu")).unwrap();
    let md = model_description("controller.fmu");
    for identifier in [
        "../../../../evil/controller",
        "/abs/controller",
        "controller/../controller",
        "2controller",
    ] {
        let sub = tempfile::tempdir_in(dir.path()).unwrap();
        let fmu = controller_with_description(
            sub.path(),
            &md.replace(
                "modelIdentifier=\"controller\"",
                &format!("modelIdentifier=\"{identifier}\""),
            ),
        );
        let e = load_error(&fmu);
        assert!(
            e.contains(&format!(
                "modelIdentifier=\"{identifier}\" is not a C identifier"
            )),
            "{identifier}: {e}"
        );
    }
}

#[test]
fn a_cut_or_foreign_binary_is_refused_by_name_without_a_signal() {
    let dir = tempfile::tempdir().unwrap();
    let fmu = fmu_dir().join("controller.fmu");
    let mut binary = Vec::new();
    let entry = format!(
        "binaries/{}/controller{}",
        cosim_engine::fmu::PLATFORM,
        fmi_rs_extension()
    );
    zip::ZipArchive::new(fs::File::open(&fmu).unwrap())
        .unwrap()
        .by_name(&entry)
        .unwrap()
        .read_to_end(&mut binary)
        .unwrap();
    let before = extraction_folders();
    let cases: [(&str, &[u8], &str); 3] = [
        ("cut", &binary[..4096], "is cut or corrupt"),
        (
            "text",
            b"#!/bin/sh\necho a text file, not a library\n",
            "it is not a shared library",
        ),
        ("empty", b"", "it is not a shared library"),
    ];
    for (what, bytes, expected) in cases {
        let sub = dir.path().join(what);
        fs::create_dir(&sub).unwrap();
        let bad = fmu_with(&fmu, &sub, &[(&entry, bytes, SimpleFileOptions::default())]);
        let e = load_error(&bad);
        assert!(
            e.contains(&format!("cannot load {entry}: ")) && e.contains(expected),
            "{what}: {e}"
        );
    }
    // Other tests of this process extract FMUs at the same time: a folder left by this
    // one is a new one holding one of its refused binaries.
    let left: Vec<PathBuf> = extraction_folders()
        .into_iter()
        .filter(|f| !before.contains(f))
        .filter(|f| {
            fs::read(f.join(&entry)).is_ok_and(|b| cases.iter().any(|(_, bytes, _)| b == *bytes))
        })
        .collect();
    assert_eq!(
        left,
        Vec::<PathBuf>::new(),
        "a refused FMU left its extracted files"
    );
}

/// A library that the checks pass but the loader refuses: its reason is in the message.
#[cfg(target_os = "linux")]
#[test]
fn the_loaders_own_reason_is_in_every_load_failure() {
    let dir = tempfile::tempdir().unwrap();
    let fmu = fmu_dir().join("controller.fmu");
    let entry = format!(
        "binaries/{}/controller{}",
        cosim_engine::fmu::PLATFORM,
        fmi_rs_extension()
    );
    // A complete library of this machine that needs a library that is nowhere: the
    // loader refuses it, naming the missing one.
    let mut binary = Vec::new();
    zip::ZipArchive::new(fs::File::open(&fmu).unwrap())
        .unwrap()
        .by_name(&entry)
        .unwrap()
        .read_to_end(&mut binary)
        .unwrap();
    let needed = b"libgcc_s.so.1";
    let at = binary
        .windows(needed.len())
        .position(|w| w == needed)
        .expect("the controller library needs libgcc_s.so.1");
    binary[at..at + needed.len()].copy_from_slice(b"libnowhere.so");
    let bad = fmu_with(
        &fmu,
        dir.path(),
        &[(&entry, &binary, SimpleFileOptions::default())],
    );
    let e = load_error(&bad);
    assert!(
        e.contains(&format!("cannot load {entry}: the loader said: "))
            && e.contains("libnowhere.so"),
        "{e}"
    );
}

fn fmi_rs_extension() -> &'static str {
    if cfg!(windows) {
        ".dll"
    } else if cfg!(target_vendor = "apple") {
        ".dylib"
    } else {
        ".so"
    }
}

#[test]
fn a_dtd_or_an_entity_in_a_model_description_is_refused_unexpanded() {
    let dir = tempfile::tempdir().unwrap();
    let md = model_description("controller.fmu");
    // The billion laughs in small: expanded, it would be gigabytes.
    let mut dtd = String::from("<!DOCTYPE fmiModelDescription [\n<!ENTITY a0 \"lol\">\n");
    for i in 1..10 {
        dtd.push_str(&format!(
            "<!ENTITY a{i} \"{}\">\n",
            format!("&a{};", i - 1).repeat(10)
        ));
    }
    dtd.push_str("]>\n");
    let at = md.find("<fmiModelDescription").unwrap();
    let mut bomb = md.clone();
    bomb.insert_str(at, &dtd);
    let bomb = bomb.replacen("description=\"", "description=\"&a9;", 1);
    let sub = dir.path().join("dtd");
    fs::create_dir(&sub).unwrap();
    let e = load_error(&controller_with_description(&sub, &bomb));
    assert!(
        e.contains("modelDescription.xml refused unparsed: line 2: has a DTD"),
        "{e}"
    );
    let sub = dir.path().join("entity");
    fs::create_dir(&sub).unwrap();
    let e = load_error(&controller_with_description(
        &sub,
        &md.replacen("<ModelVariables>", "<ModelVariables>&e;", 1),
    ));
    assert!(e.contains("entity reference &e;"), "{e}");
}

#[test]
fn a_model_description_of_too_many_elements_is_refused_before_it_is_parsed() {
    let dir = tempfile::tempdir().unwrap();
    let md = model_description("controller.fmu");
    let at = md.find("<ModelVariables>").unwrap();
    let mut many = md.clone();
    many.insert_str(at, &"<Category name=\"x\"/>".repeat(600_000));
    let e = load_error(&controller_with_description(dir.path(), &many));
    assert!(e.contains("more than 500000 elements"), "{e}");
}
