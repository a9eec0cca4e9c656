//! Opening an archive: every rule about names, types and declared sizes is checked on the
//! whole central directory before anything is read, so that a refused archive has had no
//! byte inflated or written, and an accepted one can be read in any order.

use std::collections::HashMap;
use std::fs::File;
use std::io::{Read, Seek};
use std::path::{Path, PathBuf};

use zip::{CompressionMethod, ZipArchive};

use crate::bounded;
use crate::central;
use crate::error::ArchiveError;
use crate::limits::Limits;
use crate::names;

/// File-type bits of a Unix mode: an entry may be a regular file or a directory (or carry
/// no type, as MS-DOS writers do); a symlink is refused by name, other types as special.
const S_IFMT: u32 = 0o170000;
const S_IFREG: u32 = 0o100000;
const S_IFDIR: u32 = 0o040000;
const S_IFLNK: u32 = 0o120000;

/// The most `read` reserves before the bytes arrive: a declared size is only a claim.
const INITIAL_CAPACITY: u64 = 1 << 20;

/// One accepted entry.
#[derive(Debug, Clone)]
pub(crate) struct Entry {
    /// Normal form (see `names`), without a trailing `/`: the lookup key.
    pub(crate) key: String,
    /// As `names()` shows it: the key, with a `/` after a directory's.
    pub(crate) name: String,
    /// As the archive spells it, for messages: what `unzip -l` shows the user.
    pub(crate) raw: String,
    pub(crate) is_dir: bool,
    /// Position in the zip crate's list.
    pub(crate) index: usize,
    /// Declared inflated size.
    pub(crate) size: u64,
}

/// A zip archive (.fmu, .ssp) whose central directory passed every rule; see the crate doc.
/// Reading takes `&mut self`: the zip reader seeks in the one open file.
#[derive(Debug)]
pub struct Archive {
    pub(crate) path: PathBuf,
    pub(crate) zip: ZipArchive<File>,
    pub(crate) entries: Vec<Entry>,
    by_key: HashMap<String, usize>,
    pub(crate) limits: Limits,
}

impl Archive {
    /// Opens `path` and checks its central directory: names (relative, no `..`, no Windows
    /// absolute paths or backslashes, no NUL), no duplicate names, no symlinks or special
    /// files, no encryption, only stored or deflated data, no overlapping entries, and the
    /// entry count and declared sizes within `limits`.
    pub fn open(path: impl AsRef<Path>, limits: Limits) -> Result<Archive, ArchiveError> {
        let path = path.as_ref();
        let fail = |why: String| ArchiveError::archive(path, why);
        let mut file = File::open(path).map_err(|e| fail(format!("cannot be opened ({e})")))?;
        let len = file
            .metadata()
            .map_err(|e| fail(format!("cannot be read ({e})")))?
            .len();
        if len == 0 {
            return Err(fail("is an empty file, not a zip archive".to_owned()));
        }
        let second = file
            .try_clone()
            .map_err(|e| fail(format!("cannot be read ({e})")))?;
        let mut zip = ZipArchive::new(second).map_err(|e| {
            fail(format!(
                "is not a zip archive, or a truncated or corrupt one (no valid end of central \
                 directory: {e})"
            ))
        })?;
        check_raw_directory(path, &mut file, &zip, limits.max_entries)?;
        let entries = check_entries(path, &zip, &limits)?;
        let by_key = check_paths(path, &entries)?;
        check_layout(path, &mut zip, &entries)?;
        Ok(Archive {
            path: path.to_owned(),
            zip,
            entries,
            by_key,
            limits,
        })
    }

    /// The entries' names in archive order, normalised (`./a//b` is `a/b`); a directory's
    /// ends with `/`.
    pub fn names(&self) -> impl Iterator<Item = &str> {
        self.entries.iter().map(|entry| entry.name.as_str())
    }

    /// Whether the archive has an entry (file or directory) of that name, compared in
    /// normal form.
    pub fn contains(&self, name: &str) -> bool {
        self.find(name).is_some()
    }

    /// The archive's path, as given to `open`.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The file entry `name` inflated, or `None` if there is none of that name; refused
    /// if it declares more than `max_bytes` (or the entry limit) or inflates to other
    /// than what it declares. Never holds more than the declared size plus one byte.
    pub fn read(&mut self, name: &str, max_bytes: u64) -> Result<Option<Vec<u8>>, ArchiveError> {
        let Some(entry) = self.find(name).cloned() else {
            return Ok(None);
        };
        let cap = max_bytes.min(self.limits.max_entry_bytes);
        if entry.size > cap {
            return Err(self.entry_error(
                &entry,
                format!(
                    "declares {} bytes, more than the {cap} bytes allowed",
                    entry.size
                ),
            ));
        }
        let capacity = entry.size.min(INITIAL_CAPACITY);
        let mut bytes = Vec::with_capacity(usize::try_from(capacity).unwrap_or(0));
        self.copy(&entry, &mut bytes)?;
        Ok(Some(bytes))
    }

