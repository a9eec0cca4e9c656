//! modelDescription.xml generated from a model's one declaration (serde + quick-xml).

use crate::real_text::format_real;
use crate::units::{self, UnitDef};
use crate::variables::{Causality, Start, VarType, Variable};
use crate::{LOG_CATEGORIES, ModelInfo};
use serde::Serialize;
use sha2::{Digest, Sha256};

#[derive(Serialize)]
#[serde(rename = "fmiModelDescription")]
struct FmiModelDescription {
    #[serde(rename = "@fmiVersion")]
    fmi_version: &'static str,
    #[serde(rename = "@modelName")]
    model_name: &'static str,
    #[serde(rename = "@guid")]
    guid: String,
    #[serde(rename = "@description")]
    description: &'static str,
    #[serde(rename = "@author")]
    author: &'static str,
    #[serde(rename = "@version")]
    version: &'static str,
    #[serde(rename = "@license")]
    license: &'static str,
    #[serde(rename = "@generationTool")]
    generation_tool: &'static str,
    #[serde(rename = "@variableNamingConvention")]
    variable_naming_convention: &'static str,
    #[serde(rename = "@numberOfEventIndicators")]
    number_of_event_indicators: u32,
    #[serde(rename = "CoSimulation")]
    co_simulation: CoSimulation,
    #[serde(rename = "UnitDefinitions")]
    unit_definitions: UnitDefinitions,
    #[serde(rename = "LogCategories")]
    log_categories: LogCategories,
    #[serde(rename = "DefaultExperiment")]
    default_experiment: DefaultExperiment,
    #[serde(rename = "ModelVariables")]
    model_variables: ModelVariables,
    #[serde(rename = "ModelStructure")]
    model_structure: ModelStructure,
}

#[derive(Serialize)]
struct CoSimulation {
    #[serde(rename = "@modelIdentifier")]
    model_identifier: &'static str,
    #[serde(rename = "@needsExecutionTool")]
    needs_execution_tool: bool,
    #[serde(rename = "@canHandleVariableCommunicationStepSize")]
    can_handle_variable_communication_step_size: bool,
    #[serde(rename = "@canInterpolateInputs")]
    can_interpolate_inputs: bool,
    #[serde(rename = "@maxOutputDerivativeOrder")]
    max_output_derivative_order: u32,
    #[serde(rename = "@canRunAsynchronuously")]
    can_run_asynchronuously: bool,
    #[serde(rename = "@canBeInstantiatedOnlyOncePerProcess")]
    can_be_instantiated_only_once_per_process: bool,
    #[serde(rename = "@canNotUseMemoryManagementFunctions")]
    can_not_use_memory_management_functions: bool,
    #[serde(rename = "@canGetAndSetFMUstate")]
    can_get_and_set_fmu_state: bool,
    #[serde(rename = "@canSerializeFMUstate")]
    can_serialize_fmu_state: bool,
    #[serde(rename = "@providesDirectionalDerivative")]
    provides_directional_derivative: bool,
}

#[derive(Serialize)]
struct UnitDefinitions {
    #[serde(rename = "Unit")]
    units: Vec<Unit>,
}

#[derive(Serialize)]
struct Unit {
    #[serde(rename = "@name")]
    name: &'static str,
    #[serde(rename = "BaseUnit")]
    base_unit: BaseUnit,
    #[serde(rename = "DisplayUnit", skip_serializing_if = "Vec::is_empty")]
    display_units: Vec<DisplayUnit>,
}

#[derive(Serialize)]
struct BaseUnit {
    #[serde(rename = "@kg", skip_serializing_if = "is_zero")]
    kg: i32,
    #[serde(rename = "@m", skip_serializing_if = "is_zero")]
    m: i32,
    #[serde(rename = "@s", skip_serializing_if = "is_zero")]
    s: i32,
    #[serde(rename = "@rad", skip_serializing_if = "is_zero")]
    rad: i32,
}

fn is_zero(x: &i32) -> bool {
    *x == 0
}

#[derive(Serialize)]
struct DisplayUnit {
    #[serde(rename = "@name")]
    name: &'static str,
    #[serde(rename = "@factor")]
    factor: String,
    #[serde(rename = "@offset")]
    offset: String,
}

