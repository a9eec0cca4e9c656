//! Packaging of the FMUs: release build of the shared libraries, then one `.fmu` (zip) per
//! model with its modelDescription.xml, binaries and documentation.
//!
//! Which FMUs there are comes from the registry `contact_system::FMUS`: `package` writes the
//! paper's into `dist/` with `fmus.json` (the registry's paper entries, for scripts and the
//! Python tests), `package_test_fmu` a test-only one wherever a test suite wants it.

pub mod cargo;
pub mod ssp;

pub use cargo::{BuiltLibrary, LibraryBuild, build_libraries, cargo_build_args, library_build};
use contact_system::FmuEntry;
use fmi_export::LinkedModel;
use std::fmt;
use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};

/// The linked model of the FMU whose modelIdentifier is `model_identifier` (any entry of the
/// registry, test-only ones included).
pub fn model(model_identifier: &str) -> Option<&'static LinkedModel> {
    contact_system::fmu(model_identifier).map(|f| &f.model)
}

/// What the packer knows of one FMU, taken from the model's own declaration.
pub struct FmuSpec {
    /// Its registry entry (which names the cargo package of its shared library).
    pub entry: &'static FmuEntry,
    pub model_identifier: &'static str,
    pub model_description: String,
    pub guid: String,
    pub documentation: String,
}

impl FmuSpec {
    pub fn of(fmu: &'static FmuEntry) -> Result<Self, PackError> {
        let model = &fmu.model;
        let (model_description, guid) =
            fmi_export::model_description::generate(&model.info, &(model.variables)())
                .map_err(|e| PackError(format!("{}: {e}", model.info.model_identifier)))?;
        Ok(FmuSpec {
            entry: fmu,
            model_identifier: model.info.model_identifier,
            model_description,
            guid,
            documentation: (model.documentation)(),
        })
    }
}

/// The FMUs `dist/` holds: the registry's paper FMUs (a test-only one is packaged by
/// [`package_test_fmu`] where a test asks for it).
pub fn paper_fmus() -> Result<Vec<FmuSpec>, PackError> {
    contact_system::paper_fmus().map(FmuSpec::of).collect()
}

#[derive(Debug)]
pub struct PackError(pub String);

impl fmt::Display for PackError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for PackError {}

impl From<std::io::Error> for PackError {
    fn from(e: std::io::Error) -> Self {
        PackError(e.to_string())
    }
}

impl From<zip::result::ZipError> for PackError {
    fn from(e: zip::result::ZipError) -> Self {
        PackError(e.to_string())
    }
}

/// The workspace root (the packer lives in `study/packer`).
pub fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .ancestors()
        .nth(2)
        .expect("the packer crate sits two levels inside the workspace")
        .to_path_buf()
}

/// A binary for another platform to put into an FMU beside the linux64 one.
#[derive(Clone, Debug)]
pub struct ExtraBinary {
    pub model_identifier: String,
    /// FMI platform folder name, e.g. `win64`, `darwin64`, `aarch64-linux`.
    pub platform: String,
    pub path: PathBuf,
}

impl std::str::FromStr for ExtraBinary {
    type Err = PackError;
    /// `MODEL:PLATFORM=PATH`, e.g. `robot:win64=target/x86_64-pc-windows-gnu/release/robot.dll`.
    fn from_str(s: &str) -> Result<Self, PackError> {
        let bad = || PackError(format!("--binary '{s}': expected MODEL:PLATFORM=PATH"));
        let (target, path) = s.split_once('=').ok_or_else(bad)?;
        let (model, platform) = target.split_once(':').ok_or_else(bad)?;
        if model.is_empty() || platform.is_empty() || path.is_empty() {
            return Err(bad());
        }
        Ok(ExtraBinary {
            model_identifier: model.to_owned(),
            platform: platform.to_owned(),
            path: PathBuf::from(path),
        })
    }
}

pub struct PackOptions {
    pub out_dir: PathBuf,
    pub libraries: Libraries,
    pub extra_binaries: Vec<ExtraBinary>,
}

