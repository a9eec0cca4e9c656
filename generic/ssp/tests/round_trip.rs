//! Written then read gives the same model, for every document: a made-up system that
//! uses every part of the model, and random ones (names with the characters XML escapes,
//! any finite number).

use fmi_values::Value;
use proptest::prelude::*;
use ssp_format::oms::{FixedStepMaster, SimulationInformation};
use ssp_format::ssc::Unit;
use ssp_format::ssd::{
    Component, Connection, Connector, ConnectorKind, ConnectorType, DefaultExperiment,
    ParameterBinding, Source, System, SystemStructure,
};
use ssp_format::ssm::{MappingEntry, ParameterMapping};
use ssp_format::ssv::{Parameter, ParameterSet};
use ssp_format::{Affine, Document, Origin};
use std::fmt::Debug;

/// Writes `document`, reads it back, and checks that the two models are equal and that
/// writing the read model gives the same text.
fn assert_round_trip<D: Document + PartialEq + Debug>(document: &D) {
    let text = document.to_xml();
    let read = D::from_xml("written.xml", &text).unwrap_or_else(|e| panic!("{e}\n{text}"));
    assert_eq!(&read, document, "{text}");
    assert_eq!(read.to_xml(), text);
}

fn here() -> Origin {
    Origin::default()
}

fn parameter(name: &str, value: Value, unit: Option<&str>) -> Parameter {
    Parameter {
        name: name.to_owned(),
        value: value.into(),
        unit: unit.map(str::to_owned),
        at: here(),
    }
}

fn connector(
    name: &str,
    kind: ConnectorKind,
    ty: Option<ConnectorType>,
    unit: Option<&str>,
) -> Connector {
    Connector {
        name: name.to_owned(),
        kind,
        connector_type: ty,
        unit: unit.map(str::to_owned),
        at: here(),
    }
}

fn stiffness_set() -> ParameterSet {
    ParameterSet {
        name: "stiff".to_owned(),
        description: Some("a stiffer spring & a heavier mass".to_owned()),
        parameters: vec![
            parameter("k_kN", Value::Real(2.5), Some("kN/m")),
            parameter("n", Value::Integer(-3), None),
            parameter("damped", Value::Boolean(false), None),
        ],
        units: vec![Unit {
            factor: 1000.0,
            ..Unit::si("kN/m", [1, 0, -2, 0, 0, 0, 0, 0])
        }],
        at: here(),
    }
}

fn stiffness_mapping() -> ParameterMapping {
    ParameterMapping {
        entries: vec![
            MappingEntry {
                source: "k_kN".to_owned(),
                target: "spring.k".to_owned(),
                transformation: Some(Affine {
                    factor: 1000.0,
                    offset: 0.0,
                }),
                at: here(),
            },
            MappingEntry {
                source: "n".to_owned(),
                target: "spring.n".to_owned(),
                transformation: None,
                at: here(),
            },
        ],
        at: here(),
    }
}

/// Two masses on a spring, with every part of the model used once.
fn two_masses() -> SystemStructure {
    let left = Component {
        name: "left".to_owned(),
        source: "resources/mass.fmu".to_owned(),
        connectors: vec![
            connector(
                "x",
                ConnectorKind::Output,
                Some(ConnectorType::Real),
                Some("m"),
            ),
            connector("f", ConnectorKind::Input, Some(ConnectorType::Real), None),
            connector(
                "mode",
                ConnectorKind::Parameter,
                Some(ConnectorType::Integer),
                None,
            ),
            connector(
                "on",
                ConnectorKind::CalculatedParameter,
                Some(ConnectorType::Boolean),
                None,
            ),
            connector(
                "label",
                ConnectorKind::Inout,
                Some(ConnectorType::String),
                None,
            ),
            connector(
                "gear",
                ConnectorKind::Output,
                Some(ConnectorType::Enumeration),
                None,
            ),
            connector(
                "blob",
                ConnectorKind::Output,
                Some(ConnectorType::Binary),
                None,
            ),
            connector("free", ConnectorKind::Input, None, None),
        ],
        parameter_bindings: vec![ParameterBinding {
            values: Source::Inline(stiffness_set()),
            mapping: Some(Source::Inline(stiffness_mapping())),
            prefix: None,
            at: here(),
        }],
        at: here(),
    };
    let right = Component {
        name: "right".to_owned(),
        source: "resources/mass.fmu".to_owned(),
        connectors: vec![
            connector(
                "x",
                ConnectorKind::Input,
                Some(ConnectorType::Real),
                Some("mm"),
            ),
            connector("f", ConnectorKind::Output, Some(ConnectorType::Real), None),
        ],
        parameter_bindings: vec![ParameterBinding {
            values: Source::File {
                path: "resources/right.ssv".to_owned(),
                at: here(),
            },
            mapping: Some(Source::File {
                path: "resources/right.ssm".to_owned(),
                at: here(),
            }),
            prefix: Some("spring.".to_owned()),
            at: here(),
        }],
        at: here(),
    };
    SystemStructure {
        name: "two_masses".to_owned(),
        system: System {
            name: "masses".to_owned(),
            parameter_bindings: vec![ParameterBinding {
                values: Source::File {
                    path: "resources/stiff.ssv".to_owned(),
                    at: here(),
                },
                mapping: None,
                prefix: None,
                at: here(),
            }],
            components: vec![left, right],
            connections: vec![
                Connection {
                    start: ("left".to_owned(), "x".to_owned()),
                    end: ("right".to_owned(), "x".to_owned()),
                    transformation: None,
                    suppress_unit_conversion: false,
                    at: here(),
                },
                Connection {
                    start: ("right".to_owned(), "f".to_owned()),
                    end: ("left".to_owned(), "f".to_owned()),
                    transformation: Some(Affine {
                        factor: -1.0,
                        offset: 0.25,
                    }),
                    suppress_unit_conversion: true,
                    at: here(),
                },
            ],
            simulation_information: Some(SimulationInformation {
                fixed_step_master: Some(FixedStepMaster {
                    description: Some("oms-ma".to_owned()),
                    step_size: Some(1e-4),
                }),
                ..SimulationInformation::default()
            }),
            at: here(),
        },
        units: vec![
            Unit::si("m", [0, 1, 0, 0, 0, 0, 0, 0]),
            Unit {
                factor: 1e-3,
                ..Unit::si("mm", [0, 1, 0, 0, 0, 0, 0, 0])
            },
            Unit {
                offset: 273.15,
                ..Unit::si("degC", [0, 0, 0, 0, 1, 0, 0, 0])
            },
            Unit::si("cd.mol/A", [0, 0, 0, -1, 0, 1, 1, 0]),
        ],
        default_experiment: Some(DefaultExperiment {
            start_time: Some(0.5),
            stop_time: Some(10.0),
            simulation_information: Some(SimulationInformation {
                result_file: Some("masses_res.mat".to_owned()),
                logging_interval: Some(0.01),
                fixed_step_master: None,
            }),
        }),
        at: here(),
    }
}

