//! Runs that get killed and outputs that others touch, through the `cosim` binary: SIGINT
//! or SIGTERM stops a run at the end of a step with whole rows written and no extracted
//! file left; two runs on one output leave one of them whole; an output that is an input
//! is refused; `-` is standard output and the default folder is results/ under the
//! current folder; a write error names the file; a sweep interrupted resumes; a run of
//! more than a billion steps is refused.

mod common;

use common::fmu_dir;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Output, Stdio};
use std::time::{Duration, Instant};

fn ssp() -> PathBuf {
    fmu_dir().join(fmu_packer::ssp::SSP_FILE)
}

/// `cosim run` of the paper's SSP with a scenario's set, `extra` after it, extracting into
/// `tmp` (its own temporary folder, so that what a run leaves there is seen).
fn run_command(tmp: &Path, set: &str, extra: &[&str]) -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_cosim"));
    c.arg("run")
        .arg(ssp())
        .args(["--parameter-set", set, "--quiet"])
        .args(extra)
        .env("TMPDIR", tmp)
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped());
    c
}

fn entries(dir: &Path) -> Vec<PathBuf> {
    let mut found: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    found.sort();
    found
}

/// Waits until `ready` holds (the child still running), at most a minute.
fn wait_for(child: &mut Child, ready: impl Fn() -> bool) {
    let started = Instant::now();
    while !ready() {
        assert!(
            child.try_wait().unwrap().is_none(),
            "the child ended before it was ready"
        );
        assert!(started.elapsed() < Duration::from_secs(60), "never ready");
        std::thread::sleep(Duration::from_millis(20));
    }
}

fn send(child: &Child, signal: &str) {
    let sent = Command::new("kill")
        .args([&format!("-{signal}"), &child.id().to_string()])
        .status()
        .unwrap();
    assert!(sent.success());
}

/// Every line of a CSV has the header's number of fields; the times.
fn whole_rows(csv: &Path) -> Vec<f64> {
    let text = std::fs::read_to_string(csv).unwrap();
    assert!(text.ends_with('\n'), "the last row is cut");
    let mut lines = text.lines();
    let width = lines.next().unwrap().split(',').count();
    lines
        .map(|l| {
            let fields: Vec<&str> = l.split(',').collect();
            assert_eq!(fields.len(), width, "a row that is not whole: {l}");
            fields[0].parse::<f64>().unwrap()
        })
        .collect()
}

#[cfg(unix)]
#[test]
fn a_signal_stops_a_run_at_a_step_with_whole_rows_and_nothing_left_behind() {
    for (signal, status) in [("INT", 130), ("TERM", 143)] {
        let dir = tempfile::tempdir().unwrap();
        let tmp = dir.path().join("tmp");
        std::fs::create_dir(&tmp).unwrap();
        let out = dir.path().join("out.csv");
        let mut child = run_command(&tmp, "fixed-rigid", &["--stop", "100", "--output"])
            .arg(&out)
            .spawn()
            .unwrap();
        // Running: the rows are being written beside the output.
        let partial_has_rows = || {
            entries(dir.path()).iter().any(|p| {
                p.to_string_lossy().ends_with(".partial")
                    && std::fs::metadata(p).is_ok_and(|m| m.len() > 200_000)
            })
        };
        wait_for(&mut child, partial_has_rows);
        send(&child, signal);
        let output = child.wait_with_output().unwrap();
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert_eq!(output.status.code(), Some(status), "SIG{signal}: {stderr}");
        assert!(
            stderr.contains(&format!("interrupted by SIG{signal} at t = ")),
            "{stderr}"
        );
        assert!(
            stderr.contains("rows computed before the failure are in"),
            "{stderr}"
        );
        let times = whole_rows(&out);
        assert!(times.len() > 10 && *times.last().unwrap() < 100.0);
        assert_eq!(entries(&tmp), Vec::<PathBuf>::new(), "extracted files left");
        assert_eq!(entries(dir.path()), vec![out.clone(), tmp.clone()]);
    }
}

