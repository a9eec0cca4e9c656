//! The one error type of the crate.
//!
//! A plain message rather than an enum: every caller (the master's FMU loader, the SSP
//! reader) only shows it to the user, so what matters is that it says which archive, which
//! entry and which rule, in that order: `x.fmu: entry "../evil": has a '..' component ...`.

use std::fmt;
use std::path::Path;

/// Why an archive, or one of its entries, was refused or could not be read.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ArchiveError(pub String);

impl fmt::Display for ArchiveError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for ArchiveError {}

impl ArchiveError {
    /// A failure of the archive as a whole (not a zip, cannot be opened).
    pub(crate) fn archive(archive: &Path, why: impl fmt::Display) -> ArchiveError {
        ArchiveError(format!("{}: {why}", archive.display()))
    }

    /// A failure of one entry. The name is quoted with Rust's debug escapes so that a
    /// hostile name (NUL, control characters, terminal escapes) is shown, not executed.
    pub(crate) fn entry(archive: &Path, entry: &str, why: impl fmt::Display) -> ArchiveError {
        ArchiveError(format!("{}: entry {entry:?}: {why}", archive.display()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn entry_messages_name_archive_entry_and_rule_and_escape_the_name() {
        let e = ArchiveError::entry(Path::new("a.fmu"), "x\0\u{1b}[2J", "is bad");
        assert_eq!(e.to_string(), r#"a.fmu: entry "x\0\u{1b}[2J": is bad"#);
        let e = ArchiveError::archive(Path::new("a.fmu"), "is empty");
        assert_eq!(e.to_string(), "a.fmu: is empty");
    }
}
