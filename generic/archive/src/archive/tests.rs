//! `Archive::open` and `read` on hostile and broken archives, built byte by byte
//! (`testzip`), and on an honest one. Every refused case also tries `extract_all` (see
//! `refuse`) and checks that nothing appeared outside the extraction directory.

use crate::testzip::{
    RawEntry, Scratch, assert_names, deflated_zeros, honest_zip, refuse, write_zip,
};
use crate::{Archive, Limits};

fn refused_entry(entries: &[RawEntry], limits: Limits, entry: &str, rule: &str) {
    let (scratch, message) = refuse(&write_zip(entries), limits);
    assert_names(&message, &scratch.zip, entry, rule);
}

fn small_limits() -> Limits {
    Limits {
        max_entries: 10,
        max_entry_bytes: 1 << 20,
        max_total_bytes: 1 << 20,
        max_ratio: 100,
        ratio_applies_above: 64 << 10,
    }
}

#[test]
fn names_that_climb_out_are_refused() {
    for (name, rule) in [
        ("../evil", "has a '..' component"),
        ("a/../../b", "has a '..' component"),
        ("ok/../../../../../../tmp/evil", "has a '..' component"),
    ] {
        let entries = [
            RawEntry::stored("fine.txt", b"x"),
            RawEntry::stored(name, b"evil"),
        ];
        refused_entry(&entries, Limits::default(), name, rule);
    }
}

#[test]
fn absolute_names_are_refused() {
    let scratch = tempfile::tempdir().unwrap();
    let inside_scratch = format!("{}/evil", scratch.path().display());
    for name in ["/abs/path", inside_scratch.as_str()] {
        refused_entry(
            &[RawEntry::stored(name, b"evil")],
            Limits::default(),
            name,
            "is an absolute path",
        );
    }
    assert!(!scratch.path().join("evil").exists());
}

#[test]
fn windows_names_are_refused() {
    for (name, rule) in [
        ("C:\\x", "starts with a Windows drive letter"),
        ("C:x", "starts with a Windows drive letter"),
        ("..\\x", "has a backslash"),
        ("a\\..\\..\\x", "has a backslash"),
        ("\\\\server\\share\\x", "is a Windows network path"),
        ("\\x", "is an absolute Windows path"),
        ("a.txt:stream", "has ':'"),
    ] {
        refused_entry(
            &[RawEntry::stored(name, b"evil")],
            Limits::default(),
            name,
            rule,
        );
    }
}

#[test]
fn nul_and_control_characters_are_refused() {
    refused_entry(
        &[RawEntry::stored("a\0.txt", b"x")],
        Limits::default(),
        "a\0.txt",
        "has a NUL byte",
    );
    refused_entry(
        &[RawEntry::stored("a\u{1b}[2J", b"x")],
        Limits::default(),
        "a\u{1b}[2J",
        "has a control character",
    );
}

#[test]
fn duplicate_names_are_refused_though_the_zip_crate_shows_one_entry() {
    let bytes = write_zip(&[
        RawEntry::stored("modelDescription.xml", b"<honest/>"),
        RawEntry::stored("binaries/x.so", b"x"),
        RawEntry::stored("modelDescription.xml", b"<evil/>"),
    ]);
    let zip = zip::ZipArchive::new(std::io::Cursor::new(bytes.clone())).unwrap();
    assert_eq!(zip.len(), 2);
    let (scratch, message) = refuse(&bytes, Limits::default());
    assert_names(
        &message,
        &scratch.zip,
        "modelDescription.xml",
        "appears twice",
    );
}

#[test]
fn names_equal_after_normalisation_are_refused() {
    for (first, second, path) in [
        ("a/b.txt", "a//b.txt", "a/b.txt"),
        ("x.txt", "./x.txt", "x.txt"),
        ("dir/", "dir", "dir"),
    ] {
        let rule = format!("names the same path {path:?} as entry {first:?} (duplicate entries)");
        refused_entry(
            &[RawEntry::stored(first, b""), RawEntry::stored(second, b"")],
            Limits::default(),
            second,
            &rule,
        );
    }
}

