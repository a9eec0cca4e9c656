//! The readers a stranger's files meet before anything else is parsed or loaded, fed
//! random mutations of the real files (proptest, fixed seeds, bounded cases):
//!
//! * `xml_bounds::check` (the bounds of every modelDescription.xml and SSP document) on
//!   the packaged modelDescription.xml and SystemStructure.ssd with DTDs, entities, tags
//!   and cuts put in at random: an answer, never a panic; what it accepts is within the
//!   bounds, and fmi-rs's or ssp-format's parser then answers too;
//! * the shared-library check before dlopen (`cosim_engine::fmu::binary::check_library`)
//!   on an FMU's binary cut at random lengths and with random bytes in its headers: an
//!   answer, never a panic or a signal, and a cut library is never accepted.

use proptest::prelude::*;
use proptest::test_runner::{Config, RngSeed, TestRunner};
use ssp_format::Document;
use ssp_format::ssd::SystemStructure;
use std::io::Read;

fn entry(archive: &std::path::Path, name: &str) -> Vec<u8> {
    let mut bytes = Vec::new();
    zip::ZipArchive::new(std::fs::File::open(archive).unwrap())
        .unwrap()
        .by_name(name)
        .unwrap()
        .read_to_end(&mut bytes)
        .unwrap();
    bytes
}

fn runner(cases: u32) -> TestRunner {
    TestRunner::new(Config {
        cases,
        failure_persistence: None,
        rng_seed: RngSeed::Fixed(25),
        ..Config::default()
    })
}

/// What is put into a document at random places.
const PIECES: [&str; 14] = [
    "<!DOCTYPE fmiModelDescription [<!ENTITY e \"xxxxxxxxxx\">]>",
    "&e;",
    "&lt;",
    "&#65;",
    "&#xFFFFFFFF;",
    "<a>",
    "</a>",
    "<b x='1' y='2'/>",
    "\"",
    "<",
    ">",
    "<!--",
    "]]>",
    "<?xml version=\"1.0\"?>",
];

fn mutated(text: &str, edits: &[(prop::sample::Index, usize)], cut: prop::sample::Index) -> String {
    let mut s = text.to_owned();
    for (at, piece) in edits {
        let mut i = at.index(s.len() + 1);
        while !s.is_char_boundary(i) {
            i -= 1;
        }
        s.insert_str(i, PIECES[piece % PIECES.len()]);
    }
    let mut end = cut.index(s.len() + 1).max(s.len() * 9 / 10);
    while !s.is_char_boundary(end) {
        end -= 1;
    }
    s.truncate(end);
    s
}

fn edits() -> impl Strategy<Value = (Vec<(prop::sample::Index, usize)>, prop::sample::Index)> {
    (
        prop::collection::vec((any::<prop::sample::Index>(), 0usize..64), 0..6),
        any::<prop::sample::Index>(),
    )
}

#[test]
fn mutated_model_descriptions_are_answered_and_bounded() {
    let dist = robustness::dist();
    for fmu in ["robot", "controller", "environment"] {
        let text = String::from_utf8(entry(
            &dist.join(format!("{fmu}.fmu")),
            "modelDescription.xml",
        ))
        .unwrap();
        runner(200)
            .run(&edits(), |(edits, cut)| {
                let s = mutated(&text, &edits, cut);
                if let Ok(counts) = xml_bounds::check(&s, &xml_bounds::UNTRUSTED) {
                    prop_assert!(counts.elements <= xml_bounds::UNTRUSTED.elements);
                    // No DTD a parser would see: a `<!DOCTYPE` the bounds pass is inside a
                    // comment or a malformed tag, never a declaration.
                    prop_assert!(!matches!(
                        roxmltree::Document::parse(&s),
                        Err(roxmltree::Error::DtdDetected)
                    ));
                    // Within the bounds, fmi-rs's parser answers (it allows DTDs; there
                    // is none left).
                    let _ = fmi_rs::model_description::fmi2::ModelDescription::from_string(&s);
                }
                Ok(())
            })
            .unwrap();
    }
}

#[test]
fn mutated_system_structures_are_answered() {
    let ssp = robustness::dist().join(fmu_packer::ssp::SSP_FILE);
    let text = String::from_utf8(entry(&ssp, ssp_format::names::SSD_FILE)).unwrap();
    runner(200)
        .run(&edits(), |(edits, cut)| {
            let s = mutated(&text, &edits, cut);
            match SystemStructure::from_xml("SystemStructure.ssd", &s) {
                Ok(_) => prop_assert!(!s.contains("<!DOCTYPE") && !s.contains("&e;")),
                Err(e) => prop_assert!(e.0.starts_with("SystemStructure.ssd")),
            }
            Ok(())
        })
        .unwrap();
}

#[test]
fn mutated_and_cut_libraries_are_answered_and_a_cut_one_never_accepted() {
    let dist = robustness::dist();
    let name = format!(
        "binaries/{}/controller{}",
        cosim_engine::fmu::PLATFORM,
        if cfg!(windows) {
            ".dll"
        } else if cfg!(target_vendor = "apple") {
            ".dylib"
        } else {
            ".so"
        }
    );
    let library = entry(&dist.join("controller.fmu"), &name);
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("lib.so");
    let header = library.len().min(4096);
    let strategy = (
        prop::collection::vec((0..header, any::<u8>()), 0..4),
        prop::option::of(0..library.len()),
    );
    runner(300)
        .run(&strategy, |(writes, cut)| {
            let mut bytes = library.clone();
            for (at, b) in &writes {
                bytes[*at] = *b;
            }
            if let Some(cut) = cut {
                bytes.truncate(cut);
            }
            std::fs::write(&path, &bytes).unwrap();
            let answer = cosim_engine::fmu::binary::check_library(&path);
            if writes.is_empty() && cut.is_some() {
                prop_assert!(answer.is_err(), "a library cut at {cut:?} was accepted");
            }
            Ok(())
        })
        .unwrap();
}
