//! Packaging of the FMUs: release build of the shared libraries, then one `.fmu` (zip) per
//! model with its modelDescription.xml, binaries and documentation.

pub mod ssp;

use fmi_export::Model;
use std::fmt;
use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::Command;

/// What the packer knows of one FMU, taken from the model's own declaration.
pub struct FmuSpec {
    /// Cargo package that builds the shared library.
    pub package: &'static str,
    pub model_identifier: &'static str,
    pub model_description: String,
    pub guid: String,
    pub documentation: String,
}

impl FmuSpec {
    pub fn of<M: Model>(package: &'static str) -> Result<Self, PackError> {
        let (model_description, guid) =
            fmi_export::model_description::generate(&M::INFO, &M::variables())
                .map_err(|e| PackError(format!("{}: {e}", M::INFO.model_identifier)))?;
        Ok(FmuSpec {
            package,
            model_identifier: M::INFO.model_identifier,
            model_description,
            guid,
            documentation: fmi_export::documentation::index_html::<M>(),
        })
    }
}

/// The FMUs this project builds.
pub fn all_fmus() -> Result<Vec<FmuSpec>, PackError> {
    Ok(vec![
        FmuSpec::of::<robot::Robot>("fmu-robot")?,
        FmuSpec::of::<controller::Controller>("fmu-controller")?,
        FmuSpec::of::<environment::Environment>("fmu-environment")?,
    ])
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

/// The workspace root (the packer lives one level below it).
pub fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("the packer crate sits inside the workspace")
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
    /// Run `cargo build --release` first (off when the caller has just built).
    pub build: bool,
    pub extra_binaries: Vec<ExtraBinary>,
}

/// Builds the release shared libraries of `fmus` with their C symbols exported.
pub fn build_libraries(fmus: &[FmuSpec]) -> Result<(), PackError> {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".to_owned());
    let mut command = Command::new(cargo);
    command
        .current_dir(workspace_root())
        .args(["build", "--release", "--locked"]);
    let mut features = Vec::new();
    for fmu in fmus {
        command.args(["-p", fmu.package]);
        features.push(format!("{}/export", fmu.package));
    }
    command.args(["--features", &features.join(",")]);
    let status = command.status()?;
    if status.success() {
        Ok(())
    } else {
        Err(PackError(format!(
            "cargo build of the FMU libraries failed ({status})"
        )))
    }
}

/// The release shared library of `fmu` in the target directory.
pub fn library_path(fmu: &FmuSpec) -> PathBuf {
    let target = std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| workspace_root().join("target"));
    target
        .join("release")
        .join(format!("lib{}.so", fmu.model_identifier))
}

/// Writes `<out_dir>/<modelIdentifier>.fmu` for every FMU, then the system as
/// `<out_dir>/robot-contact.ssp` (see [`ssp`]), and refreshes the committed
/// `modelDescription/<modelIdentifier>.xml` files. Returns the paths written, the `.ssp` last.
pub fn package(options: &PackOptions) -> Result<Vec<PathBuf>, PackError> {
    let fmus = all_fmus()?;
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
    if options.build {
        build_libraries(&fmus)?;
    }
    fs::create_dir_all(&options.out_dir)?;
    let committed = workspace_root().join("modelDescription");
    fs::create_dir_all(&committed)?;
    let mut written = Vec::new();
    for fmu in &fmus {
        fs::write(
            committed.join(format!("{}.xml", fmu.model_identifier)),
            &fmu.model_description,
        )?;
        let library = fs::read(library_path(fmu)).map_err(|e| {
            PackError(format!(
                "{}: {e} (build it with the packer, which enables the `export` feature)",
                library_path(fmu).display()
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
    let ssp = options.out_dir.join(ssp::SSP_FILE);
    ssp::write_ssp(&ssp, &options.out_dir, ssp::DEFAULT_SCENARIO)?;
    written.push(ssp);
    Ok(written)
}

fn write_fmu(
    path: &Path,
    fmu: &FmuSpec,
    binaries: &[(String, Vec<u8>, &str)],
) -> Result<(), PackError> {
    let partial = path.with_extension("fmu.partial");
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
