//! Support for the robustness tests: the layer's serialized FMU state read back (to compare
//! and to judge instances by their complete state), the test-only fault FMU built and
//! packaged, FMU archives repackaged with a defect, resident memory.
//!
//! The FMUs themselves are loaded as the colleague's integration tests do
//! ([`fmu_tests::Fmu`] unzips `dist/<id>.fmu`, fmi-rs or [`fmu_tests::raw`] loads it).
#![allow(clippy::missing_panics_doc)]

pub mod blob;
pub mod package;

use std::path::{Path, PathBuf};

/// The workspace root (this crate sits in `tests/robustness`).
pub fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .ancestors()
        .nth(2)
        .expect("tests/robustness sits two levels below the workspace root")
        .to_path_buf()
}

pub use fmu_tests::target_dir;

/// `dist/`, with the paper's packaged FMUs in it, or a panic that says how to make them.
pub fn dist() -> PathBuf {
    let dir = workspace_root().join("dist");
    for id in contact_system::paper_fmus().map(|f| f.model_identifier()) {
        let _ = fmu_tests::fmu_file(id);
    }
    dir
}

/// The release build of the `cosim` binary, brought up to date once per test process
/// (`cargo build --release -p cosim`: a dependency's binary is not built for the tests).
pub fn cosim_binary() -> PathBuf {
    static BUILT: std::sync::OnceLock<PathBuf> = std::sync::OnceLock::new();
    BUILT
        .get_or_init(|| {
            let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".to_owned());
            let output = std::process::Command::new(cargo)
                .current_dir(workspace_root())
                .args(["build", "--release", "--locked", "-q", "-p", "cosim"])
                .output()
                .expect("running cargo");
            assert!(
                output.status.success(),
                "cargo build -p cosim failed:\n{}",
                String::from_utf8_lossy(&output.stderr)
            );
            let path = target_dir().join("release").join("cosim");
            assert!(path.is_file(), "{} is missing", path.display());
            path
        })
        .clone()
}

/// Resident memory of this process in bytes (`/proc/self/statm`, second field).
pub fn resident_bytes() -> u64 {
    let statm = std::fs::read_to_string("/proc/self/statm").expect("/proc/self/statm");
    let pages: u64 = statm
        .split_whitespace()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .expect("resident pages in /proc/self/statm");
    // SAFETY: sysconf has no preconditions.
    let page = unsafe { libc::sysconf(libc::_SC_PAGESIZE) };
    pages * u64::try_from(page).expect("positive page size")
}

/// Whether a log message is the layer's report of a panic it caught.
pub fn is_internal_error(message: &str) -> bool {
    message.starts_with("internal error")
}

/// An FMU archive anywhere (not only `dist/`), unzipped like [`fmu_tests::Fmu::open`] does.
pub fn open_fmu(path: &Path, id: &'static str) -> fmu_tests::Fmu {
    let unzipdir = tempfile::Builder::new()
        .prefix(&format!("fmu-robustness-{id}-"))
        .tempdir()
        .expect("temporary directory");
    fmi_rs::zip::extract_zip_archive(path, unzipdir.path())
        .unwrap_or_else(|e| panic!("unzipping {}: {e}", path.display()));
    let md_path = unzipdir.path().join("modelDescription.xml");
    let xml =
        std::fs::read_to_string(&md_path).unwrap_or_else(|e| panic!("{}: {e}", md_path.display()));
    let md = fmi_rs::model_description::fmi2::ModelDescription::from_path(&md_path)
        .unwrap_or_else(|e| panic!("{}: {e:?}", md_path.display()));
    fmu_tests::Fmu {
        id,
        unzipdir,
        xml,
        md,
    }
}

/// The complete serialized state of a raw instance (getFMUstate, serialize, free).
pub fn raw_state(inst: &fmu_tests::raw::RawInstance<'_>) -> Vec<u8> {
    use fmu_tests::fmi2Status;
    use fmu_tests::raw::status;
    let f = inst.f();
    let mut state = std::ptr::null_mut();
    // SAFETY: a live component; valid out-pointers; the state is freed before returning.
    unsafe {
        assert_eq!(
            status((f.get_fmu_state)(inst.c, &mut state)),
            fmi2Status::Ok
        );
        let mut size = 0;
        assert_eq!(
            status((f.serialized_fmu_state_size)(inst.c, state, &mut size)),
            fmi2Status::Ok
        );
        let mut bytes = vec![0u8; size];
        assert_eq!(
            status((f.serialize_fmu_state)(
                inst.c,
                state,
                bytes.as_mut_ptr(),
                size
            )),
            fmi2Status::Ok
        );
        assert_eq!(
            status((f.free_fmu_state)(inst.c, &mut state)),
            fmi2Status::Ok
        );
        bytes
    }
}

/// Puts a raw instance into the state serialized in `bytes` (deserialize, set, free).
pub fn raw_restore(inst: &fmu_tests::raw::RawInstance<'_>, bytes: &[u8]) {
    use fmu_tests::fmi2Status;
    use fmu_tests::raw::status;
    let f = inst.f();
    let mut state = std::ptr::null_mut();
    // SAFETY: a live component; `bytes` is readable; the state is freed before returning.
    unsafe {
        assert_eq!(
            status((f.deserialize_fmu_state)(
                inst.c,
                bytes.as_ptr(),
                bytes.len(),
                &mut state
            )),
            fmi2Status::Ok,
            "{:#?}",
            inst.log.peek()
        );
        assert_eq!(status((f.set_fmu_state)(inst.c, state)), fmi2Status::Ok);
        assert_eq!(
            status((f.free_fmu_state)(inst.c, &mut state)),
            fmi2Status::Ok
        );
    }
}
