//! The report's own tests: inputs it refuses, and the transcription of the paper's
//! tables. The report end to end, from simulated runs and references, is tested by the
//! master (`study/cosim/tests/report/`), which runs them.

use super::metrics::Quantity;
use super::paper::{self, TABLE_XIII};
use super::{
    Grid, ReferenceRunner, ReferenceWall, ReportInputs, ScenarioResult, Table, family_index,
    write_report,
};
use contact_system::{Family, SCENARIOS, Scenario, scenario};

/// For inputs refused before any comparison: asking it for a reference fails the test.
struct NoReferences;

impl ReferenceRunner for NoReferences {
    fn run(&self, s: &'static Scenario, _: ReferenceWall, _: f64) -> Result<Table, String> {
        panic!("the reference of {} was asked for", s.name)
    }

    fn tolerance(&self) -> f64 {
        f64::NAN
    }
}

/// A scenario like `name` under another name: the same family and tool.
fn twin(name: &str, twin_name: &'static str) -> &'static Scenario {
    Box::leak(Box::new(Scenario {
        name: twin_name,
        ..*scenario(name).unwrap()
    }))
}

#[test]
fn the_papers_scenarios_fill_one_cell_each() {
    let grid = Grid::of(SCENARIOS).unwrap();
    for s in SCENARIOS {
        let arm = usize::try_from(s.tool_kind()).unwrap();
        assert_eq!(
            grid.cells[family_index(s.family)][arm],
            Some(s.name),
            "{}",
            s.name
        );
    }
    let filled = grid.cells.iter().flatten().flatten().count();
    assert_eq!(filled, SCENARIOS.len());
}

#[test]
fn two_scenarios_for_one_cell_are_refused() {
    let rigid = scenario("fixed-rigid").unwrap();
    let other = twin("fixed-rigid", "fixed-rigid-again");
    let e = Grid::of([rigid, other]).unwrap_err();
    assert!(
        e.contains("fixed-rigid and fixed-rigid-again")
            && e.contains("rigid run of the fixed environment"),
        "{e}"
    );
    // The same in either order, and with other scenarios between them.
    let spring = scenario("fixed-spring").unwrap();
    let e = Grid::of([other, spring, rigid]).unwrap_err();
    assert!(e.contains("fixed-rigid-again and fixed-rigid"), "{e}");
    // A twin in another family's cell is no clash.
    let variable = twin("variable-rigid", "variable-rigid-again");
    assert!(Grid::of([rigid, variable]).is_ok());
}

#[test]
fn a_scenario_given_twice_is_refused() {
    let rigid = scenario("fixed-rigid").unwrap();
    let e = Grid::of([rigid, rigid]).unwrap_err();
    assert_eq!(e, "scenario fixed-rigid is given twice");
}

#[test]
fn write_report_refuses_a_clash_before_reading_any_csv() {
    let dir = tempfile::tempdir().unwrap();
    let result = |scenario| ScenarioResult {
        scenario,
        step: 1e-3,
        // Never read: the clash is found first.
        csv: dir.path().join("missing.csv"),
        halved_csv: None,
    };
    let inputs = ReportInputs {
        output_interval: 1e-3,
        results: vec![
            result(scenario("variable-spring").unwrap()),
            result(twin("variable-spring", "variable-spring-2")),
        ],
        wall_seconds: 0.0,
        hunt_crossley: None,
        rest_time: Vec::new(),
        references: &NoReferences,
    };
    let out = dir.path().join("out");
    let e = write_report(&out, &inputs).unwrap_err();
    assert!(e.contains("variable-spring and variable-spring-2"), "{e}");
    assert!(!out.exists(), "a refused report wrote {}", out.display());
}

#[test]
fn a_bad_csv_is_an_error_naming_it() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("broken.csv");
    std::fs::write(&csv, "\"time\",\"robot.tip.x\"\n0,0.3\n").unwrap();
    let inputs = ReportInputs {
        output_interval: 1e-3,
        results: vec![ScenarioResult {
            scenario: &SCENARIOS[0],
            step: 1e-4,
            csv,
            halved_csv: None,
        }],
        wall_seconds: 0.0,
        hunt_crossley: None,
        rest_time: Vec::new(),
        references: &NoReferences,
    };
    let e = write_report(&dir.path().join("out"), &inputs).unwrap_err();
    assert!(e.contains("broken.csv") && e.contains("robot.tip.y"), "{e}");
}

#[test]
fn transcribed_paper_values() {
    let t = |f, q| paper::table(f, q).unwrap();
    assert_eq!(t(Family::Fixed, Quantity::Position).number, "V");
    assert_eq!(
        t(Family::Fixed, Quantity::Position).row("FANDPT"),
        Some([0.4913, 0.3649, 0.4691, 0.0301])
    );
    assert_eq!(
        t(Family::Fixed, Quantity::Force).row("TATDFE").unwrap()[3],
        17.6107
    );
    assert_eq!(
        t(Family::Fixed, Quantity::Torque).row("SAFJT").unwrap()[0],
        574.1931
    );
    assert_eq!(
        t(Family::Variable, Quantity::Force).row("FANDFT").unwrap(),
        [55.1488, 0.8984, 9.7061, 17.8709]
    );
    assert_eq!(
        t(Family::Variable, Quantity::Torque).row("TAFJT").unwrap()[3],
        5.5272
    );
    assert_eq!(
        t(Family::Variable, Quantity::Velocity)
            .row("TATDVE")
            .unwrap()[0],
        2.8662
    );
    assert_eq!(TABLE_XIII.len(), 8);
    assert_eq!(TABLE_XIII[3].printed, [27.7483, 17.6107, -36.5]);
    assert_eq!(TABLE_XIII[6].printed, [17.8709, 13.3300, -25.4]);
    assert_eq!(TABLE_XIII[7].printed, [4.9703, 5.5272, 11.2]);
    assert_eq!(TABLE_XIII[7].corrected, Some([8.2559, 9.2690, 12.3]));
    // Item 8: the printed last row is Table XII's joint-1 torque std, the corrected one
    // Table XI's tangential force-error std.
    let xii = t(Family::Variable, Quantity::Torque);
    assert_eq!(
        [xii.row("FAFJT").unwrap()[3], xii.row("TAFJT").unwrap()[3]],
        [4.9703, 5.5272]
    );
    let xi = t(Family::Variable, Quantity::Force);
    assert_eq!(
        [xi.row("FATDFE").unwrap()[3], xi.row("TATDFE").unwrap()[3]],
        [8.2559, 9.2690]
    );
}

#[test]
fn the_transcription_is_self_consistent() {
    // The relations between rows (error = desired − actual) hold in the paper within
    // its rounding; a typo in the transcription would break one.
    let violations = super::markdown::consistency_violations();
    assert!(violations.is_empty(), "{violations:#?}");
}
