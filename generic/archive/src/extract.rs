//! Writing entries to disk, under one directory only.
//!
//! The names were already checked (relative, no `..`), so joining them to the directory
//! cannot climb out by itself; what could still lead outside is a symlink on the way, put
//! there by someone else (the archive cannot make one: symlink entries are refused). So
//! each directory is walked component by component without following symlinks, files are
//! created with `create_new` (which neither follows a symlink nor overwrites anything,
//! whatever case-folding or Unicode normalisation the file system applies to names), and
//! the parent's resolved path is checked to lie under the resolved directory. Unix modes
//! from the archive are not applied: no setuid bits, no executable scripts; shared
//! libraries load without the x bit.

use std::fs::{self, File, OpenOptions};
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};

use crate::archive::{Archive, Entry};
use crate::error::ArchiveError;

impl Archive {
    /// Writes every entry under `into` (created if missing), counting the inflated bytes
    /// against the limits. Refuses to overwrite or follow anything already there. On an
    /// error, what was written stays under `into`, possibly a partial file: discard `into`
    /// (it is meant to be a fresh temporary directory).
    pub fn extract_all(&mut self, into: &Path) -> Result<(), ArchiveError> {
        let root = self.root(into)?;
        let mut written: u64 = 0;
        for entry in self.entries.clone() {
            let components: Vec<&str> = entry.key.split('/').collect();
            let (dirs, file) = if entry.is_dir {
                (&components[..], None)
            } else {
                let (file, dirs) = components
                    .split_last()
                    .ok_or_else(|| self.entry_error(&entry, "names no file"))?;
                (dirs, Some(*file))
            };
            let dir = make_dirs(&root, dirs).map_err(|why| self.entry_error(&entry, why))?;
            let Some(file) = file else { continue };
            written = written.saturating_add(entry.size);
            if written > self.limits.max_total_bytes {
                return Err(self.entry_error(
                    &entry,
                    format!(
                        "would bring the extracted total past the limit of {} bytes",
                        self.limits.max_total_bytes
                    ),
                ));
            }
            let target = dir.join(file);
            let out = create_new(&target).map_err(|why| self.entry_error(&entry, why))?;
            self.write_entry(&entry, out, &target)?;
        }
        Ok(())
    }

    /// Writes file entry `name` to the new file `into_file` (its directory must exist; an
    /// existing file is not overwritten), with the same byte limits as `read`.
    pub fn extract_entry(&mut self, name: &str, into_file: &Path) -> Result<(), ArchiveError> {
        let Some(entry) = self.find(name).cloned() else {
            return Err(ArchiveError::entry(
                &self.path,
                name,
                "is not in the archive",
            ));
        };
        if entry.is_dir {
            return Err(self.entry_error(&entry, "is a directory, not a file"));
        }
        let out = create_new(into_file).map_err(|why| self.entry_error(&entry, why))?;
        self.write_entry(&entry, out, into_file)
    }

    /// `into`, created if missing, resolved.
    fn root(&self, into: &Path) -> Result<PathBuf, ArchiveError> {
        let fail = |e: io::Error| {
            ArchiveError::archive(
                &self.path,
                format!("cannot extract into {} ({e})", into.display()),
            )
        };
        fs::create_dir_all(into).map_err(fail)?;
        fs::canonicalize(into).map_err(fail)
    }

    fn write_entry(&mut self, entry: &Entry, out: File, target: &Path) -> Result<(), ArchiveError> {
        let mut out = BufWriter::new(out);
        let at = |e: ArchiveError| ArchiveError(format!("{e} (writing {})", target.display()));
        self.copy(entry, &mut out).map_err(at)?;
        out.flush().map_err(|e| {
            self.entry_error(
                entry,
                format!("cannot be written to {} ({e})", target.display()),
            )
        })
    }
}

/// `root` joined with `dirs`, each created if missing; refused if one is a symlink or not
/// a directory, or if the result resolves outside `root`.
fn make_dirs(root: &Path, dirs: &[&str]) -> Result<PathBuf, String> {
    let mut dir = root.to_owned();
    for component in dirs {
        dir.push(component);
        match fs::symlink_metadata(&dir) {
            Ok(meta) if meta.file_type().is_symlink() => {
                return Err(format!(
                    "would be written through the symbolic link {} (refused: symlinks are \
                     never followed)",
                    dir.display()
                ));
            }
            Ok(meta) if meta.is_dir() => {}
            Ok(_) => {
                return Err(format!(
                    "needs directory {}, which is a file",
                    dir.display()
                ));
            }
            Err(e) if e.kind() == io::ErrorKind::NotFound => fs::create_dir(&dir)
                .map_err(|e| format!("cannot create directory {} ({e})", dir.display()))?,
            Err(e) => return Err(format!("cannot inspect {} ({e})", dir.display())),
        }
    }
    let resolved =
        fs::canonicalize(&dir).map_err(|e| format!("cannot resolve {} ({e})", dir.display()))?;
    if !resolved.starts_with(root) {
        return Err(format!(
            "would be written to {}, outside the extraction directory {}",
            resolved.display(),
            root.display()
        ));
    }
    Ok(dir)
}

/// A new file at `path`: never an existing one, never through a symlink.
fn create_new(path: &Path) -> Result<File, String> {
    OpenOptions::new()
        .write(true)
        .create_new(true)
        .open(path)
        .map_err(|e| {
            if e.kind() == io::ErrorKind::AlreadyExists {
                format!(
                    "would overwrite {}, which exists (refused: nothing is overwritten)",
                    path.display()
                )
            } else {
                format!("cannot be created as {} ({e})", path.display())
            }
        })
}

#[cfg(test)]
mod tests;
