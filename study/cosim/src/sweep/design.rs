//! The runs of a sweep: its points (a grid of the factors' levels, or a Latin hypercube
//! over their ranges), each repeated over the noise seeds.
//!
//! The placement is a pure function of the sweep file, so every machine (and every Dask
//! worker, which runs a share of the runs by index) computes the same runs.

use super::spec::{DesignKind, Factor, Level, Levels, Scale, Sweep};
use contact_physics::signal::noise::uniform;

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
mod tests {
    use super::*;
    use std::path::Path;

    fn sweep(text: &str) -> Sweep {
        Sweep::parse(Path::new("s.toml"), text).unwrap()
    }

    fn number(l: Level) -> f64 {
        match l {
            Level::Number(x) => x,
            Level::Boolean(_) => panic!("not a number"),
        }
    }

    #[test]
    fn a_grid_is_every_combination_first_factor_slowest() {
        let s = sweep(
            "scenario = \"x\"\n[[factor]]\nname = \"a.p\"\nlevels = [1, 2]\n\
             [[factor]]\nname = \"b.q\"\nrange = [0.1, 10]\ncount = 3\nscale = \"log\"\n\
             [repeats]\nparameter = \"a.seed\"\nseeds = [5, 6]",
        );
        let runs = runs(&s);
        assert_eq!(runs.len(), 12);
        let p: Vec<(f64, f64)> = points(&s)
            .iter()
            .map(|p| (number(p[0]), number(p[1])))
            .collect();
        assert_eq!(p[0], (1.0, 0.1));
        assert!((p[1].1 - 1.0).abs() < 1e-15);
        assert_eq!(p[2], (1.0, 10.0));
        assert_eq!(p[3], (2.0, 0.1));
        assert_eq!((runs[0].point, runs[0].seed), (0, Some(5)));
        assert_eq!((runs[1].point, runs[1].seed), (0, Some(6)));
        assert_eq!((runs[11].index, runs[11].point), (11, 5));
    }

    #[test]
    fn a_latin_hypercube_puts_one_point_in_every_stratum_of_every_factor() {
        let s = sweep(
            "scenario = \"x\"\ndesign = \"latin-hypercube\"\npoints = 50\nseed = 3\n\
             [[factor]]\nname = \"a.p\"\nrange = [-5, 5]\n\
             [[factor]]\nname = \"b.q\"\nrange = [0.1, 10]\nscale = \"log\"",
        );
        let p = points(&s);
        assert_eq!(p.len(), 50);
        let mut strata_a: Vec<usize> = p
            .iter()
            .map(|q| ((number(q[0]) + 5.0) / 10.0 * 50.0) as usize)
            .collect();
        let mut strata_b: Vec<usize> = p
            .iter()
            .map(|q| {
                ((number(q[1]).ln() - 0.1f64.ln()) / (10f64.ln() - 0.1f64.ln()) * 50.0) as usize
            })
            .collect();
        strata_a.sort();
        strata_b.sort();
        assert_eq!(strata_a, (0..50).collect::<Vec<_>>());
        assert_eq!(strata_b, (0..50).collect::<Vec<_>>());
        // The two factors are not paired in order.
        assert_ne!(
            p.iter().map(|q| number(q[0]) < 0.0).collect::<Vec<_>>(),
            p.iter().map(|q| number(q[1]) < 1.0).collect::<Vec<_>>()
        );
        // Same file, same points; another seed, other points.
        assert_eq!(points(&s), p);
        let mut other = s.clone();
        other.seed = 4;
        assert_ne!(points(&other), p);
    }
}
