//! `cosim sweep` on the packaged FMUs: the table a sweep writes, the same whatever the
//! number of workers; a factor of several parameters, each a map of the level; a failing
//! and a diverging point as rows with their reasons; an interrupted sweep resumed; names
//! and levels (or mapped values) the FMUs do not declare refused up front; a run ended a
//! duration after its first contact; the files of `sweeps/` check.

mod common;

use common::fmu_dir;
use cosim::catalogue::Scenarios;
use cosim_engine::sweep::{Sweep, SweepOptions, SweepSummary, run_sweep};

/// The paper's scenarios in the packaged FMU directory, used as they are.
fn names() -> Scenarios {
    Scenarios {
        fmu_dir: fmu_dir(),
        package_when_stale: false,
    }
}
use std::path::{Path, PathBuf};

/// Writes `text` as a sweep file in `dir` and reads it.
fn sweep_file(dir: &Path, text: &str) -> Sweep {
    let path = dir.join("sweep.toml");
    std::fs::write(&path, text).unwrap();
    Sweep::read(&path, &names()).unwrap()
}

fn options(out: PathBuf, jobs: usize) -> SweepOptions {
    SweepOptions {
        out,
        jobs,
        runs: None,
        restart: false,
        quiet: true,
    }
}

/// The table's rows without the wall time (the last column), which is the machine's.
fn rows(path: &Path) -> Vec<String> {
    std::fs::read_to_string(path)
        .unwrap()
        .lines()
        .map(|l| l.rsplit_once(',').unwrap().0.to_owned())
        .collect()
}

const GRID: &str = r#"
scenario = "fixed-spring-damper"
[[factor]]
name = "controller.model.m2"
levels = [0.25, 0.5, 0.75]
[[factor]]
name = "controller.kEnv"
range = [3e5, 1e6]
count = 2
"#;

#[test]
fn a_grid_sweep_gives_one_row_per_run_whatever_the_workers() {
    let dir = tempfile::tempdir().unwrap();
    let sweep = sweep_file(dir.path(), GRID);
    let one = dir.path().join("one.csv");
    let two = dir.path().join("two.csv");
    let s = run_sweep(&sweep, &names(), &options(one.clone(), 1)).unwrap();
    assert_eq!((s.runs, s.ran, s.completed), (6, 6, 6), "{s:?}");
    run_sweep(&sweep, &names(), &options(two.clone(), 2)).unwrap();
    let table = rows(&one);
    assert_eq!(table, rows(&two));
    assert_eq!(
        table[0],
        "run,point,controller.model.m2,controller.kEnv,force_error_std,peak_impact_force,\
         max_penetration,settle_time,position_error_std,velocity_error_std,status,diverged_at,reason"
    );
    assert_eq!(table.len(), 7);
    for (i, row) in table[1..].iter().enumerate() {
        let fields: Vec<&str> = row.split(',').collect();
        assert_eq!(fields[0], i.to_string());
        assert_eq!(fields[10], "completed", "{row}");
        // Every run reaches the wall (at about 1.35 s): a peak force of tens of N or more.
        let peak: f64 = fields[5].parse().unwrap();
        assert!(peak > 10.0 && peak < 1e4, "{row}");
    }
    // The matched model (m2 = 0.5, kEnv = 1e6: run 3) against the plant run alone: the
    // sweep sets what it says.
    assert!(table[4].starts_with("3,3,0.5,1000000.0,"), "{}", table[4]);
}

