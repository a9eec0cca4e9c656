//! The report from a made-up study whose answer is known.

use super::*;

fn factor(key: &str, log: bool) -> Factor {
    Factor {
        key: key.into(),
        title: format!("Factor {key}"),
        axis: key.into(),
        display: Display::Ratio,
        log,
        sets: vec![format!("c.{key} = level")],
        neutral: 1.0,
        by_construction: None,
    }
}

/// The rigid tool's force error grows with the level and it diverges at the top level;
/// the spring-damper's is half of it and never diverges; the spring's is the rigid's.
fn study() -> Study {
    let metric = |name: &str| Metric {
        name: name.into(),
        label: name.replace('_', " "),
        unit: "N".into(),
    };
    let levels = [0.1, 1.0, 10.0];
    let sweep = |tool: usize| Sweep {
        environment: 0,
        tool,
        factors: vec![0],
        table: format!("a-{tool}.csv"),
        runs: levels
            .iter()
            .enumerate()
            .map(|(i, &l)| {
                let diverged = tool == 0 && i == 2;
                let scale = if tool == 2 { 0.5 } else { 1.0 };
                Run {
                    point: i,
                    levels: vec![l],
                    metrics: if diverged {
                        vec![f64::NAN; 3]
                    } else {
                        vec![scale * (1.0 + l), 10.0, 0.01]
                    },
                    status: if diverged {
                        Status::Diverged(1.5)
                    } else {
                        Status::Completed
                    },
                    first_contact: None,
                }
            })
            .collect(),
    };
    let cube = |tool: usize| Sweep {
        environment: 0,
        tool,
        factors: vec![0, 1],
        table: format!("lhs-{tool}.csv"),
        runs: (0..6)
            .map(|i| Run {
                point: i,
                levels: vec![0.1 * 10f64.powi(i as i32 % 3), i as f64],
                metrics: vec![if tool == 2 { 1.0 } else { 2.0 }, 10.0, 0.01],
                status: if tool == 0 && i == 5 {
                    Status::Diverged(1.0)
                } else {
                    Status::Completed
                },
                first_contact: None,
            })
            .collect(),
    };
    Study {
        factors: vec![factor("kenv", true), factor("mass", false)],
        metrics: vec![
            metric("force_error_std"),
            metric("peak_impact_force"),
            metric("position_error_std"),
        ],
        environments: vec![Environment {
            key: "fixed".into(),
            title: "fixed wall".into(),
            scenarios: TOOLS.map(|t| format!("fixed-{t}")),
            stop: 2.0,
            scenario_stop: 2.0,
            window: None,
        }],
        baselines: (0..3)
            .map(|tool| Baseline {
                environment: 0,
                tool,
                metrics: vec![if tool == 2 { 1.0 } else { 2.0 }, 10.0, 0.01],
                status: Status::Completed,
                needs: vec![("robot.applied.tau1".into(), 3.0)],
            })
            .collect(),
        sweeps: (0..3).map(sweep).collect(),
        hypercube: (0..3).map(cube).collect(),
        step: 1e-3,
        points: 6,
        seed: 16,
        noise_seeds: vec![],
        command: "cosim robustness --quick".into(),
        quick: true,
        run_seconds: 3.0,
        wall_seconds: 1.0,
    }
}

