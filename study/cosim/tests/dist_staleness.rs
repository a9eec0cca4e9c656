//! When the study packages `dist/` again: by the sources its FMUs are made of, never by the
//! time of the program that asks (a test binary built after a win64 packaging must leave
//! the DLLs in place).

use cosim::paper::{ensure_fmus, fmus_stale};
use std::fs::File;
use std::time::{Duration, SystemTime};

/// Sets the modification time of every file in `dir`.
fn set_times(dir: &std::path::Path, time: SystemTime) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        File::options()
            .write(true)
            .open(&path)
            .unwrap()
            .set_modified(time)
            .unwrap();
    }
}

#[test]
fn packaged_fmus_are_stale_by_their_sources_not_by_the_running_program() {
    let dir = tempfile::tempdir().unwrap();
    assert!(
        fmus_stale(dir.path()).unwrap(),
        "an empty folder has no FMUs"
    );
    ensure_fmus(dir.path(), "cosim").unwrap();
    assert!(!fmus_stale(dir.path()).unwrap(), "just packaged");

    // Older than this test binary, which was built after every source it is made of.
    let program = std::env::current_exe()
        .unwrap()
        .metadata()
        .unwrap()
        .modified()
        .unwrap();
    set_times(dir.path(), program - Duration::from_millis(1));
    assert!(
        !fmus_stale(dir.path()).unwrap(),
        "FMUs packaged before the running program was built, after their sources, are not stale"
    );

    set_times(dir.path(), SystemTime::UNIX_EPOCH + Duration::from_secs(1));
    assert!(
        fmus_stale(dir.path()).unwrap(),
        "FMUs older than their sources are stale"
    );
}