#[test]
fn a_factor_of_several_parameters_sets_each_its_map_of_the_level() {
    let dir = tempfile::tempdir().unwrap();
    // The controller's model of link 2 (0.5 kg in the scenario) and its estimate of the
    // wall stiffness at -50 % and +50 %: of the scenario's value and of a given base.
    let mapped = sweep_file(
        dir.path(),
        r#"
        scenario = "fixed-spring-damper"
        stop = 1.5
        [[factor]]
        name = "m2.error"
        levels = [-0.5, 0.5]
        [[factor.set]]
        parameter = "controller.model.m2"
        map = "relative"
        [[factor.set]]
        parameter = "controller.kEnv"
        map = "relative"
        base = 1e6
        "#,
    );
    let out = dir.path().join("mapped.csv");
    run_sweep(&mapped, &names(), &options(out.clone(), 2)).unwrap();
    let table = rows(&out);
    assert!(
        table[0].starts_with("run,point,m2.error,controller.model.m2,controller.kEnv,"),
        "{}",
        table[0]
    );
    assert!(
        table[1].starts_with("0,0,-0.5,0.25,500000.0,"),
        "{}",
        table[1]
    );
    assert!(
        table[2].starts_with("1,1,0.5,0.75,1500000.0,"),
        "{}",
        table[2]
    );
    // The same runs as the one-parameter factors at those values.
    let plain = sweep_file(
        dir.path(),
        r#"
        scenario = "fixed-spring-damper"
        stop = 1.5
        [[factor]]
        name = "controller.model.m2"
        levels = [0.25, 0.75]
        [[factor]]
        name = "controller.kEnv"
        levels = [5e5, 1.5e6]
        "#,
    );
    let out = dir.path().join("plain.csv");
    run_sweep(&plain, &names(), &options(out.clone(), 2)).unwrap();
    // Past the factors' columns: 3 of the mapped factor, 2 of the plain ones.
    let metrics =
        |row: &str, skip: usize| row.split(',').skip(2 + skip).collect::<Vec<_>>().join(",");
    let other = rows(&out);
    assert!(other[1].contains(",completed,"), "{}", other[1]);
    assert_eq!(metrics(&table[1], 3), metrics(&other[1], 2));
    assert_eq!(metrics(&table[2], 3), metrics(&other[4], 2));
}

#[test]
fn failing_and_diverging_points_are_rows_with_their_reasons() {
    let dir = tempfile::tempdir().unwrap();
    // wall.n = 0 passes the declared min (0) but not the law's rule (n > 0): refused at
    // initialization. kNP = 1e9 makes the loop too stiff for the robot's solver mid-run.
    let sweep = sweep_file(
        dir.path(),
        r#"
        scenario = "fixed-spring-damper"
        stop = 0.3
        [[factor]]
        name = "controller.gain.kNP"
        levels = [2500, 1e9]
        [[factor]]
        name = "environment.wall.n"
        levels = [1.5, 0]
        "#,
    );
    let out = dir.path().join("t.csv");
    let s = run_sweep(&sweep, &names(), &options(out.clone(), 2)).unwrap();
    assert_eq!((s.completed, s.diverged, s.failed), (1, 1, 2), "{s:?}");
    let table = rows(&out);
    let status = |i: usize| table[i + 1].split(',').nth(10).unwrap().to_owned();
    assert_eq!(status(0), "completed");
    assert_eq!(status(1), "failed");
    assert!(table[2].contains("wall.n"), "{}", table[2]);
    assert_eq!(status(2), "diverged");
    let at: f64 = table[3].split(',').nth(11).unwrap().parse().unwrap();
    assert!(at > 0.0 && at < 0.3, "{}", table[3]);
    assert!(table[3].contains("fmi2DoStep"), "{}", table[3]);
    assert_eq!(status(3), "failed");
}

#[test]
fn an_interrupted_sweep_resumes_with_the_runs_it_lacks() {
    let dir = tempfile::tempdir().unwrap();
    let sweep = sweep_file(dir.path(), GRID);
    let whole = dir.path().join("whole.csv");
    run_sweep(&sweep, &names(), &options(whole.clone(), 2)).unwrap();
    // A first start that ran runs 0..4, then was cut in the middle of writing a row.
    let resumed = dir.path().join("resumed.csv");
    let first = run_sweep(
        &sweep,
        &names(),
        &SweepOptions {
            runs: Some(0..4),
            ..options(resumed.clone(), 2)
        },
    )
    .unwrap();
    assert_eq!(first.ran, 4);
    let mut text = std::fs::read_to_string(&resumed).unwrap();
    let cut = text.lines().nth(4).unwrap().len() / 2;
    let last_start = text.trim_end().rfind('\n').unwrap() + 1;
    text.truncate(last_start + cut);
    std::fs::write(&resumed, &text).unwrap();
    let again: SweepSummary = run_sweep(&sweep, &names(), &options(resumed.clone(), 2)).unwrap();
    // Runs 0..3 were complete; the cut run 3 and runs 4 and 5 are run now.
    assert_eq!((again.runs, again.ran), (6, 3), "{again:?}");
    assert_eq!(rows(&resumed), rows(&whole));
    // Nothing left: a third start runs nothing.
    assert_eq!(
        run_sweep(&sweep, &names(), &options(resumed.clone(), 2))
            .unwrap()
            .ran,
        0
    );
    // A table of another sweep is refused, not overwritten.
    let other = sweep_file(dir.path(), &GRID.replace("count = 2", "count = 3"));
    let e = run_sweep(&other, &names(), &options(resumed.clone(), 1))
        .unwrap_err()
        .0;
    assert!(e.contains("this table is not of"), "{e}");
}