#[test]
fn the_text_states_what_the_numbers_show() {
    let dir = tempfile::tempdir().unwrap();
    let written = write(dir.path(), &study()).unwrap();
    let report = std::fs::read_to_string(dir.path().join("report.md")).unwrap();
    assert!(report.contains("### Factor kenv"), "{report}");
    // Only the factor that was run one at a time has a paragraph.
    assert!(!report.contains("### Factor mass"), "{report}");
    assert!(
        report.contains("rigid: 1 of 3 runs diverged, at ×10"),
        "{report}"
    );
    assert!(
        report.contains("spring-damper: none of 3 runs diverged"),
        "{report}"
    );
    // force error: spring-damper ×0.5 at both levels where rigid completed; spring ×1.
    assert!(
        report.contains("spring-damper ×0.5 of rigid over the 2 levels where both have a value: the passive DOF helps at every level"),
        "{report}"
    );
    assert!(
        report.contains("spring ×1 of rigid over the 2 levels where both have a value: it does not matter at any level"),
        "{report}"
    );
    // rigid's force error 2.0 at ×1 against its baseline 2.0; the spring-damper's 1 at ×1 too.
    assert!(report.contains("rigid ×1 at ×1"), "{report}");
    assert!(
        report.contains("spring-damper completes 1 of the points where rigid diverges"),
        "{report}"
    );
    assert!(report.contains("| rigid | 0 | 1 of 6 (17 %) |"), "{report}");
    assert!(
        report.contains("the sweep runs took 3 s together"),
        "{report}"
    );
    // The factor changes the rigid tool's force error: not "does not matter".
    assert!(!report.contains("the factor does not matter"), "{report}");
    // One metric figure per factor run and one stability map (kenv × mass).
    let names: Vec<String> = written
        .iter()
        .map(|p| p.file_name().unwrap().to_string_lossy().into_owned())
        .collect();
    assert!(names.contains(&"kenv-fixed.svg".to_owned()), "{names:?}");
    assert!(
        names.contains(&"map-kenv-mass-fixed.svg".to_owned()),
        "{names:?}"
    );
    assert!(report.contains("](figures/kenv-fixed.svg)"));
    // The map: one panel per compliant tool, its points against rigid's at the same
    // point; the spring-damper's force error is half of rigid's at the five points where
    // both complete (blue), rigid diverges at the sixth.
    let all = figures::all(&study());
    let (_, _, map) = all
        .iter()
        .find(|(n, _, _)| n == "map-kenv-mass-fixed.svg")
        .unwrap();
    let titles: Vec<&str> = map.panels.iter().map(|p| p.title.as_str()).collect();
    assert_eq!(
        titles,
        [
            "Spring vs rigid: lower by over 10 % at 0, higher at 0 of 5 points; diverged at 0, rigid at 1",
            "Spring-damper vs rigid: lower by over 10 % at 5, higher at 0 of 5 points; diverged at 0, rigid at 1",
        ]
    );
    let half = map.colour_bar.as_ref().unwrap().scale.colour(0.5);
    let svg = std::fs::read_to_string(dir.path().join("figures/map-kenv-mass-fixed.svg")).unwrap();
    assert_eq!(svg.matches(&format!(r#"fill="{half}""#)).count(), 5);
    assert!(
        svg.contains(r##"stroke="#08306b""##),
        "rigid's divergence is marked"
    );
}

#[test]
fn levels_are_written_in_their_units() {
    assert_eq!(Display::Percent.show(0.2), "+20 %");
    assert_eq!(Display::Percent.show(-0.5), "-50 %");
    assert_eq!(Display::Percent.show(0.0), "0 %");
    assert_eq!(Display::Ratio.show(0.1), "×0.1");
    assert_eq!(Display::Millimetre.show(-0.005), "-5 mm");
    assert_eq!(Display::Millisecond.show(0.0025), "2.5 ms");
    assert_eq!(Display::Newton.show(0.0), "0 N");
}

#[test]
fn a_factor_that_moves_nothing_is_said_not_to_matter() {
    let mut s = study();
    for sweep in &mut s.sweeps {
        let base = s.baselines[sweep.tool].metrics.clone();
        for run in &mut sweep.runs {
            run.status = Status::Completed;
            // Within the band of the baseline, but not equal to it.
            run.metrics = base.iter().map(|b| b * 1.05).collect();
        }
    }
    let report = text::report(&s, &[]);
    assert!(
        report.contains("over this range the factor does not matter"),
        "{report}"
    );
    // One level 20 % off is enough to say nothing of the kind.
    s.sweeps[1].runs[0].metrics[0] *= 1.2 / 1.05;
    assert!(!text::report(&s, &[]).contains("the factor does not matter"));
}

#[test]
fn the_claim_section_gives_each_tools_verdict_and_the_tally() {
    let report = text::report(&study(), &[]);
    let section = report
        .split("## The paper's claim against these runs")
        .nth(1)
        .and_then(|s| s.split("## One factor at a time").next())
        .unwrap_or_else(|| panic!("no claim section: {report}"));
    // kenv on the fixed wall: 3 levels, rigid diverges at one; the spring is ×1 of rigid
    // at the two common levels (no difference), the spring-damper ×0.5 (helps).
    assert!(
        section.contains(
            "| Factor kenv | fixed wall | 3 | ×1, 1 | no difference (×1; lower at 0, higher at 0 of 2) | ×1, 0 | helps (×0.5; lower at 2, higher at 0 of 2) | ×1, 0 |"
        ),
        "{section}"
    );
    assert!(
        section.contains("- Spring-damper, over the 1 one-factor sweeps where the factor changes a run: the force-error std is lower than rigid's at every level in Factor kenv (fixed wall); higher at every level in none; mixed in none. The imperfection degrades it less than rigid in none; more in none. It diverges at fewer levels than rigid in 1 of them and at more in 0."),
        "{section}"
    );
    // The hypercube: the spring-damper's force error 1 against rigid's 2 at every point.
    assert!(
        section.contains("spring-damper: force-error std ×0.5, position error std ×1 (median paired ratios to rigid), 0 of 6 points diverged against rigid's 1"),
        "{section}"
    );
    // The spring's force error four times as high at every level: it grows ×4 against its
    // baseline over the levels where rigid completes, rigid ×1.
    let mut s = study();
    for run in &mut s.sweeps[1].runs {
        run.metrics[0] *= 4.0;
    }
    let report = text::report(&s, &[]);
    assert!(
        report.contains(
            "degrades it less than rigid in none; more in Factor kenv (fixed wall): ×4 against ×1."
        ),
        "{report}"
    );
    // A factor that changes no run gets no verdict.
    let mut s = study();
    for sweep in &mut s.sweeps {
        let base = s.baselines[sweep.tool].metrics.clone();
        for run in &mut sweep.runs {
            run.status = Status::Completed;
            run.metrics = base.clone();
        }
    }
    let report = text::report(&s, &[]);
    assert!(report.contains("the factor changes no run"), "{report}");
    assert!(
        report.contains("over the 0 one-factor sweeps where the factor changes a run"),
        "{report}"
    );
}

/// The study with a contact window on the fixed wall: the rigid tool's run at the top
/// level and the spring's hypercube point 2 never reach the wall.
fn windowed() -> Study {
    let mut s = study();
    s.environments[0].window = Some(Window {
        duration: 0.648,
        baseline_contact: 1.352,
        longest: "the slowest approach with a margin".into(),
    });
    s.environments[0].stop = 17.55;
    for sweep in s.sweeps.iter_mut().chain(&mut s.hypercube) {
        let (tool, cube) = (sweep.tool, sweep.factors.len() > 1);
        for run in &mut sweep.runs {
            let never = if cube {
                tool == 1 && run.point == 2
            } else {
                tool == 1 && run.levels[0] == 10.0
            };
            run.first_contact = (!never).then_some(1.352);
        }
    }
    s
}

#[test]
fn a_contact_window_names_the_runs_that_never_reach_the_wall_and_pairs_over_the_rest() {
    let s = windowed();
    let report = text::report(&s, &[]);
    assert!(
        report.contains("each run lasting from its first contact for 0.648 s (the rigid baseline's contact time: its 2 s less its first contact at 1.35 s)"),
        "{report}"
    );
    assert!(
        report.contains("at most 17.6 s per run (the slowest approach with a margin)"),
        "{report}"
    );
    assert!(
        report.contains(
            "spring: none of 3 runs diverged; 1 never reached the wall by the longest stop (17.6 s), at ×10"
        ),
        "{report}"
    );
    // The rigid run at ×10 diverged: not counted as never reaching the wall.
    assert!(
        report.contains("rigid: 1 of 3 runs diverged, at ×10; spring: none"),
        "{report}"
    );
    // Hypercube: point 2 is out for the spring, so out of every pairing.
    assert!(report.contains("| spring | 1 | 0 of 6 (0 %) |"), "{report}");
    assert!(
        report
            .contains("Points at which the tip reached the wall for all 3 tools: 5 of 6 (83.3 %)"),
        "{report}"
    );
    assert!(
        report.contains("median paired ratio to rigid ×0.5 over 4 points"),
        "{report}"
    );
    assert!(
        report.contains("ratios over the 5 of 6 points at which all three tools reached the wall"),
        "{report}"
    );
}

#[test]
fn a_factor_that_changes_no_run_by_construction_has_that_finding_checked_on_its_runs() {
    let mut s = study();
    s.factors[0].by_construction = Some("its parameter feeds no command".into());
    let finding = |s: &Study| {
        text::report(s, &[])
            .lines()
            .find(|l| l.starts_with("Finding: "))
            .map(str::to_owned)
    };
    assert_eq!(
        finding(&s).unwrap(),
        "Finding: this factor changes no run by construction (its parameter feeds no \
         command); yet the runs differ from the baselines (see below), which the model does \
         not explain."
    );
    for sweep in &mut s.sweeps {
        let base = s.baselines[sweep.tool].metrics.clone();
        for run in &mut sweep.runs {
            run.status = Status::Completed;
            run.metrics = base.clone();
        }
    }
    let f = finding(&s).unwrap();
    assert!(
        f.contains("the runs show it: every level of every tool gives its baseline's medians"),
        "{f}"
    );
    // Without the statement, no finding line.
    s.factors[0].by_construction = None;
    assert_eq!(finding(&s), None);
}
