//! `extract_all` and `extract_entry`: exact on an honest archive, and never writing outside
//! the target, through a symlink, or over an existing file.

use std::fs;

use crate::testzip::{
    RawEntry, Scratch, assert_names, deflated_zeros, honest_zip, tree, write_zip,
};
use crate::{Archive, Limits};

const FILES: [(&str, &[u8]); 7] = [
    ("modelDescription.xml", b"<fmiModelDescription/>"),
    ("binaries/", b""),
    ("binaries/linux64/", b""),
    ("binaries/linux64/robot.so", b"\x7fELF\x00\x01binary"),
    ("resources/tables/deep/er/table.csv", b"t,x\n0,1\n"),
    ("documentation/", b""),
    ("sources/", b""),
];

#[test]
fn an_honest_archive_extracts_exactly() {
    let scratch = Scratch::new(&honest_zip(&FILES));
    let mut archive = Archive::open(&scratch.zip, Limits::default()).unwrap();
    archive.extract_all(&scratch.out).unwrap();
    assert_eq!(
        tree(&scratch.out),
        [
            "binaries",
            "binaries/linux64",
            "binaries/linux64/robot.so",
            "documentation",
            "modelDescription.xml",
            "resources",
            "resources/tables",
            "resources/tables/deep",
            "resources/tables/deep/er",
            "resources/tables/deep/er/table.csv",
            "sources",
        ]
    );
    for (name, contents) in FILES {
        let path = scratch.out.join(name);
        if name.ends_with('/') {
            assert!(path.is_dir(), "{name}");
        } else {
            assert_eq!(fs::read(&path).unwrap(), contents, "{name}");
        }
    }
    scratch.assert_nothing_outside_out();
}

#[test]
fn one_entry_is_copied_to_a_new_file() {
    let scratch = Scratch::new(&honest_zip(&FILES));
    let mut archive = Archive::open(&scratch.zip, Limits::default()).unwrap();
    fs::create_dir(&scratch.out).unwrap();
    let target = scratch.out.join("robot.so");
    archive
        .extract_entry("binaries/linux64/robot.so", &target)
        .unwrap();
    assert_eq!(fs::read(&target).unwrap(), b"\x7fELF\x00\x01binary");
    let zip = &scratch.zip;
    let e = archive
        .extract_entry("binaries/linux64/robot.so", &target)
        .unwrap_err()
        .0;
    assert_names(
        &e,
        zip,
        "binaries/linux64/robot.so",
        "which exists (refused: nothing is overwritten)",
    );
    let e = archive.extract_entry("missing.fmu", &target).unwrap_err().0;
    assert_names(&e, zip, "missing.fmu", "is not in the archive");
    let e = archive.extract_entry("binaries", &target).unwrap_err().0;
    assert_names(&e, zip, "binaries/", "is a directory, not a file");
    scratch.assert_nothing_outside_out();
}

#[test]
fn a_bomb_inside_an_ssp_is_stopped_when_copied_out() {
    let mut bomb = RawEntry::stored("resources/robot.fmu", b"");
    bomb.method = 8;
    bomb.data = deflated_zeros(50_000_000);
    bomb.size = 1000;
    let scratch = Scratch::new(&write_zip(&[bomb]));
    let mut archive = Archive::open(&scratch.zip, Limits::default()).unwrap();
    fs::create_dir(&scratch.out).unwrap();
    let target = scratch.out.join("robot.fmu");
    let e = archive
        .extract_entry("resources/robot.fmu", &target)
        .unwrap_err()
        .0;
    assert_names(
        &e,
        &scratch.zip,
        "resources/robot.fmu",
        "declares 1000 bytes",
    );
    assert!(fs::metadata(&target).unwrap().len() <= 1000);
    scratch.assert_nothing_outside_out();
}

#[test]
fn existing_files_are_never_overwritten() {
    let scratch = Scratch::new(&honest_zip(&FILES));
    fs::create_dir(&scratch.out).unwrap();
    fs::write(scratch.out.join("modelDescription.xml"), b"mine").unwrap();
    let mut archive = Archive::open(&scratch.zip, Limits::default()).unwrap();
    let e = archive.extract_all(&scratch.out).unwrap_err().0;
    assert_names(
        &e,
        &scratch.zip,
        "modelDescription.xml",
        "which exists (refused",
    );
    assert_eq!(
        fs::read(scratch.out.join("modelDescription.xml")).unwrap(),
        b"mine"
    );
    scratch.assert_nothing_outside_out();
}

#[test]
fn a_file_where_a_directory_must_go_is_refused() {
    let scratch = Scratch::new(&honest_zip(&FILES));
    fs::create_dir(&scratch.out).unwrap();
    fs::write(scratch.out.join("binaries"), b"in the way").unwrap();
    let mut archive = Archive::open(&scratch.zip, Limits::default()).unwrap();
    let e = archive.extract_all(&scratch.out).unwrap_err().0;
    assert_names(&e, &scratch.zip, "binaries/", "which is a file");
    scratch.assert_nothing_outside_out();
}

#[cfg(unix)]
#[test]
fn a_symlink_in_the_target_directory_is_not_followed() {
    let scratch = Scratch::new(&honest_zip(&FILES));
    let elsewhere = tempfile::tempdir().unwrap();
    fs::create_dir(&scratch.out).unwrap();
    std::os::unix::fs::symlink(elsewhere.path(), scratch.out.join("binaries")).unwrap();
    let mut archive = Archive::open(&scratch.zip, Limits::default()).unwrap();
    let e = archive.extract_all(&scratch.out).unwrap_err().0;
    assert_names(&e, &scratch.zip, "binaries/", "symlinks are never followed");
    assert!(
        tree(elsewhere.path()).is_empty(),
        "written through the symlink"
    );
    // A symlink where a file goes: create_new does not follow it either.
    let scratch = Scratch::new(&honest_zip(&FILES));
    fs::create_dir(&scratch.out).unwrap();
    let victim = elsewhere.path().join("victim");
    fs::write(&victim, b"untouched").unwrap();
    std::os::unix::fs::symlink(&victim, scratch.out.join("modelDescription.xml")).unwrap();
    let mut archive = Archive::open(&scratch.zip, Limits::default()).unwrap();
    let e = archive.extract_all(&scratch.out).unwrap_err().0;
    assert_names(
        &e,
        &scratch.zip,
        "modelDescription.xml",
        "nothing is overwritten",
    );
    assert_eq!(fs::read(&victim).unwrap(), b"untouched");
}

#[test]
fn the_total_is_counted_on_what_is_written() {
    // Two entries each within the limits whose declared total is too: refused at open
    // already; here the extraction's own count is checked with a tighter limit.
    let scratch = Scratch::new(&write_zip(&[
        RawEntry::stored("a", &[1; 600]),
        RawEntry::stored("b", &[2; 600]),
    ]));
    let limits = Limits {
        max_total_bytes: 1200,
        ..Limits::default()
    };
    let mut archive = Archive::open(&scratch.zip, limits).unwrap();
    archive.limits.max_total_bytes = 1000;
    let e = archive.extract_all(&scratch.out).unwrap_err().0;
    assert_names(&e, &scratch.zip, "b", "past the limit of 1000 bytes");
    scratch.assert_nothing_outside_out();
}
