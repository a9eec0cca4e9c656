//! The units of an SSD (`ssc:Unit`, SSP 1.0 §5.4.x and FMI 2.0's `BaseUnit`) and the
//! conversion a connection between connectors of different units applies.

use super::xml::Element;
use crate::MasterError;
pub use crate::system::Affine;

/// A unit as FMI defines it: value in SI = factor · value + offset, with the exponents
/// of the SI base units (and rad).
#[derive(Clone, Debug, PartialEq)]
pub struct Unit {
    pub name: String,
    /// Exponents of kg, m, s, A, K, mol, cd, rad.
    pub exponents: [i32; 8],
    pub factor: f64,
    pub offset: f64,
}

const BASE_UNITS: [&str; 8] = ["kg", "m", "s", "A", "K", "mol", "cd", "rad"];

/// An `ssc:LinearTransformation` (a connection's or a mapping entry's): factor 1 and
/// offset 0 where an attribute is absent.
pub fn read_linear(element: &Element) -> Result<Affine, MasterError> {
    Ok(Affine {
        factor: element.real("factor")?.unwrap_or(1.0),
        offset: element.real("offset")?.unwrap_or(0.0),
    })
}

impl Unit {
    /// Reads an `ssc:Unit` element.
    pub fn read(element: &Element) -> Result<Unit, MasterError> {
        let name = element.required("name")?.to_owned();
        let mut unit = Unit {
            name,
            exponents: [0; 8],
            factor: 1.0,
            offset: 0.0,
        };
        for base in element.children() {
            if base.name() != "BaseUnit" {
                return Err(base.unsupported());
            }
            for (i, symbol) in BASE_UNITS.iter().enumerate() {
                unit.exponents[i] = base.integer(symbol)?.unwrap_or(0);
            }
            unit.factor = base.real("factor")?.unwrap_or(1.0);
            unit.offset = base.real("offset")?.unwrap_or(0.0);
            if unit.factor == 0.0 {
                return Err(base.error("factor=\"0\": a unit's factor must not be zero"));
            }
        }
        Ok(unit)
    }

    /// The conversion of a value in `self` to `to`: through SI, refused when the two are
    /// not the same quantity.
    pub fn conversion_to(&self, to: &Unit) -> Result<Affine, String> {
        if self.exponents != to.exponents {
            return Err(format!(
                "unit '{}' cannot be converted to '{}' (different base units)",
                self.name, to.name
            ));
        }
        // si = f1·v + o1, target = (si − o2)/f2.
        Ok(Affine {
            factor: self.factor / to.factor,
            offset: (self.offset - to.offset) / to.factor,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn unit(name: &str, exponents: [i32; 8], factor: f64, offset: f64) -> Unit {
        Unit {
            name: name.to_owned(),
            exponents,
            factor,
            offset,
        }
    }

    #[test]
    fn millimetres_to_metres_and_celsius_to_kelvin() {
        let m = unit("m", [0, 1, 0, 0, 0, 0, 0, 0], 1.0, 0.0);
        let mm = unit("mm", [0, 1, 0, 0, 0, 0, 0, 0], 1e-3, 0.0);
        let c = mm.conversion_to(&m).unwrap();
        assert_eq!(c.apply(1500.0), 1.5);
        let kelvin = unit("K", [0, 0, 0, 0, 1, 0, 0, 0], 1.0, 0.0);
        let celsius = unit("degC", [0, 0, 0, 0, 1, 0, 0, 0], 1.0, 273.15);
        assert_eq!(celsius.conversion_to(&kelvin).unwrap().apply(0.0), 273.15);
        assert!((kelvin.conversion_to(&celsius).unwrap().apply(300.0) - 26.85).abs() < 1e-12);
    }

    #[test]
    fn different_quantities_are_refused() {
        let m = unit("m", [0, 1, 0, 0, 0, 0, 0, 0], 1.0, 0.0);
        let s = unit("s", [0, 0, 1, 0, 0, 0, 0, 0], 1.0, 0.0);
        assert!(
            m.conversion_to(&s)
                .unwrap_err()
                .contains("'m' cannot be converted to 's'")
        );
    }
}
