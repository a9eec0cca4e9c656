//! `cosim run --step-control` on the packaged FMUs: fixed-spring-damper with every input
//! held (the §11 model signals unconnected, as with FMUs that publish no models) against
//! the converged answer (`cosim::reference`), rows on the output grid, contact events
//! located, and the refusal of FMUs that cannot roll back or vary their step.

mod common;

use common::fmu_dir;
use contact_system::scenario;
use cosim_engine::algorithm::step_control::{Event, StepControl};
use cosim_engine::algorithm::{RunOptions, RunSummary};
use cosim_engine::csv::Table;
use cosim_engine::observer::CsvFile;
use cosim_engine::system::System;
use cosim_engine::system::SystemSpec;
use std::io::{Read, Write};
use std::path::{Path, PathBuf};

/// libcosim's ECCO at its best on the same system with held inputs (tolerance 1e-8:
/// fx std 4.078 N against the converged 4.070), the figure to beat.
const ECCO_STEPS: u64 = 86_042;

fn options(stop: f64, control: StepControl) -> RunOptions {
    RunOptions {
        start_time: 0.0,
        stop_time: stop,
        step: 1e-3,
        output_interval: 1e-3,
        step_control: Some(control),
    }
}

fn penetration(tolerance: f64) -> StepControl {
    StepControl {
        event: Some(Event::parse("environment.penetration").unwrap()),
        ..StepControl::new(tolerance)
    }
}

fn controlled(spec: &SystemSpec, control: StepControl) -> (RunSummary, Table) {
    let s = scenario("fixed-spring-damper").unwrap();
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("run.csv");
    let mut system = System::load(spec).unwrap();
    let summary = system
        .run(
            &cosim::paper::scenario_assignments(s),
            &options(s.stop_time, control),
            &mut [&mut CsvFile::new(&csv)],
        )
        .unwrap();
    (summary, cosim_engine::csv::read(&csv).unwrap())
}

