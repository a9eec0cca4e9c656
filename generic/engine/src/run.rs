//! Running a loaded system: initialization, settling the signals at each communication
//! point in dependency order, fixed-step `fmi2DoStep`, recording every output.

use crate::MasterError;
use crate::csv::{CsvWriter, Table};
use crate::fmu::{Fmu, Kind, ok};
use crate::loops::{LoopPlan, Loops, Torn};
use crate::order::{self, Link};
use crate::system::{Affine, Assignment, SystemSpec, apply};
use fmi_rs::fmi2::types::fmi2Status;
use fmi_rs::model_description::fmi2::Causality;
use std::path::PathBuf;
use std::time::{Duration, Instant};

/// Values read from one FMU with one call and written to each destination.
struct Move {
    kind: Kind,
    from: usize,
    from_refs: Vec<u32>,
    /// (destination, its value references, the range of `from_refs` they take, the
    /// conversion of each value on the way).
    targets: Vec<Target>,
}

/// One destination of a [`Move`]: (FMU, value references, range of the read values,
/// conversion of each).
type Target = (usize, Vec<u32>, std::ops::Range<usize>, Vec<Affine>);

/// One call of the settling sequence, with its value references and buffer positions
/// fixed when the system is loaded, so a communication point only makes the calls.
enum Op {
    /// Read `refs` of `fmu` into the shared buffer of `kind` at `at..at + refs.len()`.
    Get {
        fmu: usize,
        kind: Kind,
        refs: Vec<u32>,
        at: usize,
    },
    /// Write `refs` of `fmu` from the buffer positions `from` (a contiguous run in the
    /// usual case, else gathered through `gathered`).
    Set {
        fmu: usize,
        kind: Kind,
        refs: Vec<u32>,
        from: Vec<usize>,
        contiguous: Option<std::ops::Range<usize>>,
        gathered: Vec<f64>,
        gathered_ints: Vec<i32>,
        /// The conversion of each value (empty when every one is the identity, the
        /// usual case, which then moves the values as they are).
        conversions: Vec<Affine>,
    },
    /// Settle algebraic loop `index` (`crate::loops`), its outputs into the Real buffer
    /// at `at..at + len`.
    Loop { index: usize, at: usize, len: usize },
}

/// A step of the settling sequence before it is compiled: the moves of a round, or an
/// algebraic loop (which FMUs it involves, how many connections it tears).
enum Stage {
    Round(Vec<Move>),
    Loop {
        index: usize,
        fmus: Vec<usize>,
        len: usize,
    },
}

/// The rounds as a call sequence: one get per source and type and round; the writes to
/// a destination are deferred until just before it is read again or the step, so each
/// FMU takes all its inputs of a communication point in as few calls as the dependencies
/// allow (the controller's joint values and force in one `fmi2SetReal`).
fn compile(stages: &[Stage], fmu_count: usize) -> (Vec<Op>, usize, usize) {
    let mut ops = Vec::new();
    let (mut real_len, mut int_len) = (0, 0);
    // Pending writes per (destination, type): (value references, buffer positions).
    let kinds = [Kind::Real, Kind::Integer, Kind::Boolean];
    let mut pending: Vec<Pending> = vec![(Vec::new(), Vec::new(), Vec::new()); fmu_count * 3];
    let slot =
        |fmu: usize, kind: Kind| fmu * 3 + kinds.iter().position(|k| *k == kind).expect("a kind");
    let flush = |ops: &mut Vec<Op>, pending: &mut Vec<Pending>, fmu: usize| {
        for kind in kinds {
            let (refs, from, mut conversions) = std::mem::take(&mut pending[slot(fmu, kind)]);
            if refs.is_empty() {
                continue;
            }
            if conversions.iter().all(Affine::is_identity) {
                conversions.clear();
            }
            let contiguous = (conversions.is_empty() && from.windows(2).all(|w| w[1] == w[0] + 1))
                .then(|| from[0]..from[0] + from.len());
            // Scratch for a gathered write, of the kind's own type.
            let scratch = if contiguous.is_some() { 0 } else { refs.len() };
            let (gathered, gathered_ints) = if kind == Kind::Real {
                (vec![0.0; scratch], Vec::new())
            } else {
                (Vec::new(), vec![0; scratch])
            };
            ops.push(Op::Set {
                fmu,
                kind,
                refs,
                from,
                contiguous,
                gathered,
                gathered_ints,
                conversions,
            });
        }
    };
    for stage in stages {
        let round = match stage {
            Stage::Round(round) => round,
            Stage::Loop { index, fmus, len } => {
                // The loop's FMUs take every pending input before it is iterated.
                for &fmu in fmus {
                    flush(&mut ops, &mut pending, fmu);
                }
                ops.push(Op::Loop {
                    index: *index,
                    at: real_len,
                    len: *len,
                });
                real_len += len;
                continue;
            }
        };
        for m in round {
            flush(&mut ops, &mut pending, m.from);
            let len = if m.kind == Kind::Real {
                &mut real_len
            } else {
                &mut int_len
            };
            let at = *len;
            *len += m.from_refs.len();
            ops.push(Op::Get {
                fmu: m.from,
                kind: m.kind,
                refs: m.from_refs.clone(),
                at,
            });
            for (to, refs, range, conversions) in &m.targets {
                let p = &mut pending[slot(*to, m.kind)];
                p.0.extend_from_slice(refs);
                p.1.extend(range.clone().map(|i| at + i));
                p.2.extend_from_slice(conversions);
            }
        }
    }
    for fmu in 0..fmu_count {
        flush(&mut ops, &mut pending, fmu);
    }
    (ops, real_len, int_len)
}