#[test]
fn two_runs_on_one_output_leave_one_of_them_whole() {
    let dir = tempfile::tempdir().unwrap();
    let tmp = dir.path().join("tmp");
    std::fs::create_dir(&tmp).unwrap();
    let alone = |set: &str| {
        let out = dir.path().join(format!("{set}.csv"));
        let o = run_command(&tmp, set, &["--stop", "0.3", "--output"])
            .arg(&out)
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        std::fs::read(out).unwrap()
    };
    let (rigid, spring) = (alone("fixed-rigid"), alone("fixed-spring"));
    assert_ne!(rigid, spring);
    let shared = dir.path().join("shared.csv");
    for _ in 0..3 {
        let start = |set: &str| {
            run_command(&tmp, set, &["--stop", "0.3", "--output"])
                .arg(&shared)
                .spawn()
                .unwrap()
        };
        let (a, b) = (start("fixed-rigid"), start("fixed-spring"));
        for o in [a.wait_with_output().unwrap(), b.wait_with_output().unwrap()] {
            assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        }
        let got = std::fs::read(&shared).unwrap();
        assert!(got == rigid || got == spring, "a mix of the two runs");
    }
    assert_eq!(entries(&tmp), Vec::<PathBuf>::new());
}

#[test]
fn an_output_that_is_an_input_is_refused_and_the_input_kept() {
    let dir = tempfile::tempdir().unwrap();
    let copy = dir.path().join("system.ssp");
    std::fs::copy(ssp(), &copy).unwrap();
    let before = std::fs::read(&copy).unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_cosim"))
        .arg("run")
        .arg(&copy)
        .args(["--stop", "0.01", "--quiet", "--output"])
        .arg(&copy)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains("an input of the run"), "{stderr}");
    assert_eq!(std::fs::read(&copy).unwrap(), before);
    // The same for an --fmu file, through another name of the same file.
    let fmu = dir.path().join("environment.fmu");
    std::fs::copy(fmu_dir().join("environment.fmu"), &fmu).unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_cosim"))
        .arg("run")
        .arg(&copy)
        .arg("--fmu")
        .arg(format!("environment={}", fmu.display()))
        .args(["--stop", "0.01", "--quiet", "--output"])
        .arg(dir.path().join(".").join("environment.fmu"))
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("an input of the run"));
}

#[test]
fn dash_is_standard_output_and_the_default_folder_is_results_under_the_current_one() {
    let dir = tempfile::tempdir().unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_cosim"))
        .current_dir(dir.path())
        .arg("run")
        .arg(ssp())
        .args([
            "--parameter-set",
            "fixed-rigid",
            "--stop",
            "0.01",
            "--quiet",
        ])
        .args(["--output", "-"])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = String::from_utf8(o.stdout).unwrap();
    assert!(text.starts_with("\"time\","), "{text}");
    assert_eq!(text.lines().count(), 12);
    assert_eq!(
        entries(dir.path()),
        Vec::<PathBuf>::new(),
        "nothing written for -"
    );
    let o = Command::new(env!("CARGO_BIN_EXE_cosim"))
        .current_dir(dir.path())
        .arg("run")
        .arg(ssp())
        .args([
            "--parameter-set",
            "fixed-rigid",
            "--stop",
            "0.01",
            "--quiet",
        ])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(dir.path().join("results/fixed-rigid.csv").is_file());
}

