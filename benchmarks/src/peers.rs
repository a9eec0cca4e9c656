//! The other masters on the same SSP (`fmpy`, `libcosim`): FMPy's `simulate_ssp` and
//! libcosim, timed by their Python scripts, against our master in the steady state.

use crate::harness::{Budget, Row, Stats, row, timed};
use crate::runs::cosim_run;
use crate::setup::{held_step, scenario_named};
use crate::{Config, Res};
use std::process::Command;

/// Another master that runs `dist/robot-contact.ssp`, timed by a Python script printing
/// "stop steps wall" per stop time (benchmarks/fmpy_ssp.py, benchmarks/libcosim_ssp.py).
pub(crate) struct Peer {
    section: &'static str,
    /// How the rows name it, in full and in the ratios.
    label: &'static str,
    short: &'static str,
    script: &'static str,
    /// What its whole call does, for the notes ("{}" stands for the steps).
    whole_call: &'static str,
    /// The budget on "peer / our master" (FMPy's, from the benchmark issue), if any.
    budget: Option<Budget>,
    /// Run it under `taskset -c 0`: all its threads on one core.
    one_core: bool,
}

pub(crate) fn fmpy(cfg: &Config, rows: &mut Vec<Row>) -> Res<()> {
    peer(
        cfg,
        rows,
        &Peer {
            section: "fmpy",
            label: "FMPy simulate_ssp",
            short: "FMPy",
            script: "benchmarks/fmpy_ssp.py",
            whole_call: "simulate_ssp (read_ssd, unzip, instantiate, {} steps, result array)",
            budget: Budget::at_least(20.0),
            one_core: false,
        },
    )
}

pub(crate) fn libcosim(cfg: &Config, rows: &mut Vec<Row>) -> Res<()> {
    // As a user runs it, and with its worker thread on the caller's core: on this VM
    // handing each step's three FMU steps to a worker on the other core and waiting for
    // them costs more than the steps.
    for (label, short, one_core) in [
        ("libcosim", "libcosim", false),
        (
            "libcosim on one core (taskset -c 0)",
            "libcosim on one core",
            true,
        ),
    ] {
        peer(
            cfg,
            rows,
            &Peer {
                section: "libcosim",
                label,
                short,
                script: "benchmarks/libcosim_ssp.py",
                whole_call: "from_ssp_file (unzip, load), the parameter set, {} steps",
                budget: None,
                one_core,
            },
        )?;
    }
    Ok(())
}

pub(crate) fn peer(cfg: &Config, rows: &mut Vec<Row>, p: &Peer) -> Res<()> {
    let python = cfg.root.join(".venv/bin/python");
    let script = cfg.root.join(p.script);
    let ssp = cfg.dist.join("robot-contact.ssp");
    if !python.is_file() {
        eprintln!(
            "  skipped: no {} (see tests/python/requirements.txt)",
            python.display()
        );
        return Ok(());
    }
    let name = "fixed-rigid";
    let sc = scenario_named(name)?;
    let h = held_step(sc);
    let (short, long) = if cfg.quick {
        (0.002, 0.01)
    } else {
        (0.005, 0.05)
    };
    let mut command = if p.one_core {
        let mut c = Command::new("taskset");
        c.args(["-c", "0"]).arg(&python);
        c
    } else {
        Command::new(&python)
    };
    let output = command
        .arg(&script)
        .arg(&ssp)
        .arg(name)
        .arg(h.to_string())
        .arg(short.to_string())
        .arg(long.to_string())
        .output()
        .map_err(|e| format!("{}: {e}", python.display()))?;
    if !output.status.success() {
        return Err(format!(
            "{} failed ({}): {}",
            p.script,
            output.status,
            String::from_utf8_lossy(&output.stderr)
        ));
    }
    // Lines "stop steps wall".
    let text = String::from_utf8_lossy(&output.stdout);
    let runs: Vec<(f64, f64, f64)> = text
        .lines()
        .filter_map(|l| {
            let f: Vec<f64> = l
                .split_whitespace()
                .filter_map(|x| x.parse().ok())
                .collect();
            (f.len() == 3).then(|| (f[0], f[1], f[2]))
        })
        .collect();
    let find = |stop: f64| {
        runs.iter()
            .find(|r| (r.0 - stop).abs() < 1e-12)
            .copied()
            .ok_or_else(|| format!("{} printed no run for stop {stop}: {text}", p.script))
    };
    let (fs, fl) = (find(short)?, find(long)?);
    let peer_step = (fl.2 - fs.2) / (fl.1 - fs.1);

    // Our master, same scenario, step and stop times, no CSV (neither peer writes a file:
    // FMPy keeps every step's row in memory, libcosim runs without an observer). Whole
    // call = load + run.
    let ours = |stop: f64| -> Res<(f64, f64, u64)> {
        let (mut whole, mut run) = (Vec::new(), Vec::new());
        let mut steps = 0;
        for _ in 0..3 {
            let (w, r) = timed(|| cosim_run(cfg, sc, stop, h, true));
            let (run_wall, summary) = r?;
            whole.push(w);
            run.push(run_wall);
            steps = summary.steps;
        }
        // The least disturbed of 3 runs: a difference of two walls amplifies noise.
        Ok((Stats::of(whole, 1).min, Stats::of(run, 1).min, steps))
    };
    let (os, ol) = (ours(short)?, ours(long)?);
    let our_step = (ol.1 - os.1) / (ol.2 - os.2) as f64;
    let what = format!(
        "per step = (wall({long} s) - wall({short} s)) / (steps({long} s) - steps({short} s)): setup cancels"
    );
    let (label, short) = (p.label, p.short);
    rows.push(row(
        p.section,
        format!("{label}, {name}, h = {h:e} s, per step"),
        "ns/step",
        Stats::of(vec![peer_step * 1e9], (fl.1 - fs.1) as u64),
        None,
        format!(
            "{what}; {label}: {} and {} steps in {:.2} s and {:.2} s (1 run each)",
            fs.1, fl.1, fs.2, fl.2
        ),
    ));
    rows.push(row(
        p.section,
        format!("our master (System::run, no CSV), {name}, h = {h:e} s, per step"),
        "ns/step",
        Stats::of(vec![our_step * 1e9], ol.2 - os.2),
        None,
        format!("{what}; System::run walls, min of 3 runs each"),
    ));
    rows.push(row(
        p.section,
        format!("{short} / our master, per step, {name}, h = {h:e} s"),
        "ratio",
        Stats::of(vec![peer_step / our_step], 1),
        p.budget.clone(),
        "",
    ));
    rows.push(row(
        p.section,
        format!("{short} / our master, whole call, {name}, stop {long} s"),
        "ratio",
        Stats::of(vec![fl.2 / ol.0], 1),
        p.budget.clone(),
        format!(
            "{} {:.2} s vs System::load + System::run {:.3} s",
            p.whole_call.replace("{}", &fl.1.to_string()),
            fl.2,
            ol.0
        ),
    ));
    Ok(())
}
