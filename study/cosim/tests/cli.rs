//! The command line: help on every command, the version, clap's refusals, `list --json`.

use contact_system::SCENARIOS;
use fmi_values::Value;
use std::process::{Command, Output};

fn cosim(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_cosim"))
        .args(args)
        .output()
        .unwrap()
}

fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

#[test]
fn every_command_has_help_listing_its_options() {
    for (command, options) in [
        (
            "run",
            &[
                "--scenario",
                "--step",
                "--stop",
                "--set",
                "--out",
                "--held-inputs",
                "--step-control",
                "--min-step",
                "--max-step",
                "--event",
                "--event-tolerance",
                "--loops",
                "--loop-tolerance",
                "--loop-iterations",
                "--log",
                "--python",
            ][..],
        ),
        ("paper", &["--results", "--jobs", "--no-halving", "--quiet"]),
        ("check", &["--scenario", "--reference", "--rtol", "--atol"]),
        ("reference", &["--scenario", "--stop", "--out"]),
        (
            "converged",
            &["--scenario", "--result", "--event-tolerance"],
        ),
        ("report", &["--results", "--no-halving"]),
        ("list", &["--json", "--fmus"]),
    ] {
        let out = cosim(&[command, "--help"]);
        let help = text(&out.stdout);
        assert!(
            out.status.success(),
            "{command} --help: {}",
            text(&out.stderr)
        );
        for option in options {
            assert!(
                help.contains(option),
                "{command} --help lacks {option}:\n{help}"
            );
        }
    }
    let out = cosim(&["--version"]);
    assert!(out.status.success());
    assert_eq!(
        text(&out.stdout).trim(),
        format!("cosim {}", env!("CARGO_PKG_VERSION"))
    );
}

