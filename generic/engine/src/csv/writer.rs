//! Writing result files.

use std::fs::File;
use std::io::{self, BufWriter};
use std::path::Path;

/// Writes rows as they come; flushed on drop so a failed run keeps what it had. The
/// numbers are in their shortest form that reads back bit-identical.
pub struct CsvWriter {
    out: csv::Writer<BufWriter<File>>,
    number: ryu::Buffer,
}

impl CsvWriter {
    pub fn create(path: &Path, headers: &[String]) -> io::Result<CsvWriter> {
        if let Some(parent) = path.parent() {
            std::fs::create_dir_all(parent)?;
        }
        let file = BufWriter::new(File::create(path)?);
        let mut out = csv::WriterBuilder::new()
            .quote_style(csv::QuoteStyle::Never)
            .from_writer(file);
        // The header as the FMI cross-check has it: every name double-quoted.
        let quoted: Vec<String> = std::iter::once("time".to_owned())
            .chain(headers.iter().cloned())
            .map(|h| format!("\"{}\"", h.replace('"', "\"\"")))
            .collect();
        out.write_record(&quoted).map_err(io::Error::other)?;
        Ok(CsvWriter {
            out,
            number: ryu::Buffer::new(),
        })
    }

    pub fn row(&mut self, time: f64, values: &[f64]) -> io::Result<()> {
        let CsvWriter { out, number } = self;
        for &v in std::iter::once(&time).chain(values) {
            out.write_field(number.format(v))
                .map_err(io::Error::other)?;
        }
        out.write_record(None::<&[u8]>).map_err(io::Error::other)
    }

    pub fn flush(&mut self) -> io::Result<()> {
        self.out.flush()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::csv::read;

    #[test]
    fn header_is_quoted_time_first_and_numbers_round_trip() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("r.csv");
        let values = [0.1 + 0.2, -1.5e-12, 1e300, 0.0, 12345678.9];
        {
            let mut w = CsvWriter::create(
                &path,
                &[
                    "robot.tip.x".into(),
                    "a\"b".into(),
                    "c".into(),
                    "d".into(),
                    "e".into(),
                ],
            )
            .unwrap();
            w.row(0.0, &values).unwrap();
            w.row(1e-5, &values).unwrap();
            w.flush().unwrap();
        }
        let text = std::fs::read_to_string(&path).unwrap();
        assert!(
            text.starts_with("\"time\",\"robot.tip.x\",\"a\"\"b\",\"c\""),
            "{text}"
        );
        let table = read(&path).unwrap();
        assert_eq!(table.time, vec![0.0, 1e-5]);
        for (j, v) in values.iter().enumerate() {
            assert_eq!(table.columns[j][1].to_bits(), v.to_bits());
        }
    }
}
