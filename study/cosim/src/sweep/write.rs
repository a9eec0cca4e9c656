//! A sweep written as a sweep file (`cosim robustness --write-sweeps`), which
//! [`Sweep::parse`] reads back as the same sweep: numbers in their shortest form that
//! reads back bit-identical, so the file runs the same values.

use super::spec::{Base, DesignKind, Levels, Scale, Sweep};
use std::path::Path;

/// A TOML basic string (JSON's escapes are TOML's).
fn string(s: &str) -> String {
    serde_json::to_string(s).expect("a string serializes")
}

fn number(x: f64) -> String {
    ryu::Buffer::new().format(x).to_owned()
}

/// A path a file in another directory reads the same.
fn path(p: &Path) -> String {
    string(
        &std::path::absolute(p)
            .unwrap_or_else(|_| p.to_owned())
            .to_string_lossy(),
    )
}

/// `sweep` as a sweep file, `comment` (lines) at its top. A map whose base is the
/// parameter's own value ([`super::spec::Map::OwnValue`]) is written without `base`.
pub fn to_toml(sweep: &Sweep, comment: &str) -> String {
    let mut t = String::new();
    let mut line = |text: String| {
        t.push_str(&text);
        t.push('\n');
    };
    for c in comment.lines() {
        line(format!("# {c}").trim_end().to_owned());
    }
    match &sweep.base {
        Base::Scenario(name) => line(format!("scenario = {}", string(name))),
        Base::Ssp {
            path: ssp,
            parameter_set,
        } => {
            line(format!("ssp = {}", path(ssp)));
            match parameter_set {
                Some(p) if p.ends_with(".ssv") => {
                    line(format!("parameter_set = {}", path(Path::new(p))));
                }
                Some(p) => line(format!("parameter_set = {}", string(p))),
                None => {}
            }
        }
    }
    for (key, value) in [("stop", sweep.stop), ("step", sweep.step)] {
        if let Some(v) = value {
            line(format!("{key} = {}", number(v)));
        }
    }
    match sweep.design {
        DesignKind::Grid => line("design = \"grid\"".into()),
        DesignKind::LatinHypercube => {
            line("design = \"latin-hypercube\"".into());
            line(format!("points = {}", sweep.points));
            line(format!("seed = {}", sweep.seed));
        }
    }
    let metrics: Vec<String> = sweep.metrics.iter().map(|m| string(m.name())).collect();
    line(format!("metrics = [{}]", metrics.join(", ")));
    if let Some(r) = &sweep.repeats {
        line(String::new());
        line("[repeats]".into());
        line(format!(
            "parameter = {}",
            string(&format!("{}.{}", r.component, r.variable))
        ));
        let seeds: Vec<String> = r.seeds.iter().map(i64::to_string).collect();
        line(format!("seeds = [{}]", seeds.join(", ")));
    }
    for factor in &sweep.factors {
        line(String::new());
        line("[[factor]]".into());
        line(format!("name = {}", string(&factor.name)));
        match &factor.levels {
            Levels::List(levels) => {
                let levels: Vec<String> = levels.iter().map(|l| l.text()).collect();
                line(format!("levels = [{}]", levels.join(", ")));
            }
            Levels::Range {
                low,
                high,
                count,
                scale,
            } => {
                line(format!("range = [{}, {}]", number(*low), number(*high)));
                if let Some(n) = count {
                    line(format!("count = {n}"));
                }
                if *scale == Scale::Log {
                    line("scale = \"log\"".into());
                }
            }
        }
        if factor.is_plain() {
            continue;
        }
        for target in &factor.targets {
            line("[[factor.set]]".into());
            line(format!("parameter = {}", string(&target.name())));
            line(format!("map = {}", string(target.map.kind().name())));
            if let Some(b) = target.map.base() {
                line(format!("base = {}", number(b)));
            }
        }
    }
    t
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(file: &str, text: &str) -> Sweep {
        Sweep::parse(Path::new(file), text).unwrap_or_else(|e| panic!("{e}:\n{text}"))
    }

    #[test]
    fn a_written_sweep_reads_back_as_the_same_sweep() {
        let grid = r#"
            scenario = "fixed-rigid"
            stop = 1.6
            step = 5e-4
            metrics = ["peak_impact_force", "force_error_std"]
            [[factor]]
            name = "mass \"error\""
            range = [-0.5, 0.5]
            count = 11
            [[factor.set]]
            parameter = "controller.model.m1"
            map = "relative"
            base = 0.30000000000000004
            [[factor.set]]
            parameter = "controller.model.m2"
            map = "relative"
            [[factor.set]]
            parameter = "robot.sensor.delay"
            [[factor]]
            name = "controller.gain.kNP"
            levels = [1e-7, 1e21, -0.0, 2500, 1.0000000000000002]
            [[factor]]
            name = "robot.friction.on"
            levels = [true, false]
        "#;
        let lhs = r#"
            scenario = "fixed-spring"
            design = "latin-hypercube"
            points = 7
            seed = 16
            [[factor]]
            name = "kenv_ratio"
            range = [0.1, 10]
            scale = "log"
            [[factor.set]]
            parameter = "controller.kEnv"
            map = "times"
            base = 1e6
            [[factor]]
            name = "wall_error"
            range = [-0.005, 0.005]
            [[factor.set]]
            parameter = "controller.wall.x"
            map = "plus"
            base = 0.5
            [repeats]
            parameter = "robot.sensor.noise.seed"
            seeds = [1, -2]
        "#;
        for text in [grid, lhs] {
            let s = parse("dir/a.toml", text);
            let written = to_toml(&s, "Two lines\nof comment");
            assert!(
                written.starts_with("# Two lines\n# of comment\n"),
                "{written}"
            );
            let back = parse("elsewhere/b.toml", &written);
            assert_eq!(
                Sweep {
                    file: s.file.clone(),
                    ..back
                },
                s,
                "{written}"
            );
        }
        // An SSP's path is written as one that reads the same from any directory.
        let s = parse(
            "dir/a.toml",
            "ssp = \"s.ssp\"\nparameter_set = \"p.ssv\"\n[[factor]]\nname = \"c.k\"\nlevels = [1]",
        );
        let back = parse("elsewhere/b.toml", &to_toml(&s, ""));
        let absolute = |p: &str| std::path::absolute(p).unwrap();
        assert_eq!(
            back.base,
            Base::Ssp {
                path: absolute("dir/s.ssp"),
                parameter_set: Some(absolute("dir/p.ssv").to_string_lossy().into_owned()),
            }
        );
    }
}
