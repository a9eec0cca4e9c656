//! Test helper: writes zip archives byte by byte, so that tests can build what no honest
//! writer produces (the zip crate's writer refuses duplicate names and always declares the
//! true sizes): any name, any declared size and CRC, any mode, duplicate and overlapping
//! entries.

use std::io::{Read, Write};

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
        }
    }

    pub(crate) fn mode(mut self, mode: u32) -> RawEntry {
        self.unix_mode = Some(mode);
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
        out.extend_from_slice(&UTF8_NAMES.to_le_bytes());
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
        out.extend_from_slice(&UTF8_NAMES.to_le_bytes());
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
