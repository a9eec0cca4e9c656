//! Any SSP through `cosim_engine::ssp`: the paper's scenarios through the SSP equal the system
//! built from the registry tables bit for bit; bindings on components, mappings,
//! transformations; and every malformed or hostile SSP a clear error.

mod common;

use common::{fmu_dir, set};
use contact_system::SCENARIOS;
use cosim_engine::algorithm::RunOptions;
use cosim_engine::observer::CsvFile;
use cosim_engine::ssp::load::{LoadedSsp, ParameterSetChoice, SspOptions, load};
use cosim_engine::system::Assignment;
use cosim_engine::system::System;
use fmu_packer::ssp::SSP_FILE;
use ssp_format::names::SSD_FILE;
use std::fs;
use std::io::{Read, Write};
use std::path::{Path, PathBuf};

fn ssp() -> PathBuf {
    fmu_dir().join(SSP_FILE)
}

/// Runs a loaded system and returns the CSV's bytes.
fn csv_of(mut system: System, assignments: &[Assignment], stop: f64, step: f64) -> Vec<u8> {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("run.csv");
    system
        .run(
            assignments,
            &RunOptions {
                start_time: 0.0,
                stop_time: stop,
                step,
                output_interval: 1e-3,
                step_control: None,
            },
            &mut [&mut CsvFile::new(&csv)],
        )
        .unwrap();
    fs::read(csv).unwrap()
}

/// Runs a loaded system and reads its CSV back.
fn table_of(
    system: System,
    assignments: &[Assignment],
    stop: f64,
    step: f64,
) -> cosim_engine::csv::Table {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("run.csv");
    fs::write(&csv, csv_of(system, assignments, stop, step)).unwrap();
    cosim_engine::csv::read(&csv).unwrap()
}

fn named(set: &str) -> SspOptions {
    SspOptions {
        parameter_set: ParameterSetChoice::Named(set.to_owned()),
        ..SspOptions::default()
    }
}

fn load_error(path: &Path, options: &SspOptions) -> String {
    match load(path, options) {
        Ok(_) => panic!("{} was accepted", path.display()),
        Err(e) => e.0,
    }
}

/// The text of an archive entry.
fn entry(archive: &Path, name: &str) -> String {
    let mut zip = zip::ZipArchive::new(fs::File::open(archive).unwrap()).unwrap();
    let mut text = String::new();
    zip.by_name(name)
        .unwrap()
        .read_to_string(&mut text)
        .unwrap();
    text
}

/// A copy of `archive` in `dir` with the entries of `replace` replaced (or added), and
/// the entries of `remove` left out.
fn rewrite(archive: &Path, dir: &Path, replace: &[(&str, &str)], remove: &[&str]) -> PathBuf {
    let out = dir.join(archive.file_name().unwrap());
    let mut zip_in = zip::ZipArchive::new(fs::File::open(archive).unwrap()).unwrap();
    let mut zip = zip::ZipWriter::new(fs::File::create(&out).unwrap());
    for i in 0..zip_in.len() {
        let e = zip_in.by_index(i).unwrap();
        let name: String = e.name().unwrap().to_string();
        if !remove.contains(&name.as_str()) && !replace.iter().any(|(n, _)| *n == name) {
            zip.raw_copy_file(e).unwrap();
        }
    }
    for (name, text) in replace {
        zip.start_file(*name, zip::write::SimpleFileOptions::default())
            .unwrap();
        zip.write_all(text.as_bytes()).unwrap();
    }
    zip.finish().unwrap();
    out
}

/// The SSD of our SSP with `from` replaced by `to` (which must occur).
fn ssd_with(dir: &Path, from: &str, to: &str) -> PathBuf {
    let ssd = entry(&ssp(), SSD_FILE);
    assert!(ssd.contains(from), "the SSD has no '{from}'");
    rewrite(&ssp(), dir, &[(SSD_FILE, &ssd.replacen(from, to, 1))], &[])
}

