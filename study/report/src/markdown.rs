//! `report.md`: our Tables V–XIII beside the paper's, the published-gains runs, the
//! communication-step study, the figure index and notes on the paper's tables.

use super::converged::{self, References};
use super::data::Col;
use super::discussion::discussion;
use super::facts::{SETTLE_TOLERANCE, approach_speed_bound, setting};
use super::metrics::{ARM_NAMES, ForceSource, Quantity, rows};
use super::paper::{self, PaperTable};
use super::rest_time;
use super::stats::{STAT_NAMES, Stats, fmt_percent, fmt_value, percent_change, relative_change};
use super::step_study;
use super::wording::{capitalize, ms, opt_time, per_arm, stat, v4};
use super::{FamilyData, Loaded, ReportInputs, Runs, family_slug, family_title};
use contact_system::Family;
use std::fmt::Write;
use std::path::Path;

/// A statistic smaller than this fraction of its signal's range (max − min) is judged
/// against the fraction instead of its own magnitude when set beside the paper's.
pub const NOISE_FLOOR: f64 = 1e-2;

type FigureList = [(Family, Vec<(String, String)>)];

pub(crate) fn report(
    inputs: &ReportInputs,
    runs: &Runs,
    references: &References,
    rest_times: &[rest_time::Loaded],
    figures: &FigureList,
    out_dir: &Path,
) -> String {
    let mut out = String::new();
    let o = &mut out;
    let _ = writeln!(
        o,
        "# Reproduction of the paper's Tables V–XIII and Figs. 3–18\n"
    );
    let _ = writeln!(
        o,
        "Paper: *Enhancing Robustness in Robot-Environment Interactions through Passive \
         Compliant Degrees of Freedom: A Hybrid Position-Force Control Approach with \
         Feedback Linearization* (Ardakanian, Kardan, Akbari, Mousavi). Our numbers come \
         from the co-simulation of the three FMUs (robot, environment, controller) of \
         docs/model.md; the paper's are transcribed from its appendix and printed beside ours.\n"
    );
    let loaded = runs.all;
    runs_section(o, inputs, loaded, out_dir);
    signals_section(o);
    for family in [Family::Fixed, Family::Variable] {
        family_section(o, &runs.family(family), figures, rest_times);
    }
    table_xiii_section(o, runs);
    published_gains_section(o, &runs.family(Family::VariablePublishedGains), figures);
    converged::section(o, loaded, references);
    step_study::section(o, loaded);
    paper_notes_section(o);
    out
}

fn display_path(path: &Path, base: &Path) -> String {
    path.strip_prefix(base)
        .unwrap_or(path)
        .display()
        .to_string()
}

fn runs_section(o: &mut String, inputs: &ReportInputs, loaded: &[Loaded], out_dir: &Path) {
    let _ = writeln!(o, "## Runs\n");
    let _ = writeln!(
        o,
        "- Communication step: {}. The interface models of docs/model.md §11 are connected: the \
         environment publishes its normal law and the controller an affine model of its \
         torques, and the robot evaluates both at every stage of its Dormand–Prince 5(4) \
         steps (error-controlled to `solver.tolerance`) and locates every contact onset and \
         lift-off inside them.",
        step_study::steps_text(loaded)
    );
    let used = loaded
        .first()
        .map_or(inputs.output_interval, |l| l.run.interval);
    let _ = writeln!(
        o,
        "- Output interval {:e} s; the statistics use the samples every {:e} s from t = 0 \
         to the stop time inclusive (docs/model.md §8: 1 ms{}).",
        inputs.output_interval,
        round_sig(used, 6),
        if (used - 1e-3).abs() > 1e-9 {
            "; these CSVs are not on a 1 ms grid, so all their rows are used"
        } else {
            ""
        }
    );
    if inputs.wall_seconds.is_finite() {
        let _ = writeln!(
            o,
            "- Wall-clock time of all runs: {:.1} s.\n",
            inputs.wall_seconds
        );
    } else {
        let _ = writeln!(o);
    }
    let _ = writeln!(
        o,
        "| scenario | tool | stop time (s) | samples | CSV | half-step CSV |\n|---|---|---|---|---|---|"
    );
    for l in loaded {
        let _ = writeln!(
            o,
            "| {} | {} | {} | {} | {} | {} |",
            l.scenario.name,
            tool_name(l.scenario.tool_kind()),
            l.scenario.stop_time,
            l.run.len(),
            display_path(&l.csv, out_dir),
            l.halved
                .as_ref()
                .map(|(p, _)| display_path(p, out_dir))
                .unwrap_or_else(|| "—".to_owned())
        );
    }
    let missing: Vec<&str> = contact_system::SCENARIOS
        .iter()
        .filter(|s| !loaded.iter().any(|l| l.scenario.name == s.name))
        .map(|s| s.name)
        .collect();
    if !missing.is_empty() {
        let _ = writeln!(o, "\nNot run: {}.", missing.join(", "));
    }
    o.push('\n');
}

