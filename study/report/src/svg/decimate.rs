//! Thinning a long series for drawing: min/max decimation keeps every spike.

/// Buckets of the min/max decimation: a line keeps at most two points per bucket for a
/// time series and four for a path, far more than the panel's ~230 px of width.
pub const BUCKETS: usize = 1000;

/// Keeps, in each of `buckets` runs of consecutive samples, the samples where `y` is
/// smallest and largest (in their original order), so that spikes stay visible; the
/// first and last samples are always kept.
pub fn decimate(x: &[f64], y: &[f64], buckets: usize) -> (Vec<f64>, Vec<f64>) {
    decimate_by(x, y, buckets, false)
}

/// As [`decimate`], extremes of both coordinates (for x–y paths).
pub fn decimate_path(x: &[f64], y: &[f64], buckets: usize) -> (Vec<f64>, Vec<f64>) {
    decimate_by(x, y, buckets, true)
}

fn decimate_by(x: &[f64], y: &[f64], buckets: usize, both: bool) -> (Vec<f64>, Vec<f64>) {
    let n = x.len().min(y.len());
    let per_bucket = if both { 4 } else { 2 };
    if n <= per_bucket * buckets.max(1) {
        return (x[..n].to_vec(), y[..n].to_vec());
    }
    let mut keep = Vec::with_capacity(per_bucket * buckets + 2);
    keep.push(0);
    for b in 0..buckets {
        let lo = b * n / buckets;
        let hi = ((b + 1) * n / buckets).max(lo + 1);
        let mut picks = vec![argmin(&y[lo..hi]), argmax(&y[lo..hi])];
        if both {
            picks.push(argmin(&x[lo..hi]));
            picks.push(argmax(&x[lo..hi]));
        }
        picks.sort_unstable();
        picks.dedup();
        keep.extend(picks.into_iter().map(|i| lo + i));
    }
    keep.push(n - 1);
    keep.dedup();
    (
        keep.iter().map(|&i| x[i]).collect(),
        keep.iter().map(|&i| y[i]).collect(),
    )
}

/// Index of the smallest value; a NaN wins so that a gap is never decimated away.
fn argmin(v: &[f64]) -> usize {
    let mut best = 0;
    for (i, &x) in v.iter().enumerate() {
        if x.is_nan() {
            return i;
        }
        if x < v[best] {
            best = i;
        }
    }
    best
}

fn argmax(v: &[f64]) -> usize {
    let mut best = 0;
    for (i, &x) in v.iter().enumerate() {
        if x.is_nan() {
            return i;
        }
        if x > v[best] {
            best = i;
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn decimation_keeps_spikes_and_ends() {
        let n = 100_000;
        let x: Vec<f64> = (0..n).map(|i| i as f64).collect();
        let mut y = vec![0.0; n];
        y[31_415] = 100.0;
        y[77_777] = -50.0;
        let (dx, dy) = decimate(&x, &y, 500);
        assert!(dx.len() <= 2 * 500 + 2, "{}", dx.len());
        assert!(dy.contains(&100.0) && dy.contains(&-50.0));
        assert_eq!(dx[0], 0.0);
        assert_eq!(*dx.last().unwrap(), (n - 1) as f64);
        assert!(dx.windows(2).all(|w| w[0] < w[1]), "order kept");
        // Short series pass through.
        let (sx, _) = decimate(&x[..10], &y[..10], 500);
        assert_eq!(sx.len(), 10);
        let (px, py) = decimate_path(&x, &y, 100);
        assert!(px.len() <= 4 * 100 + 2);
        assert!(py.contains(&100.0));
    }
}