/// Where the FMUs' shared libraries come from.
#[derive(Clone, Debug)]
pub enum Libraries {
    /// Built first (`cargo build --release` of their packages), beside the running program's
    /// package if one is named ([`build_libraries`]).
    Build { beside: Option<&'static str> },
    /// Where a release build of the workspace left them ([`release_library`]).
    Released,
    /// Built already, as cargo said ([`build_libraries`]).
    Built(Vec<BuiltLibrary>),
}

/// Where a release build of the workspace leaves the shared library `model_identifier`
/// (cargo's target directory, asked of cargo).
pub fn release_library(model_identifier: &str) -> Result<PathBuf, PackError> {
    let target = cargo::Metadata::of_workspace()?.target_directory;
    Ok(target.join("release").join(format!(
        "{}{model_identifier}{}",
        std::env::consts::DLL_PREFIX,
        std::env::consts::DLL_SUFFIX
    )))
}

/// The shared library of each of `fmus`, from `libraries`.
fn library_paths(fmus: &[FmuSpec], libraries: &Libraries) -> Result<Vec<PathBuf>, PackError> {
    let built = match libraries {
        Libraries::Build { beside } => {
            let entries: Vec<&FmuEntry> = fmus.iter().map(|f| f.entry).collect();
            build_libraries(&entries, *beside)?
        }
        Libraries::Built(built) => built.clone(),
        Libraries::Released => {
            return fmus
                .iter()
                .map(|f| release_library(f.model_identifier))
                .collect();
        }
    };
    fmus.iter()
        .map(|f| {
            built
                .iter()
                .find(|l| l.model_identifier == f.model_identifier)
                .map(|l| l.path.clone())
                .ok_or_else(|| {
                    PackError(format!("no library was built for {}", f.model_identifier))
                })
        })
        .collect()
}

/// A cargo target triple an FMU's library can be built for, with the FMI 2.0 platform folder
/// and the file name its library has there.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct CrossTarget {
    pub triple: &'static str,
    /// The folder under `binaries/` (FMI 2.0, section 2.1: win32, win64, linux32, linux64,
    /// darwin32, darwin64).
    pub platform: &'static str,
    prefix: &'static str,
    extension: &'static str,
}

/// The targets of the FMI 2.0 platforms the packer can name a library for.
pub const CROSS_TARGETS: &[CrossTarget] = &[
    CrossTarget::of("x86_64-pc-windows-gnu", "win64", "", "dll"),
    CrossTarget::of("x86_64-pc-windows-msvc", "win64", "", "dll"),
    CrossTarget::of("i686-pc-windows-gnu", "win32", "", "dll"),
    CrossTarget::of("i686-pc-windows-msvc", "win32", "", "dll"),
    CrossTarget::of("x86_64-unknown-linux-gnu", "linux64", "lib", "so"),
    CrossTarget::of("i686-unknown-linux-gnu", "linux32", "lib", "so"),
    CrossTarget::of("x86_64-apple-darwin", "darwin64", "lib", "dylib"),
];

impl CrossTarget {
    const fn of(
        triple: &'static str,
        platform: &'static str,
        prefix: &'static str,
        extension: &'static str,
    ) -> CrossTarget {
        CrossTarget {
            triple,
            platform,
            prefix,
            extension,
        }
    }

    /// The target of `triple`, or an error listing those known.
    pub fn named(triple: &str) -> Result<CrossTarget, PackError> {
        CROSS_TARGETS
            .iter()
            .find(|t| t.triple == triple)
            .copied()
            .ok_or_else(|| {
                let known: Vec<&str> = CROSS_TARGETS.iter().map(|t| t.triple).collect();
                PackError(format!(
                    "no FMI 2.0 platform is known for the target '{triple}' (known: {})",
                    known.join(", ")
                ))
            })
    }

    /// Where cargo leaves the release library of `fmu` for this target, relative to its
    /// target directory.
    pub fn library(&self, fmu: &FmuSpec) -> PathBuf {
        Path::new(self.triple).join("release").join(format!(
            "{}{}.{}",
            self.prefix, fmu.model_identifier, self.extension
        ))
    }
}

/// How to build the paper FMUs' libraries for `triple` elsewhere (a cross toolchain, a
/// chroot: `study/packer/cross/win64.sh`), as lines a script reads: `cargo-args ARG...`, the
/// arguments of the `cargo` command (none holds a space), then one `binary
/// MODEL:PLATFORM=PATH` per FMU, PATH relative to that build's target directory, to pass to
/// `fmu-packer --binary` with the directory put before it. Only the packer knows the
/// packages, features and library names, so a change of the build layout changes it alone.
pub fn cross_build_plan(triple: &str) -> Result<String, PackError> {
    let target = CrossTarget::named(triple)?;
    let fmus = paper_fmus()?;
    let builds: Vec<LibraryBuild> = fmus.iter().map(|f| library_build(f.entry)).collect();
    let mut args = cargo_build_args(&builds);
    args.extend(["--target".to_owned(), target.triple.to_owned()]);
    if let Some(arg) = args.iter().find(|a| a.contains(char::is_whitespace)) {
        return Err(PackError(format!(
            "the cargo argument '{arg}' holds a space, which the plan's line cannot carry"
        )));
    }
    let mut plan = format!("cargo-args {}\n", args.join(" "));
    for fmu in &fmus {
        plan.push_str(&format!(
            "binary {}:{}={}\n",
            fmu.model_identifier,
            target.platform,
            target.library(fmu).display()
        ));
    }
    Ok(plan)
}

