//! Support for the integration tests: the packaged FMUs in `dist/`, unzipped and loaded
//! through the independent importer fmi-rs (never through the project's own Rust code),
//! a logger that captures what the FMUs report, and a raw loader for the calls fmi-rs
//! cannot make (null pointers, Model Exchange functions).

pub mod raw;

pub use fmi_rs::fmi2::types::{fmi2FMUstate, fmi2Status, fmi2StatusKind};
use fmi_rs::fmi2::{CS, FMU2, log::Logger};
use fmi_rs::model_description::fmi2::{
    Causality, ModelDescription, ScalarVariable, Variability, VariableType,
};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};

/// One FMU of the project with its model linked (modelIdentifier, `ModelInfo`, variable
/// declaration, parameter check), and every FMU of the registry, test-only ones included,
/// in registry order: adding an FMU to the registry adds it here.
pub use contact_system::{FMUS, FmuEntry};

/// The command that writes the `.fmu` files the tests load.
pub const PACKER_COMMAND: &str = "cargo run --release -q -p fmu-packer -- --out dist";

pub fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("tests/ sits inside the workspace")
        .to_path_buf()
}

/// The cargo target directory (`CARGO_TARGET_DIR` or `<root>/target`).
pub fn target_dir() -> PathBuf {
    std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| workspace_root().join("target"))
}

/// The `.fmu` of the registry's FMU `id`: a paper FMU's is `dist/<id>.fmu` (or a panic that
/// says how to build it); a test-only FMU is built and packaged by the packer into
/// `<target>/test-fmus/<id>.fmu`, once per test process.
pub fn fmu_file(id: &str) -> PathBuf {
    let entry = contact_system::fmu(id)
        .unwrap_or_else(|| panic!("'{id}' is no FMU of the registry (contact_system::FMUS)"));
    if !entry.is_paper() {
        return test_fmu_file(id);
    }
    let path = workspace_root().join("dist").join(format!("{id}.fmu"));
    assert!(
        path.is_file(),
        "{} is missing: package the FMUs first with `{PACKER_COMMAND}` in {}",
        path.display(),
        workspace_root().display()
    );
    path
}

fn test_fmu_file(id: &str) -> PathBuf {
    static BUILT: Mutex<BTreeMap<String, PathBuf>> = Mutex::new(BTreeMap::new());
    let mut built = BUILT.lock().unwrap_or_else(|e| e.into_inner());
    if let Some(path) = built.get(id) {
        return path.clone();
    }
    let path = fmu_packer::package_test_fmu(id, &target_dir().join("test-fmus"), true)
        .unwrap_or_else(|e| panic!("packaging the test-only FMU {id}: {e}"));
    built.insert(id.to_owned(), path.clone());
    path
}

/// The linked model of the FMU `id`.
pub fn entry(id: &str) -> &'static FmuEntry {
    contact_system::fmu(id).unwrap_or_else(|| panic!("'{id}' is no FMU of the registry"))
}

/// A message an FMU sent to the logger.
#[derive(Clone, Debug, PartialEq)]
pub struct Logged {
    pub status: fmi2Status,
    pub category: String,
    pub message: String,
}

/// A logger for fmi-rs that keeps every message.
#[derive(Default)]
pub struct Capture {
    messages: Mutex<Vec<Logged>>,
}

impl Capture {
    /// The messages received since the last `take`.
    pub fn take(&self) -> Vec<Logged> {
        std::mem::take(&mut *self.lock())
    }

    pub fn peek(&self) -> Vec<Logged> {
        self.lock().clone()
    }

    fn lock(&self) -> std::sync::MutexGuard<'_, Vec<Logged>> {
        self.messages.lock().unwrap_or_else(|e| e.into_inner())
    }
}

impl Logger for Capture {
    fn log_call(&self, _status: fmi2Status, _message: &str) {}