/// The line of the first occurrence of `needle` in `text` (1-based).
fn line_of(text: &str, needle: &str) -> usize {
    text[..text.find(needle).unwrap()].matches('\n').count() + 1
}

#[test]
fn every_scenario_through_the_ssp_equals_the_registry_system_bit_for_bit() {
    for scenario in SCENARIOS {
        let LoadedSsp {
            system,
            assignments,
            ..
        } = load(&ssp(), &named(scenario.name)).unwrap();
        let through_ssp = csv_of(system, &assignments, scenario.stop_time, 1e-3);
        let registry = csv_of(
            System::load(&cosim::paper::system(&fmu_dir())).unwrap(),
            &cosim::paper::scenario_assignments(scenario),
            scenario.stop_time,
            1e-3,
        );
        assert!(
            through_ssp == registry,
            "{}: the SSP run differs from the registry system's",
            scenario.name
        );
    }
}

#[test]
fn held_inputs_through_the_ssp_equal_the_registry_system_bit_for_bit() {
    let scenario = &SCENARIOS[2];
    let LoadedSsp {
        system,
        assignments,
        ..
    } = load(
        &ssp(),
        &SspOptions {
            leave_out: cosim::paper::interface_model_inputs(),
            ..named(scenario.name)
        },
    )
    .unwrap();
    let through_ssp = csv_of(system, &assignments, 0.5, 1e-4);
    let registry = csv_of(
        System::load(&cosim::paper::held_system(&fmu_dir())).unwrap(),
        &cosim::paper::scenario_assignments(scenario),
        0.5,
        1e-4,
    );
    assert!(through_ssp == registry);
}

#[test]
fn the_bound_set_is_applied_and_a_named_set_replaces_it() {
    let LoadedSsp {
        assignments,
        ssp: s,
        ..
    } = load(&ssp(), &SspOptions::default()).unwrap();
    let default = contact_system::scenario(fmu_packer::ssp::DEFAULT_SCENARIO).unwrap();
    assert_eq!(assignments, cosim::paper::scenario_assignments(default));
    assert_eq!(s.step_size, Some(1e-3));
    assert_eq!(s.stop_time, Some(2.0));
    let LoadedSsp { assignments, .. } = load(&ssp(), &named("variable-rigid")).unwrap();
    let variable = contact_system::scenario("variable-rigid").unwrap();
    assert_eq!(assignments, cosim::paper::scenario_assignments(variable));
    let e = load_error(&ssp(), &named("no-such-set"));
    assert!(e.contains("no parameter set 'no-such-set'"), "{e}");
    assert!(e.contains("fixed-rigid"), "the sets are listed: {e}");
}

