//! Eight threads, each with its own three FMU instances (its own `System::load`), run the
//! fixed-spring-damper scenario at the default communication step with the interface
//! models; every thread's CSV is byte for byte the CSV of the same run alone in one
//! thread.

use contact_system::{COMMUNICATION_STEP, scenario};
use cosim_engine::algorithm::RunOptions;
use cosim_engine::observer::CsvFile;
use cosim_engine::system::System;
use cosim_engine::system::SystemSpec;
use std::path::Path;

const THREADS: usize = 8;
/// The whole scenario: the approach, the impact located inside a step, the contact.
const STOP: f64 = 2.0;

fn run(spec: &SystemSpec, csv: &Path) -> u64 {
    let s = scenario("fixed-spring-damper").expect("the scenario");
    let mut system = System::load(spec).expect("the system loads");
    let summary = system
        .run(
            &cosim::paper::scenario_assignments(s),
            &RunOptions {
                start_time: 0.0,
                stop_time: STOP,
                step: COMMUNICATION_STEP,
                output_interval: 1e-3,
                step_control: None,
            },
            &mut [&mut CsvFile::new(csv)],
        )
        .unwrap_or_else(|e| panic!("{}: {e}", csv.display()));
    summary.steps
}

#[test]
fn eight_threads_give_the_csv_of_one() {
    let spec = cosim::paper::system(&robustness::dist());
    let dir = tempfile::tempdir().expect("tempdir");
    let alone = dir.path().join("alone.csv");
    let steps = run(&spec, &alone);
    assert_eq!(steps, 2000);
    let expected = std::fs::read(&alone).expect("alone.csv");
    let paths: Vec<_> = (0..THREADS)
        .map(|i| dir.path().join(format!("thread-{i}.csv")))
        .collect();
    std::thread::scope(|scope| {
        let handles: Vec<_> = paths
            .iter()
            .map(|path| scope.spawn(|| run(&spec, path)))
            .collect();
        for h in handles {
            assert_eq!(h.join().expect("a thread panicked"), steps);
        }
    });
    for (i, path) in paths.iter().enumerate() {
        let got = std::fs::read(path).expect("thread CSV");
        assert!(
            got == expected,
            "thread {i}: {} differs from the single-threaded run",
            path.display()
        );
    }
    let rows = expected.iter().filter(|&&b| b == b'\n').count() - 1;
    assert_eq!(rows, 2001, "one row per millisecond, both ends included");
    println!(
        "{THREADS} threads x {steps} steps: every CSV ({} bytes, {rows} rows) identical to the single-threaded run",
        expected.len()
    );
}