#[derive(Serialize)]
struct LogCategories {
    #[serde(rename = "Category")]
    categories: Vec<Category>,
}

#[derive(Serialize)]
struct Category {
    #[serde(rename = "@name")]
    name: &'static str,
    #[serde(rename = "@description")]
    description: &'static str,
}

#[derive(Serialize)]
struct DefaultExperiment {
    #[serde(rename = "@startTime")]
    start_time: String,
    #[serde(rename = "@stopTime")]
    stop_time: String,
    #[serde(rename = "@stepSize")]
    step_size: String,
}

#[derive(Serialize)]
struct ModelVariables {
    #[serde(rename = "ScalarVariable")]
    variables: Vec<ScalarVariable>,
}

#[derive(Serialize)]
struct ScalarVariable {
    #[serde(rename = "@name")]
    name: &'static str,
    #[serde(rename = "@valueReference")]
    value_reference: u32,
    #[serde(rename = "@description", skip_serializing_if = "String::is_empty")]
    description: String,
    #[serde(rename = "@causality")]
    causality: &'static str,
    #[serde(rename = "@variability")]
    variability: &'static str,
    #[serde(rename = "@initial", skip_serializing_if = "Option::is_none")]
    initial: Option<&'static str>,
    #[serde(rename = "$value")]
    type_element: TypeElement,
}

#[derive(Serialize)]
enum TypeElement {
    Real {
        #[serde(rename = "@unit", skip_serializing_if = "Option::is_none")]
        unit: Option<&'static str>,
        #[serde(rename = "@displayUnit", skip_serializing_if = "Option::is_none")]
        display_unit: Option<&'static str>,
        #[serde(rename = "@min", skip_serializing_if = "Option::is_none")]
        min: Option<String>,
        #[serde(rename = "@max", skip_serializing_if = "Option::is_none")]
        max: Option<String>,
        #[serde(rename = "@start", skip_serializing_if = "Option::is_none")]
        start: Option<String>,
    },
    Integer {
        #[serde(rename = "@min", skip_serializing_if = "Option::is_none")]
        min: Option<i64>,
        #[serde(rename = "@max", skip_serializing_if = "Option::is_none")]
        max: Option<i64>,
        #[serde(rename = "@start", skip_serializing_if = "Option::is_none")]
        start: Option<i32>,
    },
    Boolean {
        #[serde(rename = "@start", skip_serializing_if = "Option::is_none")]
        start: Option<bool>,
    },
}

#[derive(Serialize)]
struct ModelStructure {
    #[serde(rename = "Outputs")]
    outputs: UnknownList,
    #[serde(rename = "InitialUnknowns")]
    initial_unknowns: UnknownList,
}

#[derive(Serialize)]
struct UnknownList {
    #[serde(rename = "Unknown")]
    unknowns: Vec<Unknown>,
}

#[derive(Serialize)]
struct Unknown {
    #[serde(rename = "@index")]
    index: usize,
    #[serde(rename = "@dependencies", skip_serializing_if = "Option::is_none")]
    dependencies: Option<String>,
}

/// Why a declaration cannot become a valid modelDescription.xml.
#[derive(Debug, Clone, PartialEq)]
pub struct DeclarationError(pub String);

impl std::fmt::Display for DeclarationError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for DeclarationError {}

