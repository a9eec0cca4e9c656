//! The zoomed rows on a made-up run whose contact and forces are known: 3 s at 1 ms,
//! contact from 1 s, a −300 N task-space swing at the impact and the measured force at
//! 10 N ± 0.2 after it.

use super::*;
use cosim_engine::csv::Table;

fn run() -> Run {
    let time: Vec<f64> = (0..=3000).map(|i| i as f64 * 1e-3).collect();
    let in_contact = |t: f64| t >= 1.0;
    let fx: Vec<f64> = time
        .iter()
        .map(|&t| {
            if in_contact(t) {
                10.0 + 0.2 * (20.0 * t).sin()
            } else {
                0.0
            }
        })
        .collect();
    let task: Vec<f64> = time
        .iter()
        .map(|&t| {
            if (1.0..1.01).contains(&t) {
                -300.0
            } else {
                13.0
            }
        })
        .collect();
    let columns = Col::ALL
        .iter()
        .map(|c| match c {
            Col::SensorFx => fx.clone(),
            Col::TaskFx => task.clone(),
            Col::RefFx => vec![10.0; time.len()],
            Col::InContact => time
                .iter()
                .map(|&t| f64::from(u8::from(in_contact(t))))
                .collect(),
            _ => vec![0.0; time.len()],
        })
        .collect();
    let table = Table {
        headers: Col::ALL.iter().map(|c| c.name().to_owned()).collect(),
        time,
        columns,
    };
    Run::from_table(table, "made up").unwrap()
}

fn force_rows(regulation: bool, run: &Run) -> Vec<Row> {
    let family = FamilyRuns {
        slug: "t",
        title: "test",
        first_paper_figure: None,
        regulation,
        runs: [Some(run), None, None],
    };
    zoomed_rows(
        &family,
        ("normal x", "f_x (N)"),
        ("tangential y", "f_y (N)"),
        true,
        Zoomed {
            signals: &[1, 2],
            others: "J⁻ᵀτ",
        },
    )
}

fn signals(run: &Run) -> Vec<(Vec<f64>, Style)> {
    vec![
        series(run.col(Col::TaskFx), SECOND),
        series(run.col(Col::SensorFx), ACTUAL),
        series(run.col(Col::RefFx), DESIRED),
    ]
}

#[test]
fn the_contact_window_shows_the_measured_force_and_cuts_the_swing() {
    let run = run();
    let rows = force_rows(false, &run);
    let windows: Vec<Window> = rows.iter().map(|r| r.window).collect();
    assert_eq!(windows, [Window::Whole, Window::Contact, Window::Whole]);
    let (panel, cut) = window_panel(&run, &rows[1], signals(&run)).unwrap();
    assert_eq!(panel.x.range, Some((0.95, 1.3)));
    let (lo, hi) = panel.y.range.unwrap();
    // From 0 N before contact to 10.2 N, padded: the −300 N swing is cut, and said so.
    assert!(lo < 0.0 && lo > -1.0 && hi > 10.2 && hi < 11.0, "{lo} {hi}");
    assert!(cut);
    // Its samples are decimated on their own: all 351 of them kept.
    assert_eq!(panel.lines[1].x.len(), 351);
    // The whole run's row cuts nothing and sets no range.
    let (whole, cut) = window_panel(&run, &rows[0], signals(&run)).unwrap();
    assert!(whole.y.range.is_none() && !cut);
}

#[test]
fn the_regulation_window_shows_at_least_one_and_a_half_newtons_around_f_d() {
    let run = run();
    let rows = force_rows(true, &run);
    assert_eq!(rows[2].window, Window::Regulation { desired: true });
    let (panel, _) = window_panel(&run, &rows[2], signals(&run)).unwrap();
    assert_eq!(panel.x.range, Some((1.3, 3.0)));
    let (lo, hi) = panel.y.range.unwrap();
    let pad = 0.04 * 3.0;
    assert!(
        (lo - (8.5 - pad)).abs() < 1e-9 && (hi - (11.5 + pad)).abs() < 1e-9,
        "{lo} {hi}"
    );
}

#[test]
fn a_family_that_never_touches_gets_no_zoomed_rows() {
    let mut run = run();
    let t = Table {
        headers: Col::ALL.iter().map(|c| c.name().to_owned()).collect(),
        time: run.time.clone(),
        columns: Col::ALL
            .iter()
            .map(|&c| {
                if c == Col::InContact {
                    vec![0.0; run.len()]
                } else {
                    run.col(c).to_vec()
                }
            })
            .collect(),
    };
    run = Run::from_table(t, "untouched").unwrap();
    assert_eq!(force_rows(true, &run).len(), 2);
    assert!(
        window_panel(
            &run,
            &Row {
                window: Window::Contact,
                ..Row::whole("", "", 0)
            },
            signals(&run)
        )
        .is_none()
    );
}
