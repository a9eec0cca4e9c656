//! Shared by the master's integration tests: the packaged FMUs, and running a system.
#![allow(dead_code)]

use cosim_engine::algorithm::RunOptions;
use cosim_engine::csv::Table;
use cosim_engine::observer::CsvFile;
use cosim_engine::system::System;
use cosim_engine::system::{Assignment, SystemSpec};
use std::path::PathBuf;

/// The directory with the packaged FMUs (`cargo run --release -p fmu-packer`).
pub fn fmu_dir() -> PathBuf {
    let dir = fmu_packer::workspace_root().join("dist");
    for f in ["robot.fmu", "controller.fmu", "environment.fmu"] {
        assert!(
            dir.join(f).is_file(),
            "{} is missing: run `cargo run --release -p fmu-packer -- --out dist` first (./run-tests.sh does)",
            dir.join(f).display()
        );
    }
    dir
}

pub fn set(text: &str) -> Assignment {
    Assignment::parse(text).unwrap()
}

/// Runs `spec` and reads the result back.
pub fn run(
    spec: &SystemSpec,
    assignments: &[Assignment],
    stop: f64,
    step: f64,
    interval: f64,
) -> Table {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("run.csv");
    let mut system = System::load(spec).unwrap();
    system
        .run(
            assignments,
            &RunOptions {
                start_time: 0.0,
                stop_time: stop,
                step,
                output_interval: interval,
                step_control: None,
            },
            &mut [&mut CsvFile::new(&csv)],
        )
        .unwrap();
    cosim_engine::csv::read(&csv).unwrap()
}

/// The robot and controller alone (no environment: the contact force stays 0).
pub fn robot_and_controller() -> SystemSpec {
    let mut spec = cosim::paper::system(&fmu_dir());
    spec.components.retain(|(name, _)| name != "environment");
    spec.connections
        .retain(|c| c.from.0 != "environment" && c.to.0 != "environment");
    spec
}

/// Runs the figure check (`contact_report::figure_check`) over every SVG in `dir`:
/// panics with the problems of the first figure a reader could not read cleanly;
/// returns how many were checked.
pub fn check_figures(dir: &std::path::Path) -> usize {
    let mut checked = 0;
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_none_or(|e| e != "svg") {
            continue;
        }
        let svg = std::fs::read_to_string(&path).unwrap();
        let problems = contact_report::figure_check::problems(&svg);
        assert!(problems.is_empty(), "{}: {problems:#?}", path.display());
        checked += 1;
    }
    checked
}