/// The file-size limit of the process (`ulimit -f`, SIGXFSZ ignored) stands for a full
/// disk: the write fails with EFBIG as it would with ENOSPC.
#[cfg(unix)]
#[test]
fn a_write_error_names_the_file_and_leaves_nothing_half_written() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out.csv");
    let o = Command::new("sh")
        .arg("-c")
        .arg(
            "trap '' XFSZ; ulimit -f 4096; exec \"$0\" run \"$1\" --parameter-set fixed-rigid \
             --stop 100 --quiet --output \"$2\"",
        )
        .arg(env!("CARGO_BIN_EXE_cosim"))
        .arg(ssp())
        .arg(&out)
        .env("TMPDIR", dir.path())
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains(&format!("{}: ", out.display())), "{stderr}");
    assert!(
        stderr.contains("too large") || stderr.contains("space"),
        "{stderr}"
    );
    assert_eq!(entries(dir.path()), Vec::<PathBuf>::new(), "left: {stderr}");
    // Standard output on a full device.
    let full = std::fs::OpenOptions::new()
        .write(true)
        .open("/dev/full")
        .unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_cosim"))
        .arg("run")
        .arg(ssp())
        .args(["--parameter-set", "fixed-rigid", "--stop", "0.5", "--quiet"])
        .args(["--output", "-"])
        .stdout(full)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{stderr}");
    assert!(
        stderr.contains("standard output: No space left on device"),
        "{stderr}"
    );
    // A device is never replaced by an output.
    let o = Command::new(env!("CARGO_BIN_EXE_cosim"))
        .arg("run")
        .arg(ssp())
        .args([
            "--parameter-set",
            "fixed-rigid",
            "--stop",
            "0.01",
            "--quiet",
        ])
        .args(["--output", "/dev/full"])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("is not a regular file"));
}

#[test]
fn a_run_of_more_than_a_billion_steps_is_refused_before_it_starts() {
    let dir = tempfile::tempdir().unwrap();
    let started = Instant::now();
    let o: Output = run_command(
        dir.path(),
        "fixed-rigid",
        &["--step", "1e-300", "--stop", "1"],
    )
    .output()
    .unwrap();
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{stderr}");
    assert!(
        stderr.contains("more than the 1e9 a run may take"),
        "{stderr}"
    );
    assert!(started.elapsed() < Duration::from_secs(30));
    assert_eq!(entries(dir.path()), Vec::<PathBuf>::new());
}

const SWEEP: &str = r#"
scenario = "fixed-rigid"
stop = 0.4
[[factor]]
name = "controller.kEnv"
range = [3e5, 1e6]
count = 8
"#;

/// A sweep that lasts seconds (100 runs of 2 s at 1 ms, some 20-40 ms each),
/// so that a signal or a second sweep comes while it runs, however fast the machine.
const LONG_SWEEP: &str = r#"
scenario = "fixed-rigid"
stop = 2.0
[[factor]]
name = "controller.kEnv"
range = [3e5, 1e6]
count = 100
"#;

/// The table's rows without the wall time (the last column).
fn rows(path: &Path) -> Vec<String> {
    std::fs::read_to_string(path)
        .unwrap()
        .lines()
        .map(|l| l.rsplit_once(',').unwrap().0.to_owned())
        .collect()
}

fn sweep_command(dir: &Path, out: &Path, extra: &[&str]) -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_cosim"));
    c.arg("sweep")
        .arg(dir.join("sweep.toml"))
        .arg("--out")
        .arg(out)
        .arg("--fmu-dir")
        .arg(fmu_dir())
        .arg("--quiet")
        .args(extra)
        .env("TMPDIR", dir.join("tmp"))
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped());
    // Two jobs unless the caller says (clap refuses the option twice).
    if !extra.contains(&"--jobs") {
        c.args(["--jobs", "2"]);
    }
    c
}

#[cfg(unix)]
#[test]
fn a_sweep_interrupted_by_a_signal_keeps_whole_rows_and_resumes() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::create_dir(dir.path().join("tmp")).unwrap();
    std::fs::write(dir.path().join("sweep.toml"), LONG_SWEEP).unwrap();
    let whole = dir.path().join("whole.csv");
    let o = sweep_command(dir.path(), &whole, &["--in-process"])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let table = dir.path().join("table.csv");
    let mut child = sweep_command(dir.path(), &table, &[]).spawn().unwrap();
    wait_for(&mut child, || {
        std::fs::read_to_string(&table).is_ok_and(|t| t.lines().count() >= 3)
    });
    send(&child, "INT");
    let output = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(130), "{stderr}");
    assert!(stderr.contains("interrupted by SIGINT"), "{stderr}");
    let kept = rows(&table);
    assert!(kept.len() < 101, "the sweep ran to its end: {stderr}");
    assert!(rows(&whole).starts_with(&kept[..1]));
    for row in &kept[1..] {
        assert!(rows(&whole).contains(row), "{row}");
    }
    assert_eq!(entries(&dir.path().join("tmp")), Vec::<PathBuf>::new());
    // Started again, it runs what is missing: the table of the whole sweep.
    let o = sweep_command(dir.path(), &table, &[]).output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(rows(&table), rows(&whole));
    assert_eq!(entries(&dir.path().join("tmp")), Vec::<PathBuf>::new());
}

