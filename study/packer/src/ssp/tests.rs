use super::declarations::component;
use super::structure::connectors_of;
use super::*;
use contact_system::{COMPONENTS, SCENARIOS, connections};
use fmi_export::{Causality, VarType};
use ssp_format::Document;
use ssp_format::names::{SSB_NAMESPACE, SSC_NAMESPACE, SSD_FILE, SSD_NAMESPACE, SSV_NAMESPACE};
use ssp_format::ssd::{ConnectorType, SystemStructure};
use std::collections::{BTreeSet, HashMap};
use std::fs;
use std::io::Read;
use std::path::PathBuf;

/// The SSD binding the default scenario, as written and read back by `ssp_format`'s
/// reader.
fn written_ssd() -> (String, SystemStructure) {
    let text = system_structure(DEFAULT_SCENARIO).unwrap().to_xml();
    let read = SystemStructure::from_xml(SSD_FILE, &text).unwrap();
    (text, read)
}

/// The archive holds exactly the SSD, the FMUs (copied as they are) and one parameter set
/// per scenario, each document the text of its model.
#[test]
fn the_archive_holds_the_documents_as_written() {
    let dir = scratch("archive");
    let fmus = dir.join("fmus");
    fs::create_dir_all(&fmus).unwrap();
    let mut expected = vec![(
        SSD_FILE.to_owned(),
        system_structure(DEFAULT_SCENARIO).unwrap().to_xml(),
    )];
    for c in COMPONENTS {
        let bytes = format!("fake {}", c.model_identifier);
        fs::write(fmus.join(format!("{}.fmu", c.model_identifier)), &bytes).unwrap();
        expected.push((component_source(c), bytes));
    }
    for s in SCENARIOS {
        expected.push((
            parameter_set_path(s.name),
            parameter_set(s).unwrap().to_xml(),
        ));
    }
    let ssp = dir.join(SSP_FILE);
    write_ssp(&ssp, &fmus, DEFAULT_SCENARIO).unwrap();
    let mut archive = zip::ZipArchive::new(fs::File::open(&ssp).unwrap()).unwrap();
    let mut entries = Vec::new();
    for i in 0..archive.len() {
        let mut entry = archive.by_index(i).unwrap();
        let mut text = String::new();
        entry.read_to_string(&mut text).unwrap();
        entries.push((entry.name().unwrap().to_string(), text));
    }
    assert_eq!(entries, expected);
    assert!(!ssp.with_extension("ssp.partial").exists());
    fs::remove_dir_all(dir).unwrap();
}

/// A fresh directory for one test.
fn scratch(test: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("fmu-packer-ssp-{}-{test}", std::process::id()));
    let _ = fs::remove_dir_all(&dir);
    fs::create_dir_all(&dir).unwrap();
    dir
}

#[test]
fn connectors_and_parameters_match_the_fmu_declarations() {
    let (_, ssd) = written_ssd();
    let mut kinds = HashMap::new();
    for c in &ssd.system.components {
        let declarations = declarations(component(&c.name).unwrap().model_identifier).unwrap();
        assert!(!c.connectors.is_empty());
        for k in &c.connectors {
            let v = declarations.iter().find(|v| v.name == k.name).unwrap();
            assert_eq!(
                k.kind.as_str(),
                v.causality.as_str(),
                "{}.{}",
                c.name,
                k.name
            );
            assert!(matches!(
                v.causality,
                Causality::Input | Causality::Output | Causality::Parameter
            ));
            let ty = match k.connector_type {
                Some(ConnectorType::Real) => VarType::Real,
                Some(ConnectorType::Integer) => VarType::Integer,
                Some(ConnectorType::Boolean) => VarType::Boolean,
                other => panic!("{}.{}: type {other:?}", c.name, k.name),
            };
            assert_eq!(ty, v.var_type, "{}.{}", c.name, k.name);
            if ty == VarType::Real {
                assert_eq!(k.unit.as_deref(), v.unit, "{}.{}", c.name, k.name);
            } else {
                assert_eq!(k.unit, None, "{}.{}", c.name, k.name);
            }
            kinds.insert((c.name.clone(), k.name.clone()), v.causality);
        }
    }
    for c in &ssd.system.connections {
        assert_eq!(kinds[&c.start], Causality::Output, "{:?}", c.start);
        assert_eq!(kinds[&c.end], Causality::Input, "{:?}", c.end);
    }
    // Every connected input is a connector, and no unconnected input is (FMPy needs a
    // connection for each input connector).
    let inputs = kinds.values().filter(|k| **k == Causality::Input).count();
    assert_eq!(inputs, connections().count());
    // Every parameter a scenario's set writes is a parameter of its FMU, of its type,
    // and a parameter connector.
    for p in SCENARIOS.iter().flat_map(|s| s.settings()) {
        let declarations = declarations(component(p.component).unwrap().model_identifier).unwrap();
        let v = declarations.iter().find(|v| v.name == p.name).unwrap();
        let at = format!("{}.{}", p.component, p.name);
        assert_eq!(v.causality, Causality::Parameter, "{at}");
        assert_eq!(p.value.ty(), v.var_type, "{at}");
        assert_eq!(
            kinds.get(&(p.component.to_owned(), p.name.to_owned())),
            Some(&Causality::Parameter),
            "{at} is not a parameter connector",
        );
    }
}