#[test]
fn a_system_using_every_part_of_the_model_reads_back_as_written() {
    let system = two_masses();
    assert_round_trip(&system);
    let text = system.to_xml();
    let read = SystemStructure::from_xml("SystemStructure.ssd", &text).unwrap();
    assert_eq!(read.step_size(), Some(1e-4));
    // What it was read from is kept, though it is not part of the value.
    let line = text[..text.find("<ssd:Component name=\"right\"").unwrap()]
        .matches('\n')
        .count()
        + 1;
    assert_eq!(
        read.system.components[1].at.to_string(),
        format!("SystemStructure.ssd line {line}")
    );
    let resolved = read.connections().unwrap();
    assert_eq!(resolved[0].conversion.factor, 1000.0);
    assert_eq!(
        resolved[1].conversion,
        Affine {
            factor: -1.0,
            offset: 0.25
        }
    );
}

#[test]
fn a_parameter_set_and_a_mapping_read_back_as_written() {
    assert_round_trip(&stiffness_set());
    assert_round_trip(&stiffness_mapping());
    let empty = ParameterSet {
        name: String::new(),
        description: None,
        parameters: Vec::new(),
        units: Vec::new(),
        at: here(),
    };
    assert_round_trip(&empty);
}

/// Text with the characters XML escapes (`<>&'"`), the white space an attribute value
/// would otherwise lose, and any printable character.
fn text() -> impl Strategy<Value = String> {
    "[\\PC\t\n\r<>&'\"]{0,12}"
}

/// A path inside the archive, as the reader keeps it.
fn path() -> impl Strategy<Value = String> {
    "[a-z][a-z0-9_/.-]{0,20}".prop_filter("inside the archive", |p| {
        !p.starts_with("./") && !p.contains("://")
    })
}

fn number() -> impl Strategy<Value = f64> {
    any::<f64>().prop_filter("finite", |x| x.is_finite())
}

fn value() -> impl Strategy<Value = (Value, Option<String>)> {
    prop_oneof![
        (number(), proptest::option::of(text())).prop_map(|(x, u)| (Value::Real(x), u)),
        any::<i32>().prop_map(|i| (Value::Integer(i), None)),
        any::<bool>().prop_map(|b| (Value::Boolean(b), None)),
    ]
}

fn unit() -> impl Strategy<Value = Unit> {
    (
        text(),
        any::<[i32; 8]>(),
        number().prop_filter("a unit's factor is not zero", |f| *f != 0.0),
        number(),
    )
        .prop_map(|(name, exponents, factor, offset)| Unit {
            factor,
            offset,
            ..Unit::si(&name, exponents)
        })
}

fn parameter_set() -> impl Strategy<Value = ParameterSet> {
    (
        text(),
        proptest::option::of(text()),
        proptest::collection::vec((text(), value()), 0..6),
        proptest::collection::vec(unit(), 0..3),
    )
        .prop_map(|(name, description, parameters, units)| ParameterSet {
            name,
            description,
            parameters: parameters
                .into_iter()
                .map(|(name, (value, unit))| Parameter {
                    name,
                    value: value.into(),
                    unit,
                    at: here(),
                })
                .collect(),
            units,
            at: here(),
        })
}

