//! Running a loaded system: initialization, settling the signals at each communication
//! point in dependency order, fixed-step `fmi2DoStep`, recording every output.

use crate::MasterError;
use crate::csv::CsvWriter;
use crate::fmu::{Fmu, Kind, ok};
use crate::order::{self, Link};
use crate::system::{Assignment, SystemSpec, apply};
use fmi_rs::fmi2::types::fmi2Status;
use fmi_rs::model_description::fmi2::Causality;
use std::path::PathBuf;
use std::time::{Duration, Instant};

/// Values read from one FMU with one call and written to each destination with one call.
struct Move {
    kind: Kind,
    from: usize,
    from_refs: Vec<u32>,
    /// (destination, its value references, the range of `reals`/`ints` they take).
    targets: Vec<(usize, Vec<u32>, std::ops::Range<usize>)>,
    reals: Vec<f64>,
    ints: Vec<i32>,
}

/// The connections of a round between one source and one destination: (from, to, type,
/// (source value reference, destination value reference) of each).
type Pair = (usize, usize, Kind, Vec<(u32, u32)>);

/// The outputs of one FMU that go into the result file.
struct Recorded {
    fmu: usize,
    real_refs: Vec<u32>,
    int_refs: Vec<u32>,
    bool_refs: Vec<u32>,
    /// Column of each value, in the order real, integer, boolean.
    columns: Vec<usize>,
}

/// A loaded, connected system ready to run.
pub struct System {
    pub fmus: Vec<Fmu>,
    /// Moves grouped in rounds (see [`order::rounds`]).
    rounds: Vec<Vec<Move>>,
    recorded: Vec<Recorded>,
    /// "<component>.<output>" for every recorded column.
    pub headers: Vec<String>,
}

/// How to run.
#[derive(Clone, Debug)]
pub struct RunOptions {
    pub start_time: f64,
    pub stop_time: f64,
    pub step: f64,
    pub output_interval: f64,
    pub csv: Option<PathBuf>,
    /// Label for progress lines; None runs silently.
    pub progress: Option<String>,
}

/// What a run did.
#[derive(Clone, Debug)]
pub struct RunSummary {
    pub steps: u64,
    pub rows: u64,
    pub wall: Duration,
    pub stop_time: f64,
}

fn call(fmu: &Fmu, function: &str, time: f64, status: fmi2Status) -> Result<(), MasterError> {
    if ok(status) {
        return Ok(());
    }
    let messages = fmu.messages();
    Err(MasterError(format!(
        "{} failed at t = {time}: {function} returned {status:?}{}\n{}",
        fmu.name,
        fmu.last_successful_time()
            .map(|t| format!(" (last successful time {t})"))
            .unwrap_or_default(),
        if messages.is_empty() {
            "  (the FMU logged nothing)".to_owned()
        } else {
            messages
                .iter()
                .rev()
                .take(10)
                .rev()
                .map(|m| format!("  {m}"))
                .collect::<Vec<_>>()
                .join("\n")
        }
    )))
}