/// fixed-rigid's parameters, but as a binding on each component with names relative to
/// it, one through an `.ssm` mapping: the same run to the last bit.
#[test]
fn component_bindings_and_mappings_set_what_the_system_binding_sets() {
    let dir = tempfile::tempdir().unwrap();
    let scenario = contact_system::scenario("fixed-rigid").unwrap();
    let ssv = |component: &str, rename: &dyn Fn(&str) -> String| {
        let mut text = String::from(
            "<?xml version=\"1.0\"?>\n<ssv:ParameterSet xmlns:ssv=\"http://ssp-standard.org/SSP1/SystemStructureParameterValues\" version=\"1.0\" name=\"mine\"><ssv:Parameters>",
        );
        for s in scenario
            .settings()
            .iter()
            .filter(|s| s.component == component)
        {
            let value = match s.value {
                fmi_values::Value::Real(x) => format!("<ssv:Real value=\"{x:e}\"/>"),
                fmi_values::Value::Integer(i) => format!("<ssv:Integer value=\"{i}\"/>"),
                fmi_values::Value::Boolean(b) => format!("<ssv:Boolean value=\"{b}\"/>"),
            };
            text += &format!(
                "<ssv:Parameter name=\"{}\">{value}</ssv:Parameter>",
                rename(s.name)
            );
        }
        text + "</ssv:Parameters></ssv:ParameterSet>"
    };
    // The environment's set uses names of its own, mapped onto the FMU's by an .ssm.
    let mut ssm = String::from(
        "<ssm:ParameterMapping xmlns:ssm=\"http://ssp-standard.org/SSP1/SystemStructureParameterMapping\" version=\"1.0\">",
    );
    for s in scenario
        .settings()
        .iter()
        .filter(|s| s.component == "environment")
    {
        ssm += &format!(
            "<ssm:MappingEntry source=\"my_{}\" target=\"{}\"/>",
            s.name.replace('.', "_"),
            s.name
        );
    }
    ssm += "</ssm:ParameterMapping>";
    let mut ssd = entry(&ssp(), SSD_FILE);
    // No system binding; one binding on each component that the scenario sets.
    let system_binding = &ssd[ssd.find("    <ssd:ParameterBindings>").unwrap()
        ..ssd.find("</ssd:ParameterBindings>").unwrap() + "</ssd:ParameterBindings>\n".len()];
    ssd = ssd.replace(system_binding, "");
    let mut files = vec![("resources/environment.ssm".to_owned(), ssm)];
    for component in ["robot", "environment", "controller"] {
        let mapped = component == "environment";
        let set = if mapped {
            ssv(component, &|n| format!("my_{}", n.replace('.', "_")))
        } else {
            ssv(component, &|n| n.to_owned())
        };
        let binding = format!(
            "<ssd:ParameterBindings><ssd:ParameterBinding source=\"resources/{component}.ssv\">{}</ssd:ParameterBinding></ssd:ParameterBindings>",
            if mapped {
                "<ssd:ParameterMapping source=\"resources/environment.ssm\"/>"
            } else {
                ""
            }
        );
        files.push((format!("resources/{component}.ssv"), set));
        let start = ssd
            .find(&format!("<ssd:Component name=\"{component}\""))
            .unwrap();
        let end =
            start + ssd[start..].find("</ssd:Connectors>").unwrap() + "</ssd:Connectors>".len();
        ssd.insert_str(end, &binding);
    }
    files.push((SSD_FILE.to_owned(), ssd));
    let replace: Vec<(&str, &str)> = files
        .iter()
        .map(|(n, t)| (n.as_str(), t.as_str()))
        .collect();
    let archive = rewrite(&ssp(), dir.path(), &replace, &[]);
    let LoadedSsp {
        system,
        assignments,
        ..
    } = load(&archive, &SspOptions::default()).unwrap();
    assert_eq!(assignments.len(), scenario.settings().len());
    let bound = csv_of(system, &assignments, 2.0, 1e-3);
    let LoadedSsp {
        system,
        assignments,
        ..
    } = load(&ssp(), &named("fixed-rigid")).unwrap();
    assert!(bound == csv_of(system, &assignments, 2.0, 1e-3));
}

