//! The layers of the workspace depend one way (docs/ARCHITECTURE.md): the generic crates
//! (generic/) know nothing of the models or the study, the models (models/) nothing of the
//! study (study/). Read from `cargo metadata`: every normal, build and dev dependency of
//! every workspace crate, placed in a layer by the folder it sits in.

use fmu_packer::cargo::Metadata;
use std::path::Path;

/// Where a crate sits.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
enum Layer {
    Generic,
    Models,
    Study,
    /// tests/ and benchmarks/: they use every layer, and no generic or model crate uses them.
    /// The study may (its registry links the test-only fault FMU's model).
    Outside,
}

/// The layer of the crate in `dir`, by its first folder under the workspace `root`; None
/// for a crate outside the workspace.
fn layer(root: &Path, dir: &Path) -> Option<Layer> {
    let first = dir.strip_prefix(root).ok()?.components().next()?;
    Some(match first.as_os_str().to_str()? {
        "generic" => Layer::Generic,
        "models" => Layer::Models,
        "study" => Layer::Study,
        _ => Layer::Outside,
    })
}

/// Whether a crate of layer `from` may depend on one of layer `to`.
fn allowed(from: Layer, to: Layer) -> bool {
    match from {
        Layer::Generic | Layer::Models => to <= from,
        Layer::Study | Layer::Outside => true,
    }
}

/// Every dependency between workspace crates that goes against the layers, as `crate
/// (layer) -> crate (layer), kind`; and how many workspace crates each layer holds.
fn violations(metadata: &Metadata) -> (Vec<String>, [usize; 4]) {
    let root = &metadata.workspace_root;
    let mut found = Vec::new();
    let mut counts = [0; 4];
    for package in &metadata.packages {
        let Some(from) = package.manifest_path.parent().and_then(|d| layer(root, d)) else {
            continue;
        };
        counts[from as usize] += 1;
        for dependency in &package.dependencies {
            let Some(to) = dependency.path.as_deref().and_then(|d| layer(root, d)) else {
                continue;
            };
            if !allowed(from, to) {
                found.push(format!(
                    "{} ({from:?}) -> {} ({to:?}), {}",
                    package.name,
                    dependency.name,
                    dependency.kind.as_deref().unwrap_or("normal")
                ));
            }
        }
    }
    (found, counts)
}

#[test]
fn the_workspace_depends_one_way() {
    let metadata = Metadata::of_workspace().expect("cargo metadata");
    let (found, counts) = violations(&metadata);
    assert!(
        found.is_empty(),
        "dependencies against the layers:\n{}",
        found.join("\n")
    );
    // Each layer holds crates, so the check above had something to check.
    assert!(
        counts.iter().all(|&n| n > 0),
        "crates per layer: {counts:?}"
    );
}

/// The check finds made-up violations of every kind, and only those.
#[test]
fn a_dependency_against_the_layers_is_found() {
    let package = |name: &str, dir: &str, deps: &[(&str, &str, Option<&str>)]| {
        let deps: Vec<String> = deps
            .iter()
            .map(|(name, dir, kind)| {
                format!(
                    r#"{{"name": "{name}", "kind": {}, "path": "/w/{dir}"}}"#,
                    kind.map_or("null".to_owned(), |k| format!("\"{k}\""))
                )
            })
            .collect();
        format!(
            r#"{{"name": "{name}", "manifest_path": "/w/{dir}/Cargo.toml", "targets": [], "dependencies": [{}, {{"name": "serde", "kind": null, "path": null}}]}}"#,
            deps.join(", ")
        )
    };
    let packages = [
        package(
            "values",
            "generic/values",
            &[("physics", "models/physics", Some("dev"))],
        ),
        package(
            "export",
            "generic/fmi-export",
            &[
                ("values", "generic/values", None),
                ("system", "study/system", Some("build")),
            ],
        ),
        package(
            "physics",
            "models/physics",
            &[
                ("values", "generic/values", None),
                ("cosim", "study/cosim", None),
            ],
        ),
        package(
            "archive",
            "generic/archive",
            &[("fmu-tests", "tests", Some("dev"))],
        ),
        package(
            "system",
            "study/system",
            &[
                ("physics", "models/physics", None),
                ("fault", "tests/fault-fmu", None),
            ],
        ),
        package("fmu-tests", "tests", &[("system", "study/system", None)]),
    ];
    let json = format!(
        r#"{{"packages": [{}], "workspace_root": "/w", "target_directory": "/w/target"}}"#,
        packages.join(", ")
    );
    let metadata = Metadata::parse(&json).unwrap();
    let (found, counts) = violations(&metadata);
    assert_eq!(
        found,
        [
            "values (Generic) -> physics (Models), dev",
            "export (Generic) -> system (Study), build",
            "physics (Models) -> cosim (Study), normal",
            "archive (Generic) -> fmu-tests (Outside), dev",
        ]
    );
    assert_eq!(counts, [3, 1, 1, 1]);
}