    /// `read`, for a text entry: refused if it is not UTF-8.
    pub fn read_text(
        &mut self,
        name: &str,
        max_bytes: u64,
    ) -> Result<Option<String>, ArchiveError> {
        let Some(bytes) = self.read(name, max_bytes)? else {
            return Ok(None);
        };
        match String::from_utf8(bytes) {
            Ok(text) => Ok(Some(text)),
            Err(e) => {
                let entry = self.find(name).cloned();
                let name = entry.map_or_else(|| name.to_owned(), |entry| entry.raw);
                Err(ArchiveError::entry(
                    &self.path,
                    &name,
                    format!("is not UTF-8 text ({})", e.utf8_error()),
                ))
            }
        }
    }

    pub(crate) fn find(&self, name: &str) -> Option<&Entry> {
        self.by_key
            .get(&names::lookup_key(name))
            .map(|&i| &self.entries[i])
    }

    pub(crate) fn entry_error(&self, entry: &Entry, why: impl std::fmt::Display) -> ArchiveError {
        ArchiveError::entry(&self.path, &entry.raw, why)
    }

    /// Inflates file entry `entry` into `out`, exactly its declared size.
    pub(crate) fn copy(
        &mut self,
        entry: &Entry,
        out: &mut impl std::io::Write,
    ) -> Result<(), ArchiveError> {
        // The path, not `self`: the zip reader borrows `self.zip` meanwhile.
        let path = &self.path;
        let fail = |why: String| ArchiveError::entry(path, &entry.raw, why);
        if entry.is_dir {
            return Err(fail("is a directory, not a file".to_owned()));
        }
        let reader = self
            .zip
            .by_index(entry.index)
            .map_err(|e| fail(format!("cannot be read ({e})")))?;
        bounded::copy_declared(reader, out, entry.size).map_err(|e| fail(e.rule(entry.size)))
    }
}

/// Counts every central directory header, duplicates included, and refuses duplicates,
/// naming one (see `central` for why the zip crate's view is not enough).
fn check_raw_directory<R: Read + Seek>(
    path: &Path,
    file: &mut R,
    zip: &ZipArchive<File>,
    max_entries: usize,
) -> Result<(), ArchiveError> {
    let start = zip.central_directory_start();
    let raw = central::raw_names(file, start, max_entries.saturating_add(1)).map_err(|e| {
        ArchiveError::archive(path, format!("central directory cannot be read ({e})"))
    })?;
    if raw.len() > max_entries || zip.len() > max_entries {
        let over = raw.get(max_entries).map(Vec::as_slice);
        let over = over.or_else(|| zip.file_names_raw().nth(max_entries));
        let name = String::from_utf8_lossy(over.unwrap_or_default());
        let number = max_entries.saturating_add(1);
        return Err(ArchiveError::entry(
            path,
            &name,
            format!("is entry number {number}, more than the limit of {max_entries} entries"),
        ));
    }
    if let Some(name) = central::first_duplicate(&raw) {
        return Err(ArchiveError::entry(
            path,
            &String::from_utf8_lossy(name),
            "appears twice in the central directory (duplicate entries: readers disagree on \
             which one is the file)",
        ));
    }
    if zip.has_duplicate_names() {
        // The crate saw a duplicate that our walk did not: refuse all the same.
        return Err(ArchiveError::archive(
            path,
            "has duplicate entry names in its central directory",
        ));
    }
    Ok(())
}

