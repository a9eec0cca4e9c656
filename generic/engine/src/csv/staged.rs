//! A file written in whole or not at all: the bytes go to a temporary file beside the
//! target (same folder, so the same file system) and are renamed onto it once complete.
//! Two writers of one target each write their own temporary file, and the target holds
//! one of them whole, never a mix; a writer that fails or is dropped unfinished removes
//! its temporary file and leaves the target as it was.

use crate::MasterError;
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};
use tempfile::NamedTempFile;

/// The target `-` is standard output, written as it comes.
pub const STDOUT: &str = "-";

/// Where the bytes go.
enum Sink {
    Staged {
        file: BufWriter<NamedTempFile>,
        target: PathBuf,
    },
    Stdout(io::Stdout),
}

/// A file being written to its target.
pub struct Staged {
    sink: Sink,
    /// The target, for messages.
    shown: String,
}

impl Staged {
    /// Starts writing `target` (its folder made if missing), or standard output for `-`.
    pub fn create(target: &Path) -> Result<Staged, MasterError> {
        let shown = if target == Path::new(STDOUT) {
            "standard output".to_owned()
        } else {
            target.display().to_string()
        };
        let fail = |e: io::Error| MasterError(format!("{shown}: {e}"));
        if target == Path::new(STDOUT) {
            return Ok(Staged {
                sink: Sink::Stdout(io::stdout()),
                shown,
            });
        }
        // A device, a pipe or a folder is never replaced by a renamed file.
        if let Ok(meta) = std::fs::metadata(target)
            && !meta.is_file()
        {
            return Err(MasterError(format!(
                "{shown}: exists and is not a regular file (refused: an output replaces only a file)"
            )));
        }
        let folder = match target.parent() {
            Some(p) if !p.as_os_str().is_empty() => p.to_owned(),
            _ => PathBuf::from("."),
        };
        std::fs::create_dir_all(&folder).map_err(fail)?;
        let name = target
            .file_name()
            .map_or("output".into(), |n| n.to_string_lossy().into_owned());
        let file = tempfile::Builder::new()
            .prefix(&format!(".{name}."))
            .suffix(".partial")
            .tempfile_in(&folder)
            .map_err(fail)?;
        Ok(Staged {
            sink: Sink::Staged {
                file: BufWriter::with_capacity(1 << 16, file),
                target: target.to_owned(),
            },
            shown,
        })
    }

    /// The target as messages name it.
    pub fn shown(&self) -> &str {
        &self.shown
    }

    /// An error of writing, naming the target.
    pub fn error(&self, e: impl std::fmt::Display) -> MasterError {
        MasterError(format!("{}: {e}", self.shown))
    }

    /// Flushes everything written and renames it onto the target.
    pub fn commit(self) -> Result<(), MasterError> {
        let shown = self.shown;
        let fail = |e: &dyn std::fmt::Display| MasterError(format!("{shown}: {e}"));
        match self.sink {
            Sink::Stdout(mut out) => out.flush().map_err(|e| fail(&e)),
            Sink::Staged { file, target } => {
                let file = file.into_inner().map_err(|e| fail(&e.into_error()))?;
                file.as_file().sync_data().map_err(|e| fail(&e))?;
                file.persist(&target).map_err(|e| fail(&e.error))?;
                Ok(())
            }
        }
    }
}

impl Write for Staged {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        match &mut self.sink {
            Sink::Staged { file, .. } => file.write(buf),
            Sink::Stdout(out) => out.write(buf),
        }
    }

    fn flush(&mut self) -> io::Result<()> {
        match &mut self.sink {
            Sink::Staged { file, .. } => file.flush(),
            Sink::Stdout(out) => out.flush(),
        }
    }
}

/// Whether `output` is the same file as `input` (both exist and are one file).
pub fn same_file(output: &Path, input: &Path) -> bool {
    same_file::is_same_file(output, input).unwrap_or(false)
}

/// Refuses an output that is one of the run's inputs, naming both.
pub fn refuse_input_as_output(output: &Path, inputs: &[&Path]) -> Result<(), MasterError> {
    match inputs.iter().find(|input| same_file(output, input)) {
        Some(input) => Err(MasterError(format!(
            "{}: the output is {}, an input of the run (refused: it would be overwritten)",
            output.display(),
            input.display()
        ))),
        None => Ok(()),
    }
}
