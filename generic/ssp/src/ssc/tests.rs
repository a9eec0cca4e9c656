use super::*;

const LENGTH: [i32; 8] = [0, 1, 0, 0, 0, 0, 0, 0];
const TEMPERATURE: [i32; 8] = [0, 0, 0, 0, 1, 0, 0, 0];

fn unit(name: &str, exponents: [i32; 8], factor: f64, offset: f64) -> Unit {
    Unit {
        factor,
        offset,
        ..Unit::si(name, exponents)
    }
}

#[test]
fn millimetres_to_metres_and_celsius_to_kelvin() {
    let m = unit("m", LENGTH, 1.0, 0.0);
    let mm = unit("mm", LENGTH, 1e-3, 0.0);
    let c = mm.conversion_to(&m).unwrap();
    assert_eq!(c.apply(1500.0), 1.5);
    let kelvin = unit("K", TEMPERATURE, 1.0, 0.0);
    let celsius = unit("degC", TEMPERATURE, 1.0, 273.15);
    assert_eq!(celsius.conversion_to(&kelvin).unwrap().apply(0.0), 273.15);
    assert!((kelvin.conversion_to(&celsius).unwrap().apply(300.0) - 26.85).abs() < 1e-12);
}

#[test]
fn different_quantities_are_refused() {
    let m = unit("m", LENGTH, 1.0, 0.0);
    let s = unit("s", [0, 0, 1, 0, 0, 0, 0, 0], 1.0, 0.0);
    assert!(
        m.conversion_to(&s)
            .unwrap_err()
            .contains("'m' cannot be converted to 's'")
    );
}
