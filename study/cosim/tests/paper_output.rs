//! The `paper` command (the README's main job) from packaged FMUs to a complete report.

mod common;

use contact_system::SCENARIOS;
use std::process::Command;

#[test]
fn paper_writes_nine_csvs_a_filled_report_and_every_figure() {
    let dir = tempfile::tempdir().unwrap();
    let results = dir.path().join("results");
    let output = Command::new(env!("CARGO_BIN_EXE_cosim"))
        .args(["paper", "--quiet", "--fmu-dir"])
        .arg(common::fmu_dir())
        .arg("--results")
        .arg(&results)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(output.status.success(), "paper failed:\n{stderr}");
    for s in SCENARIOS {
        // The published-gains runs never touch the wall and get no half-step run.
        let mut csvs = vec![results.join(format!("{}.csv", s.name))];
        if s.family != contact_system::Family::VariablePublishedGains {
            csvs.push(results.join("halved-step").join(format!("{}.csv", s.name)));
        }
        for csv in csvs {
            let table = cosim_engine::csv::read(&csv).unwrap_or_else(|e| panic!("{e}"));
            let rows = (s.stop_time / 1e-3).round() as usize + 1;
            assert_eq!(table.time.len(), rows, "{}", csv.display());
            assert!(table.headers.iter().any(|h| h == "robot.sensor.fx"));
            assert!(
                table.columns.iter().flatten().all(|x| x.is_finite()),
                "{} has a non-finite value",
                csv.display()
            );
        }
    }
    let report = std::fs::read_to_string(results.join("report.md")).unwrap();
    for title in [
        "Table V",
        "Table VI",
        "Table VII",
        "Table VIII",
        "Table IX",
        "Table X",
        "Table XI",
        "Table XII",
        "Table XIII",
        "Communication step",
        "The converged answer",
        "A Hunt–Crossley wall at 1 ms",
        "The resting contact, the converged answer",
    ] {
        assert!(report.contains(title), "report lacks {title}");
    }
    // The resting contact's study: each variable scenario again at a tenth and a
    // hundredth of its `contact.restTime`, the rigid tool's statistics converged in it
    // (docs/model.md §7), and the sentence the onset counts contradict gone.
    for s in SCENARIOS
        .iter()
        .filter(|s| s.family == contact_system::Family::Variable)
    {
        for rest_time in ["1e-5", "1e-6"] {
            let csv = results
                .join("rest-time")
                .join(format!("{}-{rest_time}.csv", s.name));
            assert!(csv.is_file(), "no {}", csv.display());
            assert!(
                report.contains(&format!("| {} | {rest_time} |", s.name)),
                "the study's table lacks {} at {rest_time} s",
                s.name
            );
        }
    }
    assert!(
        report.contains("variable-rigid: 72 of 72 statistics agree between 1e-5 s and 1e-6 s"),
        "the rigid tool's resting contact is not converged in contact.restTime"
    );
    assert!(!report.contains("convergent series"));
    // docs/model.md §8's halving rule from 1 ms to 0.5 ms: every statistic of every fixed and
    // variable run agrees (a knife-edge extreme left out is named, and counts as agreeing
    // only when its event agrees).
    for s in SCENARIOS
        .iter()
        .filter(|s| s.family != contact_system::Family::VariablePublishedGains)
    {
        let line = report
            .lines()
            .find(|l| l.starts_with(&format!("**{}**: ", s.name)))
            .unwrap_or_else(|| panic!("no step-halving summary for {}", s.name));
        assert!(line.contains("72 of 72 statistics agree"), "{line}");
    }
    // And every one of them agrees with the converged answer.
    for s in SCENARIOS
        .iter()
        .filter(|s| s.family != contact_system::Family::VariablePublishedGains)
    {
        let row = report
            .lines()
            .find(|l| l.starts_with(&format!("| {} | ", s.name)) && l.contains(" of 72 |"))
            .unwrap_or_else(|| panic!("no comparison with the reference for {}", s.name));
        assert!(row.contains("| 72 of 72 |"), "{row}");
    }
    assert!(
        report.contains("](figures/hunt-crossley.svg)"),
        "the report lacks the Hunt–Crossley figure"
    );
    // Every table row is filled: no empty cell, no NaN.
    for line in report
        .lines()
        .filter(|l| l.starts_with('|') && !l.starts_with("|---"))
    {
        let cells: Vec<&str> = line.trim_matches('|').split('|').map(str::trim).collect();
        assert!(cells.iter().all(|c| !c.is_empty()), "empty cell in: {line}");
        assert!(!line.contains("NaN"), "NaN in: {line}");
    }
    let mut figures = 0;
    for link in report.split("](figures/").skip(1) {
        let name = &link[..link.find(')').unwrap()];
        let path = results.join("figures").join(name);
        let size = std::fs::metadata(&path).map(|m| m.len()).unwrap_or(0);
        assert!(size > 1000, "{} is missing or nearly empty", path.display());
        let svg = std::fs::read_to_string(&path).unwrap();
        assert!(
            svg.starts_with("<svg") || svg.starts_with("<?xml"),
            "{} is not SVG",
            path.display()
        );
        figures += 1;
    }
    assert!(
        figures >= 16,
        "the report links {figures} figures, expected the 8 kinds of Figs. 3-18 for both families"
    );
    // Every figure written is readable: no text over another or off the canvas, two
    // labelled decades on every log axis (contact_report::figure_check).
    let checked = common::check_figures(&results.join("figures"));
    assert_eq!(checked, figures, "a figure written but not in the report");
}
