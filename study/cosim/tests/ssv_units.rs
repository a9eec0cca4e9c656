//! A `.ssv` value given in a unit is converted to its FMU variable's unit (SSP 1.0's unit
//! conversion): through the set's unit definitions or a display unit of the variable's
//! unit, and refused when the two units are of different quantities.

mod common;

use common::fmu_dir;
use cosim_engine::ssp::load::{ParameterSetChoice, SspOptions, load};
use cosim_engine::system::ParamValue;
use fmi_values::{AnyValue, Value};
use ssp_format::ssc::Unit;
use ssp_format::ssv::{Parameter, ParameterSet};
use ssp_format::{Document, Origin};
use std::path::{Path, PathBuf};

/// A set of the one parameter `environment.wall.x` = `x` in `unit`, with `units`.
fn set(dir: &Path, x: f64, unit: Option<&str>, units: Vec<Unit>) -> PathBuf {
    let path = dir.join("wall.ssv");
    let set = ParameterSet {
        name: "wall".into(),
        description: None,
        parameters: vec![Parameter {
            name: "environment.wall.x".into(),
            value: AnyValue::Scalar(Value::Real(x)),
            unit: unit.map(str::to_owned),
            at: Origin::default(),
        }],
        units,
        at: Origin::default(),
    };
    std::fs::write(&path, set.to_xml()).unwrap();
    path
}

/// The value the loaded system sets on `environment.wall.x`, or the refusal.
fn wall_x(file: &Path) -> Result<f64, String> {
    let loaded = load(
        &fmu_dir().join(fmu_packer::ssp::SSP_FILE),
        &SspOptions {
            parameter_set: ParameterSetChoice::File(file.to_owned()),
            ..SspOptions::default()
        },
    )
    .map_err(|e| e.0)?;
    let a = loaded
        .assignments
        .iter()
        .rev()
        .find(|a| a.component == "environment" && a.variable == "wall.x")
        .expect("the set's assignment");
    match a.value {
        ParamValue::Typed(Value::Real(x)) => Ok(x),
        ref other => panic!("{other:?}"),
    }
}

fn mm() -> Unit {
    Unit {
        factor: 1e-3,
        ..Unit::si("mm", [0, 1, 0, 0, 0, 0, 0, 0])
    }
}

#[test]
fn a_value_in_a_defined_unit_is_converted_to_the_variables_unit() {
    let dir = tempfile::tempdir().unwrap();
    assert_eq!(
        wall_x(&set(dir.path(), 500.0, Some("mm"), vec![mm()])).unwrap(),
        0.5
    );
    // The variable's own unit, or none: the value as it is.
    assert_eq!(
        wall_x(&set(dir.path(), 0.5, Some("m"), vec![])).unwrap(),
        0.5
    );
    assert_eq!(wall_x(&set(dir.path(), 0.5, None, vec![])).unwrap(), 0.5);
}

#[test]
fn a_display_unit_of_the_variables_unit_is_converted_without_a_definition() {
    let dir = tempfile::tempdir().unwrap();
    // The environment FMU declares mm as a display unit of m (factor 1000).
    assert_eq!(
        wall_x(&set(dir.path(), 500.0, Some("mm"), vec![])).unwrap(),
        0.5
    );
}

#[test]
fn a_unit_of_another_quantity_is_refused_naming_both() {
    let dir = tempfile::tempdir().unwrap();
    let seconds = Unit::si("s", [0, 0, 1, 0, 0, 0, 0, 0]);
    let e = wall_x(&set(dir.path(), 500.0, Some("s"), vec![seconds])).unwrap_err();
    assert!(
        e.contains("parameter 'environment.wall.x' = 500 s")
            && e.contains("cannot be converted to 'm'")
            && e.contains("another quantity"),
        "{e}"
    );
}
