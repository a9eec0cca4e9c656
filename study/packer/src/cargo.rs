//! What the packer asks cargo: which package builds each FMU's shared library, building
//! them (in the workspace's own target directory, so they reuse the rlibs every other build
//! left there), where cargo put each library and whether it was already up to date, and the
//! workspace's packages and their dependencies (`cargo metadata`).

use crate::{PackError, workspace_root};
use contact_system::FmuEntry;
use serde::Deserialize;
use std::io::{BufRead, BufReader};
use std::path::PathBuf;
use std::process::{Command, Stdio};

/// What cargo builds for one FMU's shared library.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct LibraryBuild {
    pub model_identifier: &'static str,
    /// The package (a cdylib named by the modelIdentifier).
    pub package: &'static str,
    /// Features to enable on it (none: the library crate exports its model whatever the
    /// features).
    pub features: Vec<String>,
}

/// The build of the registry entry `fmu`'s shared library: the one answer to "which cargo
/// package, with which features", for the packer and for builds elsewhere (a cross build).
pub fn library_build(fmu: &FmuEntry) -> LibraryBuild {
    LibraryBuild {
        model_identifier: fmu.model_identifier(),
        package: fmu.package,
        features: Vec::new(),
    }
}

/// The arguments of the `cargo` command (run in the workspace root) that builds `builds` in
/// the release profile.
pub fn cargo_build_args(builds: &[LibraryBuild]) -> Vec<String> {
    let mut args: Vec<String> = ["build", "--release", "--locked"].map(String::from).into();
    let mut features = Vec::new();
    for build in builds {
        args.extend(["-p".to_owned(), build.package.to_owned()]);
        features.extend(
            build
                .features
                .iter()
                .map(|f| format!("{}/{f}", build.package)),
        );
    }
    if !features.is_empty() {
        args.extend(["--features".to_owned(), features.join(",")]);
    }
    args
}

/// One shared library as cargo left it.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct BuiltLibrary {
    pub model_identifier: &'static str,
    pub path: PathBuf,
    /// Whether cargo found it up to date (built before, nothing it depends on changed).
    pub fresh: bool,
}

/// The cargo executable: the one running this program's build (`CARGO`), else `cargo`.
fn cargo() -> Command {
    let mut command = Command::new(std::env::var("CARGO").unwrap_or_else(|_| "cargo".to_owned()));
    command.current_dir(workspace_root());
    command
}

/// Builds the release shared libraries of `fmus` in the workspace's target directory and
/// says where each is. Cargo's own messages go to stderr as usual.
pub fn build_libraries(fmus: &[&FmuEntry]) -> Result<Vec<BuiltLibrary>, PackError> {
    let builds: Vec<LibraryBuild> = fmus.iter().map(|f| library_build(f)).collect();
    let mut child = cargo()
        .args(cargo_build_args(&builds))
        .arg("--message-format=json-render-diagnostics")
        .stdout(Stdio::piped())
        .spawn()
        .map_err(|e| PackError(format!("cannot run cargo to build the FMU libraries: {e}")))?;
    let mut built = Vec::new();
    if let Some(stdout) = child.stdout.take() {
        for line in BufReader::new(stdout).lines() {
            let line = line?;
            if let Some(library) = built_library(&line, &builds) {
                built.push(library);
            }
        }
    }
    let status = child.wait()?;
    if !status.success() {
        return Err(PackError(format!(
            "cargo build of the FMU libraries failed ({status})"
        )));
    }
    builds
        .iter()
        .map(|b| {
            built
                .iter()
                .find(|l| l.model_identifier == b.model_identifier)
                .cloned()
                .ok_or_else(|| {
                    PackError(format!(
                        "cargo built package {} but named no shared library `{}`",
                        b.package, b.model_identifier
                    ))
                })
        })
        .collect()
}

/// One line of `cargo build --message-format=json`, as far as the packer reads it.
#[derive(Deserialize)]
struct Message {
    reason: String,
    #[serde(default)]
    target: Option<Target>,
    #[serde(default)]
    filenames: Vec<PathBuf>,
    #[serde(default)]
    fresh: bool,
}

/// The library of `builds` that the message `line` reports built, if it reports one.
fn built_library(line: &str, builds: &[LibraryBuild]) -> Option<BuiltLibrary> {
    let message: Message = serde_json::from_str(line).ok()?;
    let target = message
        .target
        .filter(|_| message.reason == "compiler-artifact")?;
    if !target.crate_types.iter().any(|t| t == "cdylib") {
        return None;
    }
    let build = builds.iter().find(|b| b.model_identifier == target.name)?;
    let path = message.filenames.into_iter().find(|f| {
        f.extension()
            .is_some_and(|e| e == std::env::consts::DLL_EXTENSION)
    })?;
    Some(BuiltLibrary {
        model_identifier: build.model_identifier,
        path,
        fresh: message.fresh,
    })
}

/// The workspace as `cargo metadata --format-version 1 --no-deps` describes it, as far as
/// the project reads it.
#[derive(Clone, Debug, Deserialize)]
pub struct Metadata {
    /// The workspace's packages (with `--no-deps`, its members).
    pub packages: Vec<Package>,
    pub workspace_root: PathBuf,
    pub target_directory: PathBuf,
}

#[derive(Clone, Debug, Deserialize)]
pub struct Package {
    pub name: String,
    pub manifest_path: PathBuf,
    pub targets: Vec<Target>,
    pub dependencies: Vec<Dependency>,
}

#[derive(Clone, Debug, Deserialize)]
pub struct Target {
    pub name: String,
    pub crate_types: Vec<String>,
}

#[derive(Clone, Debug, Deserialize)]
pub struct Dependency {
    pub name: String,
    /// None: a normal dependency; `dev` or `build`.
    pub kind: Option<String>,
    /// Where a path dependency is (a workspace crate's folder); None for a registry crate.
    pub path: Option<PathBuf>,
}

impl Metadata {
    /// Reads the output of `cargo metadata --format-version 1`.
    pub fn parse(json: &str) -> Result<Metadata, PackError> {
        serde_json::from_str(json).map_err(|e| PackError(format!("cargo metadata's output: {e}")))
    }

    /// Asks cargo about the workspace.
    pub fn of_workspace() -> Result<Metadata, PackError> {
        let output = cargo()
            .args(["metadata", "--format-version", "1", "--no-deps", "--locked"])
            .stderr(Stdio::inherit())
            .output()
            .map_err(|e| PackError(format!("cannot run cargo metadata: {e}")))?;
        if !output.status.success() {
            return Err(PackError(format!(
                "cargo metadata failed ({})",
                output.status
            )));
        }
        Metadata::parse(&String::from_utf8_lossy(&output.stdout))
    }

    /// The package called `name`.
    pub fn package(&self, name: &str) -> Option<&Package> {
        self.packages.iter().find(|p| p.name == name)
    }

    /// The package whose library target is the crate `crate_name`.
    pub fn package_of_crate(&self, crate_name: &str) -> Option<&Package> {
        self.packages.iter().find(|p| {
            p.targets.iter().any(|t| {
                t.name.replace('-', "_") == crate_name && t.crate_types.iter().any(|c| c != "bin")
            })
        })
    }
}

#[cfg(test)]
mod tests;
