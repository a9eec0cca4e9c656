//! A result file read back as columns of numbers: what a report, a sweep's metrics or a
//! comparison with a reference reads a run through.

use std::path::Path;

/// A CSV read back: headers (without "time") and rows of numbers.
#[derive(Clone, Debug, PartialEq)]
pub struct Table {
    pub headers: Vec<String>,
    pub time: Vec<f64>,
    /// columns[j][i]: value of headers[j] at time[i].
    pub columns: Vec<Vec<f64>>,
}

impl Table {
    pub fn column(&self, name: &str) -> Option<&[f64]> {
        self.headers
            .iter()
            .position(|h| h == name)
            .map(|j| self.columns[j].as_slice())
    }
}

/// Reads a CSV written by [`super::CsvWriter`] (or any cross-check style file).
pub fn read(path: &Path) -> Result<Table, String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let mut lines = text.lines();
    let header = lines
        .next()
        .ok_or_else(|| format!("{}: empty file", path.display()))?;
    let names: Vec<String> = header
        .split(',')
        .map(|h| h.trim().trim_matches('"').to_owned())
        .collect();
    if names.first().map(|s| s.as_str()) != Some("time") {
        return Err(format!(
            "{}: the first column must be \"time\"",
            path.display()
        ));
    }
    let headers = names[1..].to_vec();
    let mut time = Vec::new();
    let mut columns = vec![Vec::new(); headers.len()];
    for (n, line) in lines.enumerate() {
        if line.trim().is_empty() {
            continue;
        }
        let mut fields = line.split(',');
        let parse = |f: Option<&str>| -> Result<f64, String> {
            f.ok_or_else(|| format!("{}: line {} has too few fields", path.display(), n + 2))?
                .trim()
                .parse::<f64>()
                .map_err(|e| format!("{}: line {}: {e}", path.display(), n + 2))
        };
        time.push(parse(fields.next())?);
        for column in columns.iter_mut() {
            column.push(parse(fields.next())?);
        }
    }
    Ok(Table {
        headers,
        time,
        columns,
    })
}
