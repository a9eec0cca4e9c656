//! The FMU's shared library, found and checked before the loader sees it.
//!
//! The path is built from the modelIdentifier of someone else's modelDescription.xml:
//! only a C identifier (what FMI 2.0 requires; `-` let through too, see
//! [`is_c_identifier`]) becomes a file name, so `../` or an absolute path never reach the
//! loader, and the file must lie inside the extracted FMU
//! with every link resolved. The file is then read as a complete shared library for this
//! platform: its format, class and machine, and every segment and section inside the
//! file. The loader maps a cut library's segments past the end of the file, and the
//! process dies of SIGBUS at the first touch; refused here, it is a message instead.
//!
//! Every failure reads `cannot load binaries/<platform>/<identifier><ext>: <reason>`,
//! the reason either one of these checks or, when the loader itself refuses,
//! `the loader said: <its own text>` (dlerror on Unix).

use object::read::ReadCache;
use object::{Architecture, BinaryFormat, Object, ObjectKind, ObjectSection, ObjectSegment};
use std::fs::File;
use std::io::Read;
use std::path::{Path, PathBuf};

/// Whether `identifier` is a C identifier: a letter or `_`, then letters, digits and
/// `_` (ASCII only), with `-` also allowed after the first character. The FMU
/// Manipulation Toolbox names a container after its file (`robot-contact`), and FMPy
/// loads it; a `-` cannot make a path (no separator, no `.`), so it is let through.
pub fn is_c_identifier(identifier: &str) -> bool {
    let mut bytes = identifier.bytes();
    bytes
        .next()
        .is_some_and(|b| b.is_ascii_alphabetic() || b == b'_')
        && bytes.all(|b| b.is_ascii_alphanumeric() || b == b'_' || b == b'-')
}

/// The binary's path inside the FMU, as messages name it.
pub fn relative_path(identifier: &str) -> String {
    format!(
        "binaries/{}/{identifier}{}",
        super::PLATFORM,
        fmi_rs::SHARED_LIBRARY_EXTENSION
    )
}

/// Why a binary cannot be loaded, in the one form of every load failure.
pub fn cannot_load(identifier: &str, reason: impl std::fmt::Display) -> String {
    format!("cannot load {}: {reason}", relative_path(identifier))
}

/// The binary of `identifier` inside the FMU extracted at `root`, refused unless the
/// identifier is a C identifier and the file, links resolved, is inside `root`. Its
/// absence is `Ok(None)` (the caller lists what the FMU has).
pub fn locate(root: &Path, identifier: &str) -> Result<Option<PathBuf>, String> {
    if !is_c_identifier(identifier) {
        return Err(format!(
            "modelIdentifier=\"{}\" is not a C identifier (letters, digits and '_', not \
             starting with a digit, as FMI 2.0 requires; '-' is let through): refused, since the binary's path \
             is built from it",
            identifier.escape_debug()
        ));
    }
    let binary = root.join(relative_path(identifier));
    if std::fs::symlink_metadata(&binary).is_err() {
        return Ok(None);
    }
    let inside = std::fs::canonicalize(root)
        .and_then(|root| Ok((root, std::fs::canonicalize(&binary)?)))
        .map_err(|e| cannot_load(identifier, e))?;
    if !inside.1.starts_with(&inside.0) {
        return Err(cannot_load(
            identifier,
            format!(
                "it resolves to {}, outside the extracted FMU (refused: only a library of \
                 the FMU is loaded)",
                inside.1.display()
            ),
        ));
    }
    if !inside.1.is_file() {
        return Err(cannot_load(identifier, "it is not a file"));
    }
    Ok(Some(binary))
}

