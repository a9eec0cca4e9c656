//! Progress bars of runs: drawn on stderr only when it is a terminal (indicatif hides them
//! otherwise), so logs and pipes get no progress noise.

use indicatif::{MultiProgress, ProgressBar, ProgressStyle};

/// A bar for one run, in communication steps, labelled with `label`; inside `group` when
/// several runs go at once. The run sets its length.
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
