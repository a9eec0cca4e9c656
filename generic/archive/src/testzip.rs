//! Test helper: writes zip archives byte by byte, so that tests can build what no honest
//! writer produces (the zip crate's writer refuses duplicate names and always declares the
//! true sizes): any name, any declared size and CRC, any mode, duplicate and overlapping
//! entries.

use std::io::{Read, Write};
use std::path::{Path, PathBuf};

use crate::{Archive, Limits};

/// One entry as it is written: `data` are the bytes stored in the archive (already
/// deflated for method 8).
pub(crate) struct RawEntry {
    pub(crate) name: Vec<u8>,
    pub(crate) method: u16,
    pub(crate) data: Vec<u8>,
    pub(crate) size: u32,
    pub(crate) crc: u32,
    /// Unix mode, written in the upper half of the external attributes by a "Unix" writer.
    pub(crate) unix_mode: Option<u32>,
    /// Write no local header: the central directory points at entry `i`'s.
    pub(crate) same_data_as: Option<usize>,
    /// General-purpose flags besides "names are UTF-8" (bit 0: encrypted).
    pub(crate) flags: u16,
}

impl RawEntry {
    /// A stored entry holding `data`, with its true size and CRC.
    pub(crate) fn stored(name: impl AsRef<[u8]>, data: &[u8]) -> RawEntry {
        RawEntry {
            name: name.as_ref().to_vec(),
            method: 0,
            data: data.to_vec(),
            size: u32::try_from(data.len()).unwrap(),
            crc: crc32fast::hash(data),
            unix_mode: None,
            same_data_as: None,
            flags: 0,
        }
    }

    /// A deflated entry inflating to `inflated`, declaring `size` bytes (true or not) and
    /// the true CRC.
    pub(crate) fn deflated(name: impl AsRef<[u8]>, inflated: &[u8], size: u32) -> RawEntry {
        RawEntry {
            name: name.as_ref().to_vec(),
            method: 8,
            data: deflate(inflated),
            size,
            crc: crc32fast::hash(inflated),
            unix_mode: None,
            same_data_as: None,
            flags: 0,
        }
    }

    pub(crate) fn mode(mut self, mode: u32) -> RawEntry {
        self.unix_mode = Some(mode);
        self
    }

    pub(crate) fn declaring(mut self, size: u32) -> RawEntry {
        self.size = size;
        self
    }
}

