//! Algebraic loops on the packaged FMUs (`cosim run --loops solve`): a robot whose
//! modelDescription is rewritten to declare that its measured force depends directly on
//! the torque input (the wrist sensor docs/model.md §2.3 rules out, which would see the
//! acceleration) closes sensor.fx -> controller -> tau1 -> robot into a loop. The master
//! refuses it by default and, told to solve it, iterates it at every communication
//! point; since the FMU's force does not really depend on the torque, the solution is the
//! run without the declaration.

mod common;

use common::{fmu_dir, run};
use contact_system::scenario;
use cosim_engine::algorithm::RunOptions;
use cosim_engine::algorithm::step_control::StepControl;
use cosim_engine::loops::{LoopSettings, Loops};
use cosim_engine::observer::CsvFile;
use cosim_engine::system::System;
use std::io::{Read, Write};
use std::path::{Path, PathBuf};

/// The packaged FMUs in `dir`, the robot's `sensor.fx` (variable 39) declared to depend
/// on `tau1` (variable 1) as well as on its own inputs.
fn fmus_with_a_loop(dir: &Path) -> PathBuf {
    for name in ["controller", "environment"] {
        std::fs::copy(
            fmu_dir().join(format!("{name}.fmu")),
            dir.join(format!("{name}.fmu")),
        )
        .unwrap();
    }
    let src = fmu_dir().join("robot.fmu");
    let mut zip = zip::ZipArchive::new(std::fs::File::open(&src).unwrap()).unwrap();
    let mut out = zip::ZipWriter::new(std::fs::File::create(dir.join("robot.fmu")).unwrap());
    for i in 0..zip.len() {
        let mut entry = zip.by_index(i).unwrap();
        let name = entry.name().unwrap().into_owned();
        let mut bytes = Vec::new();
        entry.read_to_end(&mut bytes).unwrap();
        if name == "modelDescription.xml" {
            let xml = String::from_utf8(bytes).unwrap();
            let (head, rest) = xml.split_at(xml.find("<Outputs>").unwrap());
            let from = "<Unknown index=\"39\" dependencies=\"3 ";
            assert!(
                rest.contains(from),
                "sensor.fx is variable 39 and reads contact.fx"
            );
            bytes = format!(
                "{head}{}",
                rest.replacen(from, "<Unknown index=\"39\" dependencies=\"1 3 ", 1)
            )
            .into_bytes();
        }
        out.start_file(name.as_str(), zip::write::SimpleFileOptions::default())
            .unwrap();
        out.write_all(&bytes).unwrap();
    }
    out.finish().unwrap();
    dir.to_path_buf()
}

#[test]
fn a_declared_loop_is_refused_by_default_and_solved_when_asked() {
    let dir = tempfile::tempdir().unwrap();
    let spec = cosim::paper::system(&fmus_with_a_loop(dir.path()));
    let e = match System::load(&spec) {
        Ok(_) => panic!("the loop was not refused"),
        Err(e) => e.0,
    };
    assert!(
        e.contains("algebraic loop: ")
            && e.contains("robot.sensor.fx -> controller.force.fx")
            && e.contains("controller.tau1 -> robot.tau1"),
        "{e}"
    );

    let s = scenario("fixed-spring-damper").unwrap();
    let assignments = cosim::paper::scenario_assignments(s);
    let stop = 1.4;
    let plain = run(
        &cosim::paper::system(&fmu_dir()),
        &assignments,
        stop,
        1e-3,
        1e-3,
    );
    let csv = dir.path().join("looped.csv");
    let mut system = System::load_with(&spec, Loops::Solve(LoopSettings::default())).unwrap();
    system
        .run(
            &assignments,
            &RunOptions {
                start_time: 0.0,
                stop_time: stop,
                step: 1e-3,
                output_interval: 1e-3,
                step_control: None,
            },
            &mut [&mut CsvFile::new(&csv)],
        )
        .unwrap();
    let looped = cosim_engine::csv::read(&csv).unwrap();
    assert_eq!(looped.headers, plain.headers);
    assert_eq!(looped.time, plain.time);
    // Across the contact onset at 1.352 s: every signal as without the loop, to the
    // loop's tolerance carried through 1400 steps.
    let mut worst = (0.0_f64, String::new());
    for (name, (a, b)) in plain
        .headers
        .iter()
        .zip(looped.columns.iter().zip(&plain.columns))
    {
        for (x, y) in a.iter().zip(b) {
            let d = (x - y).abs() / (1.0 + y.abs());
            if d > worst.0 {
                worst = (d, name.clone());
            }
        }
    }
    eprintln!("largest difference with the loop solved: {worst:?}");
    assert!(worst.0 < 1e-6, "{worst:?}");
}

#[test]
fn a_solved_loop_runs_under_step_control_too() {
    let dir = tempfile::tempdir().unwrap();
    let spec = cosim::paper::held_system(&fmus_with_a_loop(dir.path()));
    let mut system = System::load_with(&spec, Loops::Solve(LoopSettings::default())).unwrap();
    let summary = system
        .run(
            &cosim::paper::scenario_assignments(scenario("fixed-spring-damper").unwrap()),
            &RunOptions {
                start_time: 0.0,
                stop_time: 0.05,
                step: 1e-3,
                output_interval: 1e-3,
                step_control: Some(StepControl::new(1e-5)),
            },
            &mut [],
        )
        .unwrap();
    assert_eq!(summary.rows, 51);
    assert!(summary.steps > 0, "{summary:?}");
}