/// Sample standard deviation (n − 1), docs/model.md §8's and the benchmarks' "fx std".
fn std(x: &[f64]) -> f64 {
    let n = x.len() as f64;
    let mean = x.iter().sum::<f64>() / n;
    (x.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt()
}

fn last(table: &Table, column: &str) -> f64 {
    *table.column(column).unwrap().last().unwrap()
}

#[test]
fn held_inputs_under_step_control_beat_ecco_against_the_converged_answer() {
    let s = scenario("fixed-spring-damper").unwrap();
    let reference = cosim::reference::run(s, &[], None, &cosim::reference::SETTINGS).unwrap();
    let (summary, ours) = controlled(&cosim::paper::held_system(&fmu_dir()), penetration(1e-5));
    let (fx_ref, fx) = (
        reference.column("robot.sensor.fx").unwrap(),
        ours.column("robot.sensor.fx").unwrap(),
    );
    let std_error = (std(fx) - std(fx_ref)).abs() / std(fx_ref);
    eprintln!(
        "step control 1e-5, held inputs: {} steps, {} rejected, {} rollbacks, {} fmi2DoStep; \
         fx std {:.6} against {:.6} ({:.4} %); events {:?}",
        summary.steps,
        summary.rejected,
        summary.rollbacks,
        summary.do_steps,
        std(fx),
        std(fx_ref),
        100.0 * std_error,
        summary.events
    );
    assert!(std_error < 2e-3, "fx std off by {:.3} %", 100.0 * std_error);
    assert!(summary.steps < ECCO_STEPS, "{summary:?}");
    // Even counting every fmi2DoStep of one FMU (three per accepted step and attempt).
    assert!(summary.do_steps / 3 < ECCO_STEPS, "{summary:?}");
    // The events: onset, lift-off, onset, lift-off, onset, as the reference has them.
    assert_eq!(last(&reference, "robot.event.onsets"), 3.0);
    assert_eq!(last(&reference, "robot.event.liftOffs"), 2.0);
    assert_eq!(summary.events.len(), 5, "{:?}", summary.events);
    for (i, column) in [
        (0, "robot.event.firstOnset"),
        (3, "robot.event.lastLiftOff"),
        (4, "robot.event.lastOnset"),
    ] {
        let (ours, theirs) = (summary.events[i], last(&reference, column));
        assert!(
            (ours - theirs).abs() < 1e-5,
            "{column}: {ours} s against the reference's {theirs} s"
        );
    }
}

#[test]
fn rows_lie_on_the_output_grid_whatever_the_steps() {
    let (summary, table) = controlled(&cosim::paper::held_system(&fmu_dir()), penetration(1e-4));
    assert_eq!(summary.rows, 2001);
    assert_eq!(table.time.len(), 2001);
    for (k, &t) in table.time.iter().enumerate() {
        assert_eq!(t, k as f64 * 1e-3, "row {k}");
    }
    // Steps of every length were taken: far more than the rows, some rejected.
    assert!(
        summary.steps > 4 * 2000 && summary.rejected > 0,
        "{summary:?}"
    );
    assert!(summary.rollbacks >= summary.steps / 2, "{summary:?}");
}

#[test]
fn without_an_event_the_run_still_meets_its_tolerance_and_locates_nothing() {
    let (summary, table) = controlled(&cosim::paper::system(&fmu_dir()), StepControl::new(1e-5));
    assert!(summary.events.is_empty());
    assert_eq!(table.time.len(), 2001);
    let reference = cosim::reference::run(
        scenario("fixed-spring-damper").unwrap(),
        &[],
        None,
        &cosim::reference::SETTINGS,
    )
    .unwrap();
    let (a, b) = (
        std(table.column("robot.sensor.fx").unwrap()),
        std(reference.column("robot.sensor.fx").unwrap()),
    );
    assert!((a - b).abs() < 2e-3 * b, "fx std {a} against {b}");
}

/// A copy of the packaged FMUs in `dir`, `model`'s modelDescription.xml with `attribute`
/// set to "false".
fn fmus_with(dir: &Path, model: &str, attribute: &str) -> PathBuf {
    for name in ["robot", "controller", "environment"] {
        let (src, dst) = (
            fmu_dir().join(format!("{name}.fmu")),
            dir.join(format!("{name}.fmu")),
        );
        if name != model {
            std::fs::copy(&src, &dst).unwrap();
            continue;
        }
        let mut zip = zip::ZipArchive::new(std::fs::File::open(&src).unwrap()).unwrap();
        let mut out = zip::ZipWriter::new(std::fs::File::create(&dst).unwrap());
        for i in 0..zip.len() {
            let mut entry = zip.by_index(i).unwrap();
            let name = entry.name().unwrap().into_owned();
            let mut bytes = Vec::new();
            entry.read_to_end(&mut bytes).unwrap();
            if name == "modelDescription.xml" {
                let xml = String::from_utf8(bytes).unwrap();
                let from = format!("{attribute}=\"true\"");
                assert!(xml.contains(&from), "{model} declares {from}");
                bytes = xml
                    .replace(&from, &format!("{attribute}=\"false\""))
                    .into_bytes();
            }
            out.start_file(name.as_str(), zip::write::SimpleFileOptions::default())
                .unwrap();
            out.write_all(&bytes).unwrap();
        }
        out.finish().unwrap();
    }
    dir.to_path_buf()
}

#[test]
fn an_fmu_that_cannot_roll_back_or_vary_its_step_is_refused_by_name() {
    for (model, attribute) in [
        ("controller", "canGetAndSetFMUstate"),
        ("robot", "canHandleVariableCommunicationStepSize"),
    ] {
        let dir = tempfile::tempdir().unwrap();
        let fmus = fmus_with(dir.path(), model, attribute);
        let mut system = System::load(&cosim::paper::held_system(&fmus)).unwrap();
        let e = system
            .run(&[], &options(0.01, StepControl::new(1e-5)), &mut [])
            .unwrap_err()
            .0;
        assert!(
            e.contains(&format!("{model} (")) && e.contains(&format!("{attribute}=\"false\"")),
            "{e}"
        );
        // At a fixed step the same FMUs run.
        let mut fixed = options(0.01, StepControl::new(1e-5));
        fixed.step_control = None;
        system.run(&[], &fixed, &mut []).unwrap();
    }
}

#[test]
fn a_bad_event_output_is_refused_by_name() {
    let mut system = System::load(&cosim::paper::held_system(&fmu_dir())).unwrap();
    for (event, needle) in [
        ("wall.penetration", "no component 'wall'"),
        ("environment.depth", "environment has no variable `depth`"),
        (
            "environment.tip.x",
            "`environment.tip.x` is not a Real output",
        ),
        (
            "environment.inContact",
            "`environment.inContact` is not a Real output",
        ),
    ] {
        let control = StepControl {
            event: Some(Event::parse(event).unwrap()),
            ..StepControl::new(1e-5)
        };
        let e = system
            .run(&[], &options(0.01, control), &mut [])
            .unwrap_err()
            .0;
        assert!(e.contains(needle), "{event}: {e}");
    }
}