#[test]
fn unknown_names_and_levels_outside_the_declared_bounds_are_refused_before_any_run() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("never.csv");
    let refused = |text: &str, needle: &str| {
        let sweep = sweep_file(dir.path(), text);
        let e = run_sweep(&sweep, &names(), &options(out.clone(), 1))
            .unwrap_err()
            .0;
        assert!(e.contains(needle), "'{needle}' not in: {e}");
        assert!(e.contains("sweep.toml"), "{e}");
        assert!(!out.exists(), "a refused sweep wrote its table");
    };
    let base = "scenario = \"fixed-rigid\"\nstop = 0.1\n[[factor]]\n";
    refused(
        &format!("{base}name = \"controller.model.m3\"\nlevels = [1]"),
        "the controller FMU has no variable 'model.m3'",
    );
    refused(
        &format!("{base}name = \"arm.m2\"\nlevels = [1]"),
        "the system has no component 'arm'",
    );
    refused(
        &format!("{base}name = \"controller.model.m2\"\nlevels = [0.5, -1]"),
        "level -1 is below its declared min 0",
    );
    refused(
        &format!("{base}name = \"environment.wall.model\"\nlevels = [1, 9]"),
        "level 9 is above its declared max 3",
    );
    refused(
        &format!("{base}name = \"controller.tau1\"\nlevels = [1]"),
        "a sweep sets parameters",
    );
    refused(
        &format!("{base}name = \"environment.wall.model\"\nrange = [0, 3]\ncount = 2"),
        "an Integer parameter takes 'levels'",
    );
    refused(
        "scenario = \"no-such\"\n[[factor]]\nname = \"controller.kEnv\"\nlevels = [1]",
        "no scenario 'no-such'",
    );
    // A factor's set: its parameter declared, and its mapped values within the bounds.
    let set = format!("{base}name = \"mass.error\"\nlevels = [-0.5, -1.5]\n[[factor.set]]\n");
    refused(
        &format!("{set}parameter = \"controller.model.m3\"\nmap = \"relative\""),
        "factor 'mass.error': set 'controller.model.m3': the controller FMU has no variable \
         'model.m3'",
    );
    refused(
        &format!("{set}parameter = \"controller.model.m2\"\nmap = \"relative\""),
        "factor 'mass.error': set 'controller.model.m2': value -0.25 (of level -1.5) is \
         below its declared min 0",
    );
    refused(
        &format!("{set}parameter = \"controller.kEnv\"\nmap = \"times\"\nbase = 1e6")
            .replace("mass.error", "controller.gain.kNP"),
        "factor 'controller.gain.kNP': 'name' is a variable of the system and the factor \
         has 'set'",
    );
}

#[test]
fn the_sweep_files_of_the_workspace_check_and_mass_error_sets_what_the_study_sets() {
    let dir = fmu_packer::workspace_root().join("sweeps");
    let mut files = 0;
    for file in std::fs::read_dir(&dir).unwrap() {
        let path = file.unwrap().path();
        if path.extension().is_some_and(|x| x == "toml") {
            let sweep = Sweep::read(&path, &names()).unwrap();
            cosim_engine::sweep::check_sweep(&sweep, &names())
                .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
            files += 1;
        }
    }
    assert!(files >= 2, "{files} sweep files in {}", dir.display());
    // mass-error.toml's bases, the parameters' own values in the scenario, are the plant's
    // values `cosim robustness`'s mass error is relative to there.
    let loaded = cosim_engine::ssp::load::load(
        &fmu_dir().join(fmu_packer::ssp::SSP_FILE),
        &cosim_engine::ssp::load::SspOptions {
            parameter_set: cosim_engine::ssp::load::ParameterSetChoice::Named(
                "fixed-spring-damper".into(),
            ),
            ..Default::default()
        },
    )
    .unwrap();
    let file = Sweep::read(&dir.join("mass-error.toml"), &names())
        .unwrap()
        .with_bases(&cosim_engine::sweep::values::of_loaded(&loaded))
        .unwrap();
    let def = cosim::robustness::factors::factor("mass").unwrap();
    let study = cosim::robustness::translate::Bases::of_loaded("fixed-spring-damper", &loaded)
        .factor(def, cosim::robustness::translate::levels(def, false))
        .unwrap();
    assert_eq!(file.factors, [study]);
}

