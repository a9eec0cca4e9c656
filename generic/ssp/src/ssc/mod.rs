//! What all SSP documents share (`ssc:`): units (`ssc:Unit` with FMI 2.0's `BaseUnit`),
//! the conversion between two units of one quantity, and the linear transformation
//! (`ssc:LinearTransformation`, an [`Affine`](crate::Affine)).

mod read;
mod write;

pub(crate) use read::{read_linear, read_units};
pub(crate) use write::{linear_node, units_node};

use crate::{Affine, Origin};

/// A unit as FMI defines it: value in SI = factor · value + offset, with the exponents of
/// the SI base units and rad.
#[derive(Clone, Debug, PartialEq)]
pub struct Unit {
    pub name: String,
    /// Exponents of kg, m, s, A, K, mol, cd, rad (in this order).
    pub exponents: [i32; 8],
    pub factor: f64,
    pub offset: f64,
    pub at: Origin,
}

impl Unit {
    /// A unit of these exponents with factor 1 and offset 0.
    pub fn si(name: &str, exponents: [i32; 8]) -> Unit {
        Unit {
            name: name.to_owned(),
            exponents,
            factor: 1.0,
            offset: 0.0,
            at: Origin::default(),
        }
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
mod tests;