impl System {
    /// Loads every FMU of `spec` and plans the settling order from the connections.
    pub fn load(spec: &SystemSpec) -> Result<System, MasterError> {
        let mut fmus = Vec::new();
        for (name, path) in &spec.components {
            if fmus.iter().any(|f: &Fmu| &f.name == name) {
                return Err(MasterError(format!(
                    "component name '{name}' is used twice"
                )));
            }
            fmus.push(Fmu::load(name, path)?);
        }
        let index = |name: &str| {
            fmus.iter().position(|f| f.name == name).ok_or_else(|| {
                MasterError(format!("a connection names unknown component '{name}'"))
            })
        };
        let mut links = Vec::new();
        let mut kinds = Vec::new();
        for (from, output, to, input) in &spec.connections {
            let (a, b) = (index(from)?, index(to)?);
            let out = fmus[a].variable(output).map_err(|e| {
                MasterError(format!("connection {from}.{output} -> {to}.{input}: {e}"))
            })?;
            let inp = fmus[b].variable(input).map_err(|e| {
                MasterError(format!("connection {from}.{output} -> {to}.{input}: {e}"))
            })?;
            if out.causality != Causality::Output {
                return Err(MasterError(format!(
                    "connection {from}.{output} -> {to}.{input}: `{from}.{output}` is not an output (causality {:?})",
                    out.causality
                )));
            }
            if inp.causality != Causality::Input {
                return Err(MasterError(format!(
                    "connection {from}.{output} -> {to}.{input}: `{to}.{input}` is not an input (causality {:?})",
                    inp.causality
                )));
            }
            if out.kind != inp.kind || out.kind.is_none() {
                return Err(MasterError(format!(
                    "connection {from}.{output} -> {to}.{input}: type mismatch ({} to {})",
                    out.kind.map_or("String", |k| k.name()),
                    inp.kind.map_or("String", |k| k.name())
                )));
            }
            if let Some(j) = links.iter().position(|l: &Link| l.to == (b, input.clone())) {
                let l: &Link = &links[j];
                return Err(MasterError(format!(
                    "input {to}.{input} is connected twice (from {}.{} and {from}.{output})",
                    fmus[l.from.0].name, l.from.1
                )));
            }
            links.push(Link {
                from: (a, output.clone()),
                to: (b, input.clone()),
            });
            kinds.push((
                out.kind.expect("checked"),
                out.value_reference,
                inp.value_reference,
            ));
        }
        let names: Vec<String> = fmus.iter().map(|f| f.name.clone()).collect();
        let depends = |c: usize, output: &str| fmus[c].dependencies(output);
        let plan = order::rounds(&links, &depends, &names)?;
        let rounds = plan
            .iter()
            .map(|round| {
                // One read per source and type, then one write per destination.
                let mut moves: Vec<Move> = Vec::new();
                let mut pairs: Vec<Pair> = Vec::new();
                for &i in round {
                    let (kind, from_ref, to_ref) = kinds[i];
                    let (from, to) = (links[i].from.0, links[i].to.0);
                    match pairs
                        .iter_mut()
                        .find(|p| p.0 == from && p.1 == to && p.2 == kind)
                    {
                        Some(p) => p.3.push((from_ref, to_ref)),
                        None => pairs.push((from, to, kind, vec![(from_ref, to_ref)])),
                    }
                }
                for (from, to, kind, refs) in pairs {
                    let m = match moves
                        .iter_mut()
                        .position(|m| m.from == from && m.kind == kind)
                    {
                        Some(j) => &mut moves[j],
                        None => {
                            moves.push(Move {
                                kind,
                                from,
                                from_refs: Vec::new(),
                                targets: Vec::new(),
                                reals: Vec::new(),
                                ints: Vec::new(),
                            });
                            moves.last_mut().expect("just pushed")
                        }
                    };
                    let start = m.from_refs.len();
                    m.from_refs.extend(refs.iter().map(|r| r.0));
                    m.targets.push((
                        to,
                        refs.iter().map(|r| r.1).collect(),
                        start..m.from_refs.len(),
                    ));
                }
                for m in &mut moves {
                    m.reals = vec![0.0; m.from_refs.len()];
                    m.ints = vec![0; m.from_refs.len()];
                }
                moves
            })
            .collect();
        let mut headers = Vec::new();
        let mut recorded = Vec::new();
        for (i, fmu) in fmus.iter().enumerate() {
            let outputs = fmu.outputs();
            let mut r = Recorded {
                fmu: i,
                real_refs: Vec::new(),
                int_refs: Vec::new(),
                bool_refs: Vec::new(),
                columns: Vec::new(),
            };
            let first = headers.len();
            for (j, v) in outputs.iter().enumerate() {
                headers.push(format!("{}.{}", fmu.name, v.name));
                let _ = j;
            }
            for kind in [Kind::Real, Kind::Integer, Kind::Boolean] {
                for (j, v) in outputs.iter().enumerate() {
                    if v.kind == Some(kind) {
                        match kind {
                            Kind::Real => r.real_refs.push(v.value_reference),
                            Kind::Integer => r.int_refs.push(v.value_reference),
                            Kind::Boolean => r.bool_refs.push(v.value_reference),
                        }
                        r.columns.push(first + j);
                    }
                }
            }
            recorded.push(r);
        }
        Ok(System {
            fmus,
            rounds,
            recorded,
            headers,
        })
    }

    /// Transfers every connected value, round after round.
    fn settle(&mut self, time: f64) -> Result<(), MasterError> {
        for round in &mut self.rounds {
            for m in round.iter_mut() {
                let src = &self.fmus[m.from];
                match m.kind {
                    Kind::Real => call(
                        src,
                        "fmi2GetReal",
                        time,
                        src.instance.getReal(&m.from_refs, &mut m.reals),
                    )?,
                    Kind::Integer => call(
                        src,
                        "fmi2GetInteger",
                        time,
                        src.instance.getInteger(&m.from_refs, &mut m.ints),
                    )?,
                    Kind::Boolean => call(
                        src,
                        "fmi2GetBoolean",
                        time,
                        src.instance.getBoolean(&m.from_refs, &mut m.ints),
                    )?,
                }
                for (to, refs, range) in &m.targets {
                    let dst = &self.fmus[*to];
                    match m.kind {
                        Kind::Real => call(
                            dst,
                            "fmi2SetReal",
                            time,
                            dst.instance.setReal(refs, &m.reals[range.clone()]),
                        )?,
                        Kind::Integer => call(
                            dst,
                            "fmi2SetInteger",
                            time,
                            dst.instance.setInteger(refs, &m.ints[range.clone()]),
                        )?,
                        Kind::Boolean => call(
                            dst,
                            "fmi2SetBoolean",
                            time,
                            dst.instance.setBoolean(refs, &m.ints[range.clone()]),
                        )?,
                    }
                }
            }
        }
        Ok(())
    }

