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

/// How many levels a grid takes of a factor.
fn grid_count(factor: &Factor) -> usize {
    match &factor.levels {
        Levels::List(levels) => levels.len(),
        Levels::Range { count, .. } => count.unwrap_or(2),
    }
}

/// Level `i` a grid takes of a factor, computed, not listed.
fn grid_level(factor: &Factor, i: usize) -> Level {
    match &factor.levels {
        Levels::List(levels) => levels[i],
        Levels::Range {
            low, high, scale, ..
        } => Level::Number(spaced(*low, *high, *scale, i, grid_count(factor))),
    }
}

/// The most points a Latin hypercube may have: its strata are paired by permutations held
/// in memory (4 bytes a point and factor, 40 MB for ten factors at this bound), and a
/// million runs are months of a 2-core machine.
pub const MAX_HYPERCUBE_POINTS: usize = 1_000_000;

/// A sweep's design, its runs computed one at a time from their index: a grid's point
/// by its digits in the factors' level counts, a hypercube's from its permutations. So a
/// design of 1e12 runs is counted in the memory of its factors.
pub struct Design<'s> {
    sweep: &'s Sweep,
    seeds: Vec<Option<i64>>,
    points: usize,
    /// A hypercube's stratum of each point, per factor (empty for a grid).
    strata: Vec<Vec<u32>>,
}

impl<'s> Design<'s> {
    /// The design of `sweep`, refused when its runs cannot be counted in a machine word
    /// or its hypercube is past [`MAX_HYPERCUBE_POINTS`].
    pub fn new(sweep: &'s Sweep) -> Result<Design<'s>, String> {
        let seeds: Vec<Option<i64>> = match &sweep.repeats {
            Some(r) => r.seeds.iter().copied().map(Some).collect(),
            None => vec![None],
        };
        let too_many = || {
            format!(
                "the design has more than {} runs, which cannot be counted",
                usize::MAX
            )
        };
        let points = match sweep.design {
            DesignKind::Grid => sweep
                .factors
                .iter()
                .try_fold(1usize, |n, f| n.checked_mul(grid_count(f)))
                .ok_or_else(too_many)?,
            DesignKind::LatinHypercube if sweep.points > MAX_HYPERCUBE_POINTS => {
                return Err(format!(
                    "a Latin hypercube of {} points: more than the {MAX_HYPERCUBE_POINTS} a sweep may have",
                    sweep.points
                ));
            }
            DesignKind::LatinHypercube => sweep.points,
        };
        points.checked_mul(seeds.len()).ok_or_else(too_many)?;
        let strata = match sweep.design {
            DesignKind::Grid => Vec::new(),
            DesignKind::LatinHypercube => (0..sweep.factors.len())
                .map(|j| permutation(sweep.seed, j as u64, points))
                .collect(),
        };
        Ok(Design {
            sweep,
            seeds,
            points,
            strata,
        })
    }

    /// The number of runs.
    pub fn len(&self) -> usize {
        self.points * self.seeds.len()
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The levels of point `point` (below the number of points).
    pub fn point(&self, point: usize) -> Vec<Level> {
        let factors = &self.sweep.factors;
        match self.sweep.design {
            DesignKind::Grid => {
                // The first factor varies slowest, as nested loops written in file order.
                let mut rest = point;
                let mut levels: Vec<Level> = factors
                    .iter()
                    .rev()
                    .map(|f| {
                        let n = grid_count(f);
                        let level = grid_level(f, rest % n);
                        rest /= n;
                        level
                    })
                    .collect();
                levels.reverse();
                levels
            }
            DesignKind::LatinHypercube => {
                let (n, seed) = (self.points, self.sweep.seed);
                factors
                    .iter()
                    .zip(&self.strata)
                    .enumerate()
                    .map(|(j, (factor, stratum))| {
                        let j = j as u64;
                        let u = (stratum[point] as f64 + uniform(seed, 2 * j + 1, point as u64))
                            / n as f64;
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
            }
        }
    }

    /// Run `index` (below [`Design::len`]): points in order, the seeds of a point
    /// together.
    pub fn run(&self, index: usize) -> Run {
        let point = index / self.seeds.len();
        Run {
            index,
            point,
            seed: self.seeds[index % self.seeds.len()],
            levels: self.point(point),
        }
    }
}

/// A uniformly random permutation of `n` strata for factor `j`: the order of `n` random
/// keys (the i-th point lies in stratum `permutation[i]`).
fn permutation(seed: u64, j: u64, n: usize) -> Vec<u32> {
    let mut stratum: Vec<u32> = (0..n as u32).collect();
    stratum.sort_by(|&a, &b| {
        uniform(seed, 2 * j, a as u64).total_cmp(&uniform(seed, 2 * j, b as u64))
    });
    stratum
}

/// The design's points, each one level per factor (listed: for small designs).
pub fn points(sweep: &Sweep) -> Vec<Vec<Level>> {
    let design = Design::new(sweep).expect("a design small enough to list");
    (0..design.points).map(|p| design.point(p)).collect()
}

/// Every run of the sweep, in table order (listed: for small designs; a sweep itself
/// takes its runs one at a time from [`Design`]).
pub fn runs(sweep: &Sweep) -> Vec<Run> {
    let design = Design::new(sweep).expect("a design small enough to list");
    (0..design.len()).map(|i| design.run(i)).collect()
}

#[cfg(test)]
mod tests;