fn affine() -> impl Strategy<Value = Affine> {
    (number(), number()).prop_map(|(factor, offset)| Affine { factor, offset })
}

fn parameter_mapping() -> impl Strategy<Value = ParameterMapping> {
    proptest::collection::vec((text(), text(), proptest::option::of(affine())), 0..5).prop_map(
        |entries| ParameterMapping {
            entries: entries
                .into_iter()
                .map(|(source, target, transformation)| MappingEntry {
                    source,
                    target,
                    transformation,
                    at: here(),
                })
                .collect(),
            at: here(),
        },
    )
}

fn source<T: Debug + Clone>(inline: impl Strategy<Value = T>) -> impl Strategy<Value = Source<T>> {
    prop_oneof![
        path().prop_map(|path| Source::File { path, at: here() }),
        inline.prop_map(Source::Inline),
    ]
}

fn binding() -> impl Strategy<Value = ParameterBinding> {
    (
        source(parameter_set()),
        proptest::option::of(source(parameter_mapping())),
        proptest::option::of(text()),
    )
        .prop_map(|(values, mapping, prefix)| ParameterBinding {
            values,
            mapping,
            prefix,
            at: here(),
        })
}

fn connector_strategy() -> impl Strategy<Value = Connector> {
    (
        text(),
        proptest::sample::select(ConnectorKind::ALL.to_vec()),
        proptest::option::of(proptest::sample::select(ConnectorType::ALL.to_vec())),
        proptest::option::of(text()),
    )
        .prop_map(|(name, kind, connector_type, unit)| Connector {
            name,
            kind,
            // A unit belongs to a Real connector only.
            unit: unit.filter(|_| connector_type == Some(ConnectorType::Real)),
            connector_type,
            at: here(),
        })
}

/// A component named `name` (names are unique in a system, connectors in a component).
fn component(name: String) -> impl Strategy<Value = Component> {
    (
        path(),
        proptest::collection::vec(connector_strategy(), 0..4),
        proptest::collection::vec(binding(), 0..2),
    )
        .prop_map(move |(source, connectors, parameter_bindings)| {
            let mut unique: Vec<Connector> = Vec::new();
            for c in connectors {
                if !unique.iter().any(|u| u.name == c.name) {
                    unique.push(c);
                }
            }
            Component {
                name: name.clone(),
                source,
                connectors: unique,
                parameter_bindings,
                at: here(),
            }
        })
}

fn simulation_information() -> impl Strategy<Value = SimulationInformation> {
    (
        proptest::option::of(text()),
        proptest::option::of(number()),
        proptest::option::of(
            (proptest::option::of(text()), proptest::option::of(number())).prop_map(
                |(description, step_size)| FixedStepMaster {
                    description,
                    step_size,
                },
            ),
        ),
    )
        .prop_map(
            |(result_file, logging_interval, fixed_step_master)| SimulationInformation {
                result_file,
                logging_interval,
                fixed_step_master,
            },
        )
}

fn system_structure() -> impl Strategy<Value = SystemStructure> {
    let components = proptest::collection::btree_set(text(), 0..3)
        .prop_flat_map(|names| names.into_iter().map(component).collect::<Vec<_>>());
    let connection = (
        text(),
        text(),
        text(),
        text(),
        proptest::option::of(affine()),
        any::<bool>(),
    )
        .prop_map(
            |(a, b, c, d, transformation, suppress_unit_conversion)| Connection {
                start: (a, b),
                end: (c, d),
                transformation,
                suppress_unit_conversion,
                at: here(),
            },
        );
    let experiment = (
        proptest::option::of(number()),
        proptest::option::of(number()),
        proptest::option::of(simulation_information()),
    )
        .prop_map(
            |(start_time, stop_time, simulation_information)| DefaultExperiment {
                start_time,
                stop_time,
                simulation_information,
            },
        );
    (
        (text(), text()),
        proptest::collection::vec(binding(), 0..2),
        components,
        proptest::collection::vec(connection, 0..3),
        proptest::option::of(simulation_information()),
        proptest::collection::vec(unit(), 0..3),
        proptest::option::of(experiment),
    )
        .prop_map(
            |(
                (name, system_name),
                parameter_bindings,
                components,
                connections,
                simulation_information,
                units,
                default_experiment,
            )| {
                SystemStructure {
                    name,
                    system: System {
                        name: system_name,
                        parameter_bindings,
                        components,
                        connections,
                        simulation_information,
                        at: here(),
                    },
                    units,
                    default_experiment,
                    at: here(),
                }
            },
        )
}

proptest! {
    #[test]
    fn any_parameter_set_reads_back_as_written(set in parameter_set()) {
        assert_round_trip(&set);
    }

    #[test]
    fn any_parameter_mapping_reads_back_as_written(mapping in parameter_mapping()) {
        assert_round_trip(&mapping);
    }

    #[test]
    fn any_system_structure_reads_back_as_written(structure in system_structure()) {
        assert_round_trip(&structure);
    }
}