    fn log_message(&self, status: fmi2Status, category: &str, message: &str) {
        self.lock().push(Logged {
            status,
            category: category.to_owned(),
            message: message.to_owned(),
        });
    }
}

/// Asserts that `status` is fmi2Error and that one error message since the last check
/// contains every one of `needles`; clears the captured messages.
#[track_caller]
pub fn assert_refused(status: fmi2Status, log: &Capture, needles: &[&str]) {
    let messages = log.take();
    assert_eq!(
        status,
        fmi2Status::Error,
        "expected fmi2Error (messages: {messages:#?})"
    );
    assert_logged(&messages, fmi2Status::Error, needles);
}

/// Asserts that one message of `messages` has `status` and contains all `needles`.
#[track_caller]
pub fn assert_logged(messages: &[Logged], status: fmi2Status, needles: &[&str]) {
    let category = category_of(status);
    assert!(
        messages.iter().any(|m| m.status == status
            && m.category == category
            && needles.iter().all(|n| m.message.contains(n))),
        "no {status:?} message in category {category} containing {needles:?}; got {messages:#?}"
    );
}

/// The log category the export layer uses for messages of `status`.
pub fn category_of(status: fmi2Status) -> &'static str {
    match status {
        fmi2Status::Ok | fmi2Status::Pending => "logAll",
        fmi2Status::Warning => "logStatusWarning",
        fmi2Status::Discard => "logStatusDiscard",
        fmi2Status::Error => "logStatusError",
        fmi2Status::Fatal => "logStatusFatal",
    }
}

/// The FMI base type of a variable.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Ty {
    Real,
    Integer,
    Boolean,
    String,
}

pub fn ty(v: &ScalarVariable) -> Ty {
    match v.variableType {
        VariableType::Real { .. } => Ty::Real,
        VariableType::Integer { .. } | VariableType::Enumeration { .. } => Ty::Integer,
        VariableType::Boolean { .. } => Ty::Boolean,
        VariableType::String { .. } => Ty::String,
    }
}

/// The start value of a Real variable (0 when it has none).
pub fn real_start(v: &ScalarVariable) -> f64 {
    v.variableType
        .start()
        .as_deref()
        .map(|s| {
            s.parse()
                .unwrap_or_else(|e| panic!("start of {}: {e}", v.name))
        })
        .unwrap_or(0.0)
}

/// The declared [min, max] of a Real variable (infinite where none is declared).
pub fn real_bounds(v: &ScalarVariable) -> (f64, f64) {
    let parse = |x: &Option<String>, default: f64| {
        x.as_deref()
            .map(|s| {
                s.parse()
                    .unwrap_or_else(|e| panic!("bound of {}: {e}", v.name))
            })
            .unwrap_or(default)
    };
    match &v.variableType {
        VariableType::Real { min, max, .. } => {
            (parse(min, f64::NEG_INFINITY), parse(max, f64::INFINITY))
        }
        _ => (f64::NEG_INFINITY, f64::INFINITY),
    }
}

/// A packaged FMU, unzipped into a temporary directory by fmi-rs.
pub struct Fmu {
    pub id: &'static str,
    pub unzipdir: tempfile::TempDir,
    /// The modelDescription.xml inside the archive, as text.
    pub xml: String,
    /// The same, parsed by fmi-rs.
    pub md: ModelDescription,
}

impl Fmu {
    pub fn open(id: &'static str) -> Fmu {
        let file = fmu_file(id);
        let unzipdir = tempfile::Builder::new()
            .prefix(&format!("fmu-tests-{id}-"))
            .tempdir()
            .expect("temporary directory");
        fmi_rs::zip::extract_zip_archive(&file, &unzipdir)
            .unwrap_or_else(|e| panic!("unzipping {}: {e}", file.display()));
        let md_path = unzipdir.path().join("modelDescription.xml");
        let xml = std::fs::read_to_string(&md_path)
            .unwrap_or_else(|e| panic!("{}: {e}", md_path.display()));
        let md = ModelDescription::from_path(&md_path)
            .unwrap_or_else(|e| panic!("{}: {e:?}", md_path.display()));
        Fmu {
            id,
            unzipdir,
            xml,
            md,
        }
    }

