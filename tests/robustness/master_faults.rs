//! The master when an FMU fails: a step discarded or refused mid-run, outputs that cannot
//! be read, an FMU without a binary for this platform, an FMU whose binary does not accept
//! its own modelDescription's GUID. The master (`cosim_engine::run::System`, and the `cosim run`
//! command) names the FMU, the time, the function and its status and the FMU's logged
//! messages, and keeps the CSV rows written before the failure.
//!
//! The failures mid-run come from the test-only fault FMU (tests/fault-fmu), built and
//! packaged by the test, in the environment's place: it has the environment's interface
//! of docs/model.md §6 (not the normal-law model of §11), so the system runs with held inputs.

use cosim_engine::algorithm::RunOptions;
use cosim_engine::algorithm::step_control::StepControl;
use cosim_engine::observer::CsvFile;
use cosim_engine::system::System;
use cosim_engine::system::{Assignment, SystemSpec};
use robustness::package::{fault_fmu, guid_of_xml, read_archive, repackage};
use ssp_format::ssv::ParameterSet;
use ssp_format::{Document, Origin};
use std::path::{Path, PathBuf};
use std::process::Command;

const STEP: f64 = 1e-5;
const INTERVAL: f64 = 1e-3;
/// The fault strikes in the step from t = 0.01 (k = 1000): rows at 0, 1, ..., 10 ms exist.
const FAULT_TIME: f64 = 0.010005;
const ROWS_BEFORE: usize = 11;

/// The paper's system, its §6 connections only, with the fault FMU as the environment.
fn faulty_system() -> SystemSpec {
    let mut spec = cosim::paper::held_system(&robustness::dist());
    let env = spec
        .components
        .iter_mut()
        .find(|(name, _)| name == "environment")
        .expect("an environment component");
    env.1 = fault_fmu();
    spec
}

fn fault(kind: i32) -> Vec<Assignment> {
    [
        format!("environment.fault.kind={kind}"),
        format!("environment.fault.time={FAULT_TIME}"),
    ]
    .iter()
    .map(|s| Assignment::parse(s).expect("valid assignment"))
    .collect()
}

fn options() -> RunOptions {
    RunOptions {
        start_time: 0.0,
        stop_time: 0.05,
        step: STEP,
        output_interval: INTERVAL,
        step_control: None,
    }
}

/// The time of communication point k, computed as the master computes it.
fn point(k: u32) -> f64 {
    0.0 + f64::from(k) * STEP
}

#[track_caller]
fn assert_rows_kept(csv: &Path, rows: usize) {
    let table = cosim_engine::csv::read(csv).expect("the CSV of the failed run reads back");
    assert_eq!(
        table.time.len(),
        rows,
        "rows kept in {}: {:?}",
        csv.display(),
        table.time
    );
    for (i, &t) in table.time.iter().enumerate() {
        assert!(
            (t - i as f64 * INTERVAL).abs() < 1e-12,
            "row {i} at t = {t}"
        );
    }
    let tip = table.column("robot.tip.x").expect("robot columns");
    assert!(tip.iter().all(|x| x.is_finite()), "the kept rows are data");
}

#[track_caller]
fn run_error(kind: i32, csv: &Path) -> String {
    let mut system = System::load(&faulty_system()).expect("the system loads");
    match system.run(&fault(kind), &options(), &mut [&mut CsvFile::new(csv)]) {
        Ok(summary) => panic!("the run went through: {summary:?}"),
        Err(e) => e.0,
    }
}

#[test]
fn a_discarded_step_is_reported_with_time_fmu_and_status() {
    let dir = tempfile::tempdir().expect("tempdir");
    let csv = dir.path().join("discard.csv");
    let e = run_error(1, &csv);
    let t = point(1000);
    for needle in [
        format!("environment failed at t = {t}: fmi2DoStep returned fmi2Discard"),
        format!("(last successful time {t})"),
        format!(
            "(the {ROWS_BEFORE} rows computed before the failure are in {})",
            csv.display()
        ),
    ] {
        assert!(e.contains(&needle), "missing {needle:?} in:\n{e}");
    }
    // The master instantiates with debug logging off; the layer still sends the reason for
    // a discard (it is not debug logging), and the report shows it.
    let reason = format!(
        "fmi2DoStep: step from t = {t} by 0.00001 discarded: injected fault: the step passes fault.time = {FAULT_TIME}"
    );
    assert!(e.contains(&reason), "missing {reason:?} in:\n{e}");
    assert!(!e.contains("(the FMU logged nothing)"), "{e}");
    assert_rows_kept(&csv, ROWS_BEFORE);
}

