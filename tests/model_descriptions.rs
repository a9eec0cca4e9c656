//! The modelDescription.xml of every FMU: committed, generated and packaged copies agree,
//! the GUID is the binary's, fmi-rs reads and validates it, its ModelStructure lists the
//! declared dependencies; and the shared library exports the 44 fmi2 functions only and
//! depends on system libraries only.

use fmi_rs::model_description::fmi2::Causality;
use fmu_tests::raw::FMI2_FUNCTIONS;
use fmu_tests::{Fmu, entry, fmi2Status, workspace_root};
use std::collections::BTreeSet;
use std::process::Command;

#[test]
fn committed_generated_and_packaged_xml_agree() {
    let specs = fmu_packer::paper_fmus().expect("every declaration is valid");
    for fmu in Fmu::all() {
        let spec = specs
            .iter()
            .find(|s| s.model_identifier == fmu.id)
            .unwrap_or_else(|| panic!("the packer builds {}", fmu.id));
        let e = entry(fmu.id);
        let (generated, guid) =
            fmi_export::model_description::generate(&e.model.info, &(e.model.variables)())
                .expect("valid declaration");
        assert_eq!(spec.model_description, generated, "{}: packer spec", fmu.id);
        assert_eq!(spec.guid, guid);
        let committed_path = workspace_root()
            .join("modelDescription")
            .join(format!("{}.xml", fmu.id));
        let committed = std::fs::read_to_string(&committed_path)
            .unwrap_or_else(|e| panic!("{}: {e}", committed_path.display()));
        assert!(
            committed == generated,
            "{} differs from the generated XML: run `{}` and commit it",
            committed_path.display(),
            fmu_tests::PACKER_COMMAND
        );
        assert!(
            fmu.xml == generated,
            "dist/{}.fmu holds an outdated modelDescription.xml: run `{}`",
            fmu.id,
            fmu_tests::PACKER_COMMAND
        );
        assert_eq!(fmu.guid(), guid, "{}: GUID in the XML", fmu.id);
        assert!(
            fmu.xml.contains(&format!("guid=\"{guid}\"")),
            "the GUID attribute"
        );
    }
}

#[test]
fn the_binary_accepts_exactly_the_xml_guid() {
    for fmu in Fmu::all() {
        let inst = fmu.instantiate("guid");
        inst.init(0.0, None);
        assert_eq!(inst.doStep(0.0, 1e-3, 1), fmi2Status::Ok);
        for i in 0..fmu.guid().len() {
            let mut other = fmu.guid().as_bytes().to_vec();
            other[i] = if other[i] == b'a' { b'b' } else { b'a' };
            let other = String::from_utf8(other).expect("ASCII");
            assert!(
                fmu.try_instantiate("other guid", &other, false).is_err(),
                "{}: GUID {other} accepted",
                fmu.id
            );
        }
        assert!(
            fmu.try_instantiate("longer", &format!("{} ", fmu.guid()), false)
                .is_err()
        );
    }
}

#[test]
fn fmi_rs_reads_and_validates_the_xml() {
    for fmu in Fmu::all() {
        let md = &fmu.md;
        let problems: Vec<String> = md.validate().into_iter().map(|p| p.message).collect();
        assert!(problems.is_empty(), "{}: {problems:#?}", fmu.id);
        assert_eq!(md.modelName, entry(fmu.id).model.info.model_name);
        let cs = md.coSimulation.as_ref().expect("Co-Simulation");
        assert!(md.modelExchange.is_none(), "Co-Simulation only");
        assert_eq!(cs.modelIdentifier, fmu.id);
        assert!(cs.canHandleVariableCommunicationStepSize);
        assert!(cs.canGetAndSetFMUstate && cs.canSerializeFMUstate);
        assert!(!cs.providesDirectionalDerivative);
        assert_eq!(
            cs.canInterpolateInputs,
            entry(fmu.id).model.info.can_interpolate_inputs,
            "{}: canInterpolateInputs",
            fmu.id
        );
        assert_eq!(cs.maxOutputDerivativeOrder, 0);
        assert!(!cs.needsExecutionTool && !cs.canBeInstantiatedOnlyOncePerProcess);
        let categories: Vec<&str> = md.logCategories.iter().map(|c| c.name.as_str()).collect();
        let declared: Vec<&str> = fmi_export::LOG_CATEGORIES.iter().map(|c| c.0).collect();
        assert_eq!(categories, declared);
        let experiment = md.defaultExperiment.as_ref().expect("DefaultExperiment");
        let step: f64 = experiment
            .stepSize
            .as_deref()
            .expect("stepSize")
            .parse()
            .expect("number");
        assert_eq!(step, entry(fmu.id).model.info.default_step_size);
    }
}

