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
/// says where each is. `beside` is the cargo package of the running program, if any: built
/// in the same invocation (it is up to date, so nothing happens to it), it makes cargo
/// resolve the features of the libraries' dependencies as it did for that program, so the
/// rlibs that program's build left are reused instead of compiled again with other
/// features. Cargo's own messages go to stderr as usual.
pub fn build_libraries(
    fmus: &[&FmuEntry],
    beside: Option<&str>,
) -> Result<Vec<BuiltLibrary>, PackError> {
    let builds: Vec<LibraryBuild> = fmus.iter().map(|f| library_build(f)).collect();
    let mut args = cargo_build_args(&builds);
    if let Some(package) = beside {
        args.extend(["-p".to_owned(), package.to_owned()]);
    }
    let mut child = cargo()
        .args(args)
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

/// The workspace as `cargo metadata --format-version 1` describes it, as far as the project
/// reads it.
#[derive(Clone, Debug, Deserialize)]
pub struct Metadata {
    /// The workspace's packages (with `--no-deps`, its members; else every package).
    pub packages: Vec<Package>,
    #[serde(default)]
    pub workspace_members: Vec<String>,
    /// The resolved dependency graph (absent with `--no-deps`).
    #[serde(default)]
    pub resolve: Option<Resolve>,
    pub workspace_root: PathBuf,
    pub target_directory: PathBuf,
}

#[derive(Clone, Debug, Deserialize)]
pub struct Resolve {
    pub nodes: Vec<Node>,
}

/// A package of the resolved graph and what it depends on.
#[derive(Clone, Debug, Deserialize)]
pub struct Node {
    pub id: String,
    pub deps: Vec<NodeDep>,
}

#[derive(Clone, Debug, Deserialize)]
pub struct NodeDep {
    pub pkg: String,
    pub dep_kinds: Vec<DepKind>,
}

#[derive(Clone, Debug, Deserialize)]
pub struct DepKind {
    /// None: a normal dependency; `dev` or `build`.
    pub kind: Option<String>,
}

#[derive(Clone, Debug, Deserialize)]
pub struct Package {
    #[serde(default)]
    pub id: String,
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

    /// Asks cargo about the workspace's members.
    pub fn of_workspace() -> Result<Metadata, PackError> {
        Metadata::ask(&["--no-deps"])
    }

    /// Asks cargo about the workspace with its resolved dependency graph.
    pub fn with_dependencies() -> Result<Metadata, PackError> {
        Metadata::ask(&[])
    }

    fn ask(options: &[&str]) -> Result<Metadata, PackError> {
        let output = cargo()
            .args(["metadata", "--format-version", "1", "--locked"])
            .args(options)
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

    /// The folders of the workspace members that `packages` are built from: they and their
    /// normal and build dependencies, transitively (from the resolved graph).
    pub fn member_sources(&self, packages: &[&str]) -> Result<Vec<PathBuf>, PackError> {
        let resolve = self
            .resolve
            .as_ref()
            .ok_or_else(|| PackError("cargo metadata gave no dependency graph".to_owned()))?;
        let mut todo: Vec<&str> = Vec::new();
        for name in packages {
            let package = self
                .packages
                .iter()
                .find(|p| p.name == *name && self.workspace_members.contains(&p.id))
                .ok_or_else(|| PackError(format!("no workspace package is called {name}")))?;
            todo.push(&package.id);
        }
        let mut seen: Vec<&str> = Vec::new();
        while let Some(id) = todo.pop() {
            if seen.contains(&id) {
                continue;
            }
            seen.push(id);
            let node = resolve.nodes.iter().find(|n| n.id == id);
            for dep in node.map_or(&[][..], |n| &n.deps) {
                if dep
                    .dep_kinds
                    .iter()
                    .any(|k| k.kind.as_deref() != Some("dev"))
                {
                    todo.push(&dep.pkg);
                }
            }
        }
        Ok(self
            .packages
            .iter()
            .filter(|p| seen.contains(&p.id.as_str()) && self.workspace_members.contains(&p.id))
            .filter_map(|p| p.manifest_path.parent().map(PathBuf::from))
            .collect())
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