/// The bytes of a zip archive of `entries`, in order: local headers and data, central
/// directory, end record.
pub(crate) fn write_zip(entries: &[RawEntry]) -> Vec<u8> {
    const UTF8_NAMES: u16 = 1 << 11;
    const DOS_DATE_1980_01_01: u16 = (1 << 5) | 1;
    let u16_ = |n: usize| u16::try_from(n).unwrap().to_le_bytes();
    let u32_ = |n: usize| u32::try_from(n).unwrap().to_le_bytes();
    let mut out = Vec::new();
    let mut offsets = Vec::new();
    for entry in entries {
        if let Some(i) = entry.same_data_as {
            offsets.push(offsets[i]);
            continue;
        }
        offsets.push(out.len());
        out.extend_from_slice(b"PK\x03\x04");
        out.extend_from_slice(&20u16.to_le_bytes());
        out.extend_from_slice(&(UTF8_NAMES | entry.flags).to_le_bytes());
        out.extend_from_slice(&entry.method.to_le_bytes());
        out.extend_from_slice(&0u16.to_le_bytes());
        out.extend_from_slice(&DOS_DATE_1980_01_01.to_le_bytes());
        out.extend_from_slice(&entry.crc.to_le_bytes());
        out.extend_from_slice(&u32_(entry.data.len()));
        out.extend_from_slice(&entry.size.to_le_bytes());
        out.extend_from_slice(&u16_(entry.name.len()));
        out.extend_from_slice(&0u16.to_le_bytes());
        out.extend_from_slice(&entry.name);
        out.extend_from_slice(&entry.data);
    }
    let directory_start = out.len();
    for (entry, offset) in entries.iter().zip(&offsets) {
        // Version made by: 3 = Unix (the external attributes hold a mode), 0 = MS-DOS.
        let made_by: u16 = if entry.unix_mode.is_some() {
            (3 << 8) | 20
        } else {
            20
        };
        out.extend_from_slice(b"PK\x01\x02");
        out.extend_from_slice(&made_by.to_le_bytes());
        out.extend_from_slice(&20u16.to_le_bytes());
        out.extend_from_slice(&(UTF8_NAMES | entry.flags).to_le_bytes());
        out.extend_from_slice(&entry.method.to_le_bytes());
        out.extend_from_slice(&0u16.to_le_bytes());
        out.extend_from_slice(&DOS_DATE_1980_01_01.to_le_bytes());
        out.extend_from_slice(&entry.crc.to_le_bytes());
        out.extend_from_slice(&u32_(entry.data.len()));
        out.extend_from_slice(&entry.size.to_le_bytes());
        out.extend_from_slice(&u16_(entry.name.len()));
        out.extend_from_slice(&0u16.to_le_bytes()); // extra
        out.extend_from_slice(&0u16.to_le_bytes()); // comment
        out.extend_from_slice(&0u16.to_le_bytes()); // disk
        out.extend_from_slice(&0u16.to_le_bytes()); // internal attributes
        out.extend_from_slice(&(entry.unix_mode.unwrap_or(0) << 16).to_le_bytes());
        out.extend_from_slice(&u32_(*offset));
        out.extend_from_slice(&entry.name);
    }
    let directory_len = out.len() - directory_start;
    out.extend_from_slice(b"PK\x05\x06");
    out.extend_from_slice(&0u16.to_le_bytes());
    out.extend_from_slice(&0u16.to_le_bytes());
    out.extend_from_slice(&u16_(entries.len()));
    out.extend_from_slice(&u16_(entries.len()));
    out.extend_from_slice(&u32_(directory_len));
    out.extend_from_slice(&u32_(directory_start));
    out.extend_from_slice(&0u16.to_le_bytes());
    out
}

/// `data` as a raw deflate stream, taken out of an archive the zip crate's writer made.
pub(crate) fn deflate(data: &[u8]) -> Vec<u8> {
    let mut writer = zip::ZipWriter::new(std::io::Cursor::new(Vec::new()));
    let options = zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated)
        .compression_level(Some(1));
    writer.start_file("x", options).unwrap();
    writer.write_all(data).unwrap();
    let bytes = writer.finish().unwrap().into_inner();
    let mut archive = zip::ZipArchive::new(std::io::Cursor::new(bytes)).unwrap();
    let mut raw = Vec::new();
    archive
        .by_index_raw(0)
        .unwrap()
        .read_to_end(&mut raw)
        .unwrap();
    raw
}

/// `n` zeros (n ≥ 1) as a raw deflate stream, written by hand as a bomb maker would and
/// in no time: one literal zero, then back-references of 258 bytes at distance 1, 13 bits
/// each in the fixed Huffman code (RFC 1951 §3.2.6), so 50 MB take about 300 kB.
pub(crate) fn deflated_zeros(n: usize) -> Vec<u8> {
    let mut bits = Bits::default();
    bits.put(1, 1); // BFINAL
    bits.put(0b01, 2); // BTYPE: fixed Huffman codes
    let literal_zero = |bits: &mut Bits| bits.code(0x30, 8);
    literal_zero(&mut bits);
    let mut left = n - 1;
    while left >= 258 {
        bits.code(0xC5, 8); // length code 285: 258 bytes
        bits.code(0, 5); // distance code 0: distance 1
        left -= 258;
    }
    for _ in 0..left {
        literal_zero(&mut bits);
    }
    bits.code(0, 7); // end of block (256)
    bits.bytes
}

/// A deflate bit stream: data elements least significant bit first, Huffman codes most
/// significant bit first.
#[derive(Default)]
struct Bits {
    bytes: Vec<u8>,
    used: u32,
}

impl Bits {
    fn put(&mut self, value: u32, count: u32) {
        for i in 0..count {
            if self.used.is_multiple_of(8) {
                self.bytes.push(0);
            }
            let bit = u8::from(value >> i & 1 == 1);
            *self.bytes.last_mut().unwrap() |= bit << (self.used % 8);
            self.used += 1;
        }
    }

