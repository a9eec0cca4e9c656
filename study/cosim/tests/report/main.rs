//! The report (contact-report) end to end: synthetic runs of all nine scenarios through
//! `write_report`, with the master's converged references. Here rather than in the report
//! crate because both the runs and the references are simulations, which are the
//! master's side.

mod data;

use contact_report::{ReportInputs, ScenarioResult, write_report};
use contact_system::SCENARIOS;
use cosim::reference::References;
use data::write_csv;
use std::path::{Path, PathBuf};

/// Runs every scenario for `stop` s at step `h` (and `h/2` when `halved`) into `dir`;
/// with `reuse`, files already there are kept.
fn synthetic_inputs(
    dir: &Path,
    stop: Option<f64>,
    h: f64,
    halved: bool,
    reuse: bool,
) -> ReportInputs<'static> {
    let mut results = Vec::new();
    for scenario in SCENARIOS {
        let stop = stop.unwrap_or(scenario.stop_time);
        let run = |path: &Path, h: f64| {
            if !(reuse && path.exists()) {
                write_csv(scenario, stop, h, 1e-3, path);
            }
        };
        let csv = dir.join(format!("{}.csv", scenario.name));
        run(&csv, h);
        let halved_csv = halved.then(|| {
            let p = dir.join(format!("{}-half.csv", scenario.name));
            run(&p, h / 2.0);
            p
        });
        results.push(ScenarioResult {
            scenario,
            step: h,
            csv,
            halved_csv,
        });
    }
    ReportInputs {
        output_interval: 1e-3,
        results,
        wall_seconds: 1.0,
        hunt_crossley: None,
        rest_time: Vec::new(),
        references: &References,
    }
}

/// The cells of the markdown table rows of `text`.
fn table_rows(text: &str) -> Vec<Vec<String>> {
    text.lines()
        .filter(|l| l.starts_with('|') && !l.starts_with("|---"))
        .map(|l| {
            l.trim()
                .trim_matches('|')
                .split('|')
                .map(|c| c.trim().to_owned())
                .collect()
        })
        .collect()
}

fn parse_xml(path: &Path) {
    let text = std::fs::read_to_string(path).unwrap();
    assert!(!text.is_empty(), "{} is empty", path.display());
    let mut reader = quick_xml::Reader::from_str(&text);
    let mut elements = 0;
    let mut depth = 0i32;
    loop {
        match reader.read_event() {
            Ok(quick_xml::events::Event::Eof) => break,
            Ok(quick_xml::events::Event::Start(e)) => {
                if depth == 0 {
                    assert_eq!(e.name().as_ref(), "svg", "{}", path.display());
                }
                depth += 1;
                elements += 1;
            }
            Ok(quick_xml::events::Event::End(_)) => depth -= 1,
            Ok(quick_xml::events::Event::Empty(_)) => elements += 1,
            Ok(_) => {}
            Err(e) => panic!("{}: invalid XML: {e}", path.display()),
        }
    }
    assert_eq!(depth, 0, "{}: unbalanced", path.display());
    assert!(
        elements > 20,
        "{}: only {elements} elements",
        path.display()
    );
}