/// The fields of a table's data rows by column name.
fn by_column(path: &Path) -> Vec<std::collections::BTreeMap<String, String>> {
    let mut reader = csv::Reader::from_path(path).unwrap();
    let header: Vec<String> = reader.headers().unwrap().iter().map(String::from).collect();
    reader
        .records()
        .map(|r| {
            header
                .iter()
                .cloned()
                .zip(r.unwrap().iter().map(String::from))
                .collect()
        })
        .collect()
}

#[test]
fn a_stop_after_ends_each_run_a_duration_after_its_first_contact() {
    let dir = tempfile::tempdir().unwrap();
    // K̂ = 1e6 reaches the wall at 1.352 s; K̂ = 1e7 approaches at a tenth of the speed
    // and does not within 2 s. The tangential reference rises monotonically: its max is
    // its value where the run ended.
    let factor = "[[factor]]\nname = \"controller.kEnv\"\nlevels = [1e6, 1e7]\n\
                  [[metric]]\nname = \"reference_at_end\"\nsignal = \"controller.ref.y\"\n\
                  statistic = \"max\"\n\
                  [[metric]]\nname = \"force_error_std\"\nsignal = \"controller.error.fx\"\n\
                  statistic = \"std\"\n\
                  after = { signal = \"environment.penetration\", above = 0.0 }\n";
    let stopped = sweep_file(
        dir.path(),
        &format!(
            "scenario = \"fixed-rigid\"\nstop = 2.0\n[stop_after]\n\
             signal = \"environment.penetration\"\nduration = 0.1\n{factor}"
        ),
    );
    let out = dir.path().join("stopped.csv");
    run_sweep(&stopped, &names(), &options(out.clone(), 2)).unwrap();
    let rows = by_column(&out);
    assert_eq!(rows[0]["triggered_at"], "1.352", "{:?}", rows[0]);
    assert_eq!(rows[1]["triggered_at"], "NaN", "{:?}", rows[1]);
    assert!(rows.iter().all(|r| r["status"] == "completed"), "{rows:?}");
    // The same runs to a fixed stop: 1.452 s for the first (its window), 2 s for the
    // second (it never triggers).
    for (i, stop) in [(0, 1.452), (1, 2.0)] {
        let fixed = sweep_file(
            dir.path(),
            &format!("scenario = \"fixed-rigid\"\nstop = {stop}\n{factor}"),
        );
        let out = dir.path().join(format!("fixed-{i}.csv"));
        run_sweep(&fixed, &names(), &options(out.clone(), 2)).unwrap();
        let fixed = &by_column(&out)[i];
        assert!(!fixed.contains_key("triggered_at"), "{fixed:?}");
        for metric in ["reference_at_end", "force_error_std"] {
            assert_eq!(rows[i][metric], fixed[metric], "run {i}, {metric}");
        }
    }
    assert_eq!(rows[1]["force_error_std"], "NaN");
    // A signal the system does not record is refused before any run.
    let bad = sweep_file(
        dir.path(),
        &format!(
            "scenario = \"fixed-rigid\"\n[stop_after]\nsignal = \"environment.depth\"\n\
             duration = 0.1\n{factor}"
        ),
    );
    let e = run_sweep(&bad, &names(), &options(dir.path().join("bad.csv"), 1))
        .unwrap_err()
        .0;
    assert!(
        e.contains("stop_after: signal 'environment.depth' is not a recorded output"),
        "{e}"
    );
}
