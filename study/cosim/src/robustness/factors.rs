//! The imperfections `cosim robustness` sweeps: one table, each factor's name, its levels
//! and the FMU parameters a level sets. Every other part of the command (the plan, the
//! translation into parameter values, the tables' columns, the figures' axes and the
//! report's paragraphs) reads this table, so a parameter's name is written here only.

pub use contact_report::robustness::Display;
use cosim_engine::sweep::Scale;

/// How a factor's level becomes a parameter's value in a scenario.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Rule {
    /// The level itself (an absolute value: a noise std, a delay, a sample period).
    Level,
    /// `base × (1 + level)`, `base` the scenario's value of the named parameter (a
    /// relative model error: the controller's mass against the plant's).
    RelativeTo(&'static str),
    /// `base × level` (a ratio: K̂_env against the wall's K_env).
    Times(&'static str),
    /// `base + level` (an absolute error: the controller's wall position against the
    /// wall's).
    Plus(&'static str),
    /// `need × level`, `need` the static torque the joint applies in contact in the
    /// scenario's baseline run (the median of |the named output| after first contact).
    TimesStaticNeed(&'static str),
}

/// One parameter a factor sets.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TargetDef {
    /// `component.variable`.
    pub parameter: &'static str,
    pub rule: Rule,
}

/// The levels of a one-factor-at-a-time sweep.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum LevelsDef {
    List(&'static [f64]),
    /// `count` levels evenly spaced (in the logarithm for [`Scale::Log`]), ends included.
    Range {
        low: f64,
        high: f64,
        count: usize,
        scale: Scale,
    },
}

/// One imperfection.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FactorDef {
    /// Its name on the command line (`--factors`) and in file names.
    pub key: &'static str,
    /// Its column in the tables (the level).
    pub column: &'static str,
    /// Its name in the report.
    pub title: &'static str,
    /// What the level is, for axes.
    pub axis: &'static str,
    pub display: Display,
    /// The level without the imperfection: the baseline run's.
    pub neutral: f64,
    /// Why the factor changes no run by construction (docs/model.md's statement), if it does
    /// not; the report states it as the finding and checks the runs against it.
    pub by_construction: Option<&'static str>,
    pub levels: LevelsDef,
    /// The levels of `--quick`.
    pub quick: &'static [f64],
    /// Its range in the Latin hypercube over all factors.
    pub lhs: (f64, f64, Scale),
    /// The parameters each level sets.
    pub targets: &'static [TargetDef],
    /// A noise factor: every level repeated over these seeds of this parameter.
    pub seeds: Option<(&'static str, &'static [i64])>,
}

/// The robot's force-sensor noise seed: the repeats of a noise factor.
pub const NOISE_SEED: &str = "robot.sensor.noise.seed";
/// The seeds each noise level is repeated over.
pub const NOISE_SEEDS: &[i64] = &[1, 2, 3];

/// The static torque need is read from these outputs of the robot (after its limits).
pub const APPLIED_TAU1: &str = "robot.applied.tau1";
pub const APPLIED_TAU2: &str = "robot.applied.tau2";

/// Every factor, in the report's order.
pub const FACTORS: &[FactorDef] = &[
    FactorDef {
        key: "mass",
        column: "mass_error",
        title: "Controller mass error",
        axis: "controller model masses and inertias / plant's − 1",
        display: Display::Percent,
        neutral: 0.0,
        by_construction: None,
        levels: LevelsDef::Range {
            low: -0.5,
            high: 0.5,
            count: 11,
            scale: Scale::Linear,
        },
        quick: &[-0.5, 0.5],
        lhs: (-0.5, 0.5, Scale::Linear),
        targets: &[
            TargetDef {
                parameter: "controller.model.m1",
                rule: Rule::RelativeTo("robot.m1"),
            },
            TargetDef {
                parameter: "controller.model.m2",
                rule: Rule::RelativeTo("robot.m2"),
            },
            TargetDef {
                parameter: "controller.model.toolMass",
                rule: Rule::RelativeTo("robot.tool.mass"),
            },
            TargetDef {
                parameter: "controller.model.I1",
                rule: Rule::RelativeTo("robot.I1"),
            },
            TargetDef {
                parameter: "controller.model.I2",
                rule: Rule::RelativeTo("robot.I2"),
            },
        ],
        seeds: None,
    },
    FactorDef {
        key: "kenv",
        column: "kenv_ratio",
        title: "Wall-stiffness estimate K̂_env/K_env",
        axis: "K̂_env / K_env",
        display: Display::Ratio,
        neutral: 1.0,
        by_construction: None,
        levels: LevelsDef::Range {
            low: 0.1,
            high: 10.0,
            count: 9,
            scale: Scale::Log,
        },
        quick: &[0.1, 10.0],
        lhs: (0.1, 10.0, Scale::Log),
        targets: &[TargetDef {
            parameter: "controller.kEnv",
            rule: Rule::Times("environment.wall.k"),
        }],
        seeds: None,
    },
    FactorDef {
        key: "wall",
        column: "wall_error",
        title: "Wall-position error",
        axis: "controller wall.x − environment wall.x (mm)",
        display: Display::Millimetre,
        neutral: 0.0,
        by_construction: Some(
            "docs/model.md §4: the force-controlled approach needs no wall position; the \
             controller reports `wall.x` as x_D but no command uses it",
        ),
        levels: LevelsDef::Range {
            low: -0.005,
            high: 0.005,
            count: 11,
            scale: Scale::Linear,
        },
        quick: &[-0.005, 0.005],
        lhs: (-0.005, 0.005, Scale::Linear),
        targets: &[TargetDef {
            parameter: "controller.wall.x",
            rule: Rule::Plus("environment.wall.x"),
        }],
        seeds: None,
    },
    FactorDef {
        key: "noise",
        column: "noise_std",
        title: "Force-sensor noise",
        axis: "force-sensor noise std (N)",
        display: Display::Newton,
        neutral: 0.0,
        by_construction: None,
        levels: LevelsDef::Range {
            low: 0.0,
            high: 1.0,
            count: 6,
            scale: Scale::Linear,
        },
        quick: &[0.0, 1.0],
        lhs: (0.0, 1.0, Scale::Linear),
        targets: &[TargetDef {
            parameter: "robot.sensor.noise.std",
            rule: Rule::Level,
        }],
        seeds: Some((NOISE_SEED, NOISE_SEEDS)),
    },
    FactorDef {
        key: "delay",
        column: "sensor_delay",
        title: "Force-sensor delay",
        axis: "force-sensor delay (ms)",
        display: Display::Millisecond,
        neutral: 0.0,
        by_construction: None,
        levels: LevelsDef::Range {
            low: 0.0,
            high: 0.005,
            count: 6,
            scale: Scale::Linear,
        },
        quick: &[0.0, 0.005],
        lhs: (0.0, 0.005, Scale::Linear),
        targets: &[TargetDef {
            parameter: "robot.sensor.delay",
            rule: Rule::Level,
        }],
        seeds: None,
    },
    FactorDef {
        key: "period",
        column: "sample_period",
        title: "Controller sample period",
        axis: "controller sample period (ms; 0 = continuous)",
        display: Display::Millisecond,
        neutral: 0.0,
        by_construction: None,
        levels: LevelsDef::Range {
            low: 0.0,
            high: 0.01,
            count: 6,
            scale: Scale::Linear,
        },
        quick: &[0.0, 0.01],
        lhs: (0.0, 0.01, Scale::Linear),
        targets: &[TargetDef {
            parameter: "controller.sample.period",
            rule: Rule::Level,
        }],
        seeds: None,
    },
    FactorDef {
        key: "lag",
        column: "actuator_lag",
        title: "Actuator torque lag",
        axis: "actuator time constant (ms)",
        display: Display::Millisecond,
        neutral: 0.0,
        by_construction: None,
        levels: LevelsDef::Range {
            low: 0.0,
            high: 0.01,
            count: 6,
            scale: Scale::Linear,
        },
        quick: &[0.0, 0.01],
        // Not down to 0: a lag shorter than the robot's solver.maxStep (1e-5 s) is refused.
        lhs: (2e-4, 0.01, Scale::Linear),
        targets: &[TargetDef {
            parameter: "robot.actuator.lag",
            rule: Rule::Level,
        }],
        seeds: None,
    },
    FactorDef {
        key: "torque-limit",
        column: "torque_limit",
        title: "Torque limit",
        axis: "robot torque limit / static need in contact",
        display: Display::Ratio,
        // No limit (the robot's 0).
        neutral: 0.0,
        by_construction: None,
        levels: LevelsDef::List(&[1.0, 1.1, 1.25, 1.5, 2.0, 3.0, 4.0]),
        quick: &[1.0, 2.0],
        lhs: (1.0, 4.0, Scale::Linear),
        targets: &[
            TargetDef {
                parameter: "robot.limits.tau1",
                rule: Rule::TimesStaticNeed(APPLIED_TAU1),
            },
            TargetDef {
                parameter: "robot.limits.tau2",
                rule: Rule::TimesStaticNeed(APPLIED_TAU2),
            },
        ],
        seeds: None,
    },
];

/// The factor called `key`.
pub fn factor(key: &str) -> Option<&'static FactorDef> {
    FACTORS.iter().find(|f| f.key == key)
}

