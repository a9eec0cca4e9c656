//! The points of a grid and of a Latin hypercube, and the generator they are drawn from.

use super::*;
use crate::sweep::parse::tests::Names;
use std::path::Path;

fn sweep(text: &str) -> Sweep {
    Sweep::parse(Path::new("s.toml"), text, &Names).unwrap()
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
        .map(|q| ((number(q[1]).ln() - 0.1f64.ln()) / (10f64.ln() - 0.1f64.ln()) * 50.0) as usize)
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

#[test]
fn the_generator_is_splitmix64_over_seed_stream_and_counter() {
    // The numbers the robustness study's hypercube was placed with before the engine took
    // its own generator (SplitMix64's reference outputs mixed as `uniform` mixes them).
    fn splitmix64(mut z: u64) -> u64 {
        z = z.wrapping_add(0x9e37_79b9_7f4a_7c15);
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }
    for (seed, stream, k) in [(16, 0, 0), (16, 3, 7), (1, 14, 999), (u64::MAX, 1, 2)] {
        let bits = splitmix64(splitmix64(splitmix64(seed ^ splitmix64(stream)) ^ k));
        let expected = ((bits >> 11) as f64 + 0.5) * (1.0 / (1u64 << 53) as f64);
        assert_eq!(uniform(seed, stream, k).to_bits(), expected.to_bits());
        assert!(expected > 0.0 && expected < 1.0);
    }
}

#[test]
fn a_huge_grid_is_counted_without_listing_it_and_its_last_run_computed() {
    // 1e8 × 1e8 × 3 runs: counted from the factors alone.
    let s = sweep(
        "scenario = \"x\"\n[[factor]]\nname = \"a.p\"\nrange = [0, 1]\ncount = 100000000\n\
         [[factor]]\nname = \"b.q\"\nrange = [1, 2]\ncount = 100000000\n\
         [repeats]\nparameter = \"a.seed\"\nseeds = [1, 2, 3]",
    );
    let design = Design::new(&s).unwrap();
    assert_eq!(design.len(), 30_000_000_000_000_000);
    let last = design.run(design.len() - 1);
    assert_eq!((last.point, last.seed), (design.len() / 3 - 1, Some(3)));
    assert_eq!(last.levels, vec![Level::Number(1.0), Level::Number(2.0)]);
    let first = design.run(0);
    assert_eq!(first.levels, vec![Level::Number(0.0), Level::Number(1.0)]);
}

#[test]
fn designs_that_cannot_be_counted_or_held_are_refused() {
    let factor =
        |n: usize| format!("[[factor]]\nname = \"a.p{n}\"\nrange = [0, 1]\ncount = 4294967296\n");
    let s = sweep(&format!(
        "scenario = \"x\"\n{}{}{}",
        factor(1),
        factor(2),
        factor(3)
    ));
    let e = Design::new(&s).err().unwrap();
    assert!(e.contains("cannot be counted"), "{e}");
    let s = sweep(
        "scenario = \"x\"\ndesign = \"latin-hypercube\"\npoints = 1000001\nseed = 3\n\
         [[factor]]\nname = \"a.p\"\nrange = [-5, 5]",
    );
    let e = Design::new(&s).err().unwrap();
    assert!(e.contains("more than the 1000000"), "{e}");
}