#[test]
fn variables_and_model_structure_follow_the_declaration() {
    for fmu in Fmu::all() {
        let declared = (entry(fmu.id).model.variables)();
        let md = &fmu.md;
        let names: Vec<&str> = md.modelVariables.iter().map(|v| v.name.as_str()).collect();
        let declared_names: Vec<&str> = declared.iter().map(|v| v.name).collect();
        assert_eq!(
            names, declared_names,
            "{}: variables in declaration order",
            fmu.id
        );
        for (v, d) in md.modelVariables.iter().zip(&declared) {
            assert_eq!(v.valueReference, d.value_reference, "{}", v.name);
            assert_eq!(
                format!("{:?}", v.causality).to_lowercase(),
                d.causality.as_str().to_lowercase(),
                "{}",
                v.name
            );
        }
        let index = |name: &str| -> u32 {
            md.variable_index_by_name(name)
                .unwrap_or_else(|_| panic!("{}: no `{name}`", fmu.id)) as u32
                + 1
        };
        // Outputs: every output, in order, each with exactly the declared dependencies.
        let outputs: Vec<u32> = md.outputs.iter().map(|u| u.index).collect();
        let expected: Vec<u32> = md
            .modelVariables
            .iter()
            .enumerate()
            .filter(|(_, v)| v.causality == Causality::Output)
            .map(|(i, _)| i as u32 + 1)
            .collect();
        assert!(!expected.is_empty());
        assert_eq!(outputs, expected, "{}: ModelStructure/Outputs", fmu.id);
        for unknown in &md.outputs {
            let variable = &md.modelVariables[unknown.index as usize - 1];
            let d = declared
                .iter()
                .find(|d| d.name == variable.name)
                .expect("declared");
            let want: BTreeSet<u32> = d.declared_dependencies().iter().map(|n| index(n)).collect();
            let got: BTreeSet<u32> = unknown
                .dependencies
                .as_ref()
                .unwrap_or_else(|| panic!("{}: `dependencies` is written", variable.name))
                .iter()
                .copied()
                .collect();
            assert_eq!(got, want, "{}: dependencies of {}", fmu.id, variable.name);
            for dep in &got {
                assert_eq!(
                    md.modelVariables[*dep as usize - 1].causality,
                    Causality::Input,
                    "{}: outputs depend on inputs",
                    variable.name
                );
            }
        }
        // InitialUnknowns: exactly the outputs, ascending, each depending on the inputs
        // its Outputs entry names and on the parameters (which set the start states),
        // never on an unlisted "every known".
        let initial: Vec<u32> = md.initialUnknowns.iter().map(|u| u.index).collect();
        assert_eq!(
            initial, outputs,
            "{}: ModelStructure/InitialUnknowns",
            fmu.id
        );
        let parameters: BTreeSet<u32> = md
            .modelVariables
            .iter()
            .enumerate()
            .filter(|(_, v)| v.causality == Causality::Parameter)
            .map(|(i, _)| i as u32 + 1)
            .collect();
        for (unknown, output) in md.initialUnknowns.iter().zip(&md.outputs) {
            let name = &md.modelVariables[unknown.index as usize - 1].name;
            let got: BTreeSet<u32> = unknown
                .dependencies
                .as_ref()
                .unwrap_or_else(|| panic!("{}: initial `dependencies` of {name}", fmu.id))
                .iter()
                .copied()
                .collect();
            let mut want: BTreeSet<u32> = output.dependencies.iter().flatten().copied().collect();
            want.extend(&parameters);
            assert_eq!(got, want, "{}: initial dependencies of {name}", fmu.id);
        }
        assert!(md.derivatives.is_empty());
    }
}

/// The variables of the connected system (component, variable) that feed `node` directly:
/// for an input, the output connected to it; for an output, the inputs that its entry in
/// ModelStructure names (InitialUnknowns during initialization, else Outputs).
fn feeders(fmus: &[Fmu], node: &(String, String), initialization: bool) -> Vec<(String, String)> {
    use contact_system::{COMPONENTS, connections};
    let (component, variable) = node;
    let connected = connections()
        .filter(|c| c.to.0 == **component && c.to.1 == **variable)
        .map(|c| (c.from.0.to_string(), c.from.1.to_string()));
    let id = COMPONENTS
        .iter()
        .find(|c| c.name == component)
        .expect("a component")
        .model_identifier;
    let md = &fmus.iter().find(|f| f.id == id).expect("packaged").md;
    let unknowns = if initialization {
        &md.initialUnknowns
    } else {
        &md.outputs
    };
    let index = md.variable_index_by_name(variable).expect("declared") as u32 + 1;
    let inputs = unknowns
        .iter()
        .filter(|u| u.index == index)
        .flat_map(|u| u.dependencies.clone().expect("dependencies are written"))
        .map(|d| &md.modelVariables[d as usize - 1])
        .filter(|v| v.causality == Causality::Input)
        .map(|v| (component.clone(), v.name.clone()));
    connected.chain(inputs).collect()
}