    /// Every FMU of [`FMUS`].
    /// The paper's FMUs (those in `dist/`), which the generic tests of the export layer
    /// check; [`Fmu::every`] adds the test-only ones.
    pub fn all() -> Vec<Fmu> {
        FMUS.iter()
            .filter(|e| e.is_paper())
            .map(|e| Fmu::open(e.model_identifier()))
            .collect()
    }

    /// Every FMU of the registry, test-only ones included (the fuzz and memory suites).
    pub fn every() -> Vec<Fmu> {
        FMUS.iter()
            .map(|e| Fmu::open(e.model_identifier()))
            .collect()
    }

    pub fn dir(&self) -> &Path {
        self.unzipdir.path()
    }

    /// `binaries/linux64/<id>.so` inside the unzipped FMU.
    pub fn library(&self) -> PathBuf {
        self.dir()
            .join("binaries")
            .join(fmi_rs::fmi2::PLATFORM)
            .join(format!("{}{}", self.id, fmi_rs::SHARED_LIBRARY_EXTENSION))
    }

    pub fn guid(&self) -> &str {
        &self.md.guid
    }

    pub fn var(&self, name: &str) -> &ScalarVariable {
        self.md
            .variable_by_name(name)
            .unwrap_or_else(|_| panic!("{} has no variable `{name}`", self.id))
    }

    pub fn vr(&self, name: &str) -> u32 {
        self.var(name).valueReference
    }

    pub fn variables(&self, causality: Causality, ty_: Ty) -> Vec<&ScalarVariable> {
        self.md
            .modelVariables
            .iter()
            .filter(|v| v.causality == causality && ty(v) == ty_)
            .collect()
    }

    pub fn real_inputs(&self) -> Vec<&ScalarVariable> {
        self.variables(Causality::Input, Ty::Real)
    }

    /// Value references that no variable of type `ty_` has.
    pub fn unknown_vr(&self, ty_: Ty) -> u32 {
        let max = self
            .md
            .modelVariables
            .iter()
            .filter(|v| ty(v) == ty_)
            .map(|v| v.valueReference)
            .max();
        max.map_or(0, |m| m + 1000)
    }

    /// A parameter that can be set before initialization and is fixed afterwards.
    pub fn fixed_real_parameter(&self) -> &ScalarVariable {
        self.variables(Causality::Parameter, Ty::Real)
            .into_iter()
            .find(|v| v.variability == Variability::Fixed)
            .unwrap_or_else(|| panic!("{} has no fixed Real parameter", self.id))
    }

    /// A Real parameter with a non-zero default, and a nearby value that is also valid.
    pub fn tweakable_parameter(&self) -> (&ScalarVariable, f64) {
        self.variables(Causality::Parameter, Ty::Real)
            .into_iter()
            .find(|v| v.variability == Variability::Fixed && real_start(v) != 0.0)
            .map(|v| (v, real_start(v) * 1.05))
            .unwrap_or_else(|| panic!("{} has no non-zero Real parameter", self.id))
    }

    /// A first output of each type, for get/set checks.
    pub fn first_output(&self) -> &ScalarVariable {
        self.md
            .modelVariables
            .iter()
            .find(|v| v.causality == Causality::Output)
            .unwrap_or_else(|| panic!("{} has no output", self.id))
    }