/// A linear transformation on tip.x moves the wall as seen by the environment: the run
/// equals one with the wall moved the other way (held inputs: the wall's law does not
/// reach the robot).
#[test]
fn a_linear_transformation_applies_on_the_connection() {
    let dir = tempfile::tempdir().unwrap();
    let archive = ssd_with(
        dir.path(),
        "<ssd:Connection startElement=\"robot\" startConnector=\"tip.x\" endElement=\"environment\" endConnector=\"tip.x\"/>",
        "<ssd:Connection startElement=\"robot\" startConnector=\"tip.x\" endElement=\"environment\" endConnector=\"tip.x\">\
         <ssc:LinearTransformation factor=\"1\" offset=\"0.002\"/></ssd:Connection>",
    );
    let held = |path: &Path, extra: &[Assignment]| {
        let LoadedSsp {
            system,
            mut assignments,
            ..
        } = load(
            path,
            &SspOptions {
                leave_out: cosim::paper::interface_model_inputs(),
                ..named("fixed-spring-damper")
            },
        )
        .unwrap();
        assignments.extend(extra.iter().cloned());
        table_of(system, &assignments, 2.0, 1e-5)
    };
    let shifted = held(&archive, &[set("environment.wall.x=0.5")]);
    let moved = held(&ssp(), &[set("environment.wall.x=0.498")]);
    let column = |t: &cosim_engine::csv::Table, name: &str| t.column(name).unwrap().to_vec();
    let (a, b) = (
        column(&shifted, "environment.force.fx"),
        column(&moved, "environment.force.fx"),
    );
    assert!(
        a.iter().any(|&f| f.abs() > 1.0),
        "the tool reaches the wall"
    );
    for (x, y) in a.iter().zip(&b) {
        assert!((x - y).abs() <= 1e-6 * y.abs().max(1.0), "{x} vs {y}");
    }
}

#[test]
fn malformed_ssps_are_refused_naming_the_element_and_its_line() {
    let dir = tempfile::tempdir().unwrap();
    let ssd = entry(&ssp(), SSD_FILE);
    let options = named("fixed-rigid");
    // A component whose FMU is not in the archive.
    let sub = dir.path().join("missing");
    fs::create_dir(&sub).unwrap();
    let e = load_error(
        &rewrite(&ssp(), &sub, &[], &["resources/robot.fmu"]),
        &options,
    );
    let line = line_of(&ssd, "<ssd:Component name=\"robot\"");
    assert!(
        e.contains(&format!("SystemStructure.ssd line {line}: <Component> component 'robot': its source 'resources/robot.fmu' is not in the archive")),
        "{e}"
    );
    // A connection to a connector the component does not declare.
    let sub = dir.path().join("connector");
    fs::create_dir(&sub).unwrap();
    let connection = "endElement=\"environment\" endConnector=\"tip.x\"";
    let e = load_error(
        &ssd_with(
            &sub,
            connection,
            "endElement=\"environment\" endConnector=\"tip.z\"",
        ),
        &options,
    );
    let line = line_of(&ssd, connection);
    assert!(
        e.contains(&format!("line {line}: <Connection> endConnector=\"tip.z\": component 'environment' declares no connector of that name")),
        "{e}"
    );
    // A type mismatch between the two ends (the robot's tau1 declared Integer).
    let sub = dir.path().join("type");
    fs::create_dir(&sub).unwrap();
    let e = load_error(
        &ssd_with(
            &sub,
            "<ssd:Connector name=\"tau1\" kind=\"input\">\n            <ssc:Real unit=\"N.m\"/>",
            "<ssd:Connector name=\"tau1\" kind=\"input\">\n            <ssc:Integer/>",
        ),
        &options,
    );
    assert!(
        e.contains("controller.tau1 -> robot.tau1: type mismatch (Real to Integer)"),
        "{e}"
    );
    // An element the master does not know.
    let sub = dir.path().join("element");
    fs::create_dir(&sub).unwrap();
    let e = load_error(
        &ssd_with(&sub, "<ssd:Elements>", "<ssd:Mystery/>\n    <ssd:Elements>"),
        &options,
    );
    let line = line_of(&ssd, "<ssd:Elements>");
    assert!(
        e.contains(&format!(
            "SystemStructure.ssd line {line}: unsupported element <Mystery>"
        )),
        "{e}"
    );
    // A nested system.
    let sub = dir.path().join("nested");
    fs::create_dir(&sub).unwrap();
    let e = load_error(
        &ssd_with(
            &sub,
            "<ssd:Elements>",
            "<ssd:Elements><ssd:System name=\"inner\"/>",
        ),
        &options,
    );
    assert!(e.contains("nested system 'inner' is not supported"), "{e}");
    // A .ssv naming a parameter the FMU does not have.
    let sub = dir.path().join("ssv");
    fs::create_dir(&sub).unwrap();
    let ssv = entry(&ssp(), "resources/fixed-rigid.ssv").replacen(
        "<ssv:Parameters>",
        "<ssv:Parameters><ssv:Parameter name=\"environment.wall.q\"><ssv:Real value=\"1\"/></ssv:Parameter>",
        1,
    );
    let e = load_error(
        &rewrite(&ssp(), &sub, &[("resources/fixed-rigid.ssv", &ssv)], &[]),
        &options,
    );
    assert!(
        e.contains("unknown parameter `environment.wall.q`: the FMU of component 'environment'"),
        "{e}"
    );
    // A .ssv naming no component.
    let sub = dir.path().join("component");
    fs::create_dir(&sub).unwrap();
    let ssv = entry(&ssp(), "resources/fixed-rigid.ssv").replacen(
        "<ssv:Parameters>",
        "<ssv:Parameters>\n<ssv:Parameter name=\"wall.k\"><ssv:Real value=\"1\"/></ssv:Parameter>",
        1,
    );
    let e = load_error(
        &rewrite(&ssp(), &sub, &[("resources/fixed-rigid.ssv", &ssv)], &[]),
        &options,
    );
    assert!(
        e.contains("robot-contact.ssp: resources/fixed-rigid.ssv line 4: parameter 'wall.k' of set 'fixed-rigid' names no component"),
        "{e}"
    );
    // A connector the FMU has with another type.
    let sub = dir.path().join("fmu-type");
    fs::create_dir(&sub).unwrap();
    let e = load_error(
        &ssd_with(
            &sub,
            "<ssd:Connector name=\"tau1\" kind=\"input\">\n            <ssc:Real unit=\"N.m\"/>\n          </ssd:Connector>",
            "<ssd:Connector name=\"tau1\" kind=\"input\"/>\n          <ssd:Connector name=\"q1\" kind=\"input\"/>",
        ),
        &options,
    );
    assert!(
        e.contains("connector 'q1' of component 'robot' is of kind input, but the FMU's variable has causality Output")
            || e.contains("connector 'q1' is declared twice"),
        "{e}"
    );
    // Not XML at all, and not a zip at all.
    let sub = dir.path().join("xml");
    fs::create_dir(&sub).unwrap();
    let e = load_error(
        &rewrite(&ssp(), &sub, &[(SSD_FILE, "<ssd:Syst")], &[]),
        &options,
    );
    assert!(
        e.contains("SystemStructure.ssd: line 1: not well-formed XML"),
        "{e}"
    );
    let not_zip = dir.path().join("not-a-zip.ssp");
    fs::write(&not_zip, "hello").unwrap();
    let e = load_error(&not_zip, &options);
    assert!(e.contains("not-a-zip.ssp"), "{e}");
}