fn tool_name(kind: i32) -> &'static str {
    usize::try_from(kind)
        .ok()
        .and_then(|k| ARM_NAMES.get(k))
        .copied()
        .unwrap_or("?")
}

fn round_sig(x: f64, digits: i32) -> f64 {
    if x == 0.0 || !x.is_finite() {
        return x;
    }
    let scale = 10f64.powi(digits - 1 - x.abs().log10().floor() as i32);
    (x * scale).round() / scale
}

fn signals_section(o: &mut String) {
    let _ = writeln!(
        o,
        "## What the rows are\n\n\
         Abbreviations as in the paper's Table XIV: F/S/T = rigid / spring / spring-damper \
         arm, AN/AT = actual normal (x, the wall normal) / tangential (y, along the wall), \
         PT/VT/FT = position/velocity/force trajectory, PE/VE/FE = their errors, FJT/SJT = \
         joint 1/joint 2 torque, NDD*/TDD* = the desired values. Each statistic is over \
         every 1 ms sample of the whole run; Std is the sample standard deviation (n − 1).\n\n\
         - Positions and velocities: the tool tip, `robot.tip.x/y` and `robot.tip.vx/vy`.\n\
         - Desired: normal position `wall.x` (`controller.ref.x`), normal velocity 0, \
           tangential position and velocity `controller.ref.y`, `controller.ref.vy`; \
           desired force f_D = `controller.ref.fx` (normal) and 0 (tangential).\n\
         - Errors: desired − actual at the tool tip (the controller's own `error.*` outputs \
           are at the wrist and differ by the passive compression s).\n\
         - Forces, twice: **(a)** the measured interaction force f = `robot.sensor.fx/fy` \
           (the force the tool applies on the wall, f = −F, pushing gives fx > 0), the \
           physical contact force; **(b)** the task-space force J⁻ᵀτ = \
           `controller.taskForce.fx/fy` that the controller's torques correspond to. The \
           paper's tangential \"force\" is evidently (b): a frictionless wall carries no \
           tangential force, so (a) is identically zero there, while the paper's tangential \
           force has a mean of about 10 N, the weight the controller holds up.\n\
         - Torques: those acting on the joints, `robot.applied.tau1` (FJT) and \
           `robot.applied.tau2` (SJT), the controller's command after the actuators' \
           limit and lag (without either, the command itself).\n\n\
         Each figure beside a table has the three tools side by side ((a) rigid, (b) \
         spring, (c) spring-damper); time series with many samples are thinned by keeping \
         each bucket's minimum and maximum, so spikes stay visible.\n"
    );
}

/// The figure kinds that illustrate a quantity's table, in the order they follow it.
fn figure_kinds(q: Quantity) -> &'static [&'static str] {
    match q {
        Quantity::Position => &["position", "position-error"],
        Quantity::Velocity => &["velocity", "velocity-error"],
        Quantity::Force => &["force", "force-error"],
        Quantity::Torque => &["torque"],
    }
}

