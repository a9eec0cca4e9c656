//! The raw names of the central directory, read by us rather than through the zip crate.
//!
//! zip 9.9.0 keeps the entries in a map keyed by the raw name, so of two entries with the
//! same name only one is visible (`len()`, `by_index`, `file_names` all see one), and
//! `has_duplicate_names()` says only *that* some name repeats. Tools disagree about which of
//! the two is "the" file (the first, the last, both in turn), so an archive with duplicates
//! means different things to different readers and is refused; to say *which* name repeats,
//! and to count every entry against the limit, this module walks the central directory
//! headers from where the crate found the directory to start.

use std::io::{self, Read, Seek, SeekFrom};

/// Signature of a central directory file header (APPNOTE 4.3.12).
const CENTRAL_HEADER: [u8; 4] = *b"PK\x01\x02";
/// Fixed part of a central directory file header, signature included.
const FIXED_LEN: usize = 46;

/// The raw names of the central directory headers from `start` on, in order, stopping at
/// the first thing that is not a central header (the end records) or after `max` names.
pub(crate) fn raw_names<R: Read + Seek>(
    reader: &mut R,
    start: u64,
    max: usize,
) -> io::Result<Vec<Vec<u8>>> {
    reader.seek(SeekFrom::Start(start))?;
    let mut reader = io::BufReader::new(reader);
    let mut names = Vec::new();
    let mut fixed = [0u8; FIXED_LEN];
    while names.len() < max {
        match reader.read_exact(&mut fixed) {
            Ok(()) => {}
            Err(e) if e.kind() == io::ErrorKind::UnexpectedEof => break,
            Err(e) => return Err(e),
        }
        if fixed[..4] != CENTRAL_HEADER {
            break;
        }
        let field = |at: usize| usize::from(u16::from_le_bytes([fixed[at], fixed[at + 1]]));
        let (name_len, extra_len, comment_len) = (field(28), field(30), field(32));
        let mut name = vec![0u8; name_len];
        reader.read_exact(&mut name)?;
        let skip = i64::try_from(extra_len + comment_len).unwrap_or(i64::MAX);
        reader.seek_relative(skip)?;
        names.push(name);
    }
    Ok(names)
}

/// The first raw name that occurs twice.
pub(crate) fn first_duplicate(names: &[Vec<u8>]) -> Option<&[u8]> {
    let mut seen = std::collections::HashSet::new();
    names
        .iter()
        .find(|name| !seen.insert(name.as_slice()))
        .map(Vec::as_slice)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testzip::{RawEntry, write_zip};

    #[test]
    fn every_header_is_seen_even_those_the_crate_collapses() {
        let bytes = write_zip(&[
            RawEntry::stored("a", b"1"),
            RawEntry::stored("b", b"2"),
            RawEntry::stored("a", b"3"),
        ]);
        let mut cursor = io::Cursor::new(bytes);
        let zip = zip::ZipArchive::new(&mut cursor).unwrap();
        assert_eq!(zip.len(), 2, "zip 9.9.0 shows one entry per name");
        assert!(zip.has_duplicate_names());
        let start = zip.central_directory_start();
        let names = raw_names(&mut cursor, start, 100).unwrap();
        assert_eq!(names, [b"a".to_vec(), b"b".to_vec(), b"a".to_vec()]);
        assert_eq!(first_duplicate(&names), Some(&b"a"[..]));
        assert_eq!(raw_names(&mut cursor, start, 2).unwrap().len(), 2);
    }
}
