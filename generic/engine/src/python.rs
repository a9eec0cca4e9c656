//! The Python runtime a PythonFMU binary needs, loaded before the binary.
//!
//! PythonFMU's binaries embed the interpreter but are not linked against libpython: they
//! leave the `Py*` symbols undefined and count on the host to have them in the process's
//! global symbol scope, as a Python host (FMPy) does. Any other host's `dlopen` of such a
//! binary fails ("undefined symbol: _Py_NoneStruct"). So when a binary's dynamic symbols
//! include undefined `Py*` ones and none of its needed libraries is a libpython, the
//! master loads the interpreter's shared library first with `RTLD_NOW | RTLD_GLOBAL`,
//! found the way the README's `LD_PRELOAD` recipe finds it: the interpreter's
//! `sysconfig` `LIBDIR`/`INSTSONAME`. The interpreter is `python3` on the PATH (which is
//! also where the embedded interpreter takes its home from), or the one the caller names
//! (`cosim --python`, `COSIM_PYTHON`).

use goblin::elf::Elf;
use goblin::elf::section_header::SHN_UNDEF;
use std::path::{Path, PathBuf};
use std::process::Command;

/// The interpreter asked for its shared library when the caller names none.
pub const DEFAULT_INTERPRETER: &str = "python3";

/// An undefined `Py*` symbol of `binary` when it needs a Python runtime it does not link
/// (no libpython among its DT_NEEDED libraries); None when it needs none, or when it is
/// no ELF file this reader understands (its loading then says what is wrong).
pub fn missing_runtime(binary: &Path) -> Option<String> {
    let bytes = std::fs::read(binary).ok()?;
    let elf = Elf::parse(&bytes).ok()?;
    if elf.libraries.iter().any(|l| l.starts_with("libpython")) {
        return None;
    }
    elf.dynsyms.iter().find_map(|sym| {
        let name = elf.dynstrtab.get_at(sym.st_name)?;
        (sym.st_shndx == SHN_UNDEF as usize && is_python_symbol(name)).then(|| name.to_owned())
    })
}

/// Whether `name` is a symbol of the Python C API (`Py_Initialize`, `_Py_NoneStruct`,
/// `PyLong_FromLong`).
fn is_python_symbol(name: &str) -> bool {
    let name = name.strip_prefix('_').unwrap_or(name);
    name.starts_with("Py") && name[2..].starts_with(|c: char| c == '_' || c.is_ascii_uppercase())
}

/// The shared library of `interpreter` (its `sysconfig` LIBDIR/INSTSONAME), or why there
/// is none.
pub fn shared_library(interpreter: &Path) -> Result<PathBuf, String> {
    const ASK: &str = "import sysconfig as s\n\
                       print(s.get_config_var('LIBDIR') or '')\n\
                       print(s.get_config_var('INSTSONAME') or '')";
    let out = Command::new(interpreter)
        .args(["-c", ASK])
        .output()
        .map_err(|e| {
            format!(
                "no Python interpreter `{}` could be run ({e}): install Python 3 with its \
                 shared library (Debian: apt-get install python3 libpython3-dev), or name \
                 one with --python or COSIM_PYTHON",
                interpreter.display()
            )
        })?;
    if !out.status.success() {
        return Err(format!(
            "`{}` could not tell its shared library ({}): {}",
            interpreter.display(),
            out.status,
            String::from_utf8_lossy(&out.stderr).trim()
        ));
    }
    let text = String::from_utf8_lossy(&out.stdout);
    let mut lines = text.lines();
    let (dir, name) = (lines.next().unwrap_or(""), lines.next().unwrap_or(""));
    let library = Path::new(dir).join(name);
    if dir.is_empty() || name.is_empty() || !library.is_file() {
        return Err(format!(
            "`{}` has no shared libpython (sysconfig LIBDIR/INSTSONAME: '{}'): install a \
             Python 3 built with --enable-shared (Debian's libpython3.X, pyenv with \
             PYTHON_CONFIGURE_OPTS=--enable-shared), or name one with --python or \
             COSIM_PYTHON",
            interpreter.display(),
            library.display()
        ));
    }
    Ok(library)
}

/// Loads the shared library of `interpreter` (or of [`DEFAULT_INTERPRETER`]) into the
/// process's global symbol scope, where an FMU binary loaded next finds the `Py*`
/// symbols; or why it cannot.
#[cfg(unix)]
pub fn preload(interpreter: Option<&Path>) -> Result<PathBuf, String> {
    use crate::fmu::binary::loader_reason;
    use libloading::os::unix::{Library, RTLD_GLOBAL, RTLD_NOW};
    let interpreter = interpreter.unwrap_or(Path::new(DEFAULT_INTERPRETER));
    let library = shared_library(interpreter)?;
    // SAFETY: loading libpython runs its ELF constructors, which only set up the
    // runtime's own data (the interpreter starts when the FMU calls Py_Initialize); the
    // path is the library the interpreter names as its own.
    let loaded = unsafe { Library::open(Some(&library), RTLD_NOW | RTLD_GLOBAL) }
        .map_err(|e| format!("{}: {}", library.display(), loader_reason(&e)))?;
    // Kept loaded for the process's life: the interpreter an FMU starts in it is never
    // finalized, and its symbols stay bound in the FMU's code.
    std::mem::forget(loaded);
    Ok(library)
}

/// Without `dlopen` flags to ask for, no runtime can be put in a global scope first.
#[cfg(not(unix))]
pub fn preload(_interpreter: Option<&Path>) -> Result<PathBuf, String> {
    Err("preloading a Python runtime is supported on Linux and macOS only".to_owned())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn python_symbols_are_told_from_others() {
        for name in [
            "Py_Initialize",
            "_Py_NoneStruct",
            "PyLong_FromLong",
            "PyGILState_Ensure",
        ] {
            assert!(is_python_symbol(name), "{name}");
        }
        for name in ["Pyramid", "printf", "fmi2DoStep", "py_thing", "Py"] {
            assert!(!is_python_symbol(name), "{name}");
        }
    }

    #[test]
    fn a_binary_that_needs_no_python_is_told_so() {
        // This test's own executable: an ELF file with no Py* symbols.
        let me = std::env::current_exe().unwrap();
        assert_eq!(missing_runtime(&me), None);
        // Not an ELF file at all: nothing to say, the loader will.
        let dir = tempfile::tempdir().unwrap();
        let text = dir.path().join("x.so");
        std::fs::write(&text, "not a library").unwrap();
        assert_eq!(missing_runtime(&text), None);
    }

    #[test]
    fn a_missing_interpreter_names_what_to_install() {
        let e = shared_library(Path::new("/nonexistent/python3")).unwrap_err();
        assert!(e.contains("/nonexistent/python3"), "{e}");
        assert!(e.contains("install Python 3"), "{e}");
        assert!(e.contains("--python or COSIM_PYTHON"), "{e}");
    }
}
