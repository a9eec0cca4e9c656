//! SSP 1.0 (System Structure and Parameterization, Modelica Association): what a writer
//! and a reader of `.ssp` packages share, the names of the format ([`names`]) and the
//! connection between two components' connectors ([`Connection`], with the conversion
//! [`Affine`] a value goes through on the way).
#![forbid(unsafe_code)]

mod connection;
pub mod names;

pub use connection::{Affine, Connection};