#[test]
fn report_from_short_synthetic_runs() {
    let dir = tempfile::tempdir().unwrap();
    let inputs = synthetic_inputs(dir.path(), Some(0.05), 1e-4, true, false);
    let out = dir.path().join("out");
    let written = write_report(&out, &inputs).unwrap();
    let report = out.join("report.md");
    assert_eq!(written[0], report);
    let text = std::fs::read_to_string(&report).unwrap();

    for s in SCENARIOS {
        assert!(text.contains(s.name), "{} missing", s.name);
    }
    for n in [
        "V", "VI", "VII (a)", "VII (b)", "VIII", "IX", "X", "XI (a)", "XI (b)", "XII",
    ] {
        assert!(
            text.contains(&format!("### Table {n}")),
            "Table {n} missing"
        );
    }
    assert!(text.contains("## Table XIII"));
    assert!(!text.contains("not run"), "a table has a missing run");
    let rows = table_rows(&text);
    assert!(rows.len() > 300, "{} table rows", rows.len());
    for row in &rows {
        assert!(row.iter().all(|c| !c.is_empty()), "empty cell in {row:?}");
        assert!(!row.iter().any(|c| c.contains("NaN")), "NaN in {row:?}");
    }

    // Our FANDPT max is the rigid run's largest tip x, beside the paper's 0.4913.
    let rigid = cosim_engine::csv::read(&dir.path().join("fixed-rigid.csv")).unwrap();
    let x_max = rigid
        .column("robot.tip.x")
        .unwrap()
        .iter()
        .copied()
        .fold(f64::MIN, f64::max);
    let fandpt = rows
        .iter()
        .find(|r| r[0] == "FANDPT" && r.len() == 9)
        .expect("FANDPT row with paper columns");
    assert_eq!(fandpt[1], format!("{x_max:.4}"));
    assert_eq!(fandpt[2], "0.4913");
    let tatdfe = rows
        .iter()
        .filter(|r| r[0] == "TATDFE" && r.len() == 9)
        .nth(1)
        .expect("TATDFE of Table VII (b)");
    assert_eq!(tatdfe[8], "17.6107");

    // Table XIII: twelve rows (force rows twice), the last with the corrected values.
    let xiii: Vec<&Vec<String>> = rows
        .iter()
        .filter(|r| r.len() == 8 && (r[0] == "Fixed" || r[0] == "Variable"))
        .collect();
    assert_eq!(xiii.len(), 12);
    assert_eq!(xiii[0][3], "0.0301");
    assert_eq!(xiii[0][7], "-8.0 %");
    let last = xiii.last().unwrap();
    assert!(
        last[3].starts_with("8.2559") && last[3].contains("4.9703"),
        "{last:?}"
    );
    assert!(last[7].starts_with("+12.3 %"), "{last:?}");

    // The step study has a verdict for every scenario, and the converged answer a row
    // for each fixed and variable one.
    assert_eq!(
        text.matches(" statistics agree; closest to its limit")
            .count(),
        9
    );
    let compared = rows
        .iter()
        .filter(|r| r.len() == 7 && r[1].ends_with(" of 72"))
        .count();
    assert_eq!(compared, 6);

    // 8 figures for each of the three families, all valid XML, all linked.
    let figures: Vec<&PathBuf> = written
        .iter()
        .filter(|p| p.extension().is_some_and(|e| e == "svg"))
        .collect();
    assert_eq!(figures.len(), 24);
    for family in ["fixed", "variable", "variable-published-gains"] {
        for kind in [
            "xy-path",
            "position",
            "position-error",
            "velocity",
            "velocity-error",
            "force",
            "force-error",
            "torque",
        ] {
            let name = format!("{family}-{kind}.svg");
            let path = out.join("figures").join(&name);
            assert!(written.contains(&path), "{name} not written");
            parse_xml(&path);
            let problems =
                contact_report::figure_check::problems(&std::fs::read_to_string(&path).unwrap());
            assert!(problems.is_empty(), "{name}: {problems:#?}");
            assert!(
                text.contains(&format!("](figures/{name})")),
                "{name} not linked"
            );
        }
    }
}

#[test]
fn missing_runs_and_half_steps_are_reported_not_fatal() {
    let dir = tempfile::tempdir().unwrap();
    let scenario = contact_system::scenario("fixed-spring").unwrap();
    let csv = dir.path().join("a.csv");
    write_csv(scenario, 0.02, 1e-4, 1e-3, &csv);
    let inputs = ReportInputs {
        output_interval: 1e-3,
        results: vec![ScenarioResult {
            scenario,
            step: 1e-4,
            csv,
            halved_csv: None,
        }],
        wall_seconds: 0.1,
        hunt_crossley: None,
        rest_time: Vec::new(),
        references: &References,
    };
    let written = write_report(&dir.path().join("out"), &inputs).unwrap();
    assert_eq!(written.len(), 1 + 8);
    let text = std::fs::read_to_string(&written[0]).unwrap();
    assert!(text.contains("not run"));
    assert!(text.contains("no half-step run"));
    assert!(text.contains("Not run: fixed-rigid"));
    for f in &written[1..] {
        parse_xml(f);
    }
}

/// Full-length runs into `$COSIM_REPORT_DEMO` (step `$COSIM_REPORT_STEP`, default 1e-5;
/// CSVs already there are reused) and the report from them:
/// `COSIM_REPORT_DEMO=/tmp/demo cargo test --release -p cosim --test report demo -- --ignored`.
#[test]
#[ignore = "minutes of simulation; writes a full report for inspection"]
fn demo_full_report() {
    let Ok(dir) = std::env::var("COSIM_REPORT_DEMO") else {
        return;
    };
    let h = std::env::var("COSIM_REPORT_STEP")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(1e-5);
    let dir = PathBuf::from(dir);
    std::fs::create_dir_all(&dir).unwrap();
    let start = std::time::Instant::now();
    let mut inputs = synthetic_inputs(&dir, None, h, true, true);
    inputs.wall_seconds = start.elapsed().as_secs_f64();
    let written = write_report(&dir, &inputs).unwrap();
    for p in written {
        println!("{}", p.display());
    }
}