    /// Instantiates the FMU through fmi-rs with its own GUID and a capturing logger.
    pub fn instantiate(&self, name: &str) -> Instance<'_> {
        self.try_instantiate(name, self.guid(), false)
            .unwrap_or_else(|log| panic!("instantiating {}: {log:#?}", self.id))
    }

    pub fn instantiate_logging(&self, name: &str) -> Instance<'_> {
        self.try_instantiate(name, self.guid(), true)
            .unwrap_or_else(|log| panic!("instantiating {}: {log:#?}", self.id))
    }

    /// Instantiates through fmi-rs; on refusal, the messages the FMU logged.
    pub fn try_instantiate(
        &self,
        name: &str,
        guid: &str,
        logging_on: bool,
    ) -> Result<Instance<'_>, Vec<Logged>> {
        let log = Arc::new(Capture::default());
        let logger: Arc<dyn Logger> = log.clone();
        let model_identifier = &self
            .md
            .coSimulation
            .as_ref()
            .expect("a Co-Simulation FMU")
            .modelIdentifier;
        match FMU2::<CS>::new(
            self.dir(),
            model_identifier,
            name,
            guid,
            false,
            logging_on,
            false,
            logger,
            false,
        ) {
            Ok(fmu) => Ok(Instance {
                fmu,
                log,
                def: self,
            }),
            Err(_) => Err(log.take()),
        }
    }
}

/// One instance, through fmi-rs.
pub struct Instance<'a> {
    pub fmu: Arc<FMU2<CS>>,
    pub log: Arc<Capture>,
    pub def: &'a Fmu,
}

impl std::ops::Deref for Instance<'_> {
    type Target = FMU2<CS>;
    fn deref(&self) -> &FMU2<CS> {
        &self.fmu
    }
}

/// Every output's value as bits (Reals bit for bit), for bit-identity comparisons.
pub type Outputs = Vec<u64>;

