//! Sweep files read: a grid and a Latin hypercube, factors of several parameters,
//! metrics named and defined, step control, and every mistake named with its field.

use super::*;
use crate::ssp::load::ParameterSetChoice;
use crate::sweep::catalogue::NamedSystem;
use std::path::PathBuf;

/// A front end that names every scenario and two metrics.
pub(crate) struct Names;

impl Catalogue for Names {
    fn scenario(&self, name: &str) -> Result<NamedSystem, String> {
        Ok(NamedSystem {
            ssp: PathBuf::from("systems.ssp"),
            parameter_set: ParameterSetChoice::Named(name.to_owned()),
            stop: Some(2.0),
            step: Some(1e-3),
        })
    }

    fn metrics(&self) -> Vec<Metric> {
        vec![
            Metric {
                name: "force_error_std".into(),
                signal: "controller.error.fx".into(),
                statistic: Statistic::Std,
                after: Some(After {
                    signal: "environment.penetration".into(),
                    above: 0.0,
                }),
            },
            Metric {
                name: "peak_force".into(),
                signal: "environment.force.normal".into(),
                statistic: Statistic::Max,
                after: None,
            },
        ]
    }
}

fn parse(text: &str) -> Result<Sweep, MasterError> {
    Sweep::parse(Path::new("dir/sweep.toml"), text, &Names)
}

fn refused(text: &str, needle: &str) {
    let e = parse(text).expect_err(text).0;
    assert!(e.starts_with("dir/sweep.toml: "), "{e}");
    assert!(e.contains(needle), "'{needle}' not in: {e}");
}

#[test]
fn a_grid_and_a_latin_hypercube_read() {
    let s = parse(
        r#"
        scenario = "fixed-spring-damper"
        stop = 1.5
        [[factor]]
        name = "controller.model.m2"
        levels = [0.5, 1, 1.5]
        [[factor]]
        name = "controller.kEnv"
        range = [1e5, 1e7]
        count = 3
        scale = "log"
        [repeats]
        parameter = "robot.sensor.seed"
        seeds = [1, 2]
        "#,
    )
    .unwrap();
    assert_eq!(s.base, Base::Scenario("fixed-spring-damper".into()));
    assert_eq!(
        s.factors[0].levels,
        Levels::List(vec![
            Level::Number(0.5),
            Level::Number(1.0),
            Level::Number(1.5)
        ])
    );
    assert_eq!(s.factors[1].name(), "controller.kEnv");
    assert_eq!(s.repeats.as_ref().unwrap().seeds, vec![1, 2]);
    assert_eq!(s.metrics, Names.metrics());
    let l = parse(
        r#"
        ssp = "other.ssp"
        parameter_set = "mine.ssv"
        design = "latin-hypercube"
        points = 100
        seed = 7
        metrics = ["force_error_std"]
        [[factor]]
        name = "environment.wall.k"
        range = [1e5, 1e7]
        "#,
    )
    .unwrap();
    assert_eq!(
        l.base,
        Base::Ssp {
            path: PathBuf::from("dir/other.ssp"),
            parameter_set: Some("dir/mine.ssv".into())
        }
    );
    assert_eq!((l.points, l.seed), (100, 7));
    assert_eq!(l.metrics, Names.metrics()[..1]);
}