#[test]
fn an_error_in_a_step_is_reported_with_the_fmu_message() {
    let dir = tempfile::tempdir().expect("tempdir");
    let csv = dir.path().join("error.csv");
    let e = run_error(2, &csv);
    let t = point(1000);
    for needle in [
        format!("environment failed at t = {t}: fmi2DoStep returned fmi2Error"),
        "[fmi2Error] [logStatusError] internal error: injected panic in the step from t = 0.01"
            .to_owned(),
        "the instance is now in the error state".to_owned(),
        format!("(the {ROWS_BEFORE} rows computed before the failure are in"),
    ] {
        assert!(e.contains(&needle), "missing {needle:?} in:\n{e}");
    }
    assert_rows_kept(&csv, ROWS_BEFORE);
}

#[test]
fn outputs_that_fail_are_reported_at_the_read() {
    let dir = tempfile::tempdir().expect("tempdir");
    let csv = dir.path().join("outputs.csv");
    let e = run_error(3, &csv);
    // The first point at or after fault.time is k = 1001; its settling reads the force.
    let t = point(1001);
    for needle in [
        format!("environment failed at t = {t}: fmi2GetReal returned fmi2Error"),
        "internal error: injected panic computing the outputs".to_owned(),
        format!("(the {ROWS_BEFORE} rows computed before the failure are in"),
    ] {
        assert!(e.contains(&needle), "missing {needle:?} in:\n{e}");
    }
    assert_rows_kept(&csv, ROWS_BEFORE);
}

#[test]
fn the_fault_fmu_runs_clean_without_a_fault() {
    let dir = tempfile::tempdir().expect("tempdir");
    let csv = dir.path().join("clean.csv");
    let mut system = System::load(&faulty_system()).expect("the system loads");
    let mut o = options();
    o.stop_time = 0.02;
    let summary = system
        .run(&fault(0), &o, &mut [&mut CsvFile::new(&csv)])
        .expect("no fault, no failure");
    assert_eq!(summary.rows, 21);
    assert_rows_kept(&csv, 21);
}

/// Under step control (`cosim_engine::algorithm::step_control`) a discarded step is rolled back (the fault
/// FMU out of its step-failed state through fmi2SetFMUstate) and retried at half its
/// length: the run closes in on fault.time from below and stops only when the step would
/// be shorter than the minimum, naming the FMU and keeping the rows before.
#[test]
fn under_step_control_a_discarded_step_is_retried_shorter_up_to_the_fault() {
    let dir = tempfile::tempdir().expect("tempdir");
    let csv = dir.path().join("controlled.csv");
    let mut system = System::load(&faulty_system()).expect("the system loads");
    let min_step = 1e-9;
    let o = RunOptions {
        step: 1e-3,
        step_control: Some(StepControl {
            min_step,
            ..StepControl::new(1e-4)
        }),
        ..options()
    };
    let e = match system.run(&fault(1), &o, &mut [&mut CsvFile::new(&csv)]) {
        Ok(summary) => panic!("the run went through: {summary:?}"),
        Err(e) => e.0,
    };
    for needle in [
        "step control: environment answered fmi2Discard to the step from t = ",
        "injected fault: the step passes fault.time",
        "cannot be halved below the minimum step 0.000000001 s (--min-step)",
    ] {
        assert!(e.contains(needle), "missing {needle:?} in:\n{e}");
    }
    let after = e.rsplit("and the step from t = ").next().expect("a time");
    let t: f64 = after
        .split_whitespace()
        .next()
        .and_then(|x| x.parse().ok())
        .unwrap_or_else(|| panic!("no time in {e}"));
    assert!(
        t <= FAULT_TIME && t > FAULT_TIME - 1e3 * min_step,
        "the last step started at {t}, the fault is at {FAULT_TIME}"
    );
    assert_rows_kept(&csv, ROWS_BEFORE);
}

/// A parameter set that sets nothing, so that every FMU keeps its defaults: the SSP's
/// bound set names the environment's wall parameters, which the fault FMU lacks.
fn empty_parameter_set(dir: &Path) -> PathBuf {
    let path = dir.join("defaults.ssv");
    let defaults = ParameterSet {
        name: "defaults".to_owned(),
        description: None,
        parameters: Vec::new(),
        units: Vec::new(),
        at: Origin::default(),
    };
    std::fs::write(&path, defaults.to_xml()).expect("write the set");
    path
}