#[test]
fn a_second_sweep_on_a_table_being_written_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::create_dir(dir.path().join("tmp")).unwrap();
    std::fs::write(dir.path().join("sweep.toml"), LONG_SWEEP).unwrap();
    let table = dir.path().join("table.csv");
    let mut first = sweep_command(dir.path(), &table, &["--jobs", "1"])
        .spawn()
        .unwrap();
    wait_for(&mut first, || table.exists());
    let second = sweep_command(dir.path(), &table, &[]).output().unwrap();
    let stderr = String::from_utf8_lossy(&second.stderr);
    assert_eq!(second.status.code(), Some(2), "{stderr}");
    assert!(
        stderr.contains("another sweep is writing this table"),
        "{stderr}"
    );
    let first = first.wait_with_output().unwrap();
    assert!(
        first.status.success(),
        "{}",
        String::from_utf8_lossy(&first.stderr)
    );
    assert_eq!(rows(&table).len(), 101);
}

#[test]
fn a_sweep_of_more_than_1e9_steps_a_run_is_refused_before_any_run() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::create_dir(dir.path().join("tmp")).unwrap();
    std::fs::write(
        dir.path().join("sweep.toml"),
        SWEEP.replace("stop = 0.4", "stop = 0.4\nstep = 1e-10"),
    )
    .unwrap();
    let table = dir.path().join("table.csv");
    let o = sweep_command(dir.path(), &table, &[]).output().unwrap();
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{stderr}");
    assert!(
        stderr.contains("communication steps of 1e-10 s") && stderr.contains("more than the 1e9"),
        "{stderr}"
    );
    assert!(!table.exists());
}

#[test]
fn a_sweep_whose_stop_is_off_the_step_grid_ends_each_run_with_one_shorter_step() {
    // The grid check before the first run is the fixed-step algorithm's own: the paper's
    // FMUs declare canHandleVariableCommunicationStepSize, so 0.4 s at 0.3 ms runs.
    let dir = tempfile::tempdir().unwrap();
    std::fs::create_dir(dir.path().join("tmp")).unwrap();
    std::fs::write(
        dir.path().join("sweep.toml"),
        SWEEP.replace("stop = 0.4", "stop = 0.4\nstep = 0.0003"),
    )
    .unwrap();
    let table = dir.path().join("table.csv");
    let o = sweep_command(dir.path(), &table, &[]).output().unwrap();
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{stderr}");
    let rows = rows(&table);
    assert_eq!(rows.len(), 9, "{rows:?}");
    assert!(
        rows[1..].iter().all(|r| r.contains(",completed,")),
        "{rows:?}"
    );
}

#[test]
fn a_huge_design_is_counted_at_once() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("huge.toml");
    std::fs::write(
        &file,
        "scenario = \"fixed-rigid\"\n[[factor]]\nname = \"controller.kEnv\"\n\
         range = [3e5, 1e6]\ncount = 100000000\n[[factor]]\nname = \"controller.model.m2\"\n\
         range = [0.1, 1]\ncount = 100000000\n",
    )
    .unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_cosim"))
        .arg("sweep")
        .arg(&file)
        .arg("--count")
        .arg("--fmu-dir")
        .arg(fmu_dir())
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(
        String::from_utf8_lossy(&o.stdout).trim(),
        "10000000000000000"
    );
}
