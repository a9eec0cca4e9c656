//! A sweep's runs made in worker processes, so that an FMU binary that kills its process
//! (a memory error, an abort) costs the row of the run it was in, not the sweep.
//!
//! The parent starts `jobs` workers (the front end's own program, [`WorkerProgram`]),
//! each with a temporary folder of its own as `TMPDIR` (removed when it ends, so a
//! crashed worker's extracted FMUs do not stay behind). A worker loads the system once and
//! answers each run index it reads on its standard input, one a line, with the run's row:
//! a line `cosim-sweep-row:` and the row's CSV fields on its standard output ([`serve`]);
//! anything else an FMU prints there is passed over. A worker that ends without
//! answering died with the run: the run is a failed row naming how the process ended, and
//! a new worker takes the next run.

use super::design::Run;
use super::model::Sweep;
use super::run::{Resolved, Worker};
use super::table::{Outcome, Row, fields};
use crate::MasterError;
use crate::interrupt::Interrupt;
use std::ffi::OsString;
use std::io::{BufRead, BufReader, Write};
use std::path::PathBuf;
use std::process::{Child, ChildStdin, ChildStdout, Command, ExitStatus, Stdio};
use std::time::Instant;

/// What starts before each row on a worker's standard output.
const ROW: &str = "cosim-sweep-row:";

/// The program a worker process runs (`program args…`): one that calls [`serve`] on the
/// same sweep file.
#[derive(Clone, Debug)]
pub struct WorkerProgram {
    pub program: PathBuf,
    pub args: Vec<OsString>,
}

/// A started worker.
struct Running {
    child: Child,
    stdin: Option<ChildStdin>,
    stdout: BufReader<ChildStdout>,
    _temp: tempfile::TempDir,
}

impl Drop for Running {
    /// Its input closed, the worker ends after the run it is in; its folder goes after it.
    fn drop(&mut self) {
        drop(self.stdin.take());
        let _ = self.child.wait();
    }
}

/// One job's worker process, started when first needed and again after it dies.
pub(crate) struct WorkerProcess<'a> {
    program: &'a WorkerProgram,
    running: Option<Running>,
}

/// How a worker process ended, for the row of the run it died in.
fn ended(status: std::io::Result<ExitStatus>) -> String {
    let status = match status {
        Ok(status) => status,
        Err(e) => return format!("ended, and its status cannot be read ({e})"),
    };
    #[cfg(unix)]
    {
        use signal_hook::consts::signal::*;
        use std::os::unix::process::ExitStatusExt;
        if let Some(signal) = status.signal() {
            let name = [
                (SIGABRT, "SIGABRT"),
                (SIGSEGV, "SIGSEGV"),
                (SIGBUS, "SIGBUS"),
                (SIGILL, "SIGILL"),
                (SIGFPE, "SIGFPE"),
                (SIGKILL, "SIGKILL"),
                (SIGTERM, "SIGTERM"),
                (SIGINT, "SIGINT"),
            ]
            .iter()
            .find(|(n, _)| *n == signal)
            .map_or(format!("signal {signal}"), |(_, name)| (*name).to_owned());
            return format!("died of {name}");
        }
    }
    format!("ended ({status}) without answering")
}