#[test]
fn fmu_overrides_name_an_existing_component() {
    let e = load_error(
        &ssp(),
        &SspOptions {
            fmus: vec![("wall".to_owned(), fmu_dir().join("environment.fmu"))],
            ..SspOptions::default()
        },
    );
    assert!(
        e.contains("has no component 'wall' (components: robot, environment, controller)"),
        "{e}"
    );
    // The same FMU from the disk: the same run.
    let LoadedSsp {
        system,
        assignments,
        ..
    } = load(
        &ssp(),
        &SspOptions {
            fmus: vec![("environment".to_owned(), fmu_dir().join("environment.fmu"))],
            ..named("fixed-rigid")
        },
    )
    .unwrap();
    let swapped = csv_of(system, &assignments, 2.0, 1e-3);
    let LoadedSsp {
        system,
        assignments,
        ..
    } = load(&ssp(), &named("fixed-rigid")).unwrap();
    assert!(swapped == csv_of(system, &assignments, 2.0, 1e-3));
}

/// Connectors of different units: the connection converts through the units' SI
/// factors; with a linear transformation as well, SSP 1.0 leaves the order open, so the
/// master asks for `suppressUnitConversion`.
#[test]
fn a_connection_between_units_converts_and_an_ambiguous_one_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let ssd = entry(&ssp(), SSD_FILE);
    let robot = ssd.find("<ssd:Component name=\"robot\"").unwrap();
    let tip_x = robot + ssd[robot..].find("<ssd:Connector name=\"tip.x\"").unwrap();
    let unit = tip_x + ssd[tip_x..].find("<ssc:Real unit=\"m\"/>").unwrap();
    let mut mm = ssd.clone();
    mm.replace_range(
        unit..unit + "<ssc:Real unit=\"m\"/>".len(),
        "<ssc:Real unit=\"mm\"/>",
    );
    mm = mm.replacen(
        "<ssd:Units>",
        "<ssd:Units>\n    <ssc:Unit name=\"mm\">\n      <ssc:BaseUnit m=\"1\" factor=\"0.001\"/>\n    </ssc:Unit>",
        1,
    );
    let sub = dir.path().join("mm");
    fs::create_dir(&sub).unwrap();
    let archive = rewrite(&ssp(), &sub, &[(SSD_FILE, &mm)], &[]);
    let read = cosim_engine::ssp::Ssp::read(&archive).unwrap();
    let converted: Vec<_> = read
        .connections
        .iter()
        .filter(|c| !c.conversion.is_identity())
        .map(|c| (c.from.clone(), c.to.clone(), c.conversion))
        .collect();
    assert_eq!(converted.len(), 1, "{converted:?}");
    assert_eq!(converted[0].0, ("robot".into(), "tip.x".into()));
    assert_eq!(converted[0].1, ("environment".into(), "tip.x".into()));
    assert_eq!(converted[0].2.factor, 0.001);
    assert_eq!(converted[0].2.offset, 0.0);
    // An undeclared unit is named.
    let sub = dir.path().join("undeclared");
    fs::create_dir(&sub).unwrap();
    let mut undeclared = ssd.clone();
    undeclared.replace_range(
        unit..unit + "<ssc:Real unit=\"m\"/>".len(),
        "<ssc:Real unit=\"inch\"/>",
    );
    let e = load_error(
        &rewrite(&ssp(), &sub, &[(SSD_FILE, &undeclared)], &[]),
        &named("fixed-rigid"),
    );
    assert!(
        e.contains("unit 'inch'") && e.contains("is not declared in the SSD's Units"),
        "{e}"
    );
    // Units and a transformation together: refused, unless the conversion is suppressed.
    let connection = "<ssd:Connection startElement=\"robot\" startConnector=\"tip.x\" endElement=\"environment\" endConnector=\"tip.x\"/>";
    let with = |suppress: &str| {
        mm.replacen(
            connection,
            &format!(
                "<ssd:Connection startElement=\"robot\" startConnector=\"tip.x\" endElement=\"environment\" endConnector=\"tip.x\"{suppress}>\
                 <ssc:LinearTransformation factor=\"2\" offset=\"0\"/></ssd:Connection>"
            ),
            1,
        )
    };
    let sub = dir.path().join("both");
    fs::create_dir(&sub).unwrap();
    let e =
        match cosim_engine::ssp::Ssp::read(&rewrite(&ssp(), &sub, &[(SSD_FILE, &with(""))], &[])) {
            Ok(_) => panic!("accepted"),
            Err(e) => e.0,
        };
    assert!(e.contains("suppressUnitConversion"), "{e}");
    let sub = dir.path().join("suppressed");
    fs::create_dir(&sub).unwrap();
    let read = cosim_engine::ssp::Ssp::read(&rewrite(
        &ssp(),
        &sub,
        &[(SSD_FILE, &with(" suppressUnitConversion=\"true\""))],
        &[],
    ))
    .unwrap();
    assert!(read.connections.iter().any(|c| c.conversion.factor == 2.0));
}