    fn code(&mut self, code: u32, length: u32) {
        let reversed = code.reverse_bits() >> (32 - length);
        self.put(reversed, length);
    }
}

/// An archive the zip crate's own writer made: `(name, contents)`, a name ending in `/`
/// being a directory.
pub(crate) fn honest_zip(entries: &[(&str, &[u8])]) -> Vec<u8> {
    let mut writer = zip::ZipWriter::new(std::io::Cursor::new(Vec::new()));
    let options = zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated)
        .unix_permissions(0o644);
    for (name, contents) in entries {
        if name.ends_with('/') {
            writer.add_directory(*name, options).unwrap();
        } else {
            writer.start_file(*name, options).unwrap();
            writer.write_all(contents).unwrap();
        }
    }
    writer.finish().unwrap().into_inner()
}

/// A scratch directory holding the archive `a.zip` and, after `refuse`, the extraction
/// directory `out`: nothing else may ever appear in it.
pub(crate) struct Scratch {
    pub(crate) dir: tempfile::TempDir,
    pub(crate) zip: PathBuf,
    pub(crate) out: PathBuf,
}

impl Scratch {
    pub(crate) fn new(bytes: &[u8]) -> Scratch {
        let dir = tempfile::tempdir().unwrap();
        let zip = dir.path().join("a.zip");
        std::fs::write(&zip, bytes).unwrap();
        let out = dir.path().join("out");
        Scratch { dir, zip, out }
    }

    /// The paths under the scratch directory, relative, sorted; symlinks not followed.
    pub(crate) fn tree(&self) -> Vec<String> {
        tree(self.dir.path())
    }

    /// Asserts that only the archive and things under `out` exist.
    pub(crate) fn assert_nothing_outside_out(&self) {
        for path in self.tree() {
            assert!(
                path == "a.zip" || path == "out" || path.starts_with("out/"),
                "{path} was written outside the extraction directory"
            );
        }
    }
}

/// The paths under `root`, relative and sorted, symlinks not followed.
pub(crate) fn tree(root: &Path) -> Vec<String> {
    let mut paths = Vec::new();
    let mut pending = vec![root.to_owned()];
    while let Some(dir) = pending.pop() {
        for item in std::fs::read_dir(&dir).unwrap() {
            let path = item.unwrap().path();
            let relative = path
                .strip_prefix(root)
                .unwrap()
                .to_string_lossy()
                .into_owned();
            if std::fs::symlink_metadata(&path).unwrap().is_dir() {
                pending.push(path);
            }
            paths.push(relative);
        }
    }
    paths.sort();
    paths
}

/// Writes `bytes` as an archive and expects it refused, by `open` or else by `extract_all`;
/// checks that nothing was written outside the extraction directory and returns the
/// scratch directory and the message.
pub(crate) fn refuse(bytes: &[u8], limits: Limits) -> (Scratch, String) {
    let scratch = Scratch::new(bytes);
    let result = Archive::open(&scratch.zip, limits).and_then(|mut a| a.extract_all(&scratch.out));
    let message = result.expect_err("the archive was accepted").to_string();
    scratch.assert_nothing_outside_out();
    (scratch, message)
}

/// Asserts that `message` names the archive, the entry and the rule.
pub(crate) fn assert_names(message: &str, archive: &Path, entry: &str, rule: &str) {
    let prefix = format!("{}: entry {entry:?}: ", archive.display());
    assert!(
        message.starts_with(&prefix),
        "{message:?} does not start with {prefix:?}"
    );
    assert!(message.contains(rule), "{message:?} does not say {rule:?}");
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hand_made_deflate_of_zeros_inflates_to_zeros() {
        for n in [1, 2, 258, 259, 1000, 100_000] {
            let mut entry = RawEntry::stored("z", &vec![0u8; n]);
            entry.method = 8;
            entry.data = deflated_zeros(n);
            let bytes = write_zip(&[entry]);
            let mut zip = zip::ZipArchive::new(std::io::Cursor::new(bytes)).unwrap();
            let mut inflated = Vec::new();
            zip.by_index(0).unwrap().read_to_end(&mut inflated).unwrap();
            assert_eq!(inflated, vec![0u8; n], "{n}");
        }
        assert!(deflated_zeros(50_000_000).len() < 320_000);
    }
}
