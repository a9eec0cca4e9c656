//! The statistics of a metric on small tables: from the start or from a threshold, the
//! settling time, NaN where a run gives no answer.

use super::*;

fn table(trigger: &[f64], signal: &[f64]) -> Table {
    let n = trigger.len();
    Table {
        headers: vec!["a.trigger".into(), "b.signal".into()],
        time: (0..n).map(|i| i as f64 * 0.1).collect(),
        columns: vec![trigger.to_vec(), signal.to_vec()],
    }
}

fn metric(statistic: Statistic, after: bool) -> Metric {
    Metric {
        name: "m".into(),
        signal: "b.signal".into(),
        statistic,
        after: after.then(|| After {
            signal: "a.trigger".into(),
            above: 0.0,
        }),
    }
}

#[test]
fn statistics_start_at_the_threshold_and_settling_ends_in_the_band() {
    let t = table(
        &[-1e-3, -1e-4, 1e-4, 2e-4, 1.5e-4, 1e-4, 1e-4],
        &[50.0, 50.0, -20.0, 4.0, 0.5, -0.5, 0.2],
    );
    let after = [-20.0, 4.0, 0.5, -0.5, 0.2];
    let mean = after.iter().sum::<f64>() / 5.0;
    let std = (after.iter().map(|v| (v - mean) * (v - mean)).sum::<f64>() / 4.0).sqrt();
    assert_eq!(metric(Statistic::Std, true).of(&t), std);
    assert_eq!(metric(Statistic::Mean, true).of(&t), mean);
    assert_eq!(metric(Statistic::Max, true).of(&t), 4.0);
    assert_eq!(metric(Statistic::Max, false).of(&t), 50.0);
    assert_eq!(metric(Statistic::Min, false).of(&t), -20.0);
    // Out of the band last at index 3 (t = 0.3); settled from t = 0.4, the start at 0.2.
    let settle = metric(Statistic::SettleTime { band: 1.0 }, true).of(&t);
    assert!((settle - 0.2).abs() < 1e-12, "{settle}");
    // From the first sample: out of the band last at index 3 too, settled 0.4 s in.
    let settle = metric(Statistic::SettleTime { band: 1.0 }, false).of(&t);
    assert!((settle - 0.4).abs() < 1e-12, "{settle}");
}

#[test]
fn no_start_no_settling_a_nan_or_one_sample_is_nan() {
    let free = table(&[-1e-3; 4], &[50.0; 4]);
    assert!(metric(Statistic::Std, true).of(&free).is_nan());
    assert!(metric(Statistic::Max, true).of(&free).is_nan());
    assert!(
        metric(Statistic::SettleTime { band: 1.0 }, true)
            .of(&free)
            .is_nan()
    );
    let ringing = table(&[1e-4; 4], &[0.0, 3.0, -3.0, 3.0]);
    assert!(
        metric(Statistic::SettleTime { band: 1.0 }, true)
            .of(&ringing)
            .is_nan()
    );
    let nan = table(&[1e-4; 3], &[0.0, f64::NAN, 0.0]);
    for s in [
        Statistic::Max,
        Statistic::Std,
        Statistic::SettleTime { band: 1.0 },
    ] {
        assert!(metric(s, true).of(&nan).is_nan(), "{s:?}");
    }
    let one = table(&[-1.0, -1.0, 1.0], &[0.0, 0.0, 5.0]);
    assert!(metric(Statistic::Std, true).of(&one).is_nan());
    assert_eq!(metric(Statistic::Mean, true).of(&one), 5.0);
    // A signal the table does not have gives no samples.
    let mut missing = metric(Statistic::Max, false);
    missing.signal = "c.none".into();
    assert!(missing.of(&one).is_nan());
}
