//! The values an FMU parameter, a start value or a setting in an SSP takes, and the one
//! reader of such values from text ([`Value`], [`Type`], [`Value::parse`]; a String too
//! in [`AnyValue`]); and the one
//! table of an enumeration-like Integer parameter ([`choice_enum!`], [`Choice`]).
//!
//! A crate of its own with no dependencies, at the bottom of the generic layer: the
//! physics (plain Rust), the FMI export layer, the SSP format and the co-simulation
//! engine all read and write values through it, and none of them has to depend on
//! another for it.
#![forbid(unsafe_code)]

mod any;
mod choice;
mod value;

pub use any::{AnyType, AnyValue};
pub use choice::{Choice, rule};
pub use value::{ParseError, Type, Value};
