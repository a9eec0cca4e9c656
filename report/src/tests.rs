//! The report's own tests: a bad input, and the transcription of the paper's tables. The report end to end, from simulated runs and references, is tested by the
//! master (`master/tests/report/`), which runs them.

use super::metrics::Quantity;
use super::paper::{self, TABLE_XIII};
use super::{ReferenceRunner, ReferenceWall, ReportInputs, ScenarioResult, Table, write_report};
use contact_system::{Family, SCENARIOS, Scenario};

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
