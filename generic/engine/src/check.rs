//! `check`: a run compared with a stored reference, signal by signal, in the manner of the
//! FMI cross-check (a tolerance band around the reference scaled by the signal's range).

use crate::csv::Table;

/// Allowed deviation: `absolute * range(reference signal) + relative * |reference|`.
#[derive(Clone, Copy, Debug)]
pub struct Tolerance {
    pub relative: f64,
    pub absolute: f64,
}

impl Default for Tolerance {
    fn default() -> Self {
        Tolerance {
            relative: 1e-6,
            absolute: 1e-6,
        }
    }
}

/// Where one signal leaves its band.
#[derive(Clone, Debug, PartialEq)]
pub struct Drift {
    pub signal: String,
    /// First time outside the band, and how many samples are outside.
    pub first_time: f64,
    pub samples_outside: usize,
    /// The largest deviation, when it happened, and the band there.
    pub worst_time: f64,
    pub worst_value: f64,
    pub worst_reference: f64,
    pub worst_allowed: f64,
}

/// Compares `result` with `reference` at every reference time. Errors when a reference
/// signal or time is missing from the result.
pub fn compare(
    result: &Table,
    reference: &Table,
    tolerance: Tolerance,
) -> Result<Vec<Drift>, String> {
    let mut rows = Vec::with_capacity(reference.time.len());
    let mut cursor = 0;
    for &t in &reference.time {
        while cursor < result.time.len() && result.time[cursor] < t - 1e-9 * t.abs().max(1.0) {
            cursor += 1;
        }
        if cursor == result.time.len() || (result.time[cursor] - t).abs() > 1e-9 * t.abs().max(1.0)
        {
            return Err(format!("the run has no sample at the reference time {t}"));
        }
        rows.push(cursor);
    }
    let mut drifts = Vec::new();
    for (j, name) in reference.headers.iter().enumerate() {
        let ours = result
            .column(name)
            .ok_or_else(|| format!("the run has no signal \"{name}\" that the reference has"))?;
        let expected = &reference.columns[j];
        let (lo, hi) = expected
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
                (a.min(x), b.max(x))
            });
        let range = if hi > lo { hi - lo } else { hi.abs().max(1.0) };
        let mut drift: Option<Drift> = None;
        let mut worst_excess = 0.0;
        for (i, &row) in rows.iter().enumerate() {
            let (value, reference_value) = (ours[row], expected[i]);
            let allowed = tolerance.absolute * range + tolerance.relative * reference_value.abs();
            let deviation = (value - reference_value).abs();
            // NaN counts as outside.
            let outside = deviation.is_nan() || deviation > allowed;
            if outside {
                let d = drift.get_or_insert(Drift {
                    signal: name.clone(),
                    first_time: reference.time[i],
                    samples_outside: 0,
                    worst_time: reference.time[i],
                    worst_value: value,
                    worst_reference: reference_value,
                    worst_allowed: allowed,
                });
                d.samples_outside += 1;
                let excess = if deviation.is_nan() {
                    f64::INFINITY
                } else {
                    deviation / allowed.max(f64::MIN_POSITIVE)
                };
                if excess > worst_excess {
                    worst_excess = excess;
                    d.worst_time = reference.time[i];
                    d.worst_value = value;
                    d.worst_reference = reference_value;
                    d.worst_allowed = allowed;
                }
            }
        }
        drifts.extend(drift);
    }
    Ok(drifts)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn table(headers: &[&str], time: &[f64], columns: Vec<Vec<f64>>) -> Table {
        Table {
            headers: headers.iter().map(|s| s.to_string()).collect(),
            time: time.to_vec(),
            columns,
        }
    }

    #[test]
    fn identical_runs_do_not_drift_and_a_changed_sample_does() {
        let reference = table(&["a"], &[0.0, 0.5, 1.0], vec![vec![0.0, 1.0, 2.0]]);
        let result = table(
            &["a", "b"],
            &[0.0, 0.25, 0.5, 0.75, 1.0],
            vec![vec![0.0, 9.0, 1.0, 9.0, 2.0], vec![0.0; 5]],
        );
        assert!(
            compare(&result, &reference, Tolerance::default())
                .unwrap()
                .is_empty()
        );
        let mut changed = result.clone();
        changed.columns[0][2] = 1.001;
        let drifts = compare(&changed, &reference, Tolerance::default()).unwrap();
        assert_eq!(drifts.len(), 1);
        assert_eq!(drifts[0].signal, "a");
        assert_eq!(drifts[0].first_time, 0.5);
        assert_eq!(drifts[0].samples_outside, 1);
    }

    #[test]
    fn nan_is_a_drift_and_missing_signals_or_times_are_errors() {
        let reference = table(&["a"], &[0.0, 1.0], vec![vec![0.0, 1.0]]);
        let nan = table(&["a"], &[0.0, 1.0], vec![vec![0.0, f64::NAN]]);
        assert_eq!(
            compare(&nan, &reference, Tolerance::default())
                .unwrap()
                .len(),
            1
        );
        let other = table(&["b"], &[0.0, 1.0], vec![vec![0.0, 1.0]]);
        assert!(
            compare(&other, &reference, Tolerance::default())
                .unwrap_err()
                .contains("\"a\"")
        );
        let short = table(&["a"], &[0.0], vec![vec![0.0]]);
        assert!(
            compare(&short, &reference, Tolerance::default())
                .unwrap_err()
                .contains("reference time 1")
        );
    }
}