#[test]
fn mistakes_are_named() {
    let f = "\n[[factor]]\nname = \"controller.kEnv\"\nlevels = [1.0]\n";
    refused(f, "no system");
    refused(&format!("scenario = \"a\"\nssp = \"b.ssp\"{f}"), "not both");
    refused("scenario = \"a\"", "no [[factor]]");
    refused(&format!("scenario = \"a\"\nstep = -1{f}"), "'step' = -1");
    refused(
        &format!("scenario = \"a\"\nmetrics = [\"speed\"]{f}"),
        "unknown metric 'speed'; the metrics named here are force_error_std, peak_force",
    );
    refused(
        &format!("scenario = \"a\"\ncolour = 1{f}"),
        "unknown field `colour`",
    );
    refused(
        &format!("scenario = \"a\"\npoints = 3{f}"),
        "'points' is for a Latin hypercube",
    );
    refused(
        &format!("scenario = \"a\"\ndesign = \"latin-hypercube\"{f}"),
        "needs 'points'",
    );
    refused(
        "scenario = \"a\"\n[[factor]]\nname = \"kEnv\"\nlevels = [1]",
        "expected COMPONENT.VARIABLE",
    );
    refused(
        "scenario = \"a\"\n[[factor]]\nname = \"c.k\"\nlevels = []",
        "'levels' is empty",
    );
    refused(
        "scenario = \"a\"\n[[factor]]\nname = \"c.k\"\nlevels = [\"x\"]",
        "not a finite number",
    );
    refused(
        "scenario = \"a\"\n[[factor]]\nname = \"c.k\"\nrange = [2, 1]\ncount = 2",
        "low < high",
    );
    refused(
        "scenario = \"a\"\n[[factor]]\nname = \"c.k\"\nrange = [0, 1]\ncount = 2\nscale = \"log\"",
        "above 0",
    );
    refused(
        "scenario = \"a\"\n[[factor]]\nname = \"c.k\"\nrange = [0, 1]",
        "needs 'count'",
    );
    refused(
        "scenario = \"a\"\n[[factor]]\nname = \"c.k\"\n",
        "give 'levels",
    );
    refused(
        "scenario = \"a\"\n[[factor]]\nname = \"c.k\"\nlevels = [1]\n[[factor]]\nname = \"c.k\"\nlevels = [2]",
        "given twice",
    );
    refused(
        "scenario = \"a\"\n[repeats]\nparameter = \"c.k\"\nseeds = [1]\n[[factor]]\nname = \"c.k\"\nlevels = [2]",
        "both a factor and the repeats",
    );
}

const MASS: &str = r#"
    scenario = "fixed-rigid"
    [[factor]]
    name = "mass.error"
    range = [-0.5, 0.5]
    count = 3
    [[factor.set]]
    parameter = "controller.model.m1"
    map = "relative"
    [[factor.set]]
    parameter = "controller.model.m2"
    map = "relative"
    base = 0.5
    [[factor.set]]
    parameter = "controller.kEnv"
    map = "times"
    base = 1e6
    [[factor.set]]
    parameter = "controller.wall.x"
    map = "plus"
    [[factor.set]]
    parameter = "robot.sensor.delay"
    "#;

#[test]
fn a_factor_sets_several_parameters_each_a_map_of_the_level() {
    let s = parse(MASS).unwrap();
    let f = &s.factors[0];
    assert_eq!(f.name, "mass.error");
    let maps: Vec<(String, Map)> = f.targets.iter().map(|t| (t.name(), t.map)).collect();
    assert_eq!(
        maps,
        [
            (
                "controller.model.m1".into(),
                Map::OwnValue(MapKind::RelativeTo)
            ),
            ("controller.model.m2".into(), Map::RelativeTo(0.5)),
            ("controller.kEnv".into(), Map::Times(1e6)),
            ("controller.wall.x".into(), Map::OwnValue(MapKind::Plus)),
            ("robot.sensor.delay".into(), Map::Level),
        ]
    );
    // The columns `cosim robustness` writes: the level, then each parameter's value.
    assert_eq!(
        f.columns(),
        [
            "mass.error",
            "controller.model.m1",
            "controller.model.m2",
            "controller.kEnv",
            "controller.wall.x",
            "robot.sensor.delay"
        ]
    );
    // The bases not given are the system's values of the parameters themselves.
    let values: BTreeMap<String, f64> = [("controller.model.m1", 1.0), ("controller.wall.x", 0.5)]
        .into_iter()
        .map(|(k, v)| (k.to_owned(), v))
        .collect();
    let b = s.with_bases(&values).unwrap();
    let at = |i: usize, level: f64| {
        b.factors[0].targets[i]
            .map
            .value(Level::Number(level))
            .unwrap()
    };
    assert_eq!(at(0, -0.5), Level::Number(0.5));
    assert_eq!(at(1, 0.5), Level::Number(0.75));
    assert_eq!(at(2, 0.5), Level::Number(5e5));
    assert_eq!(at(3, -0.5), Level::Number(0.0));
    assert_eq!(at(4, 0.25), Level::Number(0.25));
    let e = s
        .with_bases(&BTreeMap::from([("controller.model.m1".to_owned(), 1.0)]))
        .unwrap_err()
        .0;
    assert!(
        e.starts_with("dir/sweep.toml: factor 'mass.error': set 'controller.wall.x'")
            && e.contains("give 'base'"),
        "{e}"
    );
    // The one-parameter form is unchanged: one column, the parameter's own.
    let one = parse("scenario = \"a\"\n[[factor]]\nname = \"c.k\"\nlevels = [1]").unwrap();
    assert!(one.factors[0].is_plain());
    assert_eq!(one.factors[0].columns(), ["c.k"]);
}