/// What to see in a figure of `fd`'s family, in one line.
fn caption(fd: &FamilyData, kind: &str) -> String {
    let contact = per_arm(fd, |l| {
        l.facts
            .first_contact
            .map_or_else(|| "never".to_owned(), |t| format!("{t:.3} s"))
    });
    let zoom = if fd.family == Family::Variable {
        "the rows below zoom on the first contact and on the regulation after it"
    } else {
        "the row below zooms on the first contact"
    };
    let touches = fd
        .runs
        .iter()
        .flatten()
        .any(|l| l.facts.first_contact.is_some());
    match kind {
        "xy-path" => "Where each tool's tip went (solid) against the desired path (dashed): the \
                      approach along x to the wall and the tangential motion along it."
            .to_owned(),
        "position" => format!(
            "Tip position against the desired one: the approach to the wall along x (first \
             contact at {contact}, rigid / spring / spring-damper), the tangential snap to \
             y_D and its tracking along y."
        ),
        "position-error" => format!(
            "Position errors (desired − actual), the error rows of the table above; the \
             tangential error settles below {} mm at {}.",
            SETTLE_TOLERANCE * 1e3,
            per_arm(fd, |l| l
                .facts
                .tangential_settle
                .map_or_else(|| "never".to_owned(), |t| format!("{t:.3} s")))
        ),
        "velocity" => format!(
            "Tip velocity against the desired one: the approach (largest normal speed \
             before contact {} m/s) and the tangential snap (fastest vy {} m/s).",
            per_arm(fd, |l| format!("{:.4}", l.facts.approach_speed)),
            per_arm(fd, |l| format!("{:.4}", l.facts.snap_speed))
        ),
        "velocity-error" => {
            "Velocity errors (desired − actual), the error rows of the table above.".to_owned()
        }
        "force" if touches => format!(
            "Measured contact force f (blue) and task-space force J⁻ᵀτ (orange) against f_D: \
             the top row is the whole run; {zoom}, where f's impact and settling show."
        ),
        "force" => "Measured contact force f (blue) and task-space force J⁻ᵀτ (orange) against \
                    f_D: no tip touches the wall, so f stays zero."
            .to_owned(),
        "force-error" if touches => format!(
            "Force errors f_D − f and f_D − J⁻ᵀτ, the error rows of the table above; {zoom}."
        ),
        "force-error" => "Force errors f_D − f and f_D − J⁻ᵀτ: without contact f_D − f is f_D \
                          throughout."
            .to_owned(),
        "torque" => "Commanded joint torques τ1 and τ2, the signals of the table above: its \
                     max and min are the highest and lowest points here."
            .to_owned(),
        other => format!("Figure {other}."),
    }
}

/// Writes `fd`'s figure of `kind` inline with its caption, if it was drawn.
fn figure(o: &mut String, fd: &FamilyData, figures: &FigureList, kind: &str) {
    let file = format!("figures/{}-{kind}.svg", family_slug(fd.family));
    let Some((path, title)) = figures
        .iter()
        .filter(|(f, _)| *f == fd.family)
        .flat_map(|(_, list)| list)
        .find(|(p, _)| *p == file)
    else {
        return;
    };
    let _ = writeln!(o, "![{title}]({path})\n\n*{}*\n", caption(fd, kind));
}

fn cell(stats: Option<Stats>, i: usize) -> String {
    match stats {
        Some(s) => fmt_value(s.as_array()[i]),
        None => "not run".to_owned(),
    }
}

/// One statistics table; with `paper`, each statistic as "ours | paper".
fn stats_table(
    o: &mut String,
    fd: &FamilyData,
    q: Quantity,
    source: ForceSource,
    paper: Option<&PaperTable>,
) {
    if paper.is_some() {
        let _ = writeln!(
            o,
            "| Variable | Max (ours) | Max (paper) | Min (ours) | Min (paper) | Mean (ours) | Mean (paper) | Std (ours) | Std (paper) |\n|---|---:|---:|---:|---:|---:|---:|---:|---:|"
        );
    } else {
        let _ = writeln!(
            o,
            "| Variable | Max | Min | Mean | Std |\n|---|---:|---:|---:|---:|"
        );
    }
    for row in rows(q) {
        let ours = fd.stats(&row, source);
        let _ = write!(o, "| {} |", row.label);
        for i in 0..4 {
            let _ = write!(o, " {} |", cell(ours, i));
            if let Some(p) = paper {
                let theirs = p
                    .row(&row.label)
                    .map(|v| format!("{:.4}", v[i]))
                    .unwrap_or_else(|| "—".to_owned());
                let _ = write!(o, " {theirs} |");
            }
        }
        o.push('\n');
    }
    o.push('\n');
}