/// What this process can load: the object format, whether 64-bit, the machine.
fn host() -> Result<(BinaryFormat, bool, Architecture), String> {
    let format = if cfg!(windows) {
        BinaryFormat::Pe
    } else if cfg!(target_vendor = "apple") {
        BinaryFormat::MachO
    } else if cfg!(unix) {
        BinaryFormat::Elf
    } else {
        return Err(format!(
            "the master has no check of shared libraries for {} (refused rather than \
             loaded unchecked)",
            std::env::consts::OS
        ));
    };
    let architecture = match std::env::consts::ARCH {
        "x86_64" => Architecture::X86_64,
        "x86" => Architecture::I386,
        "aarch64" => Architecture::Aarch64,
        "arm" => Architecture::Arm,
        "riscv64" => Architecture::Riscv64,
        "powerpc64" => Architecture::PowerPc64,
        "s390x" => Architecture::S390x,
        "loongarch64" => Architecture::LoongArch64,
        other => {
            return Err(format!(
                "the master has no check of shared libraries for the machine {other} \
                 (refused rather than loaded unchecked)"
            ));
        }
    };
    Ok((format, cfg!(target_pointer_width = "64"), architecture))
}

/// Checks the file at `path` as a complete shared library this process can load. Only
/// the headers are read (through a read cache), not the whole file.
pub fn check_library(path: &Path) -> Result<(), String> {
    let (format, is_64, architecture) = host()?;
    let file = File::open(path).map_err(|e| e.to_string())?;
    let size = file.metadata().map_err(|e| e.to_string())?.len();
    let mut magic = [0u8; 4];
    let magic = match (&file).read_exact(&mut magic) {
        Ok(()) => magic,
        Err(_) => [0; 4],
    };
    let cache = ReadCache::new(file);
    let object = object::File::parse(&cache).map_err(|e| {
        // An object file's magic number whose headers cannot be read: one cut short.
        let object_magic = [
            &b"\x7fELF"[..],
            b"MZ",
            &[0xcf, 0xfa, 0xed, 0xfe],
            &[0xce, 0xfa, 0xed, 0xfe],
        ]
        .iter()
        .any(|m| magic.starts_with(m));
        if object_magic {
            format!("it is cut or corrupt: {e} (the file has {size} bytes)")
        } else {
            format!("it is not a shared library ({e}; the file has {size} bytes)")
        }
    })?;
    let foreign = |what: String| {
        Err(format!(
            "it is {what}, not a shared library for {} ({:?} {architecture:?}, {})",
            super::PLATFORM,
            format,
            if is_64 { "64-bit" } else { "32-bit" }
        ))
    };
    if object.format() != format {
        return foreign(format!("a {:?} file", object.format()));
    }
    if object.is_64() != is_64 || object.architecture() != architecture {
        return foreign(format!(
            "for {:?}, {}",
            object.architecture(),
            if object.is_64() { "64-bit" } else { "32-bit" }
        ));
    }
    if object.kind() != ObjectKind::Dynamic {
        return foreign(format!("a {:?} object", object.kind()));
    }
    let cut = |what: String, offset: u64, length: u64| {
        Err(format!(
            "it is cut or corrupt: {what} lies at bytes {offset}..{} of a file of {size} \
             bytes",
            offset.saturating_add(length)
        ))
    };
    let mut segments = 0;
    for (i, segment) in object.segments().enumerate() {
        let (offset, length) = segment.file_range();
        if offset.checked_add(length).is_none_or(|end| end > size) {
            return cut(format!("segment {i}"), offset, length);
        }
        segments += 1;
    }
    if segments == 0 && format == BinaryFormat::Elf {
        return Err("it has no program headers, so nothing of it can be loaded".to_owned());
    }
    for section in object.sections() {
        if let Some((offset, length)) = section.file_range()
            && offset.checked_add(length).is_none_or(|end| end > size)
        {
            let name = section.name().unwrap_or("?").to_owned();
            return cut(format!("section {name}"), offset, length);
        }
    }
    Ok(())
}

/// The loader's own words in an error of fmi-rs: the innermost source of the chain (for
/// a failed dlopen, dlerror's text), else the error itself.
pub fn loader_reason(error: &(dyn std::error::Error + 'static)) -> String {
    let mut innermost = error;
    while let Some(source) = innermost.source() {
        innermost = source;
    }
    innermost.to_string()
}

#[cfg(test)]
mod tests;
