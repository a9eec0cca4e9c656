//! The benchmarks of the robot-contact co-simulation (BENCHMARKS.md):
//!
//! ```text
//! cargo run --release -p benchmarks -- [--quick] [--only SECTION]... [--json FILE] [--list]
//! cargo run --release -p benchmarks -- --probe cosim|monolithic STEPS [--scenario NAME] [--csv]
//! ```
//!
//! Sections: `fmi-calls` (one FMI call through the C ABI on a loaded FMU), `robot-step`,
//! `controller`, `master-step` (a whole three-FMU master step against the same loop
//! in-process), `scenarios` (the nine paper scenarios end to end, and co-simulation /
//! monolithic per scenario), `fmpy` (FMPy's simulate_ssp against our master), `libcosim`
//! (libcosim's master on the same system), `interface-models` (each master's accuracy at
//! 1 ms against the converged answer) and `paper-command` (the README's main command; not
//! with --quick). BENCHMARKS.md says what each measures.
//!
//! Every FMU is the packaged one in dist/, loaded through fmi-rs (so every call crosses
//! the real C boundary of the shared library). The table is printed and written as JSON
//! to target/benchmarks.json.

mod harness;
mod interface_models;
mod machine;
mod master;
mod micro;
mod paper_command;
mod peers;
mod probe;
mod runs;
mod setup;

use harness::Row;
use machine::{command_line, load_average, read_first};
use probe::Probe;
use setup::target_dir;
use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Duration;

pub(crate) type Res<T> = Result<T, String>;

/// The sections, in the order they run.
const SECTIONS: &[(&str, &str)] = &[
    (
        "fmi-calls",
        "fmi2GetReal/fmi2SetReal of 1 and 8 values and the environment's fmi2DoStep through fmi-rs",
    ),
    (
        "robot-step",
        "one robot fmi2DoStep at h = 1e-5 s and 1e-4 s for each tool kind",
    ),
    (
        "controller",
        "one controller evaluation: set its 6 inputs, get tau1 and tau2",
    ),
    (
        "master-step",
        "a whole three-FMU master step (System::run, no CSV) and the monolithic loop at the same step",
    ),
    (
        "scenarios",
        "the paper scenarios end to end (CSV), and co-simulation / monolithic per scenario (no CSV)",
    ),
    (
        "fmpy",
        "FMPy's simulate_ssp on dist/robot-contact.ssp against our master, fixed-rigid at its communication step",
    ),
    (
        "libcosim",
        "libcosim (the Open Simulation Platform's master, libcosimpy) on dist/robot-contact.ssp against our master, fixed-rigid at its communication step, as installed and on one core (taskset -c 0)",
    ),
    (
        "interface-models",
        "fixed-spring-damper against the converged answer: inputs held at 1e-6 s and 1e-3 s, the interface models at 1e-3 s in cosim, FMPy and libcosim, held inputs under libcosim's ECCO and under cosim --step-control",
    ),
    (
        "paper-command",
        "the README's main command `cosim paper` (full and --no-halving), build excluded; not with --quick",
    ),
];

pub(crate) struct Config {
    quick: bool,
    /// Repetitions of the micro benchmarks.
    reps: usize,
    /// Target duration of one repetition of a micro benchmark.
    target: Duration,
    dist: PathBuf,
    root: PathBuf,
}

const USAGE: &str = "usage: benchmarks [--quick] [--only SECTION]... [--json FILE] [--list]
       benchmarks --probe cosim|monolithic STEPS [--scenario NAME] [--csv]";

