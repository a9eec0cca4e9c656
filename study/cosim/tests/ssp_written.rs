//! The packer's SSP read back by the master (`cosim_engine::ssp`, which reads each document
//! with `ssp_format`'s reader, the one reader of the project): the declared system, every
//! scenario's parameter set, the binding, the step, and what a broken SSD is refused for. The FMUs are stand-ins: reading an SSP does not
//! open its FMUs.

use contact_system::{COMMUNICATION_STEP, COMPONENTS, SCENARIOS, scenario};
use cosim_engine::ssp::Ssp;
use fmu_packer::ssp::{DEFAULT_SCENARIO, SSP_FILE, write_ssp};
use ssp_format::names::{SSD_FILE, SSD_NAMESPACE};
use std::fs;
use std::io::{Read, Write};
use std::path::{Path, PathBuf};

/// An SSP written by the packer around stand-in FMUs, binding `default`.
fn written(dir: &Path, default: &str) -> PathBuf {
    let fmus = dir.join("fmus");
    fs::create_dir_all(&fmus).unwrap();
    for c in COMPONENTS {
        fs::write(
            fmus.join(format!("{}.fmu", c.model_identifier)),
            format!("fake {}", c.model_identifier),
        )
        .unwrap();
    }
    let ssp = dir.join(SSP_FILE);
    write_ssp(&ssp, &fmus, default).unwrap();
    ssp
}

fn ssd_text(ssp: &Path) -> String {
    let mut text = String::new();
    zip::ZipArchive::new(fs::File::open(ssp).unwrap())
        .unwrap()
        .by_name(SSD_FILE)
        .unwrap()
        .read_to_string(&mut text)
        .unwrap();
    text
}

/// A copy of `ssp` with the SSD replaced by `text` (or removed).
fn with_ssd(ssp: &Path, text: Option<&str>) -> PathBuf {
    let out = ssp.with_file_name("broken.ssp");
    let mut from = zip::ZipArchive::new(fs::File::open(ssp).unwrap()).unwrap();
    let mut zip = zip::ZipWriter::new(fs::File::create(&out).unwrap());
    for i in 0..from.len() {
        let e = from.by_index(i).unwrap();
        if e.name().unwrap() != SSD_FILE {
            zip.raw_copy_file(e).unwrap();
        }
    }
    if let Some(text) = text {
        zip.start_file(SSD_FILE, zip::write::SimpleFileOptions::default())
            .unwrap();
        zip.write_all(text.as_bytes()).unwrap();
    }
    zip.finish().unwrap();
    out
}

fn read_error(ssp: &Path) -> String {
    match Ssp::read(ssp) {
        Ok(_) => panic!("{} was accepted", ssp.display()),
        Err(e) => e.0,
    }
}

#[test]
fn round_trip_gives_the_declared_system() {
    let dir = tempfile::tempdir().unwrap();
    let ssp = written(dir.path(), DEFAULT_SCENARIO);
    let system = Ssp::read(&ssp).unwrap();
    assert_eq!(system.name, fmu_packer::ssp::SYSTEM_NAME);
    let components: Vec<(&str, &str)> = system
        .components
        .iter()
        .map(|c| (c.name.as_str(), c.source.as_str()))
        .collect();
    let sources: Vec<String> = COMPONENTS
        .iter()
        .map(fmu_packer::ssp::component_source)
        .collect();
    let expected: Vec<(&str, &str)> = COMPONENTS
        .iter()
        .zip(&sources)
        .map(|(c, s)| (c.name, s.as_str()))
        .collect();
    assert_eq!(components, expected);
    let connections: Vec<_> = system
        .connections
        .iter()
        .map(|c| (c.from.clone(), c.to.clone(), c.conversion.is_identity()))
        .collect();
    let expected: Vec<_> = contact_system::connections()
        .map(|c| (c.from.clone(), c.to.clone(), true))
        .collect();
    assert_eq!(connections, expected);
    assert_eq!(system.system_bindings.len(), 1);
    assert_eq!(system.system_bindings[0].name, DEFAULT_SCENARIO);
    assert_eq!(
        system.stop_time,
        Some(scenario(DEFAULT_SCENARIO).unwrap().stop_time)
    );
    assert_eq!(system.step_size, Some(COMMUNICATION_STEP));
    // Every scenario's set, by name, holds its settings in order with their types.
    assert_eq!(system.parameter_set_files.len(), SCENARIOS.len());
    for s in SCENARIOS {
        let set = system.parameter_set(s.name).unwrap();
        let read: Vec<_> = set
            .parameters
            .iter()
            .map(|p| (p.name.clone(), p.value.clone()))
            .collect();
        let expected: Vec<_> = s
            .settings()
            .iter()
            .map(|x| (format!("{}.{}", x.component, x.name), x.value.into()))
            .collect();
        assert_eq!(read, expected, "scenario {}", s.name);
    }
}

#[test]
fn another_default_scenario_is_bound() {
    let dir = tempfile::tempdir().unwrap();
    let system = Ssp::read(&written(dir.path(), "variable-rigid")).unwrap();
    assert_eq!(system.system_bindings[0].name, "variable-rigid");
    assert_eq!(system.stop_time, Some(22.5));
}

#[test]
fn a_broken_ssd_is_refused_naming_what_is_wrong() {
    let dir = tempfile::tempdir().unwrap();
    let ssp = written(dir.path(), DEFAULT_SCENARIO);
    let text = ssd_text(&ssp);
    let e = read_error(&with_ssd(&ssp, None));
    assert!(e.contains("no SystemStructure.ssd"), "{e}");
    let e = read_error(&with_ssd(
        &ssp,
        Some(&text.replacen("endElement=\"environment\"", "endElement=\"wall\"", 1)),
    ));
    assert!(
        e.contains("endElement=\"wall\": no component of that name"),
        "{e}"
    );
    let e = read_error(&with_ssd(
        &ssp,
        Some(&text.replacen("version=\"1.0\" name=", "version=\"2.0\" name=", 1)),
    ));
    assert!(e.contains("version=\"2.0\" is not supported"), "{e}");
    let e = read_error(&with_ssd(
        &ssp,
        Some(&text.replacen(SSD_NAMESPACE, "http://example.org/not-ssp", 1)),
    ));
    assert!(
        e.contains("found namespace http://example.org/not-ssp"),
        "{e}"
    );
    let e = read_error(&with_ssd(
        &ssp,
        Some(&text.replacen(
            "source=\"resources/fixed-spring-damper.ssv\"",
            "source=\"resources/nope.ssv\"",
            1,
        )),
    ));
    assert!(
        e.contains("the parameter set 'resources/nope.ssv' is not in the archive"),
        "{e}"
    );
}
