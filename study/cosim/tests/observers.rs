//! Every algorithm feeds every observer: the paper's system run at a fixed step and under
//! step control, each into a CSV file, a table in memory and a progress bar at once, gives
//! the same rows in the file and in memory; an observer ends a run at an output instant
//! under either algorithm, the FMUs terminated there.

mod common;

use common::fmu_dir;
use cosim_engine::MasterError;
use cosim_engine::algorithm::RunOptions;
use cosim_engine::algorithm::step_control::StepControl;
use cosim_engine::observer::{CsvFile, Flow, InMemory, Observer, Progress};
use cosim_engine::system::System;

fn fixed(stop: f64) -> RunOptions {
    RunOptions::fixed(stop, 1e-3)
}

fn controlled(stop: f64) -> RunOptions {
    RunOptions {
        step_control: Some(StepControl::new(1e-5)),
        ..fixed(stop)
    }
}

fn assignments() -> Vec<cosim_engine::system::Assignment> {
    cosim::paper::scenario_assignments(contact_system::scenario("fixed-spring-damper").unwrap())
}

/// Stops the run at the first output instant at or after `at`, counting what it saw.
struct StopAt {
    at: f64,
    seen: Vec<f64>,
}

impl Observer for StopAt {
    fn reads_values(&self) -> bool {
        false
    }

    fn observe(&mut self, time: f64, _row: &[f64]) -> Result<Flow, MasterError> {
        self.seen.push(time);
        Ok(if time >= self.at {
            Flow::Stop
        } else {
            Flow::Continue
        })
    }
}

#[test]
fn each_algorithm_gives_a_csv_file_and_memory_the_same_rows() {
    for (name, options) in [("fixed", fixed(0.05)), ("controlled", controlled(0.05))] {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("run.csv");
        let mut system = System::load(&cosim::paper::held_system(&fmu_dir())).unwrap();
        let (mut csv, mut memory) = (CsvFile::new(&path), InMemory::new());
        let mut progress = Progress::new(indicatif::ProgressBar::hidden());
        let summary = system
            .run(
                &assignments(),
                &options,
                &mut [&mut csv, &mut memory, &mut progress],
            )
            .unwrap();
        assert_eq!(summary.rows, 51, "{name}");
        assert!(!summary.stopped_early);
        let file = cosim_engine::csv::read(&path).unwrap();
        assert_eq!(file.headers, memory.table.headers, "{name}");
        assert_eq!(file.time, memory.table.time, "{name}");
        for (a, b) in file.columns.iter().zip(&memory.table.columns) {
            let bits = |c: &[f64]| c.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
            assert_eq!(bits(a), bits(b), "{name}");
        }
        assert_eq!(memory.table.headers, system.headers());
    }
}

#[test]
fn an_observer_ends_a_run_at_an_output_instant_under_either_algorithm() {
    for (name, options) in [("fixed", fixed(0.5)), ("controlled", controlled(0.5))] {
        let mut system = System::load(&cosim::paper::held_system(&fmu_dir())).unwrap();
        let mut stop = StopAt {
            at: 0.0195,
            seen: Vec::new(),
        };
        let mut memory = InMemory::new();
        let summary = system
            .run(&assignments(), &options, &mut [&mut memory, &mut stop])
            .unwrap();
        assert!(summary.stopped_early, "{name}");
        assert!(
            (summary.stop_time - 0.02).abs() < 1e-12,
            "{name}: {summary:?}"
        );
        assert_eq!(summary.rows, 21, "{name}");
        assert_eq!(stop.seen.len(), 21, "{name}");
        // Every observer had the last instant, and nothing after it was computed.
        assert_eq!(memory.table.time.len(), 21, "{name}");
        assert!((memory.table.time[20] - 0.02).abs() < 1e-12, "{name}");
        if name == "fixed" {
            assert_eq!(summary.steps, 20);
        }
        // The FMUs were terminated there: the same system runs again after a reset.
        system.reset().unwrap();
        let again = system
            .run(&assignments(), &fixed(0.01), &mut [&mut memory])
            .unwrap();
        assert_eq!((again.rows, again.stopped_early), (11, false), "{name}");
    }
}
