//! The step-control driver on a closed-form fake (an oscillator split in two), the PI
//! controller, the error norm and the parsing of an event.

use super::controller::{Controller, SAFETY, SHRINK_MIN, error_norm};
use super::drive::{Counts, Coupled, Grid, Stepped, drive};
use super::settings::{Event, StepControl};
use crate::MasterError;
use crate::observer::Flow;
use crate::system::Termination;

/// x'' = −x split in two as a co-simulation: "a" integrates x' = v with v held, "b"
/// integrates v' = −x with x held, each exactly, so the coupling is the only error
/// (explicit Euler in effect, a local error ∝ h²). "b" discards steps longer than
/// `discard_above`; the watched output is `watch(t, x)`.
struct Oscillator {
    x: f64,
    v: f64,
    held: (f64, f64),
    t: f64,
    saved: Option<(f64, f64, (f64, f64), f64)>,
    signals: [f64; 2],
    discard_above: f64,
    watch: fn(f64, f64) -> f64,
    rows: Vec<f64>,
    /// Every step taken (t, h), discarded ones included.
    steps: Vec<(f64, f64)>,
    /// The output instants from which the fake's observer says stop.
    stop_from: f64,
    /// "b" asks to end the run from a step that would pass this time (its last
    /// successful time the step's start).
    terminate_after: f64,
    /// The rows handed at a terminate request.
    terminated_rows: Vec<f64>,
}

impl Oscillator {
    fn new() -> Oscillator {
        Oscillator {
            x: 1.0,
            v: 0.0,
            held: (0.0, 0.0),
            t: 0.0,
            saved: None,
            signals: [0.0; 2],
            discard_above: f64::INFINITY,
            watch: |_, x| x,
            rows: Vec::new(),
            steps: Vec::new(),
            stop_from: f64::INFINITY,
            terminate_after: f64::INFINITY,
            terminated_rows: Vec::new(),
        }
    }
}

impl Coupled for Oscillator {
    fn save(&mut self, t: f64) -> Result<(), MasterError> {
        assert!(
            (t - self.t).abs() <= 1e-12,
            "saved at {t}, the fake is at {}",
            self.t
        );
        self.saved = Some((self.x, self.v, self.held, self.t));
        Ok(())
    }

    fn restore(&mut self, _t: f64) -> Result<(), MasterError> {
        (self.x, self.v, self.held, self.t) = self.saved.expect("a saved state");
        Ok(())
    }

    fn step(&mut self, t: f64, h: f64) -> Result<Stepped, MasterError> {
        assert!(
            (t - self.t).abs() <= 1e-12,
            "step from {t}, the fake is at {}",
            self.t
        );
        assert!(h > 0.0);
        self.steps.push((t, h));
        if t + h > self.terminate_after {
            return Ok(Stepped::Terminated(Termination {
                component: "b".to_owned(),
                time: t,
            }));
        }
        if h > self.discard_above {
            return Ok(Stepped::Discarded(format!(
                "b answered fmi2Discard to the step from t = {t} by {h} s"
            )));
        }
        self.x += self.held.0 * h;
        self.v -= self.held.1 * h;
        self.t = t + h;
        Ok(Stepped::Done)
    }

    fn settle(&mut self, _t: f64) -> Result<&[f64], MasterError> {
        self.held = (self.v, self.x);
        self.signals = [self.x, self.v];
        Ok(&self.signals)
    }

    fn event_value(&mut self, t: f64) -> Result<f64, MasterError> {
        Ok((self.watch)(t, self.x))
    }

    fn output(&mut self, t: f64) -> Result<Flow, MasterError> {
        assert!(
            (t - self.t).abs() <= 1e-12,
            "row at {t}, the fake is at {}",
            self.t
        );
        self.rows.push(t);
        Ok(if t >= self.stop_from {
            Flow::Stop
        } else {
            Flow::Continue
        })
    }

    fn terminated(&mut self, end: &Termination) -> Result<(), MasterError> {
        self.terminated_rows.push(end.time);
        Ok(())
    }

    fn signal_name(&self, i: usize) -> String {
        ["a.x", "b.v"][i].to_owned()
    }
}

fn grid(stop: f64, interval: f64) -> Grid {
    Grid {
        start: 0.0,
        stop,
        interval,
    }
}

fn drive_fake(
    fake: &mut Oscillator,
    control: &StepControl,
    grid: Grid,
) -> Result<Counts, MasterError> {
    drive(fake, control, grid, 0.05)
}

