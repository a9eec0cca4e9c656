//! A factor's levels, relative to the base scenario, translated into the absolute values
//! of the FMU parameters they set in that scenario.

use super::factors::{FactorDef, LevelsDef, Rule};
use cosim_engine::MasterError;
use cosim_engine::csv::Table;
use cosim_engine::ssp::load::LoadedSsp;
use cosim_engine::sweep::values;
use cosim_engine::sweep::{Factor, Level, Levels, Map, Target};
use std::collections::BTreeMap;

/// The values a scenario runs with, by `component.variable`: its parameter set over the
/// FMUs' declared start values; and the static torque needs of its baseline run.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Bases {
    /// The scenario's name, for messages.
    pub scenario: String,
    pub values: BTreeMap<String, f64>,
    /// The static need of each applied-torque output (N·m).
    pub needs: BTreeMap<String, f64>,
}

impl Bases {
    /// The values `loaded` runs with ([`values::of_loaded`]), no needs yet.
    pub fn of_loaded(scenario: &str, loaded: &LoadedSsp) -> Bases {
        Bases {
            scenario: scenario.to_owned(),
            values: values::of_loaded(loaded),
            needs: BTreeMap::new(),
        }
    }

    fn value(&self, def: &FactorDef, name: &str) -> Result<f64, MasterError> {
        self.values.get(name).copied().ok_or_else(|| {
            MasterError(format!(
                "robustness factor '{}': scenario {} has no value of {name}, which the factor \
                 is relative to (the FMUs do not declare it)",
                def.key, self.scenario
            ))
        })
    }

    /// Records the static needs of `baseline`, the scenario's run without imperfections:
    /// for each output, the median of its absolute value from the first recorded instant
    /// with the tip in the wall (`environment.penetration` > 0) to the end.
    pub fn add_needs(&mut self, baseline: &Table, outputs: &[&str]) -> Result<(), MasterError> {
        let contact = baseline
            .column("environment.penetration")
            .and_then(|p| p.iter().position(|&d| d > 0.0))
            .ok_or_else(|| {
                MasterError(format!(
                    "the baseline run of {} never touches the wall: no static torque need",
                    self.scenario
                ))
            })?;
        for &output in outputs {
            let column = baseline.column(output).ok_or_else(|| {
                MasterError(format!(
                    "the baseline run of {} has no output {output}",
                    self.scenario
                ))
            })?;
            let need = median(column[contact..].iter().map(|t| t.abs()).collect());
            if !(need.is_finite() && need > 0.0) {
                return Err(MasterError(format!(
                    "the baseline run of {}: static need of {output} is {need}",
                    self.scenario
                )));
            }
            self.needs.insert(output.to_owned(), need);
        }
        Ok(())
    }

    /// The sweep's map of one target of `def` in this scenario.
    pub fn map(&self, def: &FactorDef, rule: Rule) -> Result<Map, MasterError> {
        Ok(match rule {
            Rule::Level => Map::Level,
            Rule::RelativeTo(p) => Map::RelativeTo(self.value(def, p)?),
            Rule::Times(p) => Map::Times(self.value(def, p)?),
            Rule::Plus(p) => Map::Plus(self.value(def, p)?),
            Rule::TimesStaticNeed(output) => {
                Map::Times(self.needs.get(output).copied().ok_or_else(|| {
                    MasterError(format!(
                        "robustness factor '{}': no static need of {output} for {} \
                         (its baseline run gives it)",
                        def.key, self.scenario
                    ))
                })?)
            }
        })
    }

    /// `def` as a sweep factor of this scenario taking `levels`.
    pub fn factor(&self, def: &FactorDef, levels: Levels) -> Result<Factor, MasterError> {
        let targets = def
            .targets
            .iter()
            .map(|t| {
                let (component, variable) = t
                    .parameter
                    .split_once('.')
                    .expect("the factor table names component.variable");
                Ok(Target {
                    component: component.to_owned(),
                    variable: variable.to_owned(),
                    map: self.map(def, t.rule)?,
                })
            })
            .collect::<Result<Vec<_>, MasterError>>()?;
        Ok(Factor {
            name: def.column.to_owned(),
            levels,
            targets,
        })
    }
}

/// The median of `values` (NaN if empty or if any is NaN).
pub fn median(mut values: Vec<f64>) -> f64 {
    if values.is_empty() || values.iter().any(|v| v.is_nan()) {
        return f64::NAN;
    }
    values.sort_by(f64::total_cmp);
    let n = values.len();
    if n % 2 == 1 {
        values[n / 2]
    } else {
        0.5 * (values[n / 2 - 1] + values[n / 2])
    }
}

/// The one-factor-at-a-time levels of `def` (`quick`: its few).
pub fn levels(def: &FactorDef, quick: bool) -> Levels {
    if quick {
        return Levels::List(def.quick.iter().map(|&x| Level::Number(x)).collect());
    }
    match def.levels {
        LevelsDef::List(l) => Levels::List(l.iter().map(|&x| Level::Number(x)).collect()),
        LevelsDef::Range {
            low,
            high,
            count,
            scale,
        } => Levels::Range {
            low,
            high,
            count: Some(count),
            scale,
        },
    }
}

/// The Latin hypercube's range of `def`.
pub fn lhs_range(def: &FactorDef) -> Levels {
    let (low, high, scale) = def.lhs;
    Levels::Range {
        low,
        high,
        count: None,
        scale,
    }
}

#[cfg(test)]
mod tests {
    use super::super::factors::{APPLIED_TAU1, APPLIED_TAU2, factor};
    use super::*;

