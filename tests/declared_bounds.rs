//! The declared bounds of every parameter of every packaged FMU are the FMU's rules: for
//! each declared min, strict lower bound, max, choice table and the finiteness of a Real,
//! a value just outside is refused at fmi2ExitInitializationMode with the one message of
//! the export layer, the FMU staying in initialization mode, and a value on or inside it
//! is not refused by the layer. The expected messages are written here from the
//! declaration's numbers, not taken from the layer's own formatting code.

use fmi_export::{Causality, VarType, Variability, Variable};
use fmi_values::Value;
use fmu_tests::{FMUS, Fmu, Instance, fmi2Status};

/// A parameter value tried on an FMU (bounds are declared on Reals and Integers only).
trait Trial {
    fn text(self) -> String;
    fn set(self, inst: &Instance<'_>, name: &str) -> fmi2Status;
}

impl Trial for Value {
    fn text(self) -> String {
        match self {
            Value::Real(x) => x.to_string(),
            Value::Integer(x) => x.to_string(),
            Value::Boolean(b) => panic!("no bound is declared on a Boolean ({b})"),
        }
    }

    fn set(self, inst: &Instance<'_>, name: &str) -> fmi2Status {
        match self {
            Value::Real(x) => inst.set_real(name, x),
            Value::Integer(x) => inst.set_integer(name, x),
            Value::Boolean(b) => inst.set_boolean(name, b),
        }
    }
}

/// The rule as the declaration states it, in words.
fn choices_rule(choices: &[(i32, &str)]) -> String {
    let each: Vec<String> = choices.iter().map(|(k, n)| format!("{k} ({n})")).collect();
    let (last, rest) = each.split_last().expect("a choice table is not empty");
    if rest.is_empty() {
        format!("must be {last}")
    } else {
        format!("must be {} or {last}", rest.join(", "))
    }
}

/// The values just outside each declared rule of `v`, with the rule they break; and the
/// values on or just inside each bound.
fn cases(v: &Variable) -> (Vec<(Value, String)>, Vec<Value>) {
    let (mut outside, mut inside) = (Vec::new(), Vec::new());
    match v.var_type {
        VarType::Real => {
            if let Some(lo) = v.min {
                if v.min_exclusive {
                    outside.push((Value::Real(lo), format!("must be > {lo}")));
                    inside.push(Value::Real(lo.next_up()));
                } else {
                    outside.push((Value::Real(lo.next_down()), format!("must be >= {lo}")));
                    inside.push(Value::Real(lo));
                }
            }
            if let Some(hi) = v.max {
                outside.push((Value::Real(hi.next_up()), format!("must be <= {hi}")));
                inside.push(Value::Real(hi));
            }
            if v.infinite_allowed {
                outside.push((Value::Real(f64::NAN), "must be a number".to_owned()));
            } else {
                for x in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
                    outside.push((Value::Real(x), "must be finite".to_owned()));
                }
            }
        }
        VarType::Integer if !v.choices.is_empty() => {
            let rule = choices_rule(v.choices);
            let lo = v.choices.iter().map(|c| c.0).min().unwrap();
            let hi = v.choices.iter().map(|c| c.0).max().unwrap();
            for x in [lo - 1, hi + 1, i32::MIN, i32::MAX] {
                outside.push((Value::Integer(x), rule.clone()));
            }
            for x in lo..=hi {
                if v.choices.iter().any(|c| c.0 == x) {
                    inside.push(Value::Integer(x));
                } else {
                    outside.push((Value::Integer(x), rule.clone()));
                }
            }
        }
        VarType::Integer => {
            if let Some(lo) = v.min {
                outside.push((Value::Integer(lo as i32 - 1), format!("must be >= {lo}")));
                inside.push(Value::Integer(lo as i32));
            }
            if let Some(hi) = v.max {
                outside.push((Value::Integer(hi as i32 + 1), format!("must be <= {hi}")));
                inside.push(Value::Integer(hi as i32));
            }
        }
        VarType::Boolean => {}
    }
    (outside, inside)
}

/// Parameters whose value on a declared bound breaks a rule that ties it to another
/// parameter at its start value (refused by the model, not by the layer): a link of
/// 5e-324 m is shorter than its centre of mass; a profile with a speed limit of 5e-324
/// m/s takes longer than a double can say.
const CROSS_RULES: &[(&str, &str, &str)] = &[
    ("robot", "L1", "`lc1`"),
    ("robot", "L2", "`lc2`"),
    ("controller", "model.L1", "`model.lc1`"),
    ("controller", "model.L2", "`model.lc2`"),
    (
        "controller",
        "traj.vmax",
        "infeasible tangential trajectory",
    ),
];