/// The connections of a round between one source and one destination: (from, to, type,
/// (source value reference, destination value reference, conversion) of each).
type Pair = (usize, usize, Kind, Vec<(u32, u32, Affine)>);

/// The writes waiting for one destination and type: value references, buffer positions,
/// conversions.
type Pending = (Vec<u32>, Vec<usize>, Vec<Affine>);

/// The outputs of one FMU that go into the result file.
struct Recorded {
    fmu: usize,
    real_refs: Vec<u32>,
    int_refs: Vec<u32>,
    bool_refs: Vec<u32>,
    /// Column of each value, in the order real, integer, boolean.
    columns: Vec<usize>,
}

/// Which variables of each FMU a run writes to its CSV.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Recording {
    /// The outputs (the default).
    Outputs,
    /// The outputs and the locals: what a container FMU, whose connected signals are
    /// all locals, has to show.
    OutputsAndLocals,
}

/// The recorded variables of every FMU, and the CSV's headers.
fn recording(fmus: &[Fmu], which: Recording) -> (Vec<Recorded>, Vec<String>) {
    let mut headers = Vec::new();
    let mut recorded = Vec::new();
    for (i, fmu) in fmus.iter().enumerate() {
        let variables: Vec<_> = fmu
            .variables()
            .into_iter()
            .filter(|v| {
                v.kind.is_some()
                    && (v.causality == Causality::Output
                        || (which == Recording::OutputsAndLocals
                            && v.causality == Causality::Local))
            })
            .collect();
        let mut r = Recorded {
            fmu: i,
            real_refs: Vec::new(),
            int_refs: Vec::new(),
            bool_refs: Vec::new(),
            columns: Vec::new(),
        };
        let first = headers.len();
        headers.extend(variables.iter().map(|v| format!("{}.{}", fmu.name, v.name)));
        for kind in [Kind::Real, Kind::Integer, Kind::Boolean] {
            for (j, v) in variables.iter().enumerate() {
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
    (recorded, headers)
}

/// A loaded, connected system ready to run.
pub struct System {
    pub fmus: Vec<Fmu>,
    /// The algebraic loops solved at each communication point (none unless loaded with
    /// [`Loops::Solve`]).
    loops: Vec<LoopPlan>,
    /// The settling calls of a communication point (see [`order::rounds`] and [`compile`]).
    plan: Vec<Op>,
    /// The values read by `plan`, per type.
    reals: Vec<f64>,
    ints: Vec<i32>,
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
    /// The bar the run advances (`crate::progress::bar`); None runs silently.
    pub progress: Option<indicatif::ProgressBar>,
    /// Error-controlled communication steps (`crate::step_control`), `step` being the
    /// first one; None steps by `step` throughout.
    pub step_control: Option<crate::step_control::StepControl>,
}

/// What a run did.
#[derive(Clone, Debug)]
pub struct RunSummary {
    /// Communication steps of the result (under step control: two half steps per
    /// accepted step, see `crate::step_control`).
    pub steps: u64,
    pub rows: u64,
    pub wall: Duration,
    pub stop_time: f64,
    /// Steps step control rejected for their error estimate (0 at a fixed step).
    pub rejected: u64,
    /// Steps retried smaller because an FMU answered `fmi2Discard` (0 at a fixed step).
    pub discarded: u64,
    /// Times every FMU was set back to its state at the start of a step.
    pub rollbacks: u64,
    /// `fmi2DoStep` calls, summed over the FMUs.
    pub do_steps: u64,
    /// Step ends placed on a zero crossing of the watched output (`--event`), in order.
    pub events: Vec<f64>,
}

/// The hot path of every FMI call of a run: nothing but the status test.
#[inline(always)]
pub(crate) fn check(
    fmu: &Fmu,
    function: &str,
    time: f64,
    status: fmi2Status,
) -> Result<(), MasterError> {
    if ok(status) {
        Ok(())
    } else {
        Err(failure(fmu, function, time, status))
    }
}

/// What the run reports when an FMU call fails: time, FMU, status and its messages.
#[cold]
#[inline(never)]
pub(crate) fn failure(fmu: &Fmu, function: &str, time: f64, status: fmi2Status) -> MasterError {
    let messages = fmu.messages();
    MasterError(format!(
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
    ))
}

impl System {
    /// Loads every FMU of `spec` and plans the settling order from the connections; an
    /// algebraic loop is refused.
    pub fn load(spec: &SystemSpec) -> Result<System, MasterError> {
        Self::load_with(spec, Loops::Refuse)
    }

    /// [`System::load`], with algebraic loops refused or solved as `loops` says.
    pub fn load_with(spec: &SystemSpec, loops: Loops) -> Result<System, MasterError> {
        let mut fmus = Vec::new();
        for (name, path) in &spec.components {
            if fmus.iter().any(|f: &Fmu| &f.name == name) {
                return Err(MasterError(format!(
                    "component name '{name}' is used twice"
                )));
            }
            let fmu = Fmu::load(name, path)?;
            // An FMU that may be instantiated once per process cannot be a component twice.
            let once = fmu
                .model_description
                .coSimulation
                .as_ref()
                .is_some_and(|c| c.canBeInstantiatedOnlyOncePerProcess);
            if let Some(other) = fmus
                .iter()
                .find(|f: &&Fmu| once && f.model_description.guid == fmu.model_description.guid)
            {
                return Err(MasterError(format!(
                    "components '{}' and '{name}' are the same FMU ({}), which declares canBeInstantiatedOnlyOncePerProcess",
                    other.name, fmu.model_description.modelName
                )));
            }
            fmus.push(fmu);
        }
        let index = |name: &str| {
            fmus.iter().position(|f| f.name == name).ok_or_else(|| {
                MasterError(format!("a connection names unknown component '{name}'"))
            })
        };
        let mut links = Vec::new();
        let mut kinds = Vec::new();
        for connection in &spec.connections {
            let ((from, output), (to, input)) = (&connection.from, &connection.to);
            let what = connection.describe();
            let (a, b) = (
                index(from).map_err(|e| MasterError(format!("connection {what}: {e}")))?,
                index(to).map_err(|e| MasterError(format!("connection {what}: {e}")))?,
            );
            let out = fmus[a]
                .variable(output)
                .map_err(|e| MasterError(format!("connection {what}: {e}")))?;
            let inp = fmus[b]
                .variable(input)
                .map_err(|e| MasterError(format!("connection {what}: {e}")))?;
            if out.causality != Causality::Output {
                return Err(MasterError(format!(
                    "connection {what}: `{from}.{output}` is not an output (causality {:?})",
                    out.causality
                )));
            }
            if inp.causality != Causality::Input {
                return Err(MasterError(format!(
                    "connection {what}: `{to}.{input}` is not an input (causality {:?})",
                    inp.causality
                )));
            }
            if out.kind != inp.kind || out.kind.is_none() {
                return Err(MasterError(format!(
                    "connection {what}: type mismatch ({} to {})",
                    out.kind.map_or("String", |k| k.as_str()),
                    inp.kind.map_or("String", |k| k.as_str())
                )));
            }
            if !connection.conversion.is_identity() && out.kind != Some(Kind::Real) {
                return Err(MasterError(format!(
                    "connection {what}: a conversion applies only to Real variables"
                )));
            }
            if let Some(j) = links
                .iter()
                .position(|l: &Link| l.to.0 == b && l.to.1 == *input)
            {
                let l: &Link = &links[j];
                return Err(MasterError(format!(
                    "input {to}.{input} is connected twice (from {}.{} and {from}.{output})",
                    fmus[l.from.0].name, l.from.1
                )));
            }
            links.push(Link {
                from: (a, output.to_string()),
                to: (b, input.to_string()),
            });
            kinds.push((
                out.kind.expect("checked"),
                out.value_reference,
                inp.value_reference,
                connection.conversion,
            ));
        }
        let names: Vec<String> = fmus.iter().map(|f| f.name.clone()).collect();
        let depends = |c: usize, output: &str| fmus[c].dependencies(output);
        let plan = match loops {
            Loops::Refuse => order::rounds(&links, &depends, &names)?
                .into_iter()
                .map(order::Stage::Round)
                .collect(),
            Loops::Solve(_) => order::stages(&links, &depends),
        };
        let moves_of = |round: &Vec<usize>| {
            // One read per source and type, then one write per destination.
            let mut moves: Vec<Move> = Vec::new();
            let mut pairs: Vec<Pair> = Vec::new();
            for &i in round {
                let (kind, from_ref, to_ref, conversion) = kinds[i];
                let (from, to) = (links[i].from.0, links[i].to.0);
                match pairs
                    .iter_mut()
                    .find(|p| p.0 == from && p.1 == to && p.2 == kind)
                {
                    Some(p) => p.3.push((from_ref, to_ref, conversion)),
                    None => pairs.push((from, to, kind, vec![(from_ref, to_ref, conversion)])),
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
                    refs.iter().map(|r| r.2).collect(),
                ));
            }
            moves
        };
        let mut loop_plans = Vec::new();
        let mut stages = Vec::new();
        for stage in &plan {
            match stage {
                order::Stage::Round(round) => stages.push(Stage::Round(moves_of(round))),
                order::Stage::Loop(members) => {
                    let Loops::Solve(settings) = loops else {
                        unreachable!("loops are refused by order::rounds")
                    };
                    let port = |(c, v): &(usize, String)| format!("{}.{v}", names[*c]);
                    let mut torn = Vec::new();
                    for &i in members {
                        let (kind, from_ref, to_ref, conversion) = kinds[i];
                        let name = format!("{} -> {}", port(&links[i].from), port(&links[i].to));
                        if !conversion.is_identity() {
                            return Err(MasterError(format!(
                                "algebraic loop through {name}: a connection with a unit conversion or linear transformation, which the loop solver does not take"
                            )));
                        }
                        if kind != Kind::Real {
                            return Err(MasterError(format!(
                                "algebraic loop through {name}: a {} connection, and only Real loops are solved",
                                kind.as_str()
                            )));
                        }
                        torn.push(Torn {
                            from: links[i].from.0,
                            from_ref,
                            to: links[i].to.0,
                            to_ref,
                            name,
                        });
                    }
                    let mut involved: Vec<usize> =
                        torn.iter().flat_map(|t| [t.from, t.to]).collect();
                    involved.sort_unstable();
                    involved.dedup();
                    stages.push(Stage::Loop {
                        index: loop_plans.len(),
                        fmus: involved,
                        len: torn.len(),
                    });
                    loop_plans.push(LoopPlan::new(torn, settings, &fmus));
                }
            }
        }
        let (plan, real_len, int_len) = compile(&stages, fmus.len());
        let (recorded, headers) = recording(&fmus, Recording::Outputs);
        Ok(System {
            fmus,
            loops: loop_plans,
            plan,
            reals: vec![0.0; real_len],
            ints: vec![0; int_len],
            recorded,
            headers,
        })
    }

    /// Chooses what the run writes to its CSV.
    pub fn set_recording(&mut self, which: Recording) {
        (self.recorded, self.headers) = recording(&self.fmus, which);
    }

    /// Transfers every connected value, round after round.
    pub(crate) fn settle(&mut self, time: f64) -> Result<(), MasterError> {
        let System {
            fmus,
            loops,
            plan,
            reals,
            ints,
            ..
        } = self;
        for op in plan.iter_mut() {
            match op {
                Op::Loop { index, at, len } => {
                    loops[*index].settle(fmus, time, &mut reals[*at..*at + *len])?;
                }
                Op::Get {
                    fmu,
                    kind,
                    refs,
                    at,
                } => {
                    let src = &fmus[*fmu];
                    let n = refs.len();
                    match kind {
                        Kind::Real => check(
                            src,
                            "fmi2GetReal",
                            time,
                            src.instance.getReal(refs, &mut reals[*at..*at + n]),
                        )?,
                        Kind::Integer => check(
                            src,
                            "fmi2GetInteger",
                            time,
                            src.instance.getInteger(refs, &mut ints[*at..*at + n]),
                        )?,
                        Kind::Boolean => check(
                            src,
                            "fmi2GetBoolean",
                            time,
                            src.instance.getBoolean(refs, &mut ints[*at..*at + n]),
                        )?,
                    }
                }
                Op::Set {
                    fmu,
                    kind,
                    refs,
                    from,
                    contiguous,
                    gathered,
                    gathered_ints,
                    conversions,
                } => {
                    let dst = &fmus[*fmu];
                    match kind {
                        Kind::Real => {
                            let values: &[f64] = match contiguous {
                                Some(r) => &reals[r.clone()],
                                None if conversions.is_empty() => {
                                    for (g, &i) in gathered.iter_mut().zip(from.iter()) {
                                        *g = reals[i];
                                    }
                                    gathered
                                }
                                None => {
                                    for ((g, &i), c) in
                                        gathered.iter_mut().zip(from.iter()).zip(conversions.iter())
                                    {
                                        *g = c.apply(reals[i]);
                                    }
                                    gathered
                                }
                            };
                            check(dst, "fmi2SetReal", time, dst.instance.setReal(refs, values))?
                        }
                        Kind::Integer | Kind::Boolean => {
                            let values: &[i32] = match contiguous {
                                Some(r) => &ints[r.clone()],
                                None => {
                                    for (g, &i) in gathered_ints.iter_mut().zip(from.iter()) {
                                        *g = ints[i];
                                    }
                                    gathered_ints
                                }
                            };
                            if *kind == Kind::Integer {
                                check(
                                    dst,
                                    "fmi2SetInteger",
                                    time,
                                    dst.instance.setInteger(refs, values),
                                )?
                            } else {
                                check(
                                    dst,
                                    "fmi2SetBoolean",
                                    time,
                                    dst.instance.setBoolean(refs, values),
                                )?
                            }
                        }
                    }
                }
            }
        }
        Ok(())
    }

    pub(crate) fn record(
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
            check(
                fmu,
                "fmi2GetReal",
                time,
                fmu.instance.getReal(&r.real_refs, reals),
            )?;
            for &x in reals.iter() {
                row[*column.next().expect("one column per value")] = x;
            }
            ints.resize(r.int_refs.len(), 0);
            check(
                fmu,
                "fmi2GetInteger",
                time,
                fmu.instance.getInteger(&r.int_refs, ints),
            )?;
            for &x in ints.iter() {
                row[*column.next().expect("one column per value")] = f64::from(x);
            }
            ints.resize(r.bool_refs.len(), 0);
            check(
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

    /// Runs from start to stop with a fixed communication step, or under
    /// `options.step_control` with error-controlled steps (`crate::step_control`). On
    /// failure the CSV keeps the rows written so far and the error carries the time, the
    /// FMU's status and its log messages.
    pub fn run(
        &mut self,
        assignments: &[Assignment],
        options: &RunOptions,
    ) -> Result<RunSummary, MasterError> {
        self.run_into(assignments, options, None)
    }

    /// [`System::run`] at a fixed step, the recorded rows also kept in `kept` (emptied
    /// first): what a sweep computes its metrics on, without a file per run.
    pub fn run_kept(
        &mut self,
        assignments: &[Assignment],
        options: &RunOptions,
        kept: &mut Table,
    ) -> Result<RunSummary, MasterError> {
        if options.step_control.is_some() {
            return Err(MasterError(
                "a run kept in memory steps at a fixed step (no --step-control)".into(),
            ));
        }
        kept.headers = self.headers.clone();
        kept.time.clear();
        kept.columns = vec![Vec::new(); self.headers.len()];
        self.run_into(assignments, options, Some(kept))
    }

    /// Brings every FMU back to its state after instantiation (`fmi2Reset`), so the same
    /// loaded system runs again with other parameters.
    pub fn reset(&mut self) -> Result<(), MasterError> {
        for fmu in &self.fmus {
            check(fmu, "fmi2Reset", 0.0, fmu.instance.reset())?;
        }
        Ok(())
    }

    fn run_into(
        &mut self,
        assignments: &[Assignment],
        options: &RunOptions,
        mut kept: Option<&mut Table>,
    ) -> Result<RunSummary, MasterError> {
        if let Some(control) = &options.step_control {
            return crate::step_control::run(self, assignments, options, control);
        }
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
        self.initialize(assignments, start_time, stop_time)?;
        let mut writer = self.writer(options)?;
        let mut row = vec![0.0; self.headers.len()];
        let (mut reals, mut ints) = (Vec::new(), Vec::new());
        let mut rows = 0;
        let progress_every = (steps / 200).max(1);
        if let Some(bar) = &options.progress {
            bar.set_length(steps);
        }
        let result = (|| -> Result<(), MasterError> {
            for k in 0..=steps {
                let time = start_time + k as f64 * step;
                self.settle(time)?;
                if k % every == 0 {
                    if writer.is_some() || kept.is_some() {
                        self.record(time, &mut row, &mut reals, &mut ints)?;
                    }
                    if let Some(w) = writer.as_mut() {
                        w.row(time, &row)?;
                    }
                    if let Some(table) = kept.as_deref_mut() {
                        table.time.push(time);
                        for (column, &value) in table.columns.iter_mut().zip(&row) {
                            column.push(value);
                        }
                    }
                    rows += 1;
                }
                if k == steps {
                    break;
                }
                if let Some(bar) = &options.progress
                    && k % progress_every == 0
                {
                    bar.set_position(k);
                }
                for fmu in &self.fmus {
                    check(fmu, "fmi2DoStep", time, fmu.instance.doStep(time, step, 1))?;
                }
            }
            Ok(())
        })();
        if let Some(bar) = &options.progress {
            bar.finish_and_clear();
        }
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
            check(fmu, "fmi2Terminate", stop_time, fmu.instance.terminate())?;
        }
        Ok(RunSummary {
            steps,
            rows,
            wall: started.elapsed(),
            stop_time,
            rejected: 0,
            discarded: 0,
            rollbacks: 0,
            do_steps: steps * self.fmus.len() as u64,
            events: Vec::new(),
        })
    }

    /// Sets up the experiment, applies the parameters and initializes every FMU with the
    /// signals settled at the start: the same start for every way of stepping.
    pub(crate) fn initialize(
        &mut self,
        assignments: &[Assignment],
        start_time: f64,
        stop_time: f64,
    ) -> Result<(), MasterError> {
        for fmu in &self.fmus {
            check(
                fmu,
                "fmi2SetupExperiment",
                start_time,
                fmu.instance
                    .setupExperiment(None, start_time, Some(stop_time)),
            )?;
        }
        apply(&self.fmus, assignments)?;
        for fmu in &self.fmus {
            check(
                fmu,
                "fmi2EnterInitializationMode",
                start_time,
                fmu.instance.enterInitializationMode(),
            )?;
        }
        self.settle(start_time)?;
        for fmu in &self.fmus {
            check(
                fmu,
                "fmi2ExitInitializationMode",
                start_time,
                fmu.instance.exitInitializationMode(),
            )?;
        }
        Ok(())
    }

    /// The CSV writer of `options` (its header written), if it names a file.
    pub(crate) fn writer(&self, options: &RunOptions) -> Result<Option<CsvWriter>, MasterError> {
        options
            .csv
            .as_ref()
            .map(|path| {
                CsvWriter::create(path, &self.headers)
                    .map_err(|e| MasterError(format!("{}: {e}", path.display())))
            })
            .transpose()
    }

    /// The connected Real values the settling reads, in the order of [`Self::connected`]:
    /// the signals step control estimates its error on.
    pub(crate) fn connected(&self) -> &[f64] {
        &self.reals
    }

    /// "<component>.<output>" of each value of [`Self::connected`], for messages.
    pub(crate) fn connected_names(&self) -> Vec<String> {
        let mut names = vec![String::new(); self.reals.len()];
        for op in &self.plan {
            if let Op::Get {
                fmu,
                kind: Kind::Real,
                refs,
                at,
            } = op
            {
                let f = &self.fmus[*fmu];
                for (i, vr) in refs.iter().enumerate() {
                    let name = f
                        .model_description
                        .modelVariables
                        .iter()
                        .find(|v| v.valueReference == *vr && kind_of_real(v))
                        .map_or_else(|| format!("#{vr}"), |v| v.name.clone());
                    names[at + i] = format!("{}.{name}", f.name);
                }
            }
            if let Op::Loop { index, at, .. } = op {
                for (i, name) in self.loops[*index].names().enumerate() {
                    let source = name.split(" -> ").next().unwrap_or(name);
                    names[at + i] = source.to_owned();
                }
            }
        }
        names
    }
}

/// Whether `v` is a Real (value references are unique per base type only).
fn kind_of_real(v: &fmi_rs::model_description::fmi2::ScalarVariable) -> bool {
    matches!(
        v.variableType,
        fmi_rs::model_description::fmi2::VariableType::Real { .. }
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    fn get(from: usize, refs: &[u32], targets: &[(usize, &[u32], std::ops::Range<usize>)]) -> Move {
        Move {
            kind: Kind::Real,
            from,
            from_refs: refs.to_vec(),
            targets: targets
                .iter()
                .map(|(to, r, range)| {
                    (
                        *to,
                        r.to_vec(),
                        range.clone(),
                        vec![Affine::IDENTITY; r.len()],
                    )
                })
                .collect(),
        }
    }

    /// What a plan does, as (get or set, FMU, references, buffer positions).
    fn describe(plan: &[Op]) -> Vec<(&'static str, usize, Vec<u32>, Vec<usize>)> {
        plan.iter()
            .map(|op| match op {
                Op::Get { fmu, refs, at, .. } => {
                    ("get", *fmu, refs.clone(), (*at..*at + refs.len()).collect())
                }
                Op::Loop { .. } => unreachable!("no loops in these plans"),
                Op::Set {
                    fmu,
                    refs,
                    from,
                    contiguous,
                    ..
                } => {
                    if let Some(r) = contiguous {
                        assert_eq!(r.clone().collect::<Vec<_>>(), *from);
                    }
                    ("set", *fmu, refs.clone(), from.clone())
                }
            })
            .collect()
    }

    #[test]
    fn writes_wait_until_the_destination_is_read_or_stepped() {
        // The paper's rounds (robot 0, controller 1, environment 2): robot outputs to the
        // environment and the controller, the wall force to the robot, the sensor to the
        // controller, the torque to the robot.
        let rounds = vec![
            vec![get(
                0,
                &[10, 11, 12, 13, 20, 21, 22, 23],
                &[(2, &[0, 1, 2, 3], 0..4), (1, &[0, 1, 2, 3], 4..8)],
            )],
            vec![get(2, &[5, 6], &[(0, &[30, 31], 0..2)])],
            vec![get(0, &[40, 41], &[(1, &[4, 5], 0..2)])],
            vec![get(1, &[7, 8], &[(0, &[32, 33], 0..2)])],
        ];
        let stages: Vec<Stage> = rounds.into_iter().map(Stage::Round).collect();
        let (plan, reals, ints) = compile(&stages, 3);
        assert_eq!((reals, ints), (14, 0));
        assert_eq!(
            describe(&plan),
            vec![
                (
                    "get",
                    0,
                    vec![10, 11, 12, 13, 20, 21, 22, 23],
                    (0..8).collect()
                ),
                ("set", 2, vec![0, 1, 2, 3], vec![0, 1, 2, 3]),
                ("get", 2, vec![5, 6], vec![8, 9]),
                ("set", 0, vec![30, 31], vec![8, 9]),
                ("get", 0, vec![40, 41], vec![10, 11]),
                // Joint values (round 1) and force (round 3) in one call, gathered.
                ("set", 1, vec![0, 1, 2, 3, 4, 5], vec![4, 5, 6, 7, 10, 11]),
                ("get", 1, vec![7, 8], vec![12, 13]),
                ("set", 0, vec![32, 33], vec![12, 13]),
            ]
        );
        let gathered = plan.iter().any(|op| {
            matches!(op, Op::Set { fmu: 1, contiguous: None, gathered, .. } if gathered.len() == 6)
        });
        assert!(
            gathered,
            "the controller's write is not contiguous and must be gathered"
        );
    }
}