#[test]
fn the_controlled_oscillator_follows_its_exact_solution_closer_at_a_tighter_tolerance() {
    let mut errors = Vec::new();
    for tolerance in [1e-5, 1e-7] {
        let mut fake = Oscillator::new();
        let counts =
            drive_fake(&mut fake, &StepControl::new(tolerance), grid(2.0, 0.1)).expect("runs");
        let error = (fake.x - 2.0_f64.cos())
            .abs()
            .max((fake.v + 2.0_f64.sin()).abs());
        assert!(counts.rejected * 10 < counts.accepted, "{counts:?}");
        errors.push((error, counts.accepted));
    }
    // Explicit Euler under a local tolerance: global error ∝ h ∝ √tol.
    assert!(errors[0].0 < 1e-2, "{errors:?}");
    assert!(errors[1].0 < errors[0].0 / 5.0, "{errors:?}");
    assert!(errors[1].1 > 5 * errors[0].1, "{errors:?}");
}

#[test]
fn rows_land_on_the_grid_and_no_step_crosses_a_grid_point() {
    for (stop, interval) in [(2.0, 0.1), (0.25, 0.1), (1.0, 0.003)] {
        let mut fake = Oscillator::new();
        drive_fake(&mut fake, &StepControl::new(1e-6), grid(stop, interval)).expect("runs");
        let expected: Vec<f64> = (0..)
            .map(|k| k as f64 * interval)
            .take_while(|&t| t <= stop * (1.0 + 1e-12))
            .collect();
        assert_eq!(fake.rows, expected, "stop {stop}, interval {interval}");
        assert_eq!(fake.t, stop, "the run ends at the stop time");
        for &(t, h) in &fake.steps {
            for &g in &expected {
                assert!(
                    !(t < g && g < t + h - 1e-12),
                    "the step from {t} by {h} crosses the grid point {g}"
                );
            }
        }
    }
}

#[test]
fn a_discarded_step_is_rolled_back_and_retried_shorter() {
    let mut fake = Oscillator::new();
    fake.discard_above = 4e-3;
    let counts = drive_fake(&mut fake, &StepControl::new(1e-4), grid(1.0, 0.1)).expect("runs");
    assert!(counts.discarded > 0, "{counts:?}");
    assert_eq!(fake.t, 1.0);
    // The first step (0.05) is discarded, the retry of half of it too, and so on.
    assert_eq!(fake.steps[0], (0.0, 0.05));
    assert_eq!(fake.steps[1], (0.0, 0.025));
    assert!((fake.x - 1.0_f64.cos()).abs() < 1e-2, "x = {}", fake.x);
}

#[test]
fn a_discard_at_the_minimum_step_fails_naming_the_fmu() {
    let mut fake = Oscillator::new();
    fake.discard_above = 0.0;
    let control = StepControl {
        min_step: 1e-6,
        ..StepControl::new(1e-4)
    };
    let e = drive_fake(&mut fake, &control, grid(1.0, 0.1))
        .unwrap_err()
        .0;
    assert!(e.contains("b answered fmi2Discard"), "{e}");
    assert!(e.contains("--min-step"), "{e}");
    assert!(e.contains("from t = 0"), "{e}");
}

#[test]
fn a_tolerance_missed_at_the_minimum_step_fails_naming_the_signal() {
    let mut fake = Oscillator::new();
    let control = StepControl {
        min_step: 0.01,
        max_step: 0.01,
        ..StepControl::new(1e-12)
    };
    let e = drive_fake(&mut fake, &control, grid(1.0, 0.1))
        .unwrap_err()
        .0;
    assert!(e.contains("minimum step 0.01"), "{e}");
    assert!(e.contains("a.x") || e.contains("b.v"), "{e}");
}

#[test]
fn a_minimum_step_longer_than_the_run_takes_the_run_in_one_step() {
    let mut fake = Oscillator::new();
    let control = StepControl {
        min_step: 5.0,
        ..StepControl::new(1.0)
    };
    let counts = drive_fake(&mut fake, &control, grid(0.25, 1.0)).expect("runs");
    assert_eq!(counts.accepted, 1);
    assert_eq!(fake.rows, vec![0.0]);
    assert_eq!(fake.t, 0.25);
}

fn with_event(tolerance: f64, event_tolerance: f64) -> StepControl {
    StepControl {
        event: Some(Event {
            component: "a".to_owned(),
            output: "x".to_owned(),
            tolerance: event_tolerance,
        }),
        ..StepControl::new(tolerance)
    }
}

#[test]
fn a_step_ends_just_after_each_zero_of_the_watched_output() {
    // A zero known exactly: the output t − 0.3217, through the located steps.
    let mut fake = Oscillator::new();
    fake.watch = |t, _| t - 0.3217;
    let counts = drive_fake(&mut fake, &with_event(1e-5, 1e-7), grid(1.0, 0.1)).unwrap();
    assert_eq!(counts.events.len(), 1, "{counts:?}");
    let late = counts.events[0] - 0.3217;
    assert!(
        (0.0..=1e-7).contains(&late),
        "the step ends {late} s after the zero"
    );
    assert!(counts.locating > 0 && counts.locating < 40, "{counts:?}");
    // The oscillator's own zeros (near π/2 and 3π/2): each step lands on the
    // co-simulated x's sign change, x at most a velocity times 1e-7 past zero.
    let mut fake = Oscillator::new();
    let counts = drive_fake(&mut fake, &with_event(1e-7, 1e-7), grid(5.0, 0.1)).unwrap();
    assert_eq!(counts.events.len(), 2, "{counts:?}");
    for (event, zero) in counts.events.iter().zip([0.5, 1.5]) {
        let zero = zero * std::f64::consts::PI;
        assert!(
            (event - zero).abs() < 1e-3,
            "event at {event}, zero at {zero}"
        );
    }
}