#[test]
fn the_ssd_has_the_ssp_namespaces_and_units() {
    let (text, ssd) = written_ssd();
    assert!(text.contains(&format!(
        "<ssd:SystemStructureDescription xmlns:ssd=\"{SSD_NAMESPACE}\""
    )));
    for (prefix, ns) in [
        ("ssd", SSD_NAMESPACE),
        ("ssc", SSC_NAMESPACE),
        ("ssv", SSV_NAMESPACE),
        ("ssb", SSB_NAMESPACE),
    ] {
        assert!(
            text.contains(&format!("xmlns:{prefix}=\"{ns}\"")),
            "{prefix}"
        );
    }
    assert!(text.contains("<ssc:Unit name=\"N.m\">"));
    assert!(text.contains(
        "<ssd:ParameterBinding type=\"application/x-ssp-parameter-set\" \
         source=\"resources/fixed-spring-damper.ssv\"/>"
    ));
    let defined: BTreeSet<&str> = ssd.units.iter().map(|u| u.name.as_str()).collect();
    for c in &ssd.system.components {
        for unit in c.connectors.iter().filter_map(|k| k.unit.as_deref()) {
            assert!(defined.contains(unit), "unit {unit} is not defined");
        }
    }
    // The connections resolve: every unit is declared, and none needs a conversion.
    let resolved = ssd.connections().unwrap();
    assert_eq!(resolved.len(), connections().count());
    assert!(resolved.iter().all(|c| c.conversion.is_identity()));
}

/// `^[a-zA-Z][a-zA-Z0-9_]*$`, the identifiers OMSimulator accepts as model, system
/// and component names.
fn is_plain_identifier(name: &str) -> bool {
    let mut chars = name.chars();
    chars.next().is_some_and(|c| c.is_ascii_alphabetic())
        && chars.all(|c| c.is_ascii_alphanumeric() || c == '_')
}

#[test]
fn every_name_a_tool_takes_as_an_identifier_is_plain() {
    assert!(is_plain_identifier("robot_contact") && is_plain_identifier("a1"));
    for bad in ["robot-contact", "1robot", "", "_x", "a.b", "a b"] {
        assert!(!is_plain_identifier(bad), "{bad}");
    }
    for scenario in SCENARIOS {
        let ssd = system_structure(scenario.name).unwrap();
        let mut names = vec![ssd.name.clone(), ssd.system.name.clone()];
        names.extend(ssd.system.components.iter().map(|c| c.name.clone()));
        for c in &ssd.system.connections {
            names.push(c.start.0.clone());
            names.push(c.end.0.clone());
        }
        assert!(names.len() > 2 + COMPONENTS.len());
        for name in names {
            assert!(
                is_plain_identifier(&name),
                "'{name}' in the .ssd binding {} is not a plain identifier",
                scenario.name
            );
        }
    }
}

#[test]
fn the_default_experiment_carries_the_omsimulator_annotation() {
    let (text, ssd) = written_ssd();
    let experiment = ssd.default_experiment.expect("a DefaultExperiment");
    let info = experiment
        .simulation_information
        .expect("oms:SimulationInformation");
    assert_eq!(info.result_file.as_deref(), Some("robot_contact_res.mat"));
    assert_eq!(info.logging_interval, Some(1e-3));
    assert!(
        text.contains("<ssc:Annotation type=\"org.openmodelica\">"),
        "{text}"
    );
    assert!(
        text.contains("<ssd:DefaultExperiment startTime=\"0\" stopTime=\"2\">"),
        "{text}"
    );
}

/// The SSD writer describes a component from any FMU of the registry: the test-only
/// fault FMU in the environment's place has the environment's tip inputs and force
/// outputs as connectors; an FMU the registry lacks is refused.
#[test]
fn a_test_only_fmu_can_take_a_components_place() {
    let stand_in = contact_system::Component {
        name: "environment",
        model_identifier: "fault",
    };
    let names: Vec<String> = connectors_of(&stand_in)
        .unwrap()
        .into_iter()
        .map(|c| format!("{} {}", c.kind, c.name))
        .collect();
    assert_eq!(
        names,
        [
            "input tip.x",
            "input tip.y",
            "input tip.vx",
            "input tip.vy",
            "output force.fx",
            "output force.fy",
            "output steps",
            "output armed",
        ]
    );
    let unknown = contact_system::Component {
        name: "environment",
        model_identifier: "nonesuch",
    };
    assert!(connectors_of(&unknown).is_err());
}

#[test]
fn the_system_tables_match_the_declarations() {
    check_system().unwrap();
}