/// Checks the rules the FMI layer and the XML rely on: unique names, dense value
/// references per type, known units, dependencies naming inputs, starts within bounds.
pub fn check_declaration(variables: &[Variable]) -> Result<(), DeclarationError> {
    let err = |m: String| Err(DeclarationError(m));
    for (i, v) in variables.iter().enumerate() {
        if variables[..i].iter().any(|w| w.name == v.name) {
            return err(format!("variable `{}` is declared twice", v.name));
        }
        if let Some(u) = v.unit
            && units::find(u).is_none()
        {
            return err(format!("variable `{}` names unknown unit `{u}`", v.name));
        }
        if let (Some(u), Some(d)) = (v.unit, v.display_unit) {
            let known = units::find(u).is_some_and(|def| def.display.iter().any(|x| x.0 == d));
            if !known && d != u {
                return err(format!(
                    "variable `{}` names display unit `{d}` that unit `{u}` lacks",
                    v.name
                ));
            }
        }
        if v.dependencies.is_some_and(|d| !d.is_empty()) && v.causality != Causality::Output {
            return err(format!(
                "variable `{}` lists dependencies but is not an output",
                v.name
            ));
        }
        for dep in v.declared_dependencies() {
            match variables.iter().find(|w| w.name == *dep) {
                Some(w) if w.causality == Causality::Input => {}
                Some(_) => {
                    return err(format!(
                        "output `{}` depends on `{dep}`, which is not an input",
                        v.name
                    ));
                }
                None => {
                    return err(format!(
                        "output `{}` depends on unknown variable `{dep}`",
                        v.name
                    ));
                }
            }
        }
        if let Start::Real(x) = v.start {
            if v.has_start() && !x.is_finite() {
                return err(format!("variable `{}` has a non-finite start {x}", v.name));
            }
            if v.has_start() && (v.min.is_some_and(|m| x < m) || v.max.is_some_and(|m| x > m)) {
                return err(format!("start of `{}` = {x} is outside [min, max]", v.name));
            }
        }
        if let Start::Integer(x) = v.start {
            let x = f64::from(x);
            if v.has_start() && (v.min.is_some_and(|m| x < m) || v.max.is_some_and(|m| x > m)) {
                return err(format!("start of `{}` = {x} is outside [min, max]", v.name));
            }
        }
    }
    for ty in [VarType::Real, VarType::Integer, VarType::Boolean] {
        let mut refs: Vec<u32> = variables
            .iter()
            .filter(|v| v.var_type == ty)
            .map(|v| v.value_reference)
            .collect();
        refs.sort_unstable();
        if refs.iter().enumerate().any(|(i, r)| *r as usize != i) {
            return err(format!(
                "{} value references are not dense from 0",
                ty.as_str()
            ));
        }
    }
    Ok(())
}

fn description_of(v: &Variable) -> String {
    v.full_description()
}

fn scalar_variable(v: &Variable) -> ScalarVariable {
    let with_start = v.has_start();
    let type_element = match v.start {
        Start::Real(x) => TypeElement::Real {
            unit: v.unit,
            display_unit: v.display_unit,
            min: v.min.map(format_real),
            max: v.max.map(format_real),
            start: with_start.then(|| format_real(x)),
        },
        Start::Integer(x) => TypeElement::Integer {
            min: v.min.map(|m| m as i64),
            max: v.max.map(|m| m as i64),
            start: with_start.then_some(x),
        },
        Start::Boolean(x) => TypeElement::Boolean {
            start: with_start.then_some(x),
        },
    };
    ScalarVariable {
        name: v.name,
        value_reference: v.value_reference,
        description: description_of(v),
        causality: v.causality.as_str(),
        variability: v.variability.as_str(),
        initial: explicit_initial(v),
        type_element,
    }
}

/// The `initial` attribute written to the XML: only where FMI 2.0 allows a choice, so
/// the file states what the layer enforces.
fn explicit_initial(v: &Variable) -> Option<&'static str> {
    match v.causality {
        Causality::Output | Causality::Local | Causality::CalculatedParameter => {
            v.initial().map(|i| i.as_str())
        }
        Causality::Parameter => Some("exact"),
        Causality::Input | Causality::Independent => None,
    }
}

fn one_based_index(variables: &[Variable], name: &str) -> usize {
    variables
        .iter()
        .position(|v| v.name == name)
        .map(|i| i + 1)
        .unwrap_or(0)
}

/// "3 5 8": a `dependencies` attribute from one-based indices.
fn index_list(indices: &[usize]) -> String {
    indices
        .iter()
        .map(|d| d.to_string())
        .collect::<Vec<_>>()
        .join(" ")
}

