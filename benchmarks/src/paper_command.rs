//! The `paper-command` section: the README's main command as a user runs it, build excluded.

use crate::harness::{Budget, Row, Stats, row, timed};
use crate::machine::{children_cpu_seconds, load_average};
use crate::setup::target_dir;
use crate::{Config, Res};
use std::process::Command;

pub(crate) fn paper_command(cfg: &Config, rows: &mut Vec<Row>) -> Res<()> {
    const S: &str = "paper-command";
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".to_owned());
    eprintln!("  building target/release/cosim (not timed)");
    let status = Command::new(cargo)
        .args(["build", "--release", "-q", "-p", "cosim"])
        .current_dir(&cfg.root)
        .status()
        .map_err(|e| e.to_string())?;
    if !status.success() {
        return Err(format!("cargo build -p cosim failed ({status})"));
    }
    let cosim = target_dir(&cfg.root).join("release/cosim");
    for halving in [true, false] {
        let results = tempfile::tempdir().map_err(|e| e.to_string())?;
        let mut command = Command::new(&cosim);
        command
            .args(["paper", "--quiet", "--results"])
            .arg(results.path())
            .arg("--fmu-dir")
            .arg(&cfg.dist);
        if !halving {
            command.arg("--no-halving");
        }
        let cpu_before = children_cpu_seconds();
        let (wall, output) = timed(|| command.output());
        let cpu = children_cpu_seconds() - cpu_before;
        let output = output.map_err(|e| format!("{}: {e}", cosim.display()))?;
        if !output.status.success() {
            return Err(format!(
                "cosim paper failed ({}): {}",
                output.status,
                String::from_utf8_lossy(&output.stderr)
            ));
        }
        let stderr = String::from_utf8_lossy(&output.stderr);
        let runs = stderr
            .lines()
            .find(|l| l.starts_with("all runs:"))
            .unwrap_or("")
            .to_owned();
        // "all runs: 1.85 s wall": the runs alone, without the report.
        let runs_wall: f64 = runs
            .trim_start_matches("all runs:")
            .split_whitespace()
            .next()
            .and_then(|x| x.parse().ok())
            .ok_or_else(|| format!("cosim paper printed no 'all runs: X s wall': {stderr}"))?;
        let flag = if halving { "" } else { " --no-halving" };
        rows.push(row(
            S,
            format!("cosim paper --quiet{flag}: the runs (report excluded)"),
            "s",
            Stats::of(vec![runs_wall], 1),
            if halving { Budget::at_most(3.0) } else { None },
            format!(
                "{} runs at 1 ms on {} threads, as cosim reports them",
                if halving { 17 } else { 11 },
                cosim::paper::default_threads()
            ),
        ));
        rows.push(row(
            S,
            format!(
                "cosim paper --quiet{} (README main command, build excluded)",
                if halving { "" } else { " --no-halving" }
            ),
            "s",
            Stats::of(vec![wall], 1),
            None,
            format!(
                "{} runs on {} threads, CSVs + report (the references included) + figures to a temp dir; load average {} after",
                if halving { 17 } else { 11 },
                cosim::paper::default_threads(),
                load_average()
            ),
        ));
        let threads = cosim::paper::default_threads() as f64;
        rows.push(row(
            S,
            format!(
                "cosim paper --quiet{}: CPU time (user + sys)",
                if halving { "" } else { " --no-halving" }
            ),
            "s",
            Stats::of(vec![cpu], 1),
            None,
            format!(
                "getrusage(RUSAGE_CHILDREN); CPU / {threads} threads = {:.1} s is the wall time on otherwise idle cores (the neighbours' load does not inflate CPU time)",
                cpu / threads
            ),
        ));
    }
    Ok(())
}
