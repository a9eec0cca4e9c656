//! Sweeps written and read back: the same sweep, whatever its factors, design, repeats,
//! metrics, step control and stop condition, and paths that read the same from elsewhere.

use super::*;
use crate::sweep::parse::tests::Names;

fn parse(file: &str, text: &str) -> Sweep {
    Sweep::parse(Path::new(file), text, &Names).unwrap_or_else(|e| panic!("{e}:\n{text}"))
}

#[test]
fn a_written_sweep_reads_back_as_the_same_sweep() {
    let grid = r#"
        scenario = "fixed-rigid"
        stop = 1.6
        step = 5e-4
        metrics = ["peak_force", "force_error_std"]
        [step_control]
        tolerance = 1e-5
        event = "environment.penetration"
        [[metric]]
        name = "x_settle"
        signal = "robot.tip.x"
        statistic = "settle-time"
        band = 0.001
        after = { signal = "environment.penetration", above = -1e-3 }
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
        stop = 17.5
        [stop_after]
        signal = "environment.penetration"
        above = -1e-9
        duration = 0.6480000000000001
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
        let written = to_toml(&s, "Two lines\nof comment").unwrap();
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
    let back = parse("elsewhere/b.toml", &to_toml(&s, "").unwrap());
    let absolute = |p: &str| std::path::absolute(p).unwrap();
    assert_eq!(
        back.base,
        Base::Ssp {
            path: absolute("dir/s.ssp"),
            parameter_set: Some(absolute("dir/p.ssv").to_string_lossy().into_owned()),
        }
    );
}