/// How many of our statistics are within 10 % of the paper's, and the largest
/// deviations (judged against 1 % of the paper row's range near zero).
fn agreement(fd: &FamilyData, q: Quantity, source: ForceSource, p: &PaperTable) -> String {
    let mut within = 0;
    let mut total = 0;
    let mut worst: Vec<(f64, String)> = Vec::new();
    for row in rows(q) {
        let (Some(ours), Some(theirs)) = (fd.stats(&row, source), p.row(&row.label)) else {
            continue;
        };
        let floor = NOISE_FLOOR * (theirs[0] - theirs[1]).abs();
        for i in 0..4 {
            let (a, b) = (ours.as_array()[i], theirs[i]);
            if b == 0.0 && a.abs() < 5e-5 {
                within += 1;
                total += 1;
                continue;
            }
            let dev = relative_change(b, a, floor.max(5e-5));
            total += 1;
            if dev.abs() <= 10.0 {
                within += 1;
            }
            worst.push((
                dev.abs(),
                format!(
                    "{} {} ({} vs {:.4})",
                    row.label,
                    STAT_NAMES[i].to_lowercase(),
                    fmt_value(a),
                    b
                ),
            ));
        }
    }
    worst.sort_by(|a, b| b.0.total_cmp(&a.0));
    let list: Vec<String> = worst.iter().take(3).map(|w| w.1.clone()).collect();
    format!(
        "{within} of {total} statistics are within 10 % of the paper's; the largest \
         differences are {}.",
        list.join(", ")
    )
}

fn facts_table(o: &mut String, fd: &FamilyData) {
    let _ = writeln!(
        o,
        "| in our run | rigid | spring | spring-damper |\n|---|---:|---:|---:|"
    );
    let mut line = |name: &str, f: &dyn Fn(&Loaded) -> String| {
        let cells: Vec<String> = fd
            .runs
            .iter()
            .map(|l| l.map(f).unwrap_or_else(|| "not run".to_owned()))
            .collect();
        let _ = writeln!(o, "| {name} | {} |", cells.join(" | "));
    };
    line("first contact (s)", &|l| opt_time(l.facts.first_contact));
    line("time in contact", &|l| {
        format!("{:.1} %", 100.0 * l.facts.contact_fraction)
    });
    line("contact onsets", &|l| l.facts.onsets.to_string());
    line("largest normal speed before contact (m/s)", &|l| {
        format!("{:.4}", l.facts.approach_speed)
    });
    line("largest penetration x − wall.x (mm)", &|l| {
        ms(l.facts.max_penetration)
    });
    line("largest passive compression |s| (mm)", &|l| {
        ms(l.facts.max_compression)
    });
    line(
        &format!(
            "tangential error below {} mm from (s)",
            SETTLE_TOLERANCE * 1e3
        ),
        &|l| opt_time(l.facts.tangential_settle),
    );
    line("fastest tangential snap, min vy (m/s)", &|l| {
        format!("{:.4}", l.facts.snap_speed)
    });
    line("measured fx after first contact, mean ± std (N)", &|l| {
        l.facts
            .fx_after_contact
            .map(|s| format!("{:.3} ± {:.3}", s.mean, s.std))
            .unwrap_or_else(|| "—".to_owned())
    });
    line("measured fx while in contact, mean (N)", &|l| {
        l.facts
            .fx_while_touching
            .map(|m| format!("{m:.3}"))
            .unwrap_or_else(|| "—".to_owned())
    });
    line("tip x, measured fx at the end (m, N)", &|l| {
        format!("{:.5}, {:.3}", l.facts.end_x, l.facts.end_fx)
    });
    o.push('\n');
}