    /// fixed-spring-damper's bases as its parameter set and the FMUs' declared defaults
    /// give them (robot.m2 0.5 kg, the wall at 0.5 m with K_env 1e6 N/m).
    fn bases() -> Bases {
        let mut values: BTreeMap<String, f64> = [
            ("robot.m1", 1.0),
            ("robot.m2", 0.5),
            ("robot.tool.mass", 0.1),
            ("robot.I1", 1.0 * 0.4 * 0.4 / 12.0),
            ("robot.I2", 0.5 * 0.3 * 0.3 / 12.0),
            ("environment.wall.x", 0.5),
        ]
        .into_iter()
        .map(|(k, v)| (k.to_owned(), v))
        .collect();
        let scenario = contact_system::scenario("fixed-spring-damper").unwrap();
        for a in crate::paper::scenario_assignments(scenario) {
            if let cosim_engine::system::ParamValue::Typed(v) = a.value {
                values.insert(
                    format!("{}.{}", a.component, a.variable),
                    values::number(&v),
                );
            }
        }
        Bases {
            scenario: "fixed-spring-damper".into(),
            values,
            needs: [
                (APPLIED_TAU1.to_owned(), 3.0),
                (APPLIED_TAU2.to_owned(), 0.5),
            ]
            .into_iter()
            .collect(),
        }
    }

    fn values(f: &Factor, level: f64) -> BTreeMap<String, f64> {
        f.targets
            .iter()
            .map(|t| match t.map.value(Level::Number(level)).unwrap() {
                Level::Number(x) => (t.name(), x),
                Level::Boolean(_) => panic!("a number"),
            })
            .collect()
    }

    #[test]
    fn a_mass_error_scales_every_mass_and_inertia_of_the_controllers_model() {
        let b = bases();
        let f = b
            .factor(
                factor("mass").unwrap(),
                levels(factor("mass").unwrap(), true),
            )
            .unwrap();
        assert_eq!(f.name, "mass_error");
        let v = values(&f, 0.2);
        assert_eq!(v.len(), 5);
        assert_eq!(v["controller.model.m2"], 1.2 * 0.5);
        assert_eq!(v["controller.model.m1"], 1.2);
        assert!((v["controller.model.toolMass"] - 0.12).abs() < 1e-15);
        assert!((v["controller.model.I2"] - 1.2 * 0.5 * 0.09 / 12.0).abs() < 1e-15);
        assert_eq!(values(&f, -0.5)["controller.model.m1"], 0.5);
        // Its table columns: the level, then each parameter's value.
        assert_eq!(f.columns()[0], "mass_error");
        assert_eq!(f.columns()[2], "controller.model.m2");
    }

    #[test]
    fn ratios_and_offsets_are_of_the_scenarios_wall_and_torque_of_its_baseline() {
        let b = bases();
        let k = b
            .factor(factor("kenv").unwrap(), lhs_range(factor("kenv").unwrap()))
            .unwrap();
        // fixed-spring-damper's wall: K_env = 1e6 N/m.
        assert_eq!(values(&k, 0.1)["controller.kEnv"], 1e5);
        let w = b
            .factor(factor("wall").unwrap(), lhs_range(factor("wall").unwrap()))
            .unwrap();
        assert_eq!(values(&w, -0.005)["controller.wall.x"], 0.5 - 0.005);
        let t = b
            .factor(
                factor("torque-limit").unwrap(),
                lhs_range(factor("torque-limit").unwrap()),
            )
            .unwrap();
        let v = values(&t, 2.0);
        assert_eq!((v["robot.limits.tau1"], v["robot.limits.tau2"]), (6.0, 1.0));
        let d = b
            .factor(
                factor("delay").unwrap(),
                lhs_range(factor("delay").unwrap()),
            )
            .unwrap();
        assert_eq!(values(&d, 0.003)["robot.sensor.delay"], 0.003);
        assert!(!d.is_plain());
        assert_eq!(d.columns(), ["sensor_delay", "robot.sensor.delay"]);
    }

    #[test]
    fn a_missing_base_or_need_is_named() {
        let mut b = bases();
        b.values.remove("robot.m2");
        let e = b
            .factor(factor("mass").unwrap(), lhs_range(factor("mass").unwrap()))
            .unwrap_err()
            .0;
        assert!(e.contains("'mass'") && e.contains("robot.m2"), "{e}");
        b.needs.clear();
        let e = b
            .factor(
                factor("torque-limit").unwrap(),
                lhs_range(factor("torque-limit").unwrap()),
            )
            .unwrap_err()
            .0;
        assert!(e.contains(APPLIED_TAU1), "{e}");
    }

    #[test]
    fn static_needs_are_medians_after_first_contact() {
        let mut b = bases();
        let table = Table {
            headers: vec![
                "environment.penetration".into(),
                APPLIED_TAU1.into(),
                APPLIED_TAU2.into(),
            ],
            time: vec![0.0, 0.1, 0.2, 0.3, 0.4],
            columns: vec![
                vec![-1.0, 1e-4, 1e-4, 1e-4, 1e-4],
                vec![9.0, -5.0, -4.0, -4.0, -3.0],
                vec![9.0, 1.0, 2.0, 3.0, 4.0],
            ],
        };
        b.add_needs(&table, &[APPLIED_TAU1, APPLIED_TAU2]).unwrap();
        assert_eq!(b.needs[APPLIED_TAU1], 4.0);
        assert_eq!(b.needs[APPLIED_TAU2], 2.5);
        let mut free = table.clone();
        free.columns[0] = vec![-1.0; 5];
        assert!(
            b.add_needs(&free, &[APPLIED_TAU1])
                .unwrap_err()
                .0
                .contains("never touches")
        );
    }
}
