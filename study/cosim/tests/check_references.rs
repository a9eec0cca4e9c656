//! `cosim check` guards the fixed scenarios against the committed references, and reports
//! a drift with the signal and time.

mod common;

use std::process::Command;

fn reference(name: &str) -> std::path::PathBuf {
    fmu_packer::workspace_root()
        .join("tests/reference")
        .join(format!("{name}.csv"))
}

fn check(name: &str, reference: &std::path::Path, out: &std::path::Path) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_cosim"))
        .args(["check", "--quiet", "--scenario", name, "--reference"])
        .arg(reference)
        .arg("--fmu-dir")
        .arg(common::fmu_dir())
        .arg("--out")
        .arg(out)
        .output()
        .unwrap()
}

#[test]
fn the_fixed_scenarios_match_their_references() {
    let dir = tempfile::tempdir().unwrap();
    for name in ["fixed-rigid", "fixed-spring", "fixed-spring-damper"] {
        let output = check(
            name,
            &reference(name),
            &dir.path().join(format!("{name}.csv")),
        );
        let stdout = String::from_utf8_lossy(&output.stdout);
        assert!(
            output.status.success(),
            "{name} drifts from its reference:\n{stdout}\n{}",
            String::from_utf8_lossy(&output.stderr)
        );
        assert!(stdout.contains("within tolerance"), "{stdout}");
    }
}

#[test]
fn a_drift_is_reported_with_signal_and_time_and_fails() {
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(reference("fixed-rigid")).unwrap();
    // Change one value of robot.sensor.fx at t = 1.5 s.
    let header: Vec<&str> = text.lines().next().unwrap().split(',').collect();
    let column = header
        .iter()
        .position(|h| *h == "\"robot.sensor.fx\"")
        .unwrap();
    let changed: Vec<String> = text
        .lines()
        .map(|line| {
            let mut fields: Vec<String> = line.split(',').map(|s| s.to_owned()).collect();
            if fields[0]
                .parse::<f64>()
                .is_ok_and(|t| (t - 1.5).abs() < 1e-9)
            {
                let v: f64 = fields[column].parse().unwrap();
                fields[column] = (v + 1.0).to_string();
            }
            fields.join(",")
        })
        .collect();
    let perturbed = dir.path().join("perturbed.csv");
    std::fs::write(&perturbed, changed.join("\n") + "\n").unwrap();
    let output = check("fixed-rigid", &perturbed, &dir.path().join("run.csv"));
    let stdout = String::from_utf8_lossy(&output.stdout);
    assert_eq!(output.status.code(), Some(1), "{stdout}");
    assert!(stdout.contains("robot.sensor.fx"), "{stdout}");
    assert!(stdout.contains("from t = 1.5"), "{stdout}");
    assert!(stdout.contains("1 signals drift"), "{stdout}");
}
