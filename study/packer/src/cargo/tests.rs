use super::*;
use contact_system::FMUS;

fn build(id: &'static str, package: &'static str) -> LibraryBuild {
    LibraryBuild {
        model_identifier: id,
        package,
        features: Vec::new(),
    }
}

#[test]
fn the_build_arguments_name_each_package() {
    let builds = [build("robot", "fmu-robot-export"), build("fault", "x")];
    assert_eq!(
        cargo_build_args(&builds),
        [
            "build",
            "--release",
            "--locked",
            "-p",
            "fmu-robot-export",
            "-p",
            "x"
        ]
    );
    let mut featured = builds.to_vec();
    featured[1].features = vec!["a".into(), "b".into()];
    assert_eq!(cargo_build_args(&featured)[7..], ["--features", "x/a,x/b"]);
}

/// The artifact message of a cdylib gives its library and freshness; other messages and
/// other targets give nothing.
#[test]
fn a_cdylib_artifact_names_its_library() {
    let builds = [build("robot", "fmu-robot-export")];
    let line = format!(
        r#"{{"reason":"compiler-artifact","package_id":"path+file:///w/models/fmu-robot/export#fmu-robot-export@0.1.0","target":{{"kind":["cdylib"],"crate_types":["cdylib"],"name":"robot","src_path":"/w/src/lib.rs"}},"filenames":["/w/target/release/librobot.{}"],"fresh":true}}"#,
        std::env::consts::DLL_EXTENSION
    );
    let built = built_library(&line, &builds).expect("a library");
    assert_eq!(built.model_identifier, "robot");
    assert!(built.fresh);
    assert!(
        built
            .path
            .ends_with(format!("librobot.{}", std::env::consts::DLL_EXTENSION))
    );
    let rlib = line.replace(r#""crate_types":["cdylib"]"#, r#""crate_types":["lib"]"#);
    assert_eq!(built_library(&rlib, &builds), None);
    let other = line.replace(r#""name":"robot""#, r#""name":"controller""#);
    assert_eq!(built_library(&other, &builds), None);
    assert_eq!(
        built_library(r#"{"reason":"build-finished","success":true}"#, &builds),
        None
    );
    assert_eq!(built_library("not json", &builds), None);
}

/// Each registry entry's package is a workspace cdylib named by its modelIdentifier that
/// depends on the crate defining the entry's model: the registry says what cargo builds.
#[test]
fn each_entry_names_the_package_that_exports_its_model() {
    let metadata = Metadata::of_workspace().unwrap();
    for f in FMUS {
        let package = metadata.package(f.package).unwrap_or_else(|| {
            panic!(
                "{}: no workspace package {}",
                f.model_identifier(),
                f.package
            )
        });
        assert!(
            package
                .targets
                .iter()
                .any(|t| t.name == f.model_identifier() && t.crate_types == ["cdylib"]),
            "{}: {} has no cdylib named {}",
            f.model_identifier(),
            f.package,
            f.model_identifier()
        );
        let model = metadata
            .package_of_crate(f.model.crate_name())
            .unwrap_or_else(|| panic!("no workspace package defines {}", f.model.crate_name()));
        assert!(
            package
                .dependencies
                .iter()
                .any(|d| d.name == model.name && d.kind.is_none()),
            "{} does not depend on {}, which defines the model",
            f.package,
            model.name
        );
    }
}

/// What the robot's library is built from, as cargo resolves it: the model, the layers
/// below it, and nothing of the study.
#[test]
fn the_sources_of_a_library_are_its_crates_and_the_layers_below() {
    let metadata = Metadata::with_dependencies().unwrap();
    let root = metadata.workspace_root.clone();
    let sources = metadata.member_sources(&["fmu-robot-export"]).unwrap();
    let relative: Vec<String> = sources
        .iter()
        .map(|d| d.strip_prefix(&root).unwrap().display().to_string())
        .collect();
    for dir in [
        "models/fmu-robot/export",
        "models/fmu-robot",
        "models/fmu-interface",
        "models/physics",
        "generic/fmi-export",
        "generic/values",
    ] {
        assert!(
            relative.iter().any(|r| r == dir),
            "{dir} not in {relative:?}"
        );
    }
    assert!(
        relative
            .iter()
            .all(|r| r.starts_with("models/") || r.starts_with("generic/")),
        "{relative:?}"
    );
    assert!(metadata.member_sources(&["nonesuch"]).is_err());
}