/// One family's tables; the variable family's with the resting-contact study beside them.
fn family_section(
    o: &mut String,
    fd: &FamilyData,
    figures: &FigureList,
    rest_times: &[rest_time::Loaded],
) {
    let family = fd.family;
    let numbers: Vec<&str> = Quantity::ALL
        .iter()
        .filter_map(|&q| paper::table(family, q).map(|t| t.number))
        .collect();
    let _ = writeln!(
        o,
        "## {} (Tables {}–{})\n",
        capitalize(family_title(family)),
        numbers.first().unwrap_or(&"?"),
        numbers.last().unwrap_or(&"?")
    );
    if !fd.any() {
        let _ = writeln!(o, "No run of this family.\n");
        return;
    }
    let _ = writeln!(o, "### What happens in our runs\n");
    facts_table(o, fd);
    let bound = fd
        .runs
        .iter()
        .flatten()
        .next()
        .map(|l| approach_speed_bound(l.scenario, l.run.col(Col::RefFx)[0]))
        .unwrap_or(f64::NAN);
    let _ = writeln!(
        o,
        "With the model-based force rate ḟ = K̂_env ẋ (docs/model.md §4, §9 item 4) the force \
         law commands a_x = (k_NP (f_D − fx) − k_NV K̂_env ẋ) / K̂_env, which in free space \
         drives ẋ towards k_NP f_D / (k_NV K̂_env) = {bound:.4} m/s: that is the approach \
         speed bound in the table above.\n"
    );
    if family == Family::Variable {
        rest_time::section(o, rest_times);
    }
    figure(o, fd, figures, "xy-path");
    for q in Quantity::ALL {
        let p = paper::table(family, q);
        let number = p.map(|t| t.number).unwrap_or("?");
        if q == Quantity::Force {
            for (part, source) in [("a", ForceSource::Measured), ("b", ForceSource::Task)] {
                let _ = writeln!(
                    o,
                    "### Table {number} ({part}): forces, {}\n",
                    source.describe()
                );
                stats_table(o, fd, q, source, p);
            }
        } else {
            let _ = writeln!(o, "### Table {number}: {}\n", q.plural());
            stats_table(o, fd, q, ForceSource::Measured, p);
        }
        let _ = writeln!(o, "{}\n", discussion(fd, q));
        if let Some(p) = p {
            let source = if q == Quantity::Force {
                ForceSource::Task
            } else {
                ForceSource::Measured
            };
            let _ = writeln!(
                o,
                "Agreement{}: {}\n",
                if q == Quantity::Force { " of (b)" } else { "" },
                agreement(fd, q, source, p)
            );
        }
        for kind in figure_kinds(q) {
            figure(o, fd, figures, kind);
        }
    }
}