#[test]
fn the_connected_system_has_no_algebraic_loop_at_initialization_or_in_a_step() {
    // Read as a tool reads the packaged FMUs: a path of direct dependencies from an input
    // back to itself, through the connections of docs/model.md §6 and §11, is a loop.
    let fmus = Fmu::all();
    for initialization in [true, false] {
        let mut nodes: Vec<(String, String)> = contact_system::connections()
            .flat_map(|c| {
                [
                    (c.from.0.to_string(), c.from.1.to_string()),
                    (c.to.0.to_string(), c.to.1.to_string()),
                ]
            })
            .collect();
        nodes.sort();
        nodes.dedup();
        // Depth-first search with the three colours: 0 unseen, 1 on the path, 2 done.
        let mut colour = vec![0u8; nodes.len()];
        fn visit(
            i: usize,
            colour: &mut [u8],
            path: &mut Vec<usize>,
            next: &dyn Fn(usize) -> Vec<usize>,
        ) -> Option<Vec<usize>> {
            colour[i] = 1;
            path.push(i);
            for j in next(i) {
                if colour[j] == 1 {
                    let start = path.iter().position(|&k| k == j).expect("on the path");
                    return Some(path[start..].to_vec());
                }
                if colour[j] == 0
                    && let Some(cycle) = visit(j, colour, path, next)
                {
                    return Some(cycle);
                }
            }
            path.pop();
            colour[i] = 2;
            None
        }
        let next = |i: usize| -> Vec<usize> {
            feeders(&fmus, &nodes[i], initialization)
                .iter()
                .filter_map(|f| nodes.iter().position(|n| n == f))
                .collect()
        };
        for i in 0..nodes.len() {
            if colour[i] == 0 {
                let cycle = visit(i, &mut colour, &mut Vec::new(), &next);
                assert!(
                    cycle.is_none(),
                    "algebraic loop ({}): {:?}",
                    if initialization {
                        "InitialUnknowns"
                    } else {
                        "Outputs"
                    },
                    cycle
                        .unwrap()
                        .iter()
                        .map(|&k| format!("{}.{}", nodes[k].0, nodes[k].1))
                        .collect::<Vec<_>>()
                );
            }
        }
    }
}

#[test]
fn archive_layout() {
    for fmu in Fmu::all() {
        let file = fmu_tests::fmu_file(fmu.id);
        let entries = fmi_rs::zip::get_zip_contents(file.to_str().expect("UTF-8 path"))
            .expect("a zip archive");
        let entries: BTreeSet<String> = entries.into_iter().collect();
        for required in [
            "modelDescription.xml".to_owned(),
            format!("binaries/linux64/{}.so", fmu.id),
            "documentation/index.html".to_owned(),
        ] {
            assert!(
                entries.contains(&required),
                "{}: {required} in {entries:?}",
                fmu.id
            );
        }
    }
}

#[test]
fn the_library_exports_the_44_fmi2_functions_only() {
    assert_eq!(FMI2_FUNCTIONS.len(), 44);
    let expected: BTreeSet<&str> = FMI2_FUNCTIONS.iter().copied().collect();
    assert_eq!(expected.len(), 44);
    for fmu in Fmu::all() {
        let library = fmu.library();
        let output = Command::new("nm")
            .args(["-D", "--defined-only"])
            .arg(&library)
            .output()
            .expect("nm (binutils) is installed");
        assert!(
            output.status.success(),
            "nm: {}",
            String::from_utf8_lossy(&output.stderr)
        );
        let text = String::from_utf8(output.stdout).expect("UTF-8");
        let mut exported = BTreeSet::new();
        for line in text.lines() {
            let fields: Vec<&str> = line.split_whitespace().collect();
            let (kind, name) = match fields.as_slice() {
                [_, kind, name] => (*kind, *name),
                [kind, name] => (*kind, *name),
                _ => panic!("unexpected nm line {line:?}"),
            };
            assert_eq!(kind, "T", "{}: {name} is exported as {kind}", fmu.id);
            assert!(exported.insert(name.to_owned()), "{name} twice");
        }
        let exported: BTreeSet<&str> = exported.iter().map(String::as_str).collect();
        assert_eq!(
            exported,
            expected,
            "{}: exported symbols of {}",
            fmu.id,
            library.display()
        );
    }
}

#[test]
fn the_library_needs_only_system_libraries() {
    const SYSTEM: &[&str] = &[
        "linux-vdso.so",
        "libc.so",
        "libm.so",
        "libgcc_s.so",
        "ld-linux",
        "libpthread.so",
        "libdl.so",
        "librt.so",
    ];
    for fmu in Fmu::all() {
        let output = Command::new("ldd")
            .arg(fmu.library())
            .output()
            .expect("ldd is installed");
        assert!(
            output.status.success(),
            "ldd: {}",
            String::from_utf8_lossy(&output.stderr)
        );
        let text = String::from_utf8(output.stdout).expect("UTF-8");
        let mut seen = 0;
        for line in text.lines().map(str::trim).filter(|l| !l.is_empty()) {
            let name = line.split_whitespace().next().expect("a library");
            let file = name.rsplit('/').next().expect("a name");
            assert!(
                SYSTEM.iter().any(|s| file.starts_with(s)),
                "{}: depends on {line}",
                fmu.id
            );
            assert!(!line.contains("not found"), "{line}");
            seen += 1;
        }
        assert!(seen >= 2, "ldd listed the dependencies: {text}");
    }
}