/// The name, type, method and declared-size rules, entry by entry, and the declared total.
fn check_entries(
    path: &Path,
    zip: &ZipArchive<File>,
    limits: &Limits,
) -> Result<Vec<Entry>, ArchiveError> {
    let metadata = zip.metadata();
    let mut entries = Vec::with_capacity(zip.len());
    let mut total: u64 = 0;
    for index in 0..zip.len() {
        let data = metadata
            .entry(index)
            .map_err(|e| ArchiveError::archive(path, format!("entry {index}: {e}")))?;
        let raw_name = String::from_utf8_lossy(data.name_raw()).into_owned();
        let name = data.name().map_err(|e| {
            ArchiveError::entry(
                path,
                &raw_name,
                format!("has a name that cannot be decoded ({e})"),
            )
        })?;
        let fail = |why: String| ArchiveError::entry(path, &name, why);
        let key = names::normalise(&name).map_err(|why| fail(why.to_owned()))?;
        let mode = data.unix_mode().unwrap_or(0);
        let is_dir = match mode & S_IFMT {
            0 | S_IFREG => name.ends_with('/'),
            S_IFDIR => true,
            S_IFLNK => {
                return Err(fail(
                    "is a symbolic link (refused: it could point outside the extraction \
                     directory)"
                        .to_owned(),
                ));
            }
            _ => {
                return Err(fail(format!(
                    "is a special file (mode {mode:o}: a device, FIFO or socket), not a file or \
                     directory"
                )));
            }
        };
        if data.encrypted() {
            return Err(fail("is encrypted, which is not supported".to_owned()));
        }
        let size = data.size();
        let compressed = data.compressed_size();
        match data.compression() {
            CompressionMethod::Deflated => {}
            CompressionMethod::Stored if size == compressed => {}
            CompressionMethod::Stored => {
                return Err(fail(format!(
                    "is stored uncompressed but declares {size} bytes for {compressed} stored bytes"
                )));
            }
            other => {
                return Err(fail(format!(
                    "uses compression method {other}, which is not supported (only stored and \
                     deflated)"
                )));
            }
        }
        if is_dir && size > 0 {
            return Err(fail(format!(
                "is a directory but declares {size} bytes of data"
            )));
        }
        limits.check_declared(size, compressed).map_err(fail)?;
        total = total.saturating_add(size);
        if total > limits.max_total_bytes {
            return Err(fail(format!(
                "brings the declared total to {total} bytes, more than the limit of {} bytes \
                 for the whole archive",
                limits.max_total_bytes
            )));
        }
        let shown = if is_dir {
            format!("{key}/")
        } else {
            key.clone()
        };
        entries.push(Entry {
            key,
            name: shown,
            raw: name.into_owned(),
            is_dir,
            index,
            size,
        });
    }
    Ok(entries)
}

/// No two entries with the same normal form (`a/b`, `a//b`, `./a/b`, `a/b/`), and no entry
/// inside another that is a file: either would make one entry overwrite another or fail
/// half-way through an extraction.
fn check_paths(path: &Path, entries: &[Entry]) -> Result<HashMap<String, usize>, ArchiveError> {
    let mut by_key = HashMap::with_capacity(entries.len());
    for (i, entry) in entries.iter().enumerate() {
        if let Some(&j) = by_key.get(&entry.key) {
            let first: &Entry = &entries[j];
            return Err(ArchiveError::entry(
                path,
                &entry.raw,
                format!(
                    "names the same path {:?} as entry {:?} (duplicate entries)",
                    entry.key, first.raw
                ),
            ));
        }
        by_key.insert(entry.key.clone(), i);
    }
    for entry in entries {
        let mut ancestor = entry.key.as_str();
        while let Some((parent, _)) = ancestor.rsplit_once('/') {
            if let Some(&j) = by_key.get(parent)
                && !entries[j].is_dir
            {
                return Err(ArchiveError::entry(
                    path,
                    &entry.raw,
                    format!("is inside {parent:?}, which is a file entry, not a directory"),
                ));
            }
            ancestor = parent;
        }
    }
    Ok(by_key)
}

/// Every entry's local header is where the central directory says, and no two entries
/// share bytes: overlapping entries are how the worst zip bombs multiply one compressed
/// stream into many files, and no honest writer makes them.
fn check_layout(
    path: &Path,
    zip: &mut ZipArchive<File>,
    entries: &[Entry],
) -> Result<(), ArchiveError> {
    let directory_start = zip.central_directory_start();
    let mut spans = Vec::with_capacity(entries.len());
    for entry in entries {
        let fail = |why: String| ArchiveError::entry(path, &entry.raw, why);
        let file = zip
            .by_index_raw(entry.index)
            .map_err(|e| fail(format!("its local header cannot be read ({e})")))?;
        let start = file.header_start();
        let end = file
            .data_start()
            .unwrap_or(start)
            .checked_add(file.compressed_size())
            .ok_or_else(|| {
                fail("its declared sizes put its data past the largest file offset".to_owned())
            })?;
        if end > directory_start {
            return Err(fail(format!(
                "its data (bytes {start}..{end}) run into the central directory (at byte \
                 {directory_start}): the archive is truncated or corrupt"
            )));
        }
        spans.push((start, end, &entry.raw));
    }
    spans.sort_unstable();
    for pair in spans.windows(2) {
        let ((_, first_end, first), (second_start, _, second)) = (pair[0], pair[1]);
        if first_end > second_start {
            return Err(ArchiveError::entry(
                path,
                second,
                format!(
                    "shares bytes of the archive with entry {first:?} (overlapping entries, a \
                     zip bomb technique)"
                ),
            ));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests;