fn model_structure(variables: &[Variable]) -> ModelStructure {
    let outputs = variables
        .iter()
        .enumerate()
        .filter(|(_, v)| v.causality == Causality::Output)
        .map(|(i, v)| Unknown {
            index: i + 1,
            // No attribute: every input (FMI's default).
            dependencies: v.dependencies.map(|inputs| {
                let mut deps: Vec<usize> = inputs
                    .iter()
                    .map(|d| one_based_index(variables, d))
                    .collect();
                deps.sort_unstable();
                index_list(&deps)
            }),
        })
        .collect();
    // FMI 2.0 §2.2.8: InitialUnknowns lists the outputs and calculated parameters with
    // initial = approx or calculated, each with the knowns it depends on during
    // initialization: the inputs its Outputs entry names and the parameters (initial =
    // exact), which set the start states. A missing `dependencies` would mean "depends on
    // every known", inputs included, and a tool would infer an algebraic loop at
    // initialization that the outputs do not have.
    let parameters: Vec<usize> = variables
        .iter()
        .enumerate()
        .filter(|(_, v)| v.causality == Causality::Parameter)
        .map(|(i, _)| i + 1)
        .collect();
    let initial_unknowns = variables
        .iter()
        .enumerate()
        .filter(|(_, v)| {
            matches!(
                v.causality,
                Causality::Output | Causality::CalculatedParameter
            )
        })
        .map(|(i, v)| Unknown {
            index: i + 1,
            // No attribute: every known (FMI's default), for an output that depends on
            // every input.
            dependencies: v.dependencies.map(|inputs| {
                let mut deps: Vec<usize> = inputs
                    .iter()
                    .map(|d| one_based_index(variables, d))
                    .chain(parameters.iter().copied())
                    .collect();
                deps.sort_unstable();
                deps.dedup();
                index_list(&deps)
            }),
        })
        .collect();
    ModelStructure {
        outputs: UnknownList { unknowns: outputs },
        initial_unknowns: UnknownList {
            unknowns: initial_unknowns,
        },
    }
}

fn unit_definitions(variables: &[Variable]) -> UnitDefinitions {
    let used: Vec<&UnitDef> = units::UNITS
        .iter()
        .filter(|u| variables.iter().any(|v| v.unit == Some(u.name)))
        .collect();
    UnitDefinitions {
        units: used
            .into_iter()
            .map(|u| Unit {
                name: u.name,
                base_unit: BaseUnit {
                    kg: u.kg,
                    m: u.m,
                    s: u.s,
                    rad: u.rad,
                },
                display_units: u
                    .display
                    .iter()
                    .map(|(name, factor, offset)| DisplayUnit {
                        name,
                        factor: format_real(*factor),
                        offset: format_real(*offset),
                    })
                    .collect(),
            })
            .collect(),
    }
}

fn render(description: &FmiModelDescription) -> String {
    let mut body = String::new();
    let mut serializer = quick_xml::se::Serializer::new(&mut body);
    serializer.indent(' ', 2);
    description
        .serialize(serializer)
        .expect("a modelDescription of plain strings and numbers always serializes");
    format!("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n{body}\n")
}

/// The GUID of a modelDescription: a hash of its whole content, so that any change of the
/// interface (or of the declaration the binary was built from) changes it.
fn content_guid(xml_without_guid: &str) -> String {
    let digest = Sha256::digest(xml_without_guid.as_bytes());
    let h: String = digest.iter().take(16).map(|b| format!("{b:02x}")).collect();
    format!(
        "{{{}-{}-{}-{}-{}}}",
        &h[0..8],
        &h[8..12],
        &h[12..16],
        &h[16..20],
        &h[20..32]
    )
}