fn table_xiii_section(o: &mut String, runs: &Runs) {
    let _ = writeln!(
        o,
        "## Table XIII: spring-damper against rigid\n\n\
         Percentage change of a standard deviation from the rigid to the spring-damper arm \
         (negative = the spring-damper reduces it). The paper's last row prints 4.9703 → \
         5.5272 (+11.2 %), which is Table XII's joint-1 torque std (FAFJT, TAFJT), not a \
         force error; its Table XI gives the tangential force-error std as 8.2559 → 9.2690 \
         (+12.3 %), used here (docs/model.md §9 item 8). Force rows are given for both forces; \
         the paper's tangential force is the task-space one.\n"
    );
    let _ = writeln!(
        o,
        "| Environment | Metric | Rigid (ours) | Rigid (paper) | Spring-damper (ours) | Spring-damper (paper) | Change (ours) | Change (paper) |\n|---|---|---:|---:|---:|---:|---:|---:|"
    );
    for r in paper::TABLE_XIII {
        let fd = runs.family(r.family);
        let sources: &[ForceSource] = if r.quantity == Quantity::Force {
            &[ForceSource::Measured, ForceSource::Task]
        } else {
            &[ForceSource::Measured]
        };
        for &source in sources {
            let a = stat(&fd, r.rigid_row, r.quantity, source);
            let b = stat(&fd, &r.spring_damper_row(), r.quantity, source);
            let change = match (a, b) {
                (Some(a), Some(b)) => match percent_change(a.std, b.std) {
                    Some(c) => fmt_percent(c),
                    None => format!("n/a ({} → {})", fmt_value(a.std), fmt_value(b.std)),
                },
                _ => "not run".to_owned(),
            };
            let metric = if r.quantity == Quantity::Force {
                format!("{} ({})", r.metric, source.tag())
            } else {
                r.metric.to_owned()
            };
            let paper_cells = match r.corrected {
                Some(c) => [
                    format!("{:.4} (printed {:.4})", c[0], r.printed[0]),
                    format!("{:.4} (printed {:.4})", c[1], r.printed[1]),
                    format!("{:+.1} % (printed {:+.1} %)", c[2], r.printed[2]),
                ],
                None => [
                    format!("{:.4}", r.printed[0]),
                    format!("{:.4}", r.printed[1]),
                    format!("{:+.1} %", r.printed[2]),
                ],
            };
            let _ = writeln!(
                o,
                "| {} | {metric} | {} | {} | {} | {} | {change} | {} |",
                capitalize(family_slug(r.family)),
                v4(a, |s| s.std),
                paper_cells[0],
                v4(b, |s| s.std),
                paper_cells[1],
                paper_cells[2],
            );
        }
    }
    // Signs: the measured force for the normal rows, the task-space force for the
    // tangential ones (the paper's tangential force is the latter).
    let (mut agree, mut total, mut differ) = (0, 0, Vec::new());
    for r in paper::TABLE_XIII {
        let fd = runs.family(r.family);
        let source = if r.rigid_row.contains("TD") {
            ForceSource::Task
        } else {
            ForceSource::Measured
        };
        let paper_change = r.corrected.map_or(r.printed[2], |c| c[2]);
        let ours = stat(&fd, r.rigid_row, r.quantity, source)
            .zip(stat(&fd, &r.spring_damper_row(), r.quantity, source))
            .and_then(|(a, b)| percent_change(a.std, b.std));
        if let Some(c) = ours {
            total += 1;
            if c.signum() == paper_change.signum() {
                agree += 1;
            } else {
                differ.push(format!(
                    "{} {} {} (paper {paper_change:+.1} %)",
                    family_slug(r.family),
                    r.metric.to_lowercase(),
                    fmt_percent(c)
                ));
            }
        }
    }
    if total > 0 {
        let _ = write!(
            o,
            "\nTaking the measured force for the normal rows and the task-space force for \
             the tangential ones, our change has the paper's sign in {agree} of {total} rows"
        );
        if differ.is_empty() {
            let _ = write!(o, ".");
        } else {
            let _ = write!(o, "; it differs in: {}.", differ.join("; "));
        }
        let fixed = runs.family(Family::Fixed);
        if let (Some(r), Some(t)) = (fixed.runs[0], fixed.runs[2]) {
            let _ = write!(
                o,
                " In the fixed runs both tips reach the wall at t = {} and {} s, after the \
                 same free-space approach ({:.0} % of the run): the tool is relaxed then \
                 and the controller sees only the wrist, so the normal position and velocity \
                 statistics, which that approach dominates, can hardly depend on the tool.",
                opt_time(r.facts.first_contact),
                opt_time(t.facts.first_contact),
                100.0 * r.facts.first_contact.unwrap_or(r.scenario.stop_time)
                    / r.scenario.stop_time
            );
        }
        let _ = writeln!(o, "\n");
    } else {
        o.push('\n');
    }
}

fn published_gains_section(o: &mut String, fd: &FamilyData, figures: &FigureList) {
    let _ = writeln!(
        o,
        "## Variable environment with the published variable-case gains\n"
    );
    let Some(any) = fd.runs.iter().flatten().next() else {
        let _ = writeln!(o, "Not run.\n");
        return;
    };
    let sc = any.scenario;
    let k_np = setting(sc, "controller", "gain.kNP", 1e7);
    let k_nv = setting(sc, "controller", "gain.kNV", 1e3);
    let k_env = setting(sc, "controller", "kEnv", 1e6);
    let f_d = any.run.col(Col::RefFx)[0];
    let a0 = k_np * f_d / k_env;
    let stop = sc.stop_time;
    // ẍ = a0 − c ẋ from rest: x(t) = a0/c² (c t − 1 + e^{−c t}).
    let c = k_nv;
    let travel = if c > 0.0 {
        a0 / (c * c) * (c * stop - 1.0 + (-c * stop).exp())
    } else {
        0.5 * a0 * stop * stop
    };
    let gap = any.run.col(Col::RefX)[0] - any.facts.start.0;
    let _ = writeln!(
        o,
        "The paper's Table II lists k_NP = {k_np}, k_NV = {k_nv} for the variable case. With \
         them the normal command in free space is a_x = (k_NP f_D − k_NV K̂_env ẋ) / K̂_env \
         = {a0:.1e} − {k_nv} ẋ m/s²: from rest the tip would cover {:.1} mm of the \
         {:.1} mm gap in {stop} s, and never touch the wall, yet the paper's Tables IX–XII \
         show contact (FANDPT max 0.5201 m, FANDFT max 55.1 N). So our Tables IX–XII use \
         the fixed-case gains, with which the force statistics come close to the paper's \
         Table XI, and the published gains get these runs of their own (docs/model.md §9 \
         item 7). They confirm it: largest normal travel {} mm (rigid / spring / \
         spring-damper; a little more than from rest because of what the tangential snap \
         adds through sample and hold, see the communication-step section), first contact \
         {}, time in contact {}.\n",
        1e3 * travel,
        1e3 * gap,
        per_arm(fd, |l| format!("{:.1}", 1e3 * l.facts.normal_travel)),
        per_arm(fd, |l| opt_time(l.facts.first_contact)),
        per_arm(fd, |l| format!("{:.1} %", 100.0 * l.facts.contact_fraction)),
    );
    facts_table(o, fd);
    figure(o, fd, figures, "xy-path");
    for q in Quantity::ALL {
        let cf = paper::table(Family::Variable, q)
            .map(|t| format!(" (cf. Table {})", t.number))
            .unwrap_or_default();
        if q == Quantity::Force {
            for (part, source) in [("a", ForceSource::Measured), ("b", ForceSource::Task)] {
                let _ = writeln!(o, "### Forces ({part}), {}{cf}\n", source.describe());
                stats_table(o, fd, q, source, None);
            }
        } else {
            let _ = writeln!(o, "### {}{cf}\n", capitalize(q.plural()));
            stats_table(o, fd, q, ForceSource::Measured, None);
        }
        for kind in figure_kinds(q) {
            figure(o, fd, figures, kind);
        }
    }
}

