//! A diverging colour scale for a ratio: blue below 1, near-white at 1, red above, equal
//! factors equally far from the middle (it is linear in the logarithm of the ratio).

/// ColorBrewer's RdBu with 7 classes, from blue to red.
const STOPS: [(u8, u8, u8); 7] = [
    (0x21, 0x66, 0xac),
    (0x67, 0xa9, 0xcf),
    (0xd1, 0xe5, 0xf0),
    (0xf7, 0xf7, 0xf7),
    (0xfd, 0xdb, 0xc7),
    (0xef, 0x8a, 0x62),
    (0xb2, 0x18, 0x2b),
];

/// The ends a scale may have.
pub const LIMITS: [f64; 6] = [2.0, 5.0, 10.0, 20.0, 50.0, 100.0];

/// Ratios from 1/`limit` (full blue) to `limit` (full red); beyond them the ends.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Diverging {
    pub limit: f64,
}

impl Diverging {
    /// The smallest of [`LIMITS`] that holds 90 % of `ratios` (the rest take the colour
    /// of the nearer end), so that a few outliers do not wash out the others.
    pub fn covering(ratios: impl Iterator<Item = f64>) -> Diverging {
        let mut spread: Vec<f64> = ratios
            .filter(|r| r.is_finite() && *r > 0.0)
            .map(|r| r.log10().abs())
            .collect();
        spread.sort_by(f64::total_cmp);
        let widest = match spread.len() {
            0 => 0.0,
            n => spread[((0.9 * n as f64).ceil() as usize).clamp(1, n) - 1],
        };
        let limit = LIMITS
            .into_iter()
            .find(|l: &f64| l.log10() >= widest - 1e-12)
            .unwrap_or(LIMITS[LIMITS.len() - 1]);
        Diverging { limit }
    }

    /// Where `ratio` lies on the scale, −1 (1/limit or below) to 1 (limit or above).
    pub fn position(&self, ratio: f64) -> f64 {
        (ratio.log10() / self.limit.log10()).clamp(-1.0, 1.0)
    }

    /// The colour of `ratio`, `#rrggbb`.
    pub fn colour(&self, ratio: f64) -> String {
        colour_at(self.position(ratio))
    }
}

/// The colour at `p` ∈ [−1, 1] along the stops.
pub fn colour_at(p: f64) -> String {
    let x = (p.clamp(-1.0, 1.0) + 1.0) / 2.0 * (STOPS.len() - 1) as f64;
    let i = (x.floor() as usize).min(STOPS.len() - 2);
    let f = x - i as f64;
    let (a, b) = (STOPS[i], STOPS[i + 1]);
    let mix = |u: u8, v: u8| (f64::from(u) + f * (f64::from(v) - f64::from(u))).round() as u8;
    format!(
        "#{:02x}{:02x}{:02x}",
        mix(a.0, b.0),
        mix(a.1, b.1),
        mix(a.2, b.2)
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ratios_map_symmetrically_in_the_logarithm() {
        let s = Diverging { limit: 4.0 };
        assert_eq!(s.colour(1.0), "#f7f7f7");
        assert_eq!(s.colour(0.25), "#2166ac");
        assert_eq!(s.colour(4.0), "#b2182b");
        assert_eq!(s.colour(100.0), "#b2182b");
        assert!((s.position(2.0) + s.position(0.5)).abs() < 1e-12);
        assert_eq!(colour_at(-1.0 / 3.0), "#d1e5f0");
    }

    #[test]
    fn the_scale_covers_the_widest_ratio() {
        let limit = |r: &[f64]| Diverging::covering(r.iter().copied()).limit;
        assert_eq!(limit(&[1.1, 0.9]), 2.0);
        assert_eq!(limit(&[0.3, 1.0]), 5.0);
        assert_eq!(limit(&[7.0, f64::NAN]), 10.0);
        assert_eq!(limit(&[0.05]), 20.0);
        assert_eq!(limit(&[1e-5]), 100.0);
        assert_eq!(limit(&[]), 2.0);
        // One outlier in ten does not widen the scale; two do.
        let mut many = vec![1.5; 9];
        many.push(1e-4);
        assert_eq!(limit(&many), 2.0);
        many.push(1e-4);
        assert_eq!(limit(&many), 100.0);
    }
}