/// Writes `<out_dir>/<modelIdentifier>.fmu` for every FMU, then the system as
/// `<out_dir>/robot-contact.ssp` (see [`ssp`]), and refreshes the committed
/// `modelDescription/<modelIdentifier>.xml` files. Returns the paths written, the `.ssp` last.
pub fn package(options: &PackOptions) -> Result<Vec<PathBuf>, PackError> {
    let fmus = paper_fmus()?;
    for extra in &options.extra_binaries {
        if !fmus
            .iter()
            .any(|f| f.model_identifier == extra.model_identifier)
        {
            return Err(PackError(format!(
                "--binary names unknown model '{}'",
                extra.model_identifier
            )));
        }
    }
    let libraries = library_paths(&fmus, &options.libraries)?;
    fs::create_dir_all(&options.out_dir)?;
    let committed = workspace_root().join("modelDescription");
    fs::create_dir_all(&committed)?;
    let mut written = Vec::new();
    for (fmu, library) in fmus.iter().zip(&libraries) {
        fs::write(
            committed.join(format!("{}.xml", fmu.model_identifier)),
            &fmu.model_description,
        )?;
        let library = fs::read(library).map_err(|e| {
            PackError(format!(
                "{}: {e} (build it with `cargo build --release -p {}`)",
                library.display(),
                fmu.entry.package
            ))
        })?;
        let mut binaries = vec![("linux64".to_owned(), library, "so")];
        for extra in options
            .extra_binaries
            .iter()
            .filter(|e| e.model_identifier == fmu.model_identifier)
        {
            let bytes = fs::read(&extra.path)
                .map_err(|e| PackError(format!("{}: {e}", extra.path.display())))?;
            let extension = extra
                .path
                .extension()
                .and_then(|e| e.to_str())
                .unwrap_or("so")
                .to_owned();
            binaries.push((
                extra.platform.clone(),
                bytes,
                match extension.as_str() {
                    "dll" => "dll",
                    "dylib" => "dylib",
                    _ => "so",
                },
            ));
        }
        let path = options
            .out_dir
            .join(format!("{}.fmu", fmu.model_identifier));
        write_fmu(&path, fmu, &binaries)?;
        written.push(path);
    }
    let listing = options.out_dir.join(FMUS_JSON);
    fs::write(&listing, fmus_json())?;
    written.push(listing);
    let ssp = options.out_dir.join(ssp::SSP_FILE);
    ssp::write_ssp(&ssp, &options.out_dir, ssp::DEFAULT_SCENARIO)?;
    written.push(ssp);
    Ok(written)
}

/// The file beside the `.fmu`s that lists them (the registry's paper entries).
pub const FMUS_JSON: &str = "fmus.json";

/// The cargo package of this packer: what writes the archives is built from it and its
/// dependencies, so a change to any of them makes packaged FMUs stale.
pub const PACKAGE: &str = env!("CARGO_PKG_NAME");

/// `text` as a JSON string.
fn json_string(text: &str) -> String {
    let mut out = String::from('"');
    for c in text.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            c if u32::from(c) < 0x20 => out.push_str(&format!("\\u{:04x}", u32::from(c))),
            c => out.push(c),
        }
    }
    out.push('"');
    out
}

/// The text of `fmus.json`: the paper's FMUs of the registry, in its order, with the fields
/// `cosim list --fmus --json` gives (scripts can read this without building the master).
pub fn fmus_json() -> String {
    let entries: Vec<String> = contact_system::paper_fmus()
        .map(|f| {
            format!(
                "  {{\"model_identifier\": {}, \"name\": {}, \"package\": {}, \"role\": {}}}",
                json_string(f.model_identifier()),
                json_string(f.name()),
                json_string(f.package),
                json_string(f.role.as_str())
            )
        })
        .collect();
    format!("[\n{}\n]\n", entries.join(",\n"))
}

/// Builds (with `build`) and packages the FMU `model_identifier` of the registry as
/// `<out_dir>/<model_identifier>.fmu`, as [`package`] does the paper's: for the test suites,
/// which package the test-only FMUs where they need them. Returns the path written.
pub fn package_test_fmu(
    model_identifier: &str,
    out_dir: &Path,
    build: bool,
) -> Result<PathBuf, PackError> {
    let entry = contact_system::fmu(model_identifier)
        .ok_or_else(|| PackError(format!("no FMU of the registry is '{model_identifier}'")))?;
    let fmu = FmuSpec::of(entry)?;
    let libraries = if build {
        Libraries::Build { beside: None }
    } else {
        Libraries::Released
    };
    let library = &library_paths(std::slice::from_ref(&fmu), &libraries)?[0];
    let library =
        fs::read(library).map_err(|e| PackError(format!("{}: {e}", library.display())))?;
    fs::create_dir_all(out_dir)?;
    let path = out_dir.join(format!("{model_identifier}.fmu"));
    write_fmu(&path, &fmu, &[("linux64".to_owned(), library, "so")])?;
    Ok(path)
}