fn main() -> ExitCode {
    let mut quick = false;
    let mut only: Vec<String> = Vec::new();
    let mut json: Option<PathBuf> = None;
    let mut probe_run: Option<(Probe, u64)> = None;
    let mut probe_scenario = "fixed-rigid".to_owned();
    let mut probe_csv = false;
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        match a.as_str() {
            "--quick" => quick = true,
            "--only" => match args.next() {
                Some(s) => only.push(s),
                None => {
                    eprintln!("--only needs a section name\n{USAGE}");
                    return ExitCode::from(2);
                }
            },
            "--json" => json = args.next().map(PathBuf::from),
            "--probe" => {
                let what = match args.next().as_deref() {
                    Some("cosim") => Probe::Cosim,
                    Some("monolithic") => Probe::Monolithic,
                    _ => {
                        eprintln!("--probe needs cosim or monolithic\n{USAGE}");
                        return ExitCode::from(2);
                    }
                };
                match args.next().and_then(|s| s.parse().ok()) {
                    Some(steps) => probe_run = Some((what, steps)),
                    None => {
                        eprintln!(
                            "--probe {}: needs a number of steps\n{USAGE}",
                            if what == Probe::Cosim {
                                "cosim"
                            } else {
                                "monolithic"
                            }
                        );
                        return ExitCode::from(2);
                    }
                }
            }
            "--scenario" => match args.next() {
                Some(s) => probe_scenario = s,
                None => {
                    eprintln!("--scenario needs a name\n{USAGE}");
                    return ExitCode::from(2);
                }
            },
            "--csv" => probe_csv = true,
            "--list" => {
                for (name, what) in SECTIONS {
                    println!("{name:<14} {what}");
                }
                return ExitCode::SUCCESS;
            }
            "-h" | "--help" => {
                println!("{USAGE}");
                return ExitCode::SUCCESS;
            }
            other => {
                eprintln!("unknown option '{other}'\n{USAGE}");
                return ExitCode::from(2);
            }
        }
    }
    for o in &only {
        if !SECTIONS.iter().any(|(name, _)| name.contains(o.as_str())) {
            eprintln!("--only {o}: no such section (see --list)");
            return ExitCode::from(2);
        }
    }
    let root = fmu_packer::workspace_root();
    let cfg = Config {
        quick,
        reps: 7,
        target: Duration::from_millis(if quick { 10 } else { 40 }),
        dist: root.join("dist"),
        root: root.clone(),
    };
    if let Err(e) = cosim::paper::ensure_fmus(&cfg.dist, env!("CARGO_PKG_NAME")) {
        eprintln!("benchmarks: {e}");
        return ExitCode::FAILURE;
    }
    if let Some((what, steps)) = probe_run {
        return match probe::probe(&cfg, what, steps, &probe_scenario, probe_csv) {
            Ok(()) => ExitCode::SUCCESS,
            Err(e) => {
                eprintln!("benchmarks: {e}");
                ExitCode::FAILURE
            }
        };
    }
    let cpu = read_first("/proc/cpuinfo", "model name");
    let cores = std::thread::available_parallelism()
        .map(|n| n.get())
        .unwrap_or(1);
    let load_before = load_average();
    let rustc = command_line("rustc", &["--version"], &root);
    let commit = command_line("git", &["describe", "--always", "--dirty"], &root);
    eprintln!(
        "benchmarks{}: {cpu}, {cores} cores, load average {load_before}; {rustc}; commit {commit}",
        if quick { " --quick" } else { "" }
    );
    type Section = fn(&Config, &mut Vec<Row>) -> Res<()>;
    let sections: [(&str, Section); 9] = [
        ("fmi-calls", micro::fmi_calls),
        ("robot-step", micro::robot_step),
        ("controller", micro::controller),
        ("master-step", master::master_step),
        ("scenarios", master::scenarios),
        ("fmpy", peers::fmpy),
        ("libcosim", peers::libcosim),
        ("interface-models", interface_models::section),
        ("paper-command", paper_command::paper_command),
    ];
    let started = std::time::Instant::now();
    let mut rows = Vec::new();
    let mut failed = Vec::new();
    for (name, section) in sections {
        let selected = if only.is_empty() {
            !(quick && name == "paper-command")
        } else {
            only.iter().any(|o| name.contains(o.as_str()))
        };
        if !selected {
            continue;
        }
        eprintln!("[{name}]");
        if let Err(e) = section(&cfg, &mut rows) {
            eprintln!("  {name} failed: {e}");
            failed.push(format!("{name}: {e}"));
        }
    }
    let total = started.elapsed().as_secs_f64();
    let load_after = load_average();
    println!();
    println!(
        "Machine: {cpu}, {cores} cores (shared); load average {load_before} before, {load_after} after; {rustc}; commit {commit}; {:.0} s total{}",
        total,
        if quick { " (--quick)" } else { "" }
    );
    println!();
    print!("{}", harness::table(&rows));
    println!();
    print!("{}", harness::notes(&rows));
    let missed: Vec<&Row> = rows.iter().filter(|r| r.met() == Some(false)).collect();
    let met = rows.iter().filter(|r| r.met() == Some(true)).count();
    println!();
    println!(
        "budgets: {met} met, {} not met{}",
        missed.len(),
        if missed.is_empty() {
            String::new()
        } else {
            format!(
                ": {}",
                missed
                    .iter()
                    .map(|r| r.name.as_str())
                    .collect::<Vec<_>>()
                    .join("; ")
            )
        }
    );
    let json_path = json.unwrap_or_else(|| target_dir(&root).join("benchmarks.json"));
    let document = format!(
        "{{\n  \"machine\": {{\"cpu\": {}, \"cores\": {cores}, \"load_average_before\": {}, \"load_average_after\": {}, \"shared\": true}},\n  \"rustc\": {},\n  \"commit\": {},\n  \"quick\": {quick},\n  \"only\": [{}],\n  \"total_seconds\": {},\n  \"failed\": [{}],\n  \"rows\": {}\n}}\n",
        harness::json_str(&cpu),
        harness::json_str(&load_before),
        harness::json_str(&load_after),
        harness::json_str(&rustc),
        harness::json_str(&commit),
        only.iter()
            .map(|o| harness::json_str(o))
            .collect::<Vec<_>>()
            .join(", "),
        harness::json_num(total),
        failed
            .iter()
            .map(|f| harness::json_str(f))
            .collect::<Vec<_>>()
            .join(", "),
        harness::rows_json(&rows)
    );
    if let Some(parent) = json_path.parent() {
        let _ = std::fs::create_dir_all(parent);
    }
    match std::fs::write(&json_path, document) {
        Ok(()) => eprintln!("wrote {}", json_path.display()),
        Err(e) => eprintln!("{}: {e}", json_path.display()),
    }
    if failed.is_empty() {
        ExitCode::SUCCESS
    } else {
        for f in &failed {
            eprintln!("failed: {f}");
        }
        ExitCode::FAILURE
    }
}