/// `--factors a,b,c` read: each a key of [`FACTORS`], none twice, in the table's order.
pub fn select(list: &str) -> Result<Vec<&'static FactorDef>, cosim_engine::MasterError> {
    let keys: Vec<&str> = FACTORS.iter().map(|f| f.key).collect();
    let mut chosen = Vec::new();
    for key in list.split(',').map(str::trim) {
        let f = factor(key).ok_or_else(|| {
            cosim_engine::MasterError(format!(
                "--factors: no factor '{key}' (the factors are {})",
                keys.join(", ")
            ))
        })?;
        if chosen.contains(&f) {
            return Err(cosim_engine::MasterError(format!(
                "--factors: '{key}' is given twice"
            )));
        }
        chosen.push(f);
    }
    chosen.sort_by_key(|f| FACTORS.iter().position(|g| g == *f));
    Ok(chosen)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keys_and_columns_are_unique_and_every_factor_sets_a_parameter() {
        for (i, f) in FACTORS.iter().enumerate() {
            assert!(!f.targets.is_empty(), "{}", f.key);
            for g in &FACTORS[i + 1..] {
                assert_ne!(f.key, g.key);
                assert_ne!(f.column, g.column);
            }
            for t in f.targets {
                assert!(t.parameter.split_once('.').is_some(), "{}", t.parameter);
            }
            assert!(f.quick.len() >= 2 && f.lhs.0 < f.lhs.1, "{}", f.key);
        }
    }

    #[test]
    fn a_factor_list_is_read_in_the_tables_order_and_mistakes_are_named() {
        let s = select("torque-limit, mass,kenv").unwrap();
        assert_eq!(
            s.iter().map(|f| f.key).collect::<Vec<_>>(),
            ["mass", "kenv", "torque-limit"]
        );
        let e = select("mass,speed").unwrap_err().0;
        assert!(
            e.contains("no factor 'speed'") && e.contains("torque-limit"),
            "{e}"
        );
        assert!(select("mass,mass").unwrap_err().0.contains("twice"));
    }
}