/// The modelDescription.xml of a model and its GUID.
pub fn generate(
    info: &ModelInfo,
    variables: &[Variable],
) -> Result<(String, String), DeclarationError> {
    check_declaration(variables)?;
    let mut description = FmiModelDescription {
        fmi_version: "2.0",
        model_name: info.model_name,
        guid: String::new(),
        description: info.description,
        author: info.producer.author,
        version: info.producer.version,
        license: info.producer.license,
        generation_tool: concat!("fmi-export ", env!("CARGO_PKG_VERSION")),
        variable_naming_convention: "structured",
        number_of_event_indicators: 0,
        co_simulation: CoSimulation {
            model_identifier: info.model_identifier,
            needs_execution_tool: false,
            can_handle_variable_communication_step_size: true,
            can_interpolate_inputs: info.can_interpolate_inputs,
            max_output_derivative_order: 0,
            can_run_asynchronuously: false,
            can_be_instantiated_only_once_per_process: false,
            can_not_use_memory_management_functions: true,
            can_get_and_set_fmu_state: true,
            can_serialize_fmu_state: true,
            provides_directional_derivative: false,
        },
        unit_definitions: unit_definitions(variables),
        log_categories: LogCategories {
            categories: LOG_CATEGORIES
                .iter()
                .map(|(name, description)| Category { name, description })
                .collect(),
        },
        default_experiment: DefaultExperiment {
            start_time: format_real(0.0),
            stop_time: format_real(info.default_stop_time),
            step_size: format_real(info.default_step_size),
        },
        model_variables: ModelVariables {
            variables: variables.iter().map(scalar_variable).collect(),
        },
        model_structure: model_structure(variables),
    };
    let guid = content_guid(&render(&description));
    description.guid = guid.clone();
    Ok((render(&description), guid))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::variables::{Causality::*, Variability::*};

    fn declare(mut variables: Vec<Variable>) -> Vec<Variable> {
        let mut next = [0u32; 3];
        for v in &mut variables {
            let slot = match v.var_type {
                VarType::Real => 0,
                VarType::Integer => 1,
                VarType::Boolean => 2,
            };
            v.value_reference = next[slot];
            next[slot] += 1;
        }
        variables
    }

    fn valid() -> Vec<Variable> {
        declare(vec![
            Variable::real("u", Input, Continuous, 0.0).unit("m"),
            Variable::real("y", Output, Continuous, 0.0)
                .unit("N")
                .depends_on(&["u"]),
            Variable::real("k", Parameter, Fixed, 2.0)
                .min(0.0)
                .max(10.0),
            Variable::integer("mode", Parameter, Fixed, 1)
                .min(0.0)
                .max(3.0),
            Variable::boolean("on", Output, Discrete, false).depends_on_nothing(),
        ])
    }

    const INFO: ModelInfo = ModelInfo {
        model_identifier: "unit",
        model_name: "Unit test model",
        description: "A model for the generator's tests",
        default_stop_time: 1.0,
        default_step_size: 1e-3,
        can_interpolate_inputs: false,
        producer: crate::Producer {
            author: "the generator's tests",
            version: "1.2.3",
            license: "MIT",
        },
    };

    #[track_caller]
    fn refused(variables: Vec<Variable>, needle: &str) {
        let e = check_declaration(&variables).unwrap_err();
        assert!(e.0.contains(needle), "{e} does not mention {needle}");
        assert!(generate(&INFO, &variables).is_err());
    }

    #[test]
    fn a_valid_declaration_passes() {
        assert_eq!(check_declaration(&valid()), Ok(()));
    }

    #[test]
    fn declaration_errors_name_the_variable() {
        let mut twice = valid();
        twice.push(Variable::real("u", Input, Continuous, 0.0));
        refused(declare(twice), "variable `u` is declared twice");

        let mut unit = valid();
        unit[0] = Variable::real("u", Input, Continuous, 0.0).unit("furlong");
        refused(declare(unit), "variable `u` names unknown unit `furlong`");

        let mut display = valid();
        display[0] = Variable::real("u", Input, Continuous, 0.0)
            .unit("N")
            .display_unit("mm");
        refused(declare(display), "display unit `mm` that unit `N` lacks");

        let mut deps = valid();
        deps[2] = Variable::real("k", Parameter, Fixed, 2.0).depends_on(&["u"]);
        refused(declare(deps), "`k` lists dependencies but is not an output");

        let mut on_output = valid();
        on_output[1] = Variable::real("y", Output, Continuous, 0.0).depends_on(&["k"]);
        refused(
            declare(on_output),
            "output `y` depends on `k`, which is not an input",
        );

        let mut unknown = valid();
        unknown[1] = Variable::real("y", Output, Continuous, 0.0).depends_on(&["nope"]);
        refused(
            declare(unknown),
            "output `y` depends on unknown variable `nope`",
        );

        let mut nan = valid();
        nan[2] = Variable::real("k", Parameter, Fixed, f64::NAN);
        refused(declare(nan), "variable `k` has a non-finite start NaN");

        let mut outside = valid();
        outside[2] = Variable::real("k", Parameter, Fixed, 11.0).max(10.0);
        refused(declare(outside), "start of `k` = 11 is outside [min, max]");

        let mut int_outside = valid();
        int_outside[3] = Variable::integer("mode", Parameter, Fixed, -1).min(0.0);
        refused(
            declare(int_outside),
            "start of `mode` = -1 is outside [min, max]",
        );

        let mut sparse = valid();
        sparse[2].value_reference = 7;
        refused(sparse, "Real value references are not dense from 0");
    }

    #[test]
    fn calculated_outputs_need_no_valid_start() {
        // An output's start is not written to the XML, so it is not checked either.
        let mut v = valid();
        v[1] = Variable::real("y", Output, Continuous, f64::NAN).depends_on(&["u"]);
        assert_eq!(check_declaration(&declare(v)), Ok(()));
    }

    #[test]
    fn format_real_reads_back_bit_identical() {
        for x in [
            0.0,
            -0.0,
            1.0,
            0.1,
            1e-5,
            1e-4,
            1e7,
            123456.789,
            -2.5e-12,
            std::f64::consts::PI,
            f64::MAX,
            f64::MIN_POSITIVE,
            5e-324,
        ] {
            let text = format_real(x);
            let back: f64 = text.parse().unwrap();
            assert_eq!(back.to_bits(), x.to_bits(), "{x} -> {text}");
        }
        assert_eq!(format_real(1e6), "1000000");
        assert_eq!(format_real(1e-5), "1e-5");
    }

    #[test]
    fn the_guid_follows_the_content() {
        let (xml, guid) = generate(&INFO, &valid()).unwrap();
        assert_eq!(
            generate(&INFO, &valid()).unwrap(),
            (xml.clone(), guid.clone())
        );
        assert!(xml.contains(&format!("guid=\"{guid}\"")));
        assert_eq!(guid.len(), 38);
        let mut changed = valid();
        changed[2] = Variable::real("k", Parameter, Fixed, 3.0);
        let (_, other) = generate(&INFO, &declare(changed)).unwrap();
        assert_ne!(guid, other, "a changed start value changes the GUID");
    }

    /// The producer fields are the model's: the layer writes no author, version or license
    /// of its own, and the generation tool is the layer.
    #[test]
    fn the_producer_fields_are_the_models() {
        let (xml, _) = generate(&INFO, &valid()).unwrap();
        assert!(
            xml.contains(
                r#"author="the generator's tests" version="1.2.3" license="MIT" generationTool="fmi-export "#
            ),
            "{xml}"
        );
    }

    #[test]
    fn model_structure_lists_outputs_with_their_dependencies() {
        let (xml, _) = generate(&INFO, &valid()).unwrap();
        // y (index 2) depends on u (index 1); on (index 5) on nothing.
        assert!(
            xml.contains(r#"<Unknown index="2" dependencies="1"/>"#),
            "{xml}"
        );
        assert!(
            xml.contains(r#"<Unknown index="5" dependencies=""/>"#),
            "{xml}"
        );
        // During initialization y reads u and the parameters k (3) and mode (4); `on`
        // only the parameters.
        let initial = &xml[xml.find("<InitialUnknowns>").expect("listed")..];
        assert!(
            initial.contains(r#"<Unknown index="2" dependencies="1 3 4"/>"#),
            "{xml}"
        );
        assert!(
            initial.contains(r#"<Unknown index="5" dependencies="3 4"/>"#),
            "{xml}"
        );
        assert!(!xml.contains("index=\"3\""), "parameters are not unknowns");
    }

    /// An output declared without dependencies depends on every input, FMI's default:
    /// no `dependencies` attribute in either list, so no master can miss a loop through it.
    #[test]
    fn an_output_without_declared_dependencies_depends_on_every_input() {
        let (xml, _) = generate(
            &INFO,
            &declare(vec![
                Variable::real("u", Input, Continuous, 0.0),
                Variable::real("y", Output, Continuous, 0.0),
            ]),
        )
        .unwrap();
        let outputs = &xml[xml.find("<Outputs>").unwrap()..xml.find("</Outputs>").unwrap()];
        let initial = &xml[xml.find("<InitialUnknowns>").unwrap()..];
        for list in [outputs, initial] {
            assert!(list.contains(r#"<Unknown index="2"/>"#), "{xml}");
        }
    }
}
