//! SSP 1.0 (System Structure and Parameterization, Modelica Association): one model of
//! the documents an `.ssp` package holds, written to XML and read back by the same types.
//!
//! A writer (a packer) builds the model and calls [`Document::to_xml`]; a reader (a
//! co-simulation master) calls [`Document::from_xml`] on each document of an archive and
//! gets the same model back, with where each item was read ([`Origin`]). Reading an
//! archive (zip) is not this crate's job: the caller hands it each document's text and
//! fetches the files the model refers to ([`ssd::Source::File`]).
//!
//! The names of the crate:
//!
//! - [`Document`]: a document read from its text and written back to text, implemented by
//!   the three documents below. Every refusal is an [`SspError`] that names the file, the
//!   element and its line; a DTD (and with it entity expansion) is refused.
//! - [`ssd`]: the system structure (`SystemStructure.ssd`): [`ssd::SystemStructure`] with
//!   its [`ssd::System`] of FMU [`ssd::Component`]s, their [`ssd::Connector`]s
//!   ([`ssd::ConnectorKind`], [`ssd::ConnectorType`]), the [`ssd::Connection`]s as
//!   declared, [`ssd::ParameterBinding`]s (values and mapping each a [`ssd::Source`]:
//!   a file of the archive or inline), units and the [`ssd::DefaultExperiment`].
//!   [`ssd::SystemStructure::connections`] gives the connections a co-simulation runs, each
//!   a [`Connection`] with the conversion ([`Affine`]) its units or linear transformation
//!   give; [`ssd::SystemStructure::step_size`] the communication step.
//! - [`ssv`]: a parameter set (`.ssv`): [`ssv::ParameterSet`] of [`ssv::Parameter`]s,
//!   each a name, a value ([`fmi_values::Value`]) and the unit it is given in.
//! - [`ssm`]: a parameter mapping (`.ssm`): [`ssm::ParameterMapping`] of
//!   [`ssm::MappingEntry`]s, applied to a set by [`ssm::ParameterMapping::apply`] (a
//!   binding applies its mapping and prefix with [`ssd::ParameterBinding::apply`]).
//! - [`ssc`]: what the documents share: [`ssc::Unit`] and the conversion between two
//!   units.
//! - [`oms`]: OMSimulator's annotation, where SSP systems keep their fixed communication
//!   step ([`oms::SimulationInformation`], [`oms::FixedStepMaster`]).
//! - [`names`]: the names the standard fixes (namespaces, the SSD's file name, the MIME
//!   types of components and resources).
//! - [`Connection`] and [`Affine`]: an output of one component feeding an input of
//!   another, with the conversion on the way; also the type of a system written as a
//!   static table.
//! - [`Origin`]: where an item was read, for messages; never part of its value.
//! - [`MAX_DOCUMENT_BYTES`]: the largest document read; an archive reader stops there.
//!
//! What SSP allows and the model does not hold is refused when read, naming the element
//! and its line: nested systems, signal dictionaries, components other than Co-Simulation
//! FMUs, connections to the system's own connectors, mapping transformations other than
//! linear, String, Enumeration and Binary parameter values, sources outside the archive.
#![forbid(unsafe_code)]

mod connection;
mod document;
mod error;
pub mod names;
pub mod oms;
mod origin;
mod schema;
pub mod ssc;
pub mod ssd;
pub mod ssm;
pub mod ssv;
mod xml;

pub use connection::{Affine, Connection};
pub use document::Document;
pub use error::SspError;
pub use origin::Origin;
pub use xml::MAX_DOCUMENT_BYTES;