#[test]
fn the_cosim_command_reports_a_discard_and_keeps_the_rows() {
    let dir = tempfile::tempdir().expect("tempdir");
    let csv = dir.path().join("cli.csv");
    let output = Command::new(robustness::cosim_binary())
        .arg("run")
        .arg(robustness::dist().join(fmu_packer::ssp::SSP_FILE))
        .arg("--fmu")
        .arg(format!("environment={}", fault_fmu().display()))
        .arg("--parameter-set")
        .arg(empty_parameter_set(dir.path()))
        .args([
            "--stop",
            "0.05",
            "--step",
            "1e-5",
            // A given SSP's rows come every step unless told otherwise.
            "--output-interval",
            "1e-3",
            "--held-inputs",
            "--quiet",
        ])
        .args(["--set", "environment.fault.kind=1"])
        .args(["--set", &format!("environment.fault.time={FAULT_TIME}")])
        .arg("--out")
        .arg(&csv)
        .output()
        .expect("running cosim");
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(2), "{stderr}");
    let t = point(1000);
    for needle in [
        format!("cosim: environment failed at t = {t}: fmi2DoStep returned fmi2Discard"),
        format!("(last successful time {t})"),
        format!("(the {ROWS_BEFORE} rows computed before the failure are in"),
        "injected fault: the step passes fault.time".to_owned(),
    ] {
        assert!(stderr.contains(&needle), "missing {needle:?} in:\n{stderr}");
    }
    assert_rows_kept(&csv, ROWS_BEFORE);
}

#[test]
fn an_fmu_without_a_binary_for_this_platform_is_named() {
    let dir = tempfile::tempdir().expect("tempdir");
    let robot = dir.path().join("robot.fmu");
    // The linux64 library moved to another platform's folder: the archive is otherwise
    // complete (a win64 DLL that dist/ may already hold is left out, replaced below).
    repackage(&fmu_tests::fmu_file("robot"), &robot, |name, bytes| {
        Some(match name {
            "binaries/linux64/robot.so" | "binaries/win64/robot.dll" => return None,
            _ => bytes,
        })
    });
    let mut entries = read_archive(&robot);
    entries.push(("binaries/win64/robot.dll".to_owned(), b"MZ".to_vec()));
    robustness::package::write_archive(&robot, &entries);
    let mut spec = cosim::paper::system(&robustness::dist());
    spec.components[0].1 = robot.clone();
    let e = System::load(&spec).err().expect("refused").0;
    for needle in [
        format!(
            "robot ({}): no binary for platform linux64",
            robot.display()
        ),
        "binaries/linux64/robot.so".to_owned(),
        "the FMU has: win64".to_owned(),
    ] {
        assert!(e.contains(&needle), "missing {needle:?} in:\n{e}");
    }
    // And through the command, which names the file as well.
    let output = Command::new(robustness::cosim_binary())
        .arg("run")
        .arg(robustness::dist().join(fmu_packer::ssp::SSP_FILE))
        .args([
            "--parameter-set",
            "fixed-rigid",
            "--stop",
            "0.001",
            "--quiet",
        ])
        .arg("--fmu")
        .arg(format!("robot={}", robot.display()))
        .arg("--out")
        .arg(dir.path().join("never.csv"))
        .output()
        .expect("running cosim");
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(2), "{stderr}");
    assert!(
        stderr.contains("no binary for platform linux64") && stderr.contains("robot.fmu"),
        "{stderr}"
    );
    assert!(
        !dir.path().join("never.csv").exists(),
        "no CSV without a run"
    );
}

#[test]
fn an_fmu_whose_guid_does_not_match_its_binary_is_named() {
    let dir = tempfile::tempdir().expect("tempdir");
    let controller = dir.path().join("controller.fmu");
    let original = fmu_tests::Fmu::open("controller");
    let guid = original.guid().to_owned();
    let mut edited = guid.clone().into_bytes();
    edited[1] = if edited[1] == b'0' { b'1' } else { b'0' };
    let edited = String::from_utf8(edited).expect("ASCII");
    repackage(
        &fmu_tests::fmu_file("controller"),
        &controller,
        |name, bytes| {
            Some(if name == "modelDescription.xml" {
                let xml = String::from_utf8(bytes).expect("UTF-8");
                assert_eq!(guid_of_xml(&xml), guid);
                xml.replacen(
                    &format!("guid=\"{guid}\""),
                    &format!("guid=\"{edited}\""),
                    1,
                )
                .into_bytes()
            } else {
                bytes
            })
        },
    );
    let mut spec = cosim::paper::system(&robustness::dist());
    spec.components[2].1 = controller.clone();
    let e = System::load(&spec).err().expect("refused").0;
    for needle in [
        format!(
            "controller ({}): fmi2Instantiate failed",
            controller.display()
        ),
        format!(
            "fmi2Instantiate: fmuGUID {edited} does not match this binary's {guid}: the modelDescription.xml and the binary come from different builds"
        ),
    ] {
        assert!(e.contains(&needle), "missing {needle:?} in:\n{e}");
    }
}
