//! Reading zip archives that came from someone else: `.fmu` and `.ssp` files.
//!
//! An FMU or SSP is a zip archive a user got from another tool or person, and the master
//! extracts it before it loads anything. A hostile or broken archive must not write outside
//! the extraction directory, fill the disk or the memory, or mean something different to us
//! than to another tool. So [`Archive::open`] checks the whole central directory before any
//! byte is inflated:
//!
//! - every name is a relative path that stays inside: no `..` component, no absolute path
//!   (`/x`, `C:\x`, `C:x`, `\\server\share`), no backslash, no `:`, no NUL or other control
//!   character (`names`);
//! - no two entries share a name, byte for byte or after normalisation (`a/b`, `./a//b`),
//!   and none lies inside a file entry (`central`, `archive`);
//! - no symlinks or special files, no encryption, only stored or deflated data, no
//!   overlapping entries;
//! - the entry count, each declared size, their total and each compression ratio are
//!   within [`Limits`] (`limits`).
//!
//! Reading then counts the bytes actually inflated and stops one byte past what an entry
//! declared (`bounded`), and extraction writes under the target directory only, never
//! through a symlink and never over an existing file (`extract`). Every error is an
//! [`ArchiveError`] naming the archive, the entry and the rule.

mod archive;
mod bounded;
mod central;
mod error;
mod extract;
mod limits;
mod names;
#[cfg(test)]
mod testzip;

pub use archive::Archive;
pub use error::ArchiveError;
pub use limits::Limits;