    fn record(
        &self,
        time: f64,
        row: &mut [f64],
        reals: &mut Vec<f64>,
        ints: &mut Vec<i32>,
    ) -> Result<(), MasterError> {
        for r in &self.recorded {
            let fmu = &self.fmus[r.fmu];
            let mut column = r.columns.iter();
            reals.resize(r.real_refs.len(), 0.0);
            call(
                fmu,
                "fmi2GetReal",
                time,
                fmu.instance.getReal(&r.real_refs, reals),
            )?;
            for &x in reals.iter() {
                row[*column.next().expect("one column per value")] = x;
            }
            ints.resize(r.int_refs.len(), 0);
            call(
                fmu,
                "fmi2GetInteger",
                time,
                fmu.instance.getInteger(&r.int_refs, ints),
            )?;
            for &x in ints.iter() {
                row[*column.next().expect("one column per value")] = f64::from(x);
            }
            ints.resize(r.bool_refs.len(), 0);
            call(
                fmu,
                "fmi2GetBoolean",
                time,
                fmu.instance.getBoolean(&r.bool_refs, ints),
            )?;
            for &x in ints.iter() {
                row[*column.next().expect("one column per value")] = f64::from(i32::from(x != 0));
            }
        }
        Ok(())
    }

    /// Runs from start to stop with a fixed communication step. On failure the CSV keeps
    /// the rows written so far and the error carries the time, the FMU's status and its
    /// log messages.
    pub fn run(
        &mut self,
        assignments: &[Assignment],
        options: &RunOptions,
    ) -> Result<RunSummary, MasterError> {
        let started = Instant::now();
        let RunOptions {
            start_time,
            stop_time,
            step,
            output_interval,
            ..
        } = *options;
        if !(step.is_finite() && step > 0.0) {
            return Err(MasterError(format!(
                "communication step {step}: must be finite and > 0"
            )));
        }
        if !(stop_time.is_finite() && stop_time > start_time) {
            return Err(MasterError(format!(
                "stop time {stop_time}: must be finite and > start time {start_time}"
            )));
        }
        let steps = ((stop_time - start_time) / step).round();
        if (steps * step - (stop_time - start_time)).abs() > 1e-9 * stop_time.abs().max(1.0) {
            return Err(MasterError(format!(
                "stop time {stop_time} is not a whole number of communication steps of {step} s"
            )));
        }
        let every = (output_interval / step).round();
        if !(every >= 1.0 && (every * step - output_interval).abs() <= 1e-9 * output_interval) {
            return Err(MasterError(format!(
                "output interval {output_interval} must be a whole multiple of the communication step {step}"
            )));
        }
        let (steps, every) = (steps as u64, every as u64);
        for fmu in &self.fmus {
            call(
                fmu,
                "fmi2SetupExperiment",
                start_time,
                fmu.instance
                    .setupExperiment(None, start_time, Some(stop_time)),
            )?;
        }
        apply(&self.fmus, assignments)?;
        for fmu in &self.fmus {
            call(
                fmu,
                "fmi2EnterInitializationMode",
                start_time,
                fmu.instance.enterInitializationMode(),
            )?;
        }
        self.settle(start_time)?;
        for fmu in &self.fmus {
            call(
                fmu,
                "fmi2ExitInitializationMode",
                start_time,
                fmu.instance.exitInitializationMode(),
            )?;
        }
        let mut writer = match &options.csv {
            Some(path) => Some(
                CsvWriter::create(path, &self.headers)
                    .map_err(|e| MasterError(format!("{}: {e}", path.display())))?,
            ),
            None => None,
        };
        let mut row = vec![0.0; self.headers.len()];
        let (mut reals, mut ints) = (Vec::new(), Vec::new());
        let mut rows = 0;
        let progress_every = (steps / 10).max(1);
        let result = (|| -> Result<(), MasterError> {
            for k in 0..=steps {
                let time = start_time + k as f64 * step;
                self.settle(time)?;
                if k % every == 0 {
                    if let Some(w) = writer.as_mut() {
                        self.record(time, &mut row, &mut reals, &mut ints)?;
                        w.row(time, &row)?;
                    }
                    rows += 1;
                }
                if k == steps {
                    break;
                }
                if let Some(label) = &options.progress
                    && k > 0
                    && k % progress_every == 0
                {
                    eprintln!(
                        "[{label}] t = {time:.3} / {stop_time} s ({:.0} %)",
                        100.0 * k as f64 / steps as f64
                    );
                }
                for fmu in &self.fmus {
                    call(fmu, "fmi2DoStep", time, fmu.instance.doStep(time, step, 1))?;
                }
            }
            Ok(())
        })();
        if let Some(w) = writer.as_mut() {
            w.flush()?;
        }
        result.map_err(|e| match &options.csv {
            Some(path) => MasterError(format!(
                "{e}\n  (the {rows} rows computed before the failure are in {})",
                path.display()
            )),
            None => e,
        })?;
        for fmu in &self.fmus {
            call(fmu, "fmi2Terminate", stop_time, fmu.instance.terminate())?;
        }
        Ok(RunSummary {
            steps,
            rows,
            wall: started.elapsed(),
            stop_time,
        })
    }
}
