//! Writing result files.

use super::staged::Staged;
use crate::MasterError;
use std::path::Path;

/// How a numeric column is written.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    /// In the shortest form that reads back bit-identical (ryu).
    Real,
    /// As an integer (an Integer, a Boolean as 0 or 1, an Enumeration's value).
    Integer,
}

/// Writes rows as they come, to a temporary file beside the target (or to standard
/// output for `-`), renamed onto it by [`CsvWriter::finish`]: a run that is dropped
/// unfinished leaves nothing, two runs on one target leave one of them whole. Reals are
/// in their shortest form that reads back bit-identical, Integers as integers, and the
/// String columns after the numbers, quoted as CSV quotes (RFC 4180: a field with a
/// comma, a quote or a line break in double quotes, its quotes doubled).
pub struct CsvWriter {
    out: csv::Writer<Staged>,
    number: ryu::Buffer,
    integer: itoa::Buffer,
    formats: Vec<Format>,
    quoted: String,
}

impl CsvWriter {
    /// A file of Real columns named `headers`.
    pub fn create(path: &Path, headers: &[String]) -> Result<CsvWriter, MasterError> {
        CsvWriter::typed(path, headers, &vec![Format::Real; headers.len()], &[])
    }

    /// A file of numeric columns named `headers`, each written as `formats` says, then
    /// String columns named `strings`.
    pub fn typed(
        path: &Path,
        headers: &[String],
        formats: &[Format],
        strings: &[String],
    ) -> Result<CsvWriter, MasterError> {
        let staged = Staged::create(path)?;
        let mut out = csv::WriterBuilder::new()
            .quote_style(csv::QuoteStyle::Never)
            .buffer_capacity(1 << 16)
            .from_writer(staged);
        // The header as the FMI cross-check has it: every name double-quoted.
        let quoted: Vec<String> = std::iter::once("time")
            .chain(headers.iter().chain(strings).map(String::as_str))
            .map(|h| format!("\"{}\"", h.replace('"', "\"\"")))
            .collect();
        out.write_record(&quoted)
            .map_err(|e| out.get_ref().error(e))?;
        Ok(CsvWriter {
            out,
            number: ryu::Buffer::new(),
            integer: itoa::Buffer::new(),
            formats: formats.to_vec(),
            quoted: String::new(),
        })
    }

    /// A row of numbers (no String columns).
    pub fn row(&mut self, time: f64, values: &[f64]) -> Result<(), MasterError> {
        self.row_with_strings(time, values, &[])
    }

    /// A row: the time, the numbers, the Strings.
    pub fn row_with_strings(
        &mut self,
        time: f64,
        values: &[f64],
        strings: &[String],
    ) -> Result<(), MasterError> {
        let CsvWriter {
            out,
            number,
            integer,
            formats,
            quoted,
        } = self;
        if let Err(e) = out.write_field(number.format(time)) {
            return Err(out.get_ref().error(e));
        }
        for (i, &v) in values.iter().enumerate() {
            let field = match formats.get(i) {
                // A value read from an fmi2Integer or an fmi2Boolean is a whole number.
                Some(Format::Integer) => integer.format(v as i64),
                _ => number.format(v),
            };
            if let Err(e) = out.write_field(field) {
                return Err(out.get_ref().error(e));
            }
        }
        for text in strings {
            if let Err(e) = out.write_field(csv_field(text, quoted)) {
                return Err(out.get_ref().error(e));
            }
        }
        out.write_record(None::<&[u8]>)
            .map_err(|e| out.get_ref().error(e))
    }

    /// The target as messages name it.
    pub fn shown(&self) -> &str {
        self.out.get_ref().shown()
    }

    /// Flushes every row and puts the file in place.
    pub fn finish(self) -> Result<(), MasterError> {
        let staged = self.out.into_inner().map_err(|e| {
            let error = e.error().to_string();
            e.into_inner().get_ref().error(error)
        })?;
        staged.commit()
    }
}

/// `text` as a CSV field (RFC 4180), through `scratch` when it needs quotes.
fn csv_field<'a>(text: &'a str, scratch: &'a mut String) -> &'a str {
    if !text.contains([',', '"', '\n', '\r']) {
        return text;
    }
    scratch.clear();
    scratch.push('"');
    scratch.push_str(&text.replace('"', "\"\""));
    scratch.push('"');
    scratch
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
        assert!(!path.exists(), "the target appears only when finished");
        w.finish().unwrap();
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
        assert_eq!(
            std::fs::read_dir(dir.path()).unwrap().count(),
            1,
            "no temporary file left"
        );
    }

    #[test]
    fn an_unfinished_file_leaves_the_target_as_it_was_and_nothing_beside_it() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("r.csv");
        std::fs::write(&path, "before").unwrap();
        let mut w = CsvWriter::create(&path, &["x".into()]).unwrap();
        w.row(0.0, &[1.0]).unwrap();
        drop(w);
        assert_eq!(std::fs::read_to_string(&path).unwrap(), "before");
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
    }

    #[test]
    fn two_writers_of_one_target_leave_one_of_them_whole() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("r.csv");
        let mut a = CsvWriter::create(&path, &["x".into()]).unwrap();
        let mut b = CsvWriter::create(&path, &["x".into()]).unwrap();
        for k in 0..10_000 {
            a.row(k as f64, &[1.0]).unwrap();
            b.row(k as f64, &[2.0]).unwrap();
        }
        a.finish().unwrap();
        b.finish().unwrap();
        let table = read(&path).unwrap();
        assert_eq!(table.time.len(), 10_000);
        assert!(table.columns[0].iter().all(|&x| x == 2.0));
    }

    #[test]
    fn integers_are_written_as_integers_and_strings_quoted_as_csv_quotes() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("r.csv");
        {
            let mut w = CsvWriter::typed(
                &path,
                &["a.x".into(), "a.n".into(), "a.on".into()],
                &[Format::Real, Format::Integer, Format::Integer],
                &["a.s".into(), "a.t".into()],
            )
            .unwrap();
            w.row_with_strings(
                0.5,
                &[1.0, f64::from(i32::MAX), 1.0],
                &["plain".into(), "a, \"b\"\nc".into()],
            )
            .unwrap();
            w.finish().unwrap();
        }
        let text = std::fs::read_to_string(&path).unwrap();
        assert_eq!(
            text,
            "\"time\",\"a.x\",\"a.n\",\"a.on\",\"a.s\",\"a.t\"\n\
             0.5,1.0,2147483647,1,plain,\"a, \"\"b\"\"\nc\"\n"
        );
    }
}