/// A fresh instance in initialization mode.
fn initializing(inst: &Instance<'_>) {
    assert_eq!(inst.reset(), fmi2Status::Ok);
    assert_eq!(inst.setupExperiment(None, 0.0, None), fmi2Status::Ok);
    assert_eq!(inst.enterInitializationMode(), fmi2Status::Ok);
    inst.log.take();
}

#[test]
fn every_declared_bound_is_enforced_by_the_layer_with_one_message() {
    let (mut refused, mut accepted, mut by_cross_rule) = (0, 0, Vec::new());
    for entry in FMUS {
        let fmu = Fmu::open(entry.model_identifier());
        let inst = fmu.instantiate("declared bounds");
        for v in (entry.model.variables)()
            .iter()
            .filter(|v| v.causality == Causality::Parameter)
        {
            assert_ne!(
                v.variability,
                Variability::Tunable,
                "{}: a tunable parameter would be checked at fmi2SetReal too: add that case",
                v.name
            );
            let (outside, inside) = cases(v);
            for (value, rule) in outside {
                initializing(&inst);
                // Setting it is allowed (FMI checks parameters when initialization ends).
                assert_eq!(value.set(&inst, v.name), fmi2Status::Ok, "{}", v.name);
                assert_eq!(
                    inst.exitInitializationMode(),
                    fmi2Status::Error,
                    "{} = {value:?}",
                    v.name
                );
                let messages = inst.log.take();
                let expected = format!(
                    "fmi2ExitInitializationMode: parameter `{}` = {}: {rule} (declared bound) (the FMU stays in initialization mode; set a valid value and call again)",
                    v.name,
                    value.text()
                );
                assert_eq!(
                    messages
                        .iter()
                        .map(|m| (m.status, m.message.as_str()))
                        .collect::<Vec<_>>(),
                    vec![(fmi2Status::Error, expected.as_str())],
                    "{}",
                    fmu.id
                );
                // The FMU kept its state: still initializing, a corrected value goes through.
                let start = match v.start {
                    fmi_export::Start::Real(x) => Value::Real(x),
                    fmi_export::Start::Integer(x) => Value::Integer(x),
                    fmi_export::Start::Boolean(_) => unreachable!(),
                };
                assert_eq!(start.set(&inst, v.name), fmi2Status::Ok);
                assert_eq!(
                    inst.exitInitializationMode(),
                    fmi2Status::Ok,
                    "{:#?}",
                    inst.log.take()
                );
                refused += 1;
            }
            for value in inside {
                initializing(&inst);
                assert_eq!(value.set(&inst, v.name), fmi2Status::Ok, "{}", v.name);
                let status = inst.exitInitializationMode();
                let messages = inst.log.take();
                assert!(
                    messages
                        .iter()
                        .all(|m| !m.message.contains("(declared bound)")),
                    "{}: {} = {value:?} is inside its declaration: {messages:#?}",
                    fmu.id,
                    v.name
                );
                if status == fmi2Status::Ok {
                    accepted += 1;
                    continue;
                }
                assert_eq!(status, fmi2Status::Error);
                let cross = CROSS_RULES
                    .iter()
                    .find(|(id, name, _)| *id == fmu.id && *name == v.name)
                    .unwrap_or_else(|| {
                        panic!("{}: {} = {value:?} refused: {messages:#?}", fmu.id, v.name)
                    });
                assert!(
                    messages.iter().any(|m| m.message.contains(cross.2)),
                    "{}: {} = {value:?}: {messages:#?}",
                    fmu.id,
                    v.name
                );
                by_cross_rule.push(format!("{}.{}", fmu.id, v.name));
            }
        }
    }
    // Each listed cross rule was met (a stale entry would hide nothing, but says
    // something false).
    for (id, name, _) in CROSS_RULES {
        assert!(
            by_cross_rule.contains(&format!("{id}.{name}")),
            "{id}.{name} was accepted on its bound: remove it from CROSS_RULES"
        );
    }
    assert!(
        refused > 200 && accepted > 50,
        "{refused} refused, {accepted} accepted"
    );
    println!("{refused} values outside a declaration refused, {accepted} on or inside accepted");
}