#[test]
fn an_entry_inside_a_file_entry_is_refused() {
    refused_entry(
        &[
            RawEntry::stored("a", b"file"),
            RawEntry::stored("a/b", b"x"),
        ],
        Limits::default(),
        "a/b",
        "is inside \"a\", which is a file entry",
    );
}

#[test]
fn symlinks_and_special_files_are_refused() {
    refused_entry(
        &[RawEntry::stored("link", b"/etc/passwd").mode(0o120777)],
        Limits::default(),
        "link",
        "is a symbolic link",
    );
    refused_entry(
        &[RawEntry::stored("fifo", b"").mode(0o010644)],
        Limits::default(),
        "fifo",
        "is a special file (mode 10644",
    );
}

#[test]
fn too_many_entries_are_refused_duplicates_counted() {
    let many: Vec<RawEntry> = (0..11)
        .map(|i| RawEntry::stored(format!("f{i}"), b""))
        .collect();
    refused_entry(
        &many,
        small_limits(),
        "f10",
        "more than the limit of 10 entries",
    );
    // Eleven entries with one name: zip 9.9.0 sees one; they are still eleven.
    let same: Vec<RawEntry> = (0..11).map(|_| RawEntry::stored("a", b"")).collect();
    refused_entry(
        &same,
        small_limits(),
        "a",
        "more than the limit of 10 entries",
    );
}

#[test]
fn honest_sizes_above_the_limits_are_refused_before_inflating() {
    let two_mib = vec![0u8; 2 << 20];
    refused_entry(
        &[RawEntry::deflated("big", &two_mib, 2 << 20)],
        Limits {
            max_ratio: 10_000,
            ..small_limits()
        },
        "big",
        "declares 2097152 bytes, more than the limit of 1048576 bytes per entry",
    );
    let part = vec![7u8; 400 << 10];
    let parts: Vec<RawEntry> = (0..3)
        .map(|i| RawEntry::stored(format!("part{i}"), &part))
        .collect();
    refused_entry(
        &parts,
        small_limits(),
        "part2",
        "brings the declared total to 1228800 bytes, more than the limit of 1048576 bytes",
    );
    let zeros = vec![0u8; 1 << 20];
    refused_entry(
        &[RawEntry::deflated("zeros", &zeros, 1 << 20)],
        small_limits(),
        "zeros",
        "a compression ratio above the limit of 100:1",
    );
}

#[test]
fn a_zip_bomb_declaring_a_small_size_is_stopped_at_it() {
    // 50 MB of zeros in 300 kB of deflate; the headers claim 100 bytes.
    let mut bomb = RawEntry::stored("bomb", b"");
    bomb.method = 8;
    bomb.data = deflated_zeros(50_000_000);
    bomb.size = 100;
    let bytes = write_zip(&[RawEntry::stored("fine.txt", b"fine"), bomb]);
    let scratch = Scratch::new(&bytes);
    let mut archive = Archive::open(&scratch.zip, Limits::default()).unwrap();
    let message = archive.read("bomb", u64::MAX).unwrap_err().to_string();
    assert_names(&message, &scratch.zip, "bomb", "declares 100 bytes");
    assert!(message.contains("larger than its declared"), "{message}");
    assert_eq!(archive.read_text("fine.txt", 10).unwrap().unwrap(), "fine");
    let (scratch, message) = refuse(&bytes, Limits::default());
    assert_names(&message, &scratch.zip, "bomb", "declares 100 bytes");
    let written = std::fs::metadata(scratch.out.join("bomb")).unwrap().len();
    assert!(written <= 100, "{written} bytes of the bomb were written");
}

#[test]
fn stored_entries_must_hold_what_they_declare() {
    refused_entry(
        &[RawEntry::stored("liar", b"short").declaring(1000)],
        Limits::default(),
        "liar",
        "is stored uncompressed but declares 1000 bytes for 5 stored bytes",
    );
}