fn write_fmu(
    path: &Path,
    fmu: &FmuSpec,
    binaries: &[(String, Vec<u8>, &str)],
) -> Result<(), PackError> {
    // Named by process: the test suites package test-only FMUs from several processes.
    let partial = path.with_extension(format!("fmu.partial.{}", std::process::id()));
    let file = fs::File::create(&partial)?;
    let mut zip = zip::ZipWriter::new(file);
    let options = zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated)
        .unix_permissions(0o644);
    zip.start_file("modelDescription.xml", options)?;
    zip.write_all(fmu.model_description.as_bytes())?;
    for (platform, bytes, extension) in binaries {
        zip.start_file(
            format!("binaries/{platform}/{}.{extension}", fmu.model_identifier),
            options.unix_permissions(0o755),
        )?;
        zip.write_all(bytes)?;
    }
    zip.start_file("documentation/index.html", options)?;
    zip.write_all(fmu.documentation.as_bytes())?;
    zip.finish()?;
    fs::rename(&partial, path)?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use contact_system::{FMUS, Role};

    /// Every registry entry's model declares the modelIdentifier and modelName the entry
    /// gives, and the generator accepts its declaration.
    #[test]
    fn every_registry_entry_generates_its_model_description() {
        for f in FMUS {
            let spec = FmuSpec::of(f).unwrap();
            assert_eq!(spec.model_identifier, f.model_identifier());
            assert!(
                spec.model_description
                    .contains(&format!("modelIdentifier=\"{}\"", f.model_identifier()))
            );
            assert!(
                spec.model_description
                    .contains(&format!("modelName=\"{}\"", f.name()))
            );
        }
        // The fault FMU is registered as a test-only FMU and linked like the others.
        assert_eq!(
            contact_system::fmu("fault").map(|f| f.role),
            Some(Role::TestOnly)
        );
        assert!(model("fault").is_some() && model("nonesuch").is_none());
    }

    /// dist/ gets the paper's FMUs only, and fmus.json lists exactly those.
    #[test]
    fn dist_holds_the_paper_fmus_and_lists_them() {
        let packed: Vec<&str> = paper_fmus()
            .unwrap()
            .iter()
            .map(|f| f.model_identifier)
            .collect();
        assert_eq!(packed, ["robot", "controller", "environment"]);
        let json = fmus_json();
        for f in FMUS {
            let listed = json.contains(&format!(
                "\"model_identifier\": \"{}\"",
                f.model_identifier()
            ));
            assert_eq!(listed, f.is_paper(), "{}\n{json}", f.model_identifier());
        }
        assert_eq!(json_string("a\"b\\c\n"), "\"a\\\"b\\\\c\\u000a\"");
    }

    /// The cross-build plan names each paper FMU's library where cargo leaves it for the
    /// target, under the target's FMI platform, with the arguments the native build uses.
    #[test]
    fn the_cross_build_plan_names_each_library_and_its_platform() {
        let plan = cross_build_plan("x86_64-pc-windows-gnu").unwrap();
        let lines: Vec<&str> = plan.lines().collect();
        let fmus = paper_fmus().unwrap();
        assert_eq!(lines.len(), 1 + fmus.len(), "{plan}");
        let builds: Vec<LibraryBuild> = fmus.iter().map(|f| library_build(f.entry)).collect();
        let mut expected = cargo_build_args(&builds);
        expected.extend(["--target".to_owned(), "x86_64-pc-windows-gnu".to_owned()]);
        assert_eq!(lines[0], format!("cargo-args {}", expected.join(" ")));
        for (line, fmu) in lines[1..].iter().zip(&fmus) {
            let id = fmu.model_identifier;
            assert_eq!(
                *line,
                format!("binary {id}:win64=x86_64-pc-windows-gnu/release/{id}.dll")
            );
            // What the line says parses as the packer's own --binary argument.
            let binary: ExtraBinary = line["binary ".len()..].parse().unwrap();
            assert_eq!(binary.platform, "win64");
        }
        let linux = CrossTarget::named("x86_64-unknown-linux-gnu").unwrap();
        assert_eq!(linux.platform, "linux64");
        assert_eq!(
            linux.library(&fmus[0]),
            Path::new("x86_64-unknown-linux-gnu/release/librobot.so")
        );
        let e = cross_build_plan("riscv64gc-unknown-linux-gnu")
            .unwrap_err()
            .0;
        assert!(
            e.contains("riscv64gc-unknown-linux-gnu") && e.contains("known: x86_64-pc-windows-gnu"),
            "{e}"
        );
    }
}