#[test]
fn mistakes_in_a_factors_set_name_the_factor_and_the_field() {
    let head = "scenario = \"a\"\n[[factor]]\nname = \"mass.error\"\nlevels = [-0.5, 0.5]\n";
    let set = |body: &str| format!("{head}[[factor.set]]\n{body}");
    refused(
        &set("parameter = \"controller.model.m1\"\nmap = \"relatve\""),
        "factor 'mass.error': set 'controller.model.m1': unknown map 'relatve' \
         (the maps are level, times, relative, plus)",
    );
    refused(
        &set("parameter = \"controller.model.m1\"\nmap = \"level\"\nbase = 2.0"),
        "factor 'mass.error': set 'controller.model.m1': base = 2 with map 'level'",
    );
    refused(
        &set("parameter = \"controller.model.m1\"\nbase = 2.0"),
        "base = 2 with map 'level'",
    );
    refused(
        &set("parameter = \"controller.model.m1\"\nmap = \"times\"\nbase = inf"),
        "set 'controller.model.m1': base = inf is not a finite number",
    );
    refused(
        &set("parameter = \"m1\"\nmap = \"times\""),
        "factor 'mass.error': set.parameter 'm1': expected COMPONENT.VARIABLE",
    );
    refused(
        &set("parameter = \"c.m1\"\nmaps = \"times\""),
        "unknown field `maps`",
    );
    refused(
        &set("parameter = \"c.m1\"\n[[factor.set]]\nparameter = \"c.m1\"\nmap = \"plus\""),
        "factor 'mass.error': set.parameter 'c.m1' is given twice",
    );
    refused(
        &format!("{head}set = []"),
        "factor 'mass.error': 'set' is empty",
    );
    // `name` as a parameter and `set` together: which does the factor set?
    refused(
        &set("parameter = \"mass.error\"\nmap = \"times\"\nbase = 1.0"),
        "factor 'mass.error': 'name' is the parameter 'mass.error' and the factor has 'set'",
    );
    refused(
        "scenario = \"a\"\n[[factor]]\nname = \"c.on\"\nlevels = [true, false]\n\
         [[factor.set]]\nparameter = \"c.gain\"\nmap = \"times\"\nbase = 2.0",
        "factor 'c.on': set 'c.gain': map 'times' takes numbers, and level true is a boolean",
    );
    // A parameter set by two factors, a factor named as another's parameter.
    refused(
        &format!(
            "{}\n[[factor]]\nname = \"controller.model.m1\"\nlevels = [1]",
            set("parameter = \"controller.model.m1\"\nmap = \"relative\"")
        ),
        "the table would have the column 'controller.model.m1' twice (of factor \
         'mass.error', factor 'controller.model.m1')",
    );
    refused(
        &set(
            "parameter = \"c.m1\"\n[[factor]]\nname = \"k\"\nlevels = [1]\n\
              [[factor.set]]\nparameter = \"c.m1\"\nmap = \"plus\"",
        ),
        "the table would have the column 'c.m1' twice",
    );
    refused(
        &set("parameter = \"c.m1\"").replace("mass.error", "status"),
        "the table would have the column 'status' twice (of factor 'status')",
    );
    refused(
        &(set("parameter = \"robot.sensor.noise.seed\"\nmap = \"plus\"\nbase = 1.0")
            + "\n[repeats]\nparameter = \"robot.sensor.noise.seed\"\nseeds = [1]"),
        "both a factor and the repeats",
    );
}

