use super::*;

#[test]
fn only_c_identifiers_name_a_binary() {
    for good in ["robot", "_x", "Model_2", "a", "robot-contact"] {
        assert!(is_c_identifier(good), "{good}");
    }
    for bad in [
        "",
        "2model",
        "../../../../evil/environment",
        "/abs/path",
        "a/b",
        "a.b",
        "-a",
        "a b",
        "é",
        "a\0b",
        "C:\\x",
    ] {
        assert!(!is_c_identifier(bad), "{bad:?}");
    }
}

#[test]
fn a_path_identifier_is_refused_naming_the_attribute() {
    let root = tempfile::tempdir().unwrap();
    let e = locate(root.path(), "../../../../evil/environment").unwrap_err();
    assert!(
        e.starts_with("modelIdentifier=\"../../../../evil/environment\" is not a C identifier"),
        "{e}"
    );
    assert!(locate(root.path(), "absent").unwrap().is_none());
}

#[cfg(unix)]
#[test]
fn a_binary_linked_outside_the_fmu_is_refused() {
    let root = tempfile::tempdir().unwrap();
    let outside = tempfile::tempdir().unwrap();
    let target = outside.path().join("evil.so");
    std::fs::write(&target, b"not loaded").unwrap();
    let dir = root
        .path()
        .join(relative_path("m"))
        .parent()
        .unwrap()
        .to_owned();
    std::fs::create_dir_all(&dir).unwrap();
    std::os::unix::fs::symlink(&target, root.path().join(relative_path("m"))).unwrap();
    let e = locate(root.path(), "m").unwrap_err();
    assert!(e.contains("outside the extracted FMU"), "{e}");
    // A link to a folder above the binaries folder is resolved the same way.
    std::fs::remove_file(root.path().join(relative_path("m"))).unwrap();
    std::fs::remove_dir(&dir).unwrap();
    std::os::unix::fs::symlink(outside.path(), &dir).unwrap();
    std::fs::rename(
        &target,
        dir.join(format!("m{}", fmi_rs::SHARED_LIBRARY_EXTENSION)),
    )
    .unwrap();
    let e = locate(root.path(), "m").unwrap_err();
    assert!(e.contains("outside the extracted FMU"), "{e}");
}

/// A shared library of this machine to cut and mangle.
#[cfg(all(target_os = "linux", target_arch = "x86_64"))]
fn a_real_library() -> Vec<u8> {
    [
        "/lib/x86_64-linux-gnu/libc.so.6",
        "/usr/lib/x86_64-linux-gnu/libc.so.6",
        "/lib64/libc.so.6",
    ]
    .iter()
    .find_map(|p| std::fs::read(p).ok())
    .expect("the C library of this machine")
}

#[cfg(all(target_os = "linux", target_arch = "x86_64"))]
#[test]
fn a_complete_library_passes_and_a_cut_or_foreign_one_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let at = |name: &str, bytes: &[u8]| {
        let path = dir.path().join(name);
        std::fs::write(&path, bytes).unwrap();
        path
    };
    let library = a_real_library();
    check_library(&at("whole.so", &library)).unwrap();
    for cut in [0, 1, 16, 64, 4096, library.len() / 2, library.len() - 1] {
        let e = check_library(&at("cut.so", &library[..cut])).unwrap_err();
        assert!(
            e.starts_with("it is not a shared library") || e.starts_with("it is cut or corrupt"),
            "cut at {cut}: {e}"
        );
    }
    let e = check_library(&at("text.so", b"#!/bin/sh\necho not a library\n")).unwrap_err();
    assert!(e.starts_with("it is not a shared library"), "{e}");
    // The same library said to be 32-bit, or for another machine.
    let mut other = library.clone();
    other[4] = 1; // ELFCLASS32
    assert!(check_library(&at("class.so", &other)).is_err());
    let mut other = library.clone();
    other[18] = 183; // EM_AARCH64
    let e = check_library(&at("machine.so", &other)).unwrap_err();
    assert!(e.contains("for Aarch64"), "{e}");
    let mut other = library;
    other[16] = 1; // ET_REL
    let e = check_library(&at("relocatable.so", &other)).unwrap_err();
    assert!(e.contains("Relocatable"), "{e}");
}

#[test]
fn the_loader_reason_is_the_innermost_source() {
    #[derive(Debug)]
    struct Outer(std::io::Error);
    impl std::fmt::Display for Outer {
        fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
            f.write_str("dlopen failed")
        }
    }
    impl std::error::Error for Outer {
        fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
            Some(&self.0)
        }
    }
    let e = Outer(std::io::Error::other("x.so: invalid ELF header"));
    assert_eq!(loader_reason(&e), "x.so: invalid ELF header");
}
