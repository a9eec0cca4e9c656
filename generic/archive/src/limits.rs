//! How much an archive may make us allocate, write or inflate.
//!
//! The limits are checked twice: on the sizes the central directory declares, when the
//! archive is opened (so an honest but oversized archive is refused before any byte is
//! inflated), and on the bytes actually inflated, while reading (so a lying one is refused
//! as soon as it inflates past what it declared, see `bounded`).

const MIB: u64 = 1 << 20;
const GIB: u64 = 1 << 30;

/// Bounds on an archive's entries. `Limits::default()` suits FMUs and SSPs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Limits {
    /// Most entries (files and directories) in the central directory, duplicates counted.
    pub max_entries: usize,
    /// Most bytes one entry may inflate to.
    pub max_entry_bytes: u64,
    /// Most bytes all entries together may inflate to (what an extraction writes to disk).
    pub max_total_bytes: u64,
    /// Highest compression ratio (inflated bytes per compressed byte) of an entry larger
    /// than `ratio_applies_above`.
    pub max_ratio: u64,
    /// Entries up to this many inflated bytes may have any ratio: a small file of padding
    /// compresses a thousandfold, and costs nothing.
    pub ratio_applies_above: u64,
}

impl Default for Limits {
    /// Limits far above any real FMU or SSP and far below what hurts the machine.
    ///
    /// - 100 000 entries: our FMUs hold about 10 entries (≈1 MB), an SSP a few dozen; an FMU
    ///   that ships its sources or a resource tree may have thousands. A hundred thousand
    ///   names still take only a few MB to check, while a central directory of millions of
    ///   (possibly duplicate) entries is refused.
    /// - 2 GiB per entry: the largest real entry is a shared library or a resource table of
    ///   some MB; 2 GiB leaves three orders of magnitude, and is the most one `read` may
    ///   hold in memory.
    /// - 4 GiB in total: the most an extraction into a temporary directory may write, so
    ///   that a hostile FMU cannot fill the disk.
    /// - 1000:1 above 4 MiB: deflate cannot exceed about 1032:1, and only data that is
    ///   practically one repeated byte, which is what zip bombs are made of, comes near it;
    ///   real FMU contents (XML, C, binaries, CSV tables) stay below 20:1. The rule also
    ///   refuses, before inflating anything, declared sizes deflate cannot produce from the
    ///   stored bytes. Entries up to 4 MiB are exempt: their ratio costs nothing.
    fn default() -> Limits {
        Limits {
            max_entries: 100_000,
            max_entry_bytes: 2 * GIB,
            max_total_bytes: 4 * GIB,
            max_ratio: 1000,
            ratio_applies_above: 4 * MIB,
        }
    }
}

impl Limits {
    /// Checks the sizes the central directory declares for one entry; the error is the
    /// rule broken, for the caller to prefix with the archive and the entry.
    pub(crate) fn check_declared(&self, size: u64, compressed: u64) -> Result<(), String> {
        if size > self.max_entry_bytes {
            return Err(format!(
                "declares {size} bytes, more than the limit of {} bytes per entry",
                self.max_entry_bytes
            ));
        }
        if size > self.ratio_applies_above && size > compressed.saturating_mul(self.max_ratio) {
            return Err(format!(
                "declares {size} bytes from {compressed} compressed bytes, a compression ratio \
                 above the limit of {}:1 (a zip bomb)",
                self.max_ratio
            ));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_limits_accept_a_real_fmu_entry_and_refuse_bombs() {
        let limits = Limits::default();
        // A 1 MB shared library deflated to 400 kB, a 10 MB XML file at 20:1.
        assert!(limits.check_declared(1_000_000, 400_000).is_ok());
        assert!(limits.check_declared(10_000_000, 500_000).is_ok());
        // A small file of zeros: any ratio.
        assert!(limits.check_declared(4 * MIB, 4_000).is_ok());
        // 100 MB of zeros deflated at deflate's ceiling (1032:1).
        let e = limits
            .check_declared(100 * MIB, 100 * MIB / 1032)
            .unwrap_err();
        assert!(
            e.contains("compression ratio above the limit of 1000:1"),
            "{e}"
        );
        let e = limits.check_declared(3 * GIB, 3 * GIB).unwrap_err();
        assert!(
            e.contains("more than the limit of 2147483648 bytes per entry"),
            "{e}"
        );
        // Nothing compressed at all for a large entry: no overflow, refused.
        assert!(limits.check_declared(5 * MIB, 0).is_err());
        assert!(limits.check_declared(u64::MAX, u64::MAX).is_err());
    }
}