#[test]
fn a_base_not_yet_known_is_an_error_not_a_panic() {
    let e = Map::OwnValue(MapKind::Times)
        .value(Level::Number(2.0))
        .unwrap_err();
    assert!(e.0.contains("before the system was loaded"), "{}", e.0);
    // A Boolean level passes through any map.
    assert_eq!(
        Map::OwnValue(MapKind::Times)
            .value(Level::Boolean(true))
            .unwrap(),
        Level::Boolean(true)
    );
}

#[test]
fn metrics_are_named_from_the_preset_or_defined_in_the_file() {
    let s = parse(
        "ssp = \"s.ssp\"\nmetrics = [\"peak_force\"]\n\
         [[metric]]\nname = \"x_max\"\nsignal = \"mass1.x\"\nstatistic = \"max\"\n\
         [[metric]]\nname = \"x_settle\"\nsignal = \"mass1.x\"\nstatistic = \"settle-time\"\n\
         band = 0.01\nafter = { signal = \"spring.force\", above = 1.5 }\n\
         [[factor]]\nname = \"mass1.m\"\nlevels = [1]",
    )
    .unwrap();
    let names: Vec<&str> = s.metrics.iter().map(|m| m.name.as_str()).collect();
    assert_eq!(names, ["peak_force", "x_max", "x_settle"]);
    assert_eq!(
        s.metrics[2],
        Metric {
            name: "x_settle".into(),
            signal: "mass1.x".into(),
            statistic: Statistic::SettleTime { band: 0.01 },
            after: Some(After {
                signal: "spring.force".into(),
                above: 1.5
            }),
        }
    );
    // Defined only: the preset is not added.
    let s = parse(
        "ssp = \"s.ssp\"\n[[metric]]\nname = \"x\"\nsignal = \"m.x\"\nstatistic = \"mean\"\n\
         [[factor]]\nname = \"m.k\"\nlevels = [1]",
    )
    .unwrap();
    assert_eq!(s.metrics.len(), 1);
    // Without a catalogue a file must define its metrics.
    let e = Sweep::parse(
        Path::new("dir/sweep.toml"),
        "ssp = \"s.ssp\"\n[[factor]]\nname = \"m.k\"\nlevels = [1]",
        &crate::sweep::NoCatalogue,
    )
    .unwrap_err()
    .0;
    assert!(e.starts_with("dir/sweep.toml: no metric"), "{e}");
}