/// A strict bound, which the XML can only write as `min`, is said in the description.
#[test]
fn a_strict_bound_is_said_in_the_xml() {
    for entry in FMUS {
        let fmu = Fmu::open(entry.model_identifier());
        for v in (entry.model.variables)().iter().filter(|v| v.min_exclusive) {
            let lo = v.min.expect("a strict bound has a value");
            let sv = fmu.var(v.name);
            assert!(
                sv.description
                    .as_deref()
                    .is_some_and(|d| d.ends_with(&format!("(> {lo})"))),
                "{}: {} {:?}",
                fmu.id,
                v.name,
                sv.description
            );
            assert_eq!(
                fmu_tests::real_bounds(sv).0,
                lo,
                "{}: the XML's min of {}",
                fmu.id,
                v.name
            );
        }
    }
}

/// The controller's double-S planner keeps its own preconditions (a zero or infinite
/// limit makes its segment durations 0/0 or inf; the physics' own unit and property tests
/// call it with such values, and the master calls it outside an FMU): the one place a
/// declared bound is checked again, behind the layer, so never reached from the FMU.
const PLANNER_PRECONDITIONS: &[&str] = &[
    "traj.vmax",
    "traj.amax",
    "traj.jmax",
    "traj.y0",
    "traj.y1",
    "traj.tStart",
];

/// `M::configure` (the model's own checks and the physics' `validate`), given the start
/// values with one parameter outside its declaration.
fn configure_alone(
    alone: fn(&fmi_export::Values) -> Result<f64, String>,
    variables: &[Variable],
    v: &Variable,
    value: Value,
) -> Result<(), String> {
    let mut values = fmi_export::Values::from_starts(variables);
    let slot = v.value_reference as usize;
    match value {
        Value::Real(x) => values.reals[slot] = x,
        Value::Integer(x) => values.integers[slot] = x,
        Value::Boolean(x) => values.booleans[slot] = x,
    }
    alone(&values).map(|_| ())
}

/// No model and no physics validation repeats a declared bound: with the layer's check
/// left out, a value outside its declaration (the others at their starts) is not refused
/// in the parameter's name. What is refused then is a rule that ties it to another one
/// (`lc1` must be <= `L1`), which names that other, or a choice read by a model whose
/// declaration does not take its table (which would be a bug, and is refused here too).
#[test]
fn no_model_repeats_a_declared_bound() {
    let mut checked = 0;
    for entry in FMUS {
        let variables = (entry.model.variables)();
        let configure = |variables: &[Variable], v: &Variable, value: Value| {
            configure_alone(entry.model.configure_alone, variables, v, value)
        };
        for v in variables
            .iter()
            .filter(|v| v.causality == Causality::Parameter)
        {
            for (value, rule) in cases(v).0 {
                if v.var_type == VarType::Integer && !v.choices.is_empty() {
                    // A choice outside its table cannot become an enum variant: the model
                    // reads it through the same table (`Values::choice`), which refuses
                    // it without a second spelling of the rule.
                    let e = configure(&variables, v, value).expect_err(v.name);
                    assert!(e.contains("Integer value reference"), "{}: {e}", v.name);
                    continue;
                }
                match configure(&variables, v, value) {
                    Ok(()) => {}
                    Err(e) if PLANNER_PRECONDITIONS.contains(&v.name) => {
                        assert!(e.starts_with("infeasible tangential trajectory"), "{e}");
                    }
                    Err(e) => {
                        // Refused in its own name, the rule must tie it to another
                        // parameter (`lc1` = inf: must be <= L1 = 0.4).
                        if let Some((_, refusal)) = e.split_once(&format!("`{}` = ", v.name)) {
                            let others = refusal
                                .split(|c: char| !(c.is_alphanumeric() || c == '.'))
                                .filter(|word| {
                                    *word != v.name
                                        && variables.iter().any(|o| {
                                            o.causality == Causality::Parameter && o.name == *word
                                        })
                                })
                                .count();
                            assert!(
                                others > 0,
                                "{}: {} = {value:?} ({rule}) is refused again by the model: {e}",
                                entry.model_identifier(),
                                v.name
                            );
                        }
                    }
                }
                checked += 1;
            }
        }
    }
    assert!(checked > 150, "{checked}");
}