impl<'a> WorkerProcess<'a> {
    pub(crate) fn new(program: &'a WorkerProgram) -> WorkerProcess<'a> {
        WorkerProcess {
            program,
            running: None,
        }
    }

    fn start(&mut self) -> Result<&mut Running, String> {
        if self.running.is_none() {
            let temp = tempfile::TempDir::new().map_err(|e| e.to_string())?;
            let mut child = Command::new(&self.program.program)
                .args(&self.program.args)
                .env("TMPDIR", temp.path())
                .stdin(Stdio::piped())
                .stdout(Stdio::piped())
                .stderr(Stdio::inherit())
                .spawn()
                .map_err(|e| format!("{}: {e}", self.program.program.display()))?;
            let (Some(stdin), Some(stdout)) = (child.stdin.take(), child.stdout.take()) else {
                return Err("the worker process has no pipes".to_owned());
            };
            self.running = Some(Running {
                child,
                stdin: Some(stdin),
                stdout: BufReader::new(stdout),
                _temp: temp,
            });
        }
        Ok(self.running.as_mut().expect("started above"))
    }

    /// The worker's answer to run `index`: the row's line, or how the worker ended.
    fn ask(&mut self, index: usize) -> Result<String, String> {
        let running = self
            .start()
            .map_err(|e| format!("the worker process cannot be started: {e}"))?;
        let sent = running
            .stdin
            .as_mut()
            .map(|stdin| writeln!(stdin, "{index}").and_then(|()| stdin.flush()));
        if matches!(sent, Some(Ok(()))) {
            let mut line = String::new();
            loop {
                line.clear();
                match running.stdout.read_line(&mut line) {
                    Ok(0) | Err(_) => break,
                    Ok(_) => {
                        if let Some(row) = line.trim_end_matches(['\r', '\n']).strip_prefix(ROW) {
                            return Ok(row.to_owned());
                        }
                    }
                }
            }
        }
        let mut running = self.running.take().expect("started above");
        drop(running.stdin.take());
        let status = running.child.wait();
        Err(format!(
            "the worker process running this point {} (its FMUs' binary ended the \
             process; the sweep went on in a new one)",
            ended(status)
        ))
    }

    /// The fields of run `run`'s row, or None when `interrupt` stopped it.
    pub(crate) fn fields(
        &mut self,
        sweep: &Sweep,
        run: &Run,
        interrupt: &Interrupt,
    ) -> Result<Option<Vec<String>>, MasterError> {
        let started = Instant::now();
        let width = super::table::header(sweep).len();
        let reason = match self.ask(run.index) {
            Ok(line) => {
                let record = csv::ReaderBuilder::new()
                    .has_headers(false)
                    .from_reader(line.as_bytes())
                    .records()
                    .next();
                match record {
                    Some(Ok(r)) if r.len() == width => {
                        return Ok(Some(r.iter().map(String::from).collect()));
                    }
                    _ => format!("the worker process answered a row that is not whole: {line}"),
                }
            }
            // A worker the interrupt reached stopped its run: abandoned, not a row.
            Err(_) if interrupt.signal().is_some() => return Ok(None),
            Err(reason) => reason,
        };
        fields(
            sweep,
            &Row {
                run: run.clone(),
                metrics: vec![f64::NAN; sweep.metrics.len()],
                triggered_at: None,
                outcome: Outcome::Failed { reason },
                wall_seconds: started.elapsed().as_secs_f64(),
            },
        )
        .map(Some)
    }
}

/// The worker's side: answers every run index read from standard input with its row on
/// standard output, until the input ends or `interrupt` stops a run.
pub(crate) fn serve(sweep: &Sweep, r: &Resolved, interrupt: &Interrupt) -> Result<(), MasterError> {
    let design = super::design::Design::new(sweep)
        .map_err(|e| MasterError(format!("{}: {e}", sweep.file.display())))?;
    let mut worker = Worker::default();
    for line in std::io::stdin().lock().lines() {
        let line = line?;
        let index: usize = line
            .trim()
            .parse()
            .ok()
            .filter(|&i| i < design.len())
            .ok_or_else(|| MasterError(format!("worker: '{line}' is not a run of the sweep")))?;
        let Some(fields) = worker.fields(sweep, r, &design.run(index), interrupt)? else {
            return Ok(());
        };
        let mut out = csv::WriterBuilder::new()
            .has_headers(false)
            .terminator(csv::Terminator::Any(b'\n'))
            .from_writer(Vec::new());
        out.write_record(&fields)
            .map_err(|e| MasterError(e.to_string()))?;
        let record = out.into_inner().map_err(|e| MasterError(e.to_string()))?;
        let mut stdout = std::io::stdout().lock();
        // A line of its own, whatever an FMU left unfinished on the same output.
        stdout.write_all(format!("\n{ROW}").as_bytes())?;
        stdout.write_all(&record)?;
        stdout.flush()?;
    }
    Ok(())
}

#[cfg(all(test, unix))]
mod tests;