fn paper_notes_section(o: &mut String) {
    let _ = writeln!(
        o,
        "## Notes on the paper's tables\n\n\
         Besides Table XIII's last row (docs/model.md §9 item 8) and the published \
         variable-case gains (§9 item 7):\n"
    );
    for note in paper_notes() {
        let _ = writeln!(o, "- {note}");
    }
    o.push('\n');
}

/// Observations on the paper's tables: checks computed from the transcribed values,
/// then the ones that need reading the text.
pub(crate) fn paper_notes() -> Vec<String> {
    let mut notes = consistency_violations();
    if notes.is_empty() {
        notes.push(
            "Internally the tables are consistent where they must be: for every arm the \
             normal errors are the desired constant minus the actual values (max ↔ min, \
             mean, equal std), the tangential force errors are the negated forces, and the \
             tangential error means are the desired mean minus the actual mean, all within \
             the four-decimal rounding; Table XIII's first seven rows match Tables V–XII."
                .to_owned(),
        );
    }
    notes.extend(identical_spring_entries());
    notes.extend([
        "The fixed-case normal force never drops below 9.0895 N (FANDFT min) for the rigid \
         arm, nor below 0.8984 N in the variable case, although every tip starts 0.135 m \
         from the wall (FANDPT min 0.3649 m, NDDP 0.5 m): a contact force is zero in free \
         space, so the paper's normal \"force trajectory\" is not the contact force over \
         the whole run, or its tips touch something from t = 0."
            .to_owned(),
        "In the fixed case the rigid and spring-damper tips never pass x = 0.4913 and \
         0.4888 m (FANDPE and TANDPE min +0.0087 and +0.0112 m), yet the force means are \
         about 10 N; the spring tip does pass the wall plane (SANDPT max 0.5152 m). A \
         contact geometry offset (e.g. a contact sphere of about 1 cm) that the paper does \
         not describe would explain both."
            .to_owned(),
        "Fixed case, tangential reference: TDDP max 0.0038 m and TDDV max 0.0044 m/s over \
         the 2 s do not fit Eq. (36) (jerk 0.005 m/s³ and acceleration 0.01 m/s² give a \
         first jerk phase of 2 s, y(2 s) = 0.0067 m, ẏ(2 s) = 0.01 m/s), nor each other: in \
         a jerk phase from rest y = ẏ t / 3, so ẏ ≤ 0.0044 m/s allows y ≤ 0.0029 m at \
         t = 2 s."
            .to_owned(),
        "Text against tables: the fixed-environment torque discussion and Fig. 10's caption \
         give the rigid arm a peak of 574 N·m, but 574.1931 is SAFJT (the spring arm); the \
         rigid arm's FAFJT max is 247.1739. Fig. 4's caption has the spring-damper tip at \
         ~0.3 m tangential within 1 s, but the tangential reference stays below 0.0038 m \
         in the fixed runs (TDDP). Fig. 13's \"variances halved to 0.025 m\" is a std \
         reduction of 19 % (0.0311 → 0.0251, variance −35 %)."
            .to_owned(),
    ]);
    notes
}

