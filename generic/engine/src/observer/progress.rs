//! The observer that shows a run's progress: a bar drawn on stderr only when it is a
//! terminal (indicatif hides it otherwise), so logs and pipes get no progress noise.

use super::interface::{Flow, Observer};
use crate::MasterError;
use indicatif::{MultiProgress, ProgressBar, ProgressStyle};

/// A bar labelled with `label`; inside `group` when several runs go at once.
pub fn bar(label: &str, group: Option<&MultiProgress>) -> ProgressBar {
    let bar = ProgressBar::hidden();
    bar.set_style(
        ProgressStyle::with_template(
            "{prefix:<44} [{bar:30}] {percent:>3} % {elapsed}, {eta} left",
        )
        .expect("a valid template")
        .progress_chars("=> "),
    );
    bar.set_prefix(label.to_owned());
    match group {
        Some(group) => group.add(bar),
        None => {
            bar.set_draw_target(indicatif::ProgressDrawTarget::stderr());
            bar
        }
    }
}

/// The bar's resolution: a thousandth of the run, so that a long run redraws it at most
/// a thousand times.
const STEPS: u64 = 1000;

/// Advances a bar with the simulated time of each output instant; reads no values.
pub struct Progress {
    bar: ProgressBar,
    start: f64,
    stop: f64,
    shown: u64,
}

impl Progress {
    pub fn new(bar: ProgressBar) -> Progress {
        Progress {
            bar,
            start: 0.0,
            stop: 1.0,
            shown: 0,
        }
    }
}

impl Observer for Progress {
    fn start(&mut self, _columns: &[String], start: f64, stop: f64) -> Result<(), MasterError> {
        (self.start, self.stop, self.shown) = (start, stop, 0);
        self.bar.set_length(STEPS);
        self.bar.set_position(0);
        Ok(())
    }

    fn reads_values(&self) -> bool {
        false
    }

    fn observe(&mut self, time: f64, _row: &[f64]) -> Result<Flow, MasterError> {
        let at = ((time - self.start) / (self.stop - self.start) * STEPS as f64) as u64;
        if at > self.shown {
            self.shown = at.min(STEPS);
            self.bar.set_position(self.shown);
        }
        Ok(Flow::Continue)
    }

    fn finish(&mut self) -> Result<(), MasterError> {
        self.bar.finish_and_clear();
        Ok(())
    }
}