impl Instance<'_> {
    /// setupExperiment, enter and exit initialization mode, asserting success.
    #[track_caller]
    pub fn init(&self, start: f64, stop: Option<f64>) {
        assert_eq!(self.setupExperiment(None, start, stop), fmi2Status::Ok);
        assert_eq!(self.enterInitializationMode(), fmi2Status::Ok);
        assert_eq!(
            self.exitInitializationMode(),
            fmi2Status::Ok,
            "{:#?}",
            self.log.peek()
        );
    }

    pub fn set_real(&self, name: &str, value: f64) -> fmi2Status {
        self.setReal(&[self.def.vr(name)], &[value])
    }

    pub fn set_integer(&self, name: &str, value: i32) -> fmi2Status {
        self.setInteger(&[self.def.vr(name)], &[value])
    }

    pub fn set_boolean(&self, name: &str, value: bool) -> fmi2Status {
        self.setBoolean(&[self.def.vr(name)], &[i32::from(value)])
    }

    #[track_caller]
    pub fn real(&self, name: &str) -> f64 {
        let mut value = [0.0];
        let status = self.getReal(&[self.def.vr(name)], &mut value);
        assert_eq!(
            status,
            fmi2Status::Ok,
            "getReal {name}: {:#?}",
            self.log.peek()
        );
        value[0]
    }

    #[track_caller]
    pub fn boolean(&self, name: &str) -> bool {
        let mut value = [0];
        let status = self.getBoolean(&[self.def.vr(name)], &mut value);
        assert_eq!(
            status,
            fmi2Status::Ok,
            "getBoolean {name}: {:#?}",
            self.log.peek()
        );
        value[0] != 0
    }

    /// All outputs, with the status of the reads.
    pub fn try_outputs(&self) -> (fmi2Status, Outputs) {
        let md = &self.def.md;
        let mut status = fmi2Status::Ok;
        let mut bits = Vec::new();
        let of = |t: Ty| -> Vec<u32> {
            md.modelVariables
                .iter()
                .filter(|v| v.causality == Causality::Output && ty(v) == t)
                .map(|v| v.valueReference)
                .collect()
        };
        let reals = of(Ty::Real);
        let mut r = vec![0.0; reals.len()];
        status = status.max(self.getReal(&reals, &mut r));
        bits.extend(r.iter().map(|x| x.to_bits()));
        let integers = of(Ty::Integer);
        let mut i = vec![0; integers.len()];
        status = status.max(self.getInteger(&integers, &mut i));
        bits.extend(i.iter().map(|&x| x as u32 as u64));
        let booleans = of(Ty::Boolean);
        let mut b = vec![0; booleans.len()];
        status = status.max(self.getBoolean(&booleans, &mut b));
        bits.extend(b.iter().map(|&x| x as u32 as u64));
        (status, bits)
    }

    #[track_caller]
    pub fn outputs(&self) -> Outputs {
        let (status, bits) = self.try_outputs();
        assert_eq!(status, fmi2Status::Ok, "{:#?}", self.log.peek());
        bits
    }

    /// Sets every Real input to the value of [`input_signal`] at `t`.
    #[track_caller]
    pub fn set_inputs(&self, t: f64, seed: f64) {
        let inputs = self.def.real_inputs();
        let vrs: Vec<u32> = inputs.iter().map(|v| v.valueReference).collect();
        let values: Vec<f64> = inputs
            .iter()
            .enumerate()
            .map(|(i, v)| {
                let (lo, hi) = real_bounds(v);
                input_signal(real_start(v), i, t, seed).clamp(lo, hi)
            })
            .collect();
        assert_eq!(
            self.setReal(&vrs, &values),
            fmi2Status::Ok,
            "{:#?}",
            self.log.peek()
        );
    }

    /// From the current time `t0`: for each step size, set the inputs, step, and record
    /// every output.
    #[track_caller]
    pub fn run(&self, t0: f64, steps: &[f64], seed: f64) -> Vec<Outputs> {
        let mut t = t0;
        let mut recorded = Vec::with_capacity(steps.len());
        for &h in steps {
            self.set_inputs(t, seed);
            let status = self.doStep(t, h, 1);
            assert_eq!(
                status,
                fmi2Status::Ok,
                "doStep({t}, {h}): {:#?}",
                self.log.peek()
            );
            t += h;
            recorded.push(self.outputs());
        }
        recorded
    }

    /// The instance's complete state as serialized by the FMU (for "nothing changed"
    /// checks): getFMUstate, serialize, freeFMUstate.
    #[track_caller]
    pub fn state_bytes(&self) -> Vec<u8> {
        let mut state: fmi2FMUstate = std::ptr::null_mut();
        assert_eq!(self.getFMUstate(&mut state), fmi2Status::Ok);
        let bytes = self.serialize(state);
        assert_eq!(self.freeFMUstate(&mut state), fmi2Status::Ok);
        assert!(state.is_null(), "fmi2FreeFMUstate sets the pointer to NULL");
        bytes
    }

    #[track_caller]
    pub fn serialize(&self, state: fmi2FMUstate) -> Vec<u8> {
        let mut size = 0;
        assert_eq!(
            self.serializedFMUstateSize(state, &mut size),
            fmi2Status::Ok
        );
        let mut bytes = vec![0u8; size];
        assert_eq!(
            self.serializeFMUstate(state, &mut bytes),
            fmi2Status::Ok,
            "{:#?}",
            self.log.peek()
        );
        bytes
    }

    pub fn time(&self) -> f64 {
        let mut t = f64::NAN;
        let status = self.getRealStatus(&fmi2StatusKind::LastSuccessfulTime, &mut t);
        assert_eq!(status, fmi2Status::Ok, "{:#?}", self.log.peek());
        t
    }
}

/// The input signal of the generic scenarios: the start value plus a few tenths of
/// slow oscillation, different for each input and for each `seed`.
pub fn input_signal(start: f64, index: usize, t: f64, seed: f64) -> f64 {
    start + 0.2 * (7.0 * t + index as f64 + seed).sin()
}

/// Variable communication step sizes.
pub const STEPS: &[f64] = &[1e-3, 5e-4, 2e-3, 1e-4, 1e-3, 3e-3, 2.5e-4, 1e-3];
