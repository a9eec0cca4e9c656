//! The runs of a sweep: its points (a grid of the factors' levels, or a Latin hypercube
//! over their ranges), each repeated over the noise seeds.
//!
//! The placement is a pure function of the sweep file, so every machine (and every worker
//! of a cluster, which runs a share of the runs by index) computes the same runs.

use super::model::{DesignKind, Factor, Level, Levels, Scale, Sweep};
use rand_xoshiro::SplitMix64;
use rand_xoshiro::rand_core::{Rng, SeedableRng};

/// SplitMix64's mix of `z`: the first number of the generator seeded with it.
fn mix(z: u64) -> u64 {
    SplitMix64::seed_from_u64(z).next_u64()
}

/// The k-th uniform number in (0, 1) of stream `stream` of the design's seed: a pure
/// function of the three (a counter-based generator: SplitMix64 over the seed, the stream
/// and k), from 53 random bits, never 0 or 1.
fn uniform(seed: u64, stream: u64, k: u64) -> f64 {
    let bits = mix(mix(mix(seed ^ mix(stream)) ^ k));
    ((bits >> 11) as f64 + 0.5) * (1.0 / (1u64 << 53) as f64)
}

/// One run: a point of the design with one seed.
#[derive(Clone, Debug, PartialEq)]
pub struct Run {
    /// Position in the table (points in order, the seeds of a point together).
    pub index: usize,
    pub point: usize,
    pub seed: Option<i64>,
    /// One level per factor, in the file's order.
    pub levels: Vec<Level>,
}

/// Level `i` of `count` evenly spaced over a range, its ends exact.
fn spaced(low: f64, high: f64, scale: Scale, i: usize, count: usize) -> f64 {
    if i == 0 {
        return low;
    }
    if i + 1 == count {
        return high;
    }
    let u = i as f64 / (count - 1) as f64;
    at(low, high, scale, u)
}

/// The point a fraction `u` of the way through a range.
fn at(low: f64, high: f64, scale: Scale, u: f64) -> f64 {
    match scale {
        Scale::Linear => low + u * (high - low),
        Scale::Log => (low.ln() + u * (high.ln() - low.ln())).exp(),
    }
}

/// The levels a grid takes of a factor.
fn grid_levels(factor: &Factor) -> Vec<Level> {
    match &factor.levels {
        Levels::List(levels) => levels.clone(),
        Levels::Range {
            low,
            high,
            count,
            scale,
        } => {
            let count = count.unwrap_or(2);
            (0..count)
                .map(|i| Level::Number(spaced(*low, *high, *scale, i, count)))
                .collect()
        }
    }
}

/// The design's points, each one level per factor.
pub fn points(sweep: &Sweep) -> Vec<Vec<Level>> {
    match sweep.design {
        DesignKind::Grid => {
            // The first factor varies slowest, as nested loops written in file order.
            let mut points = vec![Vec::new()];
            for factor in &sweep.factors {
                let levels = grid_levels(factor);
                points = points
                    .into_iter()
                    .flat_map(|p| {
                        levels.iter().map(move |l| {
                            let mut q = p.clone();
                            q.push(*l);
                            q
                        })
                    })
                    .collect();
            }
            points
        }
        DesignKind::LatinHypercube => latin_hypercube(sweep),
    }
}

/// `n` points; each factor's range is cut in `n` strata and every stratum holds one point,
/// the strata of the factors paired by independent random permutations.
fn latin_hypercube(sweep: &Sweep) -> Vec<Vec<Level>> {
    let n = sweep.points;
    let columns: Vec<Vec<Level>> = sweep
        .factors
        .iter()
        .enumerate()
        .map(|(j, factor)| {
            let j = j as u64;
            // A uniformly random permutation: the order of n random keys.
            let mut stratum: Vec<usize> = (0..n).collect();
            stratum.sort_by(|&a, &b| {
                uniform(sweep.seed, 2 * j, a as u64).total_cmp(&uniform(
                    sweep.seed,
                    2 * j,
                    b as u64,
                ))
            });
            (0..n)
                .map(|i| {
                    let u =
                        (stratum[i] as f64 + uniform(sweep.seed, 2 * j + 1, i as u64)) / n as f64;
                    match &factor.levels {
                        Levels::Range {
                            low, high, scale, ..
                        } => Level::Number(at(*low, *high, *scale, u)),
                        Levels::List(levels) => {
                            levels[((u * levels.len() as f64) as usize).min(levels.len() - 1)]
                        }
                    }
                })
                .collect()
        })
        .collect();
    (0..n)
        .map(|i| columns.iter().map(|c| c[i]).collect())
        .collect()
}

/// Every run of the sweep, in table order.
pub fn runs(sweep: &Sweep) -> Vec<Run> {
    let seeds: Vec<Option<i64>> = match &sweep.repeats {
        Some(r) => r.seeds.iter().copied().map(Some).collect(),
        None => vec![None],
    };
    points(sweep)
        .into_iter()
        .enumerate()
        .flat_map(|(point, levels)| {
            let seeds = seeds.clone();
            seeds
                .into_iter()
                .map(move |seed| (point, seed, levels.clone()))
        })
        .enumerate()
        .map(|(index, (point, seed, levels))| Run {
            index,
            point,
            seed,
            levels,
        })
        .collect()
}

#[cfg(test)]
mod tests;