#[test]
fn without_an_event_nothing_is_located() {
    let mut fake = Oscillator::new();
    let counts = drive_fake(&mut fake, &StepControl::new(1e-6), grid(5.0, 0.1)).unwrap();
    assert!(
        counts.events.is_empty() && counts.locating == 0,
        "{counts:?}"
    );
}

#[test]
fn the_controller_grows_at_most_fourfold_and_not_right_after_a_rejection() {
    let mut c = Controller::new();
    assert_eq!(c.accepted(1e-3, 1e-12), 4e-3);
    let retry = c.rejected(1e-3, 4.0);
    assert!((retry - 1e-3 * SAFETY / 2.0).abs() < 1e-15, "{retry}");
    assert_eq!(c.rejected(1e-3, 1e6), 1e-3 * SHRINK_MIN);
    assert_eq!(c.rejected(1e-3, f64::NAN), 1e-3 * SHRINK_MIN);
    assert!(
        c.accepted(1e-3, 1e-12) <= 1e-3,
        "no growth after a rejection"
    );
    assert!(
        c.accepted(1e-3, 1e-12) > 1e-3,
        "growth again after an acceptance"
    );
    // An error just within the tolerance shrinks the next step a little.
    let mut c = Controller::new();
    c.accepted(1e-3, 0.5);
    let next = c.accepted(1e-3, 1.0);
    assert!(next < 1e-3 && next > 0.5e-3, "{next}");
}

#[test]
fn the_error_norm_scales_each_signal_and_names_the_worst() {
    let (e, i) = error_norm(&[1.0, 10.0], &[1.0 + 2e-6, 10.0 + 1e-5], 1e-6);
    assert!((e - 1.0).abs() < 1e-3, "{e}");
    assert_eq!(i, 0);
    assert_eq!(
        error_norm(&[0.0, 1.0], &[0.0, f64::NAN], 1e-6),
        (f64::INFINITY, 1)
    );
    assert_eq!(error_norm(&[], &[], 1e-6), (0.0, 0));
}

#[test]
fn an_event_is_parsed_as_component_and_output() {
    let e = Event::parse("environment.penetration").unwrap();
    assert_eq!(
        (e.component.as_str(), e.output.as_str()),
        ("environment", "penetration")
    );
    let e = Event::parse("robot.event.inContact").unwrap();
    assert_eq!(e.output, "event.inContact");
    for bad in ["penetration", ".x", "robot."] {
        let e = Event::parse(bad).unwrap_err().0;
        assert!(e.contains(bad) && e.contains("COMPONENT.OUTPUT"), "{e}");
    }
}
#[test]
fn an_observer_that_says_stop_ends_the_run_at_that_output_instant() {
    let mut fake = Oscillator::new();
    fake.stop_from = 0.3;
    let counts = drive_fake(&mut fake, &StepControl::new(1e-6), grid(2.0, 0.1)).unwrap();
    let stopped = counts.stopped_at.expect("stopped");
    assert!((stopped - 0.3).abs() < 1e-12, "{stopped}");
    assert_eq!(fake.rows.len(), 4, "{:?}", fake.rows);
    // No step is taken after the instant the observer stopped at.
    assert!(
        (fake.t - stopped).abs() < 1e-12,
        "the fake is at {}",
        fake.t
    );
    // Stopped at the first instant: no step at all.
    let mut fake = Oscillator::new();
    fake.stop_from = 0.0;
    let counts = drive_fake(&mut fake, &StepControl::new(1e-6), grid(2.0, 0.1)).unwrap();
    assert_eq!((counts.stopped_at, counts.accepted), (Some(0.0), 0));
    assert!(fake.steps.is_empty());
}

#[test]
fn a_terminate_request_ends_the_run_at_the_last_successful_time_with_its_row() {
    let mut fake = Oscillator::new();
    fake.terminate_after = 0.42;
    let counts = drive_fake(&mut fake, &StepControl::new(1e-5), grid(1.0, 0.1)).expect("runs");
    let end = counts.terminated.clone().expect("the request is kept");
    assert_eq!(end.component, "b");
    assert!(end.time <= 0.42 && end.time > 0.3, "{end:?}");
    assert_eq!(fake.terminated_rows, vec![end.time]);
    // The grid's rows up to the request, then no step: the run is over.
    assert_eq!(*fake.rows.last().unwrap(), 0.4);
    assert_eq!(fake.steps.last().unwrap().0, end.time);
    assert_eq!(
        counts.discarded, 0,
        "a terminate request is no discard: {counts:?}"
    );
}