#[test]
fn corrupt_data_is_refused_when_read() {
    let mut entry = RawEntry::stored("data.bin", b"payload");
    entry.crc ^= 1;
    let bytes = write_zip(&[entry]);
    let scratch = Scratch::new(&bytes);
    let mut archive = Archive::open(&scratch.zip, Limits::default()).unwrap();
    let message = archive.read("data.bin", 100).unwrap_err().to_string();
    assert_names(
        &message,
        &scratch.zip,
        "data.bin",
        "cannot be inflated (Invalid checksum)",
    );
    let (scratch, message) = refuse(&bytes, Limits::default());
    assert_names(&message, &scratch.zip, "data.bin", "Invalid checksum");
}

#[test]
fn encryption_and_other_methods_are_refused() {
    let mut encrypted = RawEntry::stored("secret", b"x");
    encrypted.flags = 1;
    refused_entry(&[encrypted], Limits::default(), "secret", "is encrypted");
    let mut bzip2 = RawEntry::stored("packed", b"x");
    bzip2.method = 12;
    refused_entry(
        &[bzip2],
        Limits::default(),
        "packed",
        "uses compression method",
    );
}

#[test]
fn overlapping_entries_are_refused() {
    let mut second = RawEntry::stored("b", b"same");
    second.same_data_as = Some(0);
    refused_entry(
        &[RawEntry::stored("a", b"same"), second],
        Limits::default(),
        "b",
        "shares bytes of the archive with entry \"a\"",
    );
}

#[test]
fn files_that_are_not_zip_archives_are_refused() {
    let honest = honest_zip(&[("a.txt", b"hello hello hello"), ("b/c.txt", b"more")]);
    let cases: [(&[u8], &str); 4] = [
        (b"", "is an empty file, not a zip archive"),
        (b"<fmiModelDescription/>", "is not a zip archive"),
        (
            &honest[..honest.len() / 2],
            "is not a zip archive, or a truncated",
        ),
        (
            &honest[..honest.len() - 10],
            "is not a zip archive, or a truncated",
        ),
    ];
    for (bytes, rule) in cases {
        let (scratch, message) = refuse(bytes, Limits::default());
        let prefix = format!("{}: {rule}", scratch.zip.display());
        assert!(message.starts_with(&prefix), "{message:?}, not {prefix:?}");
    }
    let missing = Archive::open("/nonexistent/x.fmu", Limits::default()).unwrap_err();
    assert!(
        missing
            .0
            .starts_with("/nonexistent/x.fmu: cannot be opened"),
        "{missing}"
    );
}

#[test]
fn an_honest_archive_is_read_by_normalised_name() {
    let bytes = honest_zip(&[
        ("modelDescription.xml", b"<fmiModelDescription/>"),
        ("binaries/", b""),
        ("binaries/linux64/m.so", b"\x7fELF\xff"),
        ("resources/", b""),
    ]);
    let scratch = Scratch::new(&bytes);
    let mut archive = Archive::open(&scratch.zip, Limits::default()).unwrap();
    let names: Vec<&str> = archive.names().collect();
    assert_eq!(
        names,
        [
            "modelDescription.xml",
            "binaries/",
            "binaries/linux64/m.so",
            "resources/"
        ]
    );
    assert!(archive.contains("./binaries/linux64/m.so"));
    assert!(archive.contains("resources"));
    assert!(
        !archive.contains("binaries/linux64"),
        "no entry of that name"
    );
    assert!(!archive.contains("../modelDescription.xml"));
    assert_eq!(
        archive
            .read_text("modelDescription.xml", 1000)
            .unwrap()
            .unwrap(),
        "<fmiModelDescription/>"
    );
    assert_eq!(
        archive.read("binaries/linux64/m.so", 5).unwrap().unwrap(),
        b"\x7fELF\xff"
    );
    assert_eq!(archive.read("missing.xml", 1000).unwrap(), None);
    let zip = &scratch.zip;
    let e = archive.read("binaries/linux64/m.so", 4).unwrap_err().0;
    assert_names(
        &e,
        zip,
        "binaries/linux64/m.so",
        "declares 5 bytes, more than the 4 bytes allowed",
    );
    let e = archive.read_text("binaries/linux64/m.so", 5).unwrap_err().0;
    assert_names(&e, zip, "binaries/linux64/m.so", "is not UTF-8 text");
    let e = archive.read("resources/", 5).unwrap_err().0;
    assert_names(&e, zip, "resources/", "is a directory, not a file");
}