#[test]
fn mistakes_in_a_metric_name_the_metric_and_the_field() {
    let f = "\n[[factor]]\nname = \"m.k\"\nlevels = [1]\n";
    let metric = |body: &str| format!("ssp = \"s.ssp\"\n[[metric]]\nname = \"x\"\n{body}{f}");
    refused(
        &metric("signal = \"m.x\"\nstatistic = \"median\""),
        "metric 'x': unknown statistic 'median' (the statistics are max, min, mean, std, settle-time)",
    );
    refused(
        &metric("signal = \"m.x\"\nstatistic = \"settle-time\""),
        "metric 'x': statistic 'settle-time' needs 'band'",
    );
    refused(
        &metric("signal = \"m.x\"\nstatistic = \"max\"\nband = 1.0"),
        "metric 'x': 'band' goes with statistic 'settle-time', not 'max'",
    );
    refused(
        &metric("signal = \"x\"\nstatistic = \"max\""),
        "metric 'x': signal 'x': expected COMPONENT.VARIABLE",
    );
    refused(
        &metric("signal = \"m.x\"\nstatistic = \"max\"\nafter = { signal = \"y\" }"),
        "metric 'x': after.signal 'y': expected COMPONENT.VARIABLE",
    );
    refused(&metric("statistic = \"max\""), "missing field `signal`");
    refused(
        &metric("signal = \"m.x\"\nstatistic = \"max\"\nfrom = 1"),
        "unknown field `from`",
    );
    refused(
        &format!(
            "{}\n[[metric]]\nname = \"x\"\nsignal = \"m.y\"\nstatistic = \"min\"",
            metric("signal = \"m.x\"\nstatistic = \"max\"")
        ),
        "the table would have the column 'x' twice",
    );
}

#[test]
fn step_control_reads_with_its_bounds_and_event() {
    let s = parse(
        "scenario = \"a\"\n[step_control]\ntolerance = 1e-5\nmax_step = 1e-3\n\
         event = \"environment.penetration\"\nevent_tolerance = 1e-6\n\
         [[factor]]\nname = \"c.k\"\nlevels = [1]",
    )
    .unwrap();
    let c = s.step_control.unwrap();
    assert_eq!((c.tolerance, c.max_step), (1e-5, 1e-3));
    let e = c.event.unwrap();
    assert_eq!(
        (e.component.as_str(), e.output.as_str(), e.tolerance),
        ("environment", "penetration", 1e-6)
    );
    let f = "\n[[factor]]\nname = \"c.k\"\nlevels = [1]";
    refused(
        &format!("scenario = \"a\"\n[step_control]\ntolerance = 0{f}"),
        "step_control.tolerance = 0: must be a number > 0",
    );
    refused(
        &format!("scenario = \"a\"\n[step_control]\ntolerance = 1e-5\nevent = \"x\"{f}"),
        "step_control.event 'x': expected COMPONENT.OUTPUT",
    );
    refused(
        &format!("scenario = \"a\"\n[step_control]\ntolerance = 1e-5\nevent_tolerance = 1e-3{f}"),
        "event_tolerance goes with step_control.event",
    );
    refused(
        &format!(
            "scenario = \"a\"\n[step_control]\ntolerance = 1e-5\nmin_step = 1\nmax_step = 0.1{f}"
        ),
        "max_step = 0.1 is below min_step = 1",
    );
}

#[test]
fn a_stop_after_reads_and_its_mistakes_are_named() {
    let f = "\n[[factor]]\nname = \"c.k\"\nlevels = [1]";
    let s = parse(&format!(
        "scenario = \"a\"\nstop = 20\n[stop_after]\nsignal = \"environment.penetration\"\n\
         duration = 0.648{f}"
    ))
    .unwrap();
    let c = s.stop_after.unwrap();
    assert_eq!(
        (c.signal.as_str(), c.above, c.duration, s.stop),
        ("environment.penetration", 0.0, 0.648, Some(20.0))
    );
    let stop = |body: &str| format!("scenario = \"a\"\n[stop_after]\n{body}{f}");
    refused(
        &stop("signal = \"penetration\"\nduration = 1"),
        "stop_after.signal 'penetration': expected COMPONENT.VARIABLE",
    );
    refused(
        &stop("signal = \"e.p\"\nduration = -1"),
        "stop_after.duration = -1: must be a time >= 0",
    );
    refused(
        &stop("signal = \"e.p\"\nabove = nan\nduration = 1"),
        "stop_after.above = NaN: must be a finite number",
    );
    refused(&stop("signal = \"e.p\""), "missing field `duration`");
    refused(
        &stop("signal = \"e.p\"\nduration = 1\nafter = 2"),
        "unknown field `after`",
    );
}
