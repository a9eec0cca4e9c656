//! Copying one entry's inflated bytes, counted, never more than it declared.
//!
//! The declared size was checked against the limits when the archive was opened; what an
//! entry really inflates to is known only by inflating it. So the copy reads through
//! `take(declared + 1)`: one byte past the declaration proves a lie without inflating (or
//! allocating, or writing) the rest of a zip bomb, whatever its real size. zip 9.9.0 makes
//! the same check inside its reader; this one does not depend on it.

use std::io::{self, Read, Write};

/// Size of the copy buffer: the most held in memory at once while extracting.
const BUFFER: usize = 64 * 1024;

/// Why a copy stopped.
#[derive(Debug)]
pub(crate) enum CopyError {
    /// Inflating failed: corrupt or truncated data, a CRC mismatch, or the zip crate's own
    /// size check.
    Read(io::Error),
    /// The destination refused the bytes.
    Write(io::Error),
    /// More bytes came out than the entry declared.
    Longer,
    /// Fewer bytes came out than the entry declared (this many).
    Shorter(u64),
}

impl CopyError {
    /// The rule broken, for a message that already names the archive and the entry.
    pub(crate) fn rule(&self, declared: u64) -> String {
        match self {
            CopyError::Read(e) => format!("cannot be inflated ({e}); it declares {declared} bytes"),
            CopyError::Write(e) => format!("cannot be written ({e})"),
            CopyError::Longer => format!(
                "inflates to more than the {declared} bytes it declares (a zip bomb or a \
                 corrupt archive); reading stopped there"
            ),
            CopyError::Shorter(n) => {
                format!("inflates to {n} bytes, fewer than the {declared} bytes it declares")
            }
        }
    }
}

/// Copies exactly `declared` bytes of `reader` into `out`.
pub(crate) fn copy_declared<R: Read, W: Write>(
    reader: R,
    out: &mut W,
    declared: u64,
) -> Result<(), CopyError> {
    let mut reader = reader.take(declared.saturating_add(1));
    let mut buffer = vec![0u8; BUFFER];
    let mut copied: u64 = 0;
    loop {
        let n = match reader.read(&mut buffer) {
            Ok(0) => break,
            Ok(n) => n,
            Err(e) if e.kind() == io::ErrorKind::Interrupted => continue,
            Err(e) => return Err(CopyError::Read(e)),
        };
        copied += n as u64;
        if copied > declared {
            return Err(CopyError::Longer);
        }
        out.write_all(&buffer[..n]).map_err(CopyError::Write)?;
    }
    if copied < declared {
        return Err(CopyError::Shorter(copied));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A reader of endless zeros that counts what was taken from it.
    struct Endless(u64);

    impl Read for Endless {
        fn read(&mut self, buf: &mut [u8]) -> io::Result<usize> {
            buf.fill(0);
            self.0 += buf.len() as u64;
            Ok(buf.len())
        }
    }

    #[test]
    fn an_endless_entry_is_stopped_one_byte_past_its_declaration() {
        let mut source = Endless(0);
        let mut out = Vec::new();
        let e = copy_declared(&mut source, &mut out, 100).unwrap_err();
        assert!(matches!(e, CopyError::Longer));
        assert!(e.rule(100).contains("more than the 100 bytes it declares"));
        assert_eq!(source.0, 101, "read no more than declared + 1");
        assert_eq!(out.len(), 0, "the chunk that overflowed is not written");
    }

    #[test]
    fn exact_short_and_failing_copies() {
        let mut out = Vec::new();
        copy_declared(&b"hello"[..], &mut out, 5).unwrap();
        assert_eq!(out, b"hello");
        let e = copy_declared(&b"hi"[..], &mut Vec::new(), 5).unwrap_err();
        assert_eq!(
            e.rule(5),
            "inflates to 2 bytes, fewer than the 5 bytes it declares"
        );
        let mut full = [0u8; 2];
        let e = copy_declared(&b"hello"[..], &mut &mut full[..], 5).unwrap_err();
        assert!(matches!(e, CopyError::Write(_)), "{e:?}");
    }
}