/// Checks the relations that Tables V–XII must satisfy between their rows, and that
/// Table XIII's first seven rows are the tables' values; returns what fails.
pub(crate) fn consistency_violations() -> Vec<String> {
    const TOL: f64 = 1.5e-4;
    let mut out = Vec::new();
    for t in paper::TABLES {
        if t.quantity == Quantity::Torque {
            continue;
        }
        let letter = match t.quantity {
            Quantity::Position => 'P',
            Quantity::Velocity => 'V',
            _ => 'F',
        };
        for arm in ['F', 'S', 'T'] {
            for axis in ['N', 'T'] {
                let actual = t.row(&format!("{arm}A{axis}D{letter}T"));
                let error = t.row(&format!("{arm}A{axis}D{letter}E"));
                let desired = t.row(&format!("{axis}DD{letter}"));
                let (Some(a), Some(e), Some(d)) = (actual, error, desired) else {
                    out.push(format!("Table {}: a row of arm {arm} is missing", t.number));
                    continue;
                };
                let constant = d[0] == d[1];
                let mut check = |what: &str, got: f64, want: f64| {
                    if (got - want).abs() > TOL {
                        out.push(format!(
                            "Table {}: {arm}A{axis}D{letter}E {what} is {got:.4}, but the \
                             desired value minus {arm}A{axis}D{letter}T gives {want:.4}",
                            t.number
                        ));
                    }
                };
                if constant {
                    check("max", e[0], d[0] - a[1]);
                    check("min", e[1], d[0] - a[0]);
                    check("std", e[3], a[3]);
                }
                check("mean", e[2], d[2] - a[2]);
            }
        }
    }
    for r in paper::TABLE_XIII.iter().filter(|r| r.corrected.is_none()) {
        let Some(t) = paper::table(r.family, r.quantity) else {
            continue;
        };
        let (Some(a), Some(b)) = (t.row(r.rigid_row), t.row(&r.spring_damper_row())) else {
            continue;
        };
        let change = 100.0 * (b[3] - a[3]) / a[3];
        if a[3] != r.printed[0] || b[3] != r.printed[1] || (change - r.printed[2]).abs() > 0.051 {
            out.push(format!(
                "Table XIII \"{}\" ({:?}) prints {} → {} ({:+.1} %), Table {} gives {} → {} \
                 ({change:+.1} %)",
                r.metric, r.family, r.printed[0], r.printed[1], r.printed[2], t.number, a[3], b[3]
            ));
        }
    }
    out
}

/// Entries where the spring and spring-damper arms print exactly the same extreme while
/// the other statistics of the two rows differ: possible copy errors, or the same
/// transient before the passive elements differ.
fn identical_spring_entries() -> Option<String> {
    let mut found = Vec::new();
    // Positions are left out: every arm starts at the same place, so equal extremes
    // there are the initial values.
    for t in paper::TABLES
        .iter()
        .filter(|t| t.quantity != Quantity::Position)
    {
        // Error rows repeat their force's extremes shifted by the desired value: left out.
        for (label, s) in t
            .rows
            .iter()
            .filter(|(l, _)| l.starts_with('S') && l.ends_with('T'))
        {
            let Some(tt) = t.row(&format!("T{}", &label[1..])) else {
                continue;
            };
            for i in 0..2 {
                if s[i] == tt[i] && s[i] != 0.0 {
                    found.push(format!(
                        "Table {} {} {label}/T{} = {:.4}",
                        t.number,
                        STAT_NAMES[i].to_lowercase(),
                        &label[1..],
                        s[i]
                    ));
                }
            }
        }
    }
    (!found.is_empty()).then(|| {
        format!(
            "The spring and spring-damper arms print identical extremes in several rows \
             whose other statistics differ: {}. Identical minima would be plausible if \
             they came from the same transient before the damper acts, but the two arms' \
             velocities and positions already differ then (e.g. Table VI SATDVT min \
             −2.9723 vs TATDVT −2.8735), so these may be copy errors.",
            found.join("; ")
        )
    })
}