#[test]
fn bad_options_are_refused_in_one_form_with_status_2() {
    for (args, needle) in [
        (
            &["run", "--no-such-option"][..],
            "unexpected argument '--no-such-option'",
        ),
        (
            &["run", "--scenario", "nope"],
            "invalid value 'nope' for '--scenario <NAME>': unknown scenario (scenarios: fixed-rigid,",
        ),
        (
            &["run", "--step", "0"],
            "invalid value '0' for '--step <H>': expected a positive number",
        ),
        (
            &["run", "--set", "robot.L1"],
            "invalid value 'robot.L1' for '--set <COMPONENT.VARIABLE=VALUE>'",
        ),
        (
            &["run", "--step-control", "-1e-5"],
            "invalid value '-1e-5' for '--step-control <TOL>': expected a positive number",
        ),
        (
            &["run", "--min-step", "1e-9"],
            "the following required arguments were not provided:\n  --step-control <TOL>",
        ),
        (
            &["run", "--step-control", "1e-5", "--event", "penetration"],
            "invalid value 'penetration' for '--event <COMPONENT.OUTPUT>'",
        ),
        (
            &["run", "--step-control", "1e-5", "--event-tolerance", "1e-6"],
            "the following required arguments were not provided:\n  --event <COMPONENT.OUTPUT>",
        ),
        (
            &["run", "--loops", "maybe"],
            "invalid value 'maybe' for '--loops <POLICY>'",
        ),
        (
            &["run", "--loops", "refuse", "--loop-tolerance", "1e-8"],
            "--loop-tolerance and --loop-iterations are for solved loops, and --loops refuse \
             refuses them",
        ),
        (
            &["run", "--log", ","],
            "invalid value ',' for '--log <CATEGORIES|all>'",
        ),
        (
            &["converged", "--result", "x.csv"],
            "the following required arguments were not provided",
        ),
        (
            &["paper", "--jobs", "0"],
            "invalid value '0' for '--jobs <N>'",
        ),
        (&["fly"], "unrecognized subcommand 'fly'"),
    ] {
        let out = cosim(args);
        let stderr = text(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {stderr}");
        assert!(stderr.contains(needle), "{args:?}: {stderr}");
    }
}

#[test]
fn list_json_gives_every_scenario_with_its_settings() {
    let out = cosim(&["list", "--json"]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let listed: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let listed = listed.as_array().unwrap();
    assert_eq!(listed.len(), SCENARIOS.len());
    for (json, s) in listed.iter().zip(SCENARIOS) {
        assert_eq!(json["name"], s.name);
        assert_eq!(json["tool_kind"], s.tool_kind());
        assert_eq!(json["stop_time"], s.stop_time);
        let settings = json["settings"].as_array().unwrap();
        assert_eq!(settings.len(), s.settings().len(), "{}", s.name);
        for (j, setting) in settings.iter().zip(s.settings()) {
            assert_eq!(j["component"], setting.component);
            assert_eq!(j["name"], setting.name);
            match setting.value {
                Value::Real(x) => assert_eq!(j["value"].as_f64(), Some(x)),
                Value::Integer(i) => assert_eq!(j["value"].as_i64(), Some(i64::from(i))),
                Value::Boolean(b) => assert_eq!(j["value"].as_bool(), Some(b)),
            }
        }
    }
}

/// `cosim list --fmus` is the registry, test-only FMUs (the fault FMU) included: a
/// registry entry is all it takes to be listed.
#[test]
fn list_fmus_gives_the_registry() {
    let out = cosim(&["list", "--fmus", "--json"]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let listed: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let listed = listed.as_array().unwrap();
    assert_eq!(listed.len(), contact_system::FMUS.len());
    for (json, f) in listed.iter().zip(contact_system::FMUS) {
        assert_eq!(json["model_identifier"], f.model_identifier());
        assert_eq!(json["package"], f.package);
        assert_eq!(json["name"], f.name());
        assert_eq!(json["role"], f.role.as_str());
    }
    let fault = listed
        .iter()
        .find(|j| j["model_identifier"] == "fault")
        .expect("the test-only fault FMU is registered");
    assert_eq!(fault["role"], "test-only");
    let out = cosim(&["list", "--fmus"]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let lines: Vec<String> = text(&out.stdout).lines().map(str::to_owned).collect();
    assert_eq!(lines.len(), contact_system::FMUS.len());
    for (line, f) in lines.iter().zip(contact_system::FMUS) {
        assert!(
            line.starts_with(f.model_identifier()) && line.contains(f.role.as_str()),
            "{line}"
        );
    }
}

/// A directory given with `--fmu-dir` is the user's: used as it is, never packaged into,
/// however old its FMUs; a missing one is named.
#[test]
fn a_given_fmu_dir_is_never_rebuilt_into() {
    let dir = tempfile::tempdir().unwrap();
    let dist = fmu_packer::workspace_root().join("dist");
    let old = std::time::SystemTime::UNIX_EPOCH + std::time::Duration::from_secs(1_600_000_000);
    for id in ["robot", "controller"] {
        let file = dir.path().join(format!("{id}.fmu"));
        std::fs::copy(dist.join(format!("{id}.fmu")), &file).unwrap();
        std::fs::File::options()
            .write(true)
            .open(&file)
            .unwrap()
            .set_modified(old)
            .unwrap();
    }
    let listing = || {
        let mut entries: Vec<(String, std::time::SystemTime)> = std::fs::read_dir(dir.path())
            .unwrap()
            .map(|e| {
                let e = e.unwrap();
                (
                    e.file_name().to_string_lossy().into_owned(),
                    e.metadata().unwrap().modified().unwrap(),
                )
            })
            .collect();
        entries.sort();
        entries
    };
    let before = listing();
    let out = cosim(&[
        "run",
        "--scenario",
        "fixed-rigid",
        "--stop",
        "0.01",
        "--quiet",
        "--fmu-dir",
        dir.path().to_str().unwrap(),
        "--out",
        dir.path().join("run.csv").to_str().unwrap(),
    ]);
    let stderr = text(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(
        stderr.contains("robot-contact.ssp") && stderr.contains("cannot be opened"),
        "{stderr}"
    );
    assert!(!stderr.contains("packaging"), "{stderr}");
    assert_eq!(
        listing(),
        before,
        "nothing written into the user's directory"
    );
}

#[test]
fn run_under_step_control_reports_its_steps_rejections_and_events() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("run.csv");
    let out = cosim(&[
        "run",
        "--scenario",
        "fixed-spring-damper",
        "--held-inputs",
        "--stop",
        "1.36",
        "--quiet",
        "--fmu-dir",
        fmu_packer::workspace_root().join("dist").to_str().unwrap(),
        "--step-control",
        "1e-4",
        "--event",
        "environment.penetration",
        "--out",
        csv.to_str().unwrap(),
    ]);
    let stderr = text(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    for needle in [
        " steps (",
        " rejected, 0 discarded; ",
        " rollbacks, ",
        " fmi2DoStep calls; ",
        " zero crossings of environment.penetration, the first at t = 1.3519",
        ", 1361 rows in ",
    ] {
        assert!(stderr.contains(needle), "missing {needle:?} in {stderr}");
    }
}

/// `run` of a given system takes its step and stop from the file (the SSD's fixed-step
/// annotation, the FMU's DefaultExperiment) and writes a row every step unless told
/// otherwise; a stale workspace `dist/` is not packaged for it.
#[test]
fn run_of_a_given_system_takes_its_defaults_from_the_file() {
    let dir = tempfile::tempdir().unwrap();
    let dist = fmu_packer::workspace_root().join("dist");
    let rows = |csv: &std::path::Path| std::fs::read_to_string(csv).unwrap().lines().count() - 1;
    // The SSP's step (1 ms), a row at every step of 0.5 ms when the step is given.
    let csv = dir.path().join("half.csv");
    let ssp = dist.join("robot-contact.ssp");
    let out = cosim(&[
        "run",
        ssp.to_str().unwrap(),
        "--parameter-set",
        "fixed-rigid",
        "--step",
        "5e-4",
        "--stop",
        "0.01",
        "--quiet",
        "--out",
        csv.to_str().unwrap(),
    ]);
    let stderr = text(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    assert!(stderr.starts_with("20 steps, 21 rows"), "{stderr}");
    assert!(!stderr.contains("packaging"), "{stderr}");
    assert_eq!(rows(&csv), 21);
    // One FMU: its DefaultExperiment's step (1 ms); the stop given.
    let csv = dir.path().join("environment.csv");
    let fmu = dist.join("environment.fmu");
    let out = cosim(&[
        "run",
        fmu.to_str().unwrap(),
        "--stop",
        "0.01",
        "--quiet",
        "--out",
        csv.to_str().unwrap(),
    ]);
    let stderr = text(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    assert!(stderr.starts_with("10 steps, 11 rows"), "{stderr}");
    // The paper's own system keeps the paper's 1 ms rows at a smaller step.
    let csv = dir.path().join("paper.csv");
    let out = cosim(&[
        "run",
        "--scenario",
        "fixed-rigid",
        "--step",
        "5e-4",
        "--stop",
        "0.01",
        "--quiet",
        "--out",
        csv.to_str().unwrap(),
    ]);
    let stderr = text(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    assert_eq!(rows(&csv), 11);
}

#[test]
fn a_reader_that_has_gone_ends_the_answer_quietly() {
    // A pipe whose reading end is already closed: every write to it fails with EPIPE,
    // which `println!` turns into a panic.
    for args in [
        &["list", "--json"][..],
        &["list", "--fmus"][..],
        &["list"][..],
    ] {
        let (reader, writer) = std::io::pipe().unwrap();
        drop(reader);
        let out = Command::new(env!("CARGO_BIN_EXE_cosim"))
            .args(args)
            .stdout(writer)
            .output()
            .unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(
            out.status.success() && stderr.is_empty(),
            "cosim {args:?} into a closed pipe: {:?}, stderr {stderr}",
            out.status
        );
    }
}

#[test]
fn the_robustness_help_names_every_factor_of_the_study() {
    let out = cosim(&["robustness", "--help"]);
    assert!(out.status.success());
    let help = String::from_utf8_lossy(&out.stdout);
    // The words of the --factors option's help, up to the next option.
    let option = help
        .split("--factors")
        .nth(1)
        .and_then(|rest| rest.split("--").next())
        .unwrap_or_else(|| panic!("no --factors in `cosim robustness --help`:\n{help}"));
    let listed: Vec<&str> = option
        .split(|c: char| c == ',' || c == ':' || c.is_whitespace())
        .collect();
    for f in cosim::robustness::factors::FACTORS {
        assert!(
            listed.contains(&f.key),
            "`cosim robustness --help` does not list the factor {} under --factors:{option}",
            f.key
        );
    }
}
