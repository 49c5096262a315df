//! modelDescription.xml in the FMI 2.0 schema, written from a model's variable table (and the start
//! values a binary was built with), and the GUID: a name-based UUID of that description itself written
//! with an empty GUID, so a binary and an XML from different tables disagree.

use super::guid::cached;
use super::shared::{
    self, dependency_text, initial_unknowns, outputs, real_text, DefaultExperiment, LogCategories, UnitDefinitions,
};
use super::starts::{declared, Starts};
use crate::model::{continuous_states, Initial, Model, Type, VariableSet};
use serde::Serialize;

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
    #[serde(rename = "@version")]
    version: &'static str,
    #[serde(rename = "@generationTool")]
    generation_tool: String,
    #[serde(rename = "@variableNamingConvention")]
    naming: &'static str,
    #[serde(rename = "@numberOfEventIndicators")]
    event_indicators: usize,
    #[serde(rename = "ModelExchange")]
    model_exchange: ModelExchange,
    #[serde(rename = "CoSimulation")]
    co_simulation: CoSimulation,
    #[serde(rename = "UnitDefinitions", skip_serializing_if = "UnitDefinitions::is_empty")]
    units: UnitDefinitions,
    #[serde(rename = "LogCategories")]
    log_categories: LogCategories,
    #[serde(rename = "DefaultExperiment")]
    default_experiment: DefaultExperiment,
    #[serde(rename = "ModelVariables")]
    model_variables: ModelVariables,
    #[serde(rename = "ModelStructure")]
    model_structure: ModelStructure,
}

/// The capability flags both interfaces declare, the same for both: the runtime is one.
#[derive(Serialize)]
struct Capabilities {
    #[serde(rename = "@canBeInstantiatedOnlyOncePerProcess")]
    once_per_process: bool,
    #[serde(rename = "@canNotUseMemoryManagementFunctions")]
    no_memory_management: bool,
    #[serde(rename = "@canGetAndSetFMUstate")]
    get_set_state: bool,
    #[serde(rename = "@canSerializeFMUstate")]
    serialize_state: bool,
    #[serde(rename = "@providesDirectionalDerivative")]
    directional_derivative: bool,
}

impl Capabilities {
    fn of<M: Model>() -> Self {
        Capabilities {
            once_per_process: false,
            no_memory_management: true,
            get_set_state: true,
            serialize_state: true,
            directional_derivative: M::PROVIDES_DIRECTIONAL_DERIVATIVE,
        }
    }
}

/// The capability flags say exactly what the runtime implements (core/continuous.rs).
#[derive(Serialize)]
struct ModelExchange {
    #[serde(rename = "@modelIdentifier")]
    model_identifier: &'static str,
    #[serde(rename = "@needsExecutionTool")]
    needs_execution_tool: bool,
    /// fmi2CompletedIntegratorStep does nothing here: no model has step events or delays.
    #[serde(rename = "@completedIntegratorStepNotNeeded")]
    completed_integrator_step_not_needed: bool,
    #[serde(flatten)]
    common: Capabilities,
}

/// The capability flags say exactly what the runtime implements.
#[derive(Serialize)]
struct CoSimulation {
    #[serde(rename = "@modelIdentifier")]
    model_identifier: &'static str,
    #[serde(rename = "@needsExecutionTool")]
    needs_execution_tool: bool,
    #[serde(rename = "@canHandleVariableCommunicationStepSize")]
    variable_step: bool,
    #[serde(rename = "@canInterpolateInputs")]
    interpolate_inputs: bool,
    #[serde(rename = "@maxOutputDerivativeOrder")]
    max_output_derivative_order: u32,
    #[serde(rename = "@canRunAsynchronuously")]
    asynchronous: bool,
    #[serde(flatten)]
    common: Capabilities,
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
    #[serde(rename = "@description", skip_serializing_if = "str::is_empty")]
    description: &'static str,
    #[serde(rename = "@causality")]
    causality: &'static str,
    #[serde(rename = "@variability")]
    variability: &'static str,
    #[serde(rename = "@initial", skip_serializing_if = "Option::is_none")]
    initial: Option<&'static str>,
    #[serde(rename = "$value")]
    ty: TypeElement,
}

#[derive(Serialize)]
enum TypeElement {
    Real(RealAttributes),
    Integer(IntegerAttributes),
    Boolean(BooleanAttributes),
}

/// Real attributes hold their value's shortest round-trip text (`1e-10`, `15.0`): exact and readable.
#[derive(Serialize)]
struct RealAttributes {
    #[serde(rename = "@unit", skip_serializing_if = "Option::is_none")]
    unit: Option<&'static str>,
    #[serde(rename = "@start", skip_serializing_if = "Option::is_none")]
    start: Option<String>,
    #[serde(rename = "@min", skip_serializing_if = "Option::is_none")]
    min: Option<String>,
    #[serde(rename = "@max", skip_serializing_if = "Option::is_none")]
    max: Option<String>,
    /// The index (in ModelVariables, 1-based) of the state this variable is the derivative of.
    #[serde(rename = "@derivative", skip_serializing_if = "Option::is_none")]
    derivative: Option<usize>,
}

#[derive(Serialize)]
struct IntegerAttributes {
    #[serde(rename = "@start", skip_serializing_if = "Option::is_none")]
    start: Option<i32>,
    #[serde(rename = "@min", skip_serializing_if = "Option::is_none")]
    min: Option<i32>,
    #[serde(rename = "@max", skip_serializing_if = "Option::is_none")]
    max: Option<i32>,
}

#[derive(Serialize)]
struct BooleanAttributes {
    #[serde(rename = "@start", skip_serializing_if = "Option::is_none")]
    start: Option<bool>,
}

#[derive(Serialize)]
struct ModelStructure {
    #[serde(rename = "Outputs", skip_serializing_if = "Unknowns::is_empty")]
    outputs: Unknowns,
    #[serde(rename = "Derivatives", skip_serializing_if = "Unknowns::is_empty")]
    derivatives: Unknowns,
    #[serde(rename = "InitialUnknowns", skip_serializing_if = "Unknowns::is_empty")]
    initial_unknowns: Unknowns,
}

#[derive(Serialize)]
struct Unknowns {
    #[serde(rename = "Unknown")]
    unknowns: Vec<UnknownElement>,
}

impl Unknowns {
    fn is_empty(&self) -> bool {
        self.unknowns.is_empty()
    }
}

#[derive(Serialize)]
struct UnknownElement {
    #[serde(rename = "@index")]
    index: usize,
    /// Always written, empty included (shared.rs, `dependency_text`).
    #[serde(rename = "@dependencies")]
    dependencies: String,
}

/// Position in ModelVariables (1-based), the way ModelStructure refers to variables.
fn index_of<V: VariableSet>(v: V) -> usize {
    v.index() + 1
}

fn unknown<V: VariableSet>(v: V, deps: &[V]) -> UnknownElement {
    UnknownElement { index: index_of(v), dependencies: dependency_text(deps.iter().map(|&d| index_of(d)).collect()) }
}

fn scalar_variable<V: VariableSet>(v: V, starts: Starts<V>) -> ScalarVariable {
    let spec = declared(v, starts);
    let s = &spec;
    let int = |x: Option<f64>| x.map(|x| x as i32);
    let ty = match s.ty {
        Type::Real => TypeElement::Real(RealAttributes {
            unit: s.unit,
            start: real_text(s.start),
            min: real_text(s.min),
            max: real_text(s.max),
            derivative: s.derivative_of.map(index_of),
        }),
        Type::Integer => {
            TypeElement::Integer(IntegerAttributes { start: int(s.start), min: int(s.min), max: int(s.max) })
        }
        Type::Boolean => TypeElement::Boolean(BooleanAttributes { start: s.start.map(|x| x != 0.0) }),
    };
    ScalarVariable {
        name: s.name,
        value_reference: v.vr(),
        description: s.description,
        causality: s.causality.fmi_name(),
        variability: s.variability.fmi_name(),
        // Calculated variables say so explicitly; for inputs and parameters `exact` is the default.
        initial: (s.initial == Initial::Calculated).then_some("calculated"),
        ty,
    }
}

fn document<M: Model>(guid: String, starts: Starts<M::Var>) -> FmiModelDescription {
    let all = M::Var::ALL;
    FmiModelDescription {
        fmi_version: "2.0",
        model_name: M::INFO.identifier,
        guid,
        description: M::INFO.description,
        version: env!("CARGO_PKG_VERSION"),
        generation_tool: format!("syncfmu fmu-runtime {}", env!("CARGO_PKG_VERSION")),
        naming: "flat",
        event_indicators: M::NUMBER_OF_EVENT_INDICATORS,
        model_exchange: ModelExchange {
            model_identifier: M::INFO.identifier,
            needs_execution_tool: false,
            completed_integrator_step_not_needed: true,
            common: Capabilities::of::<M>(),
        },
        co_simulation: CoSimulation {
            model_identifier: M::INFO.identifier,
            needs_execution_tool: false,
            variable_step: true,
            interpolate_inputs: M::INPUT_DERIVATIVES.any(),
            max_output_derivative_order: M::OUTPUT_DERIVATIVES.max_order as u32,
            asynchronous: false,
            common: Capabilities::of::<M>(),
        },
        units: UnitDefinitions::of::<M::Var>(),
        log_categories: LogCategories::all(),
        default_experiment: DefaultExperiment::of::<M>(),
        model_variables: ModelVariables { variables: all.iter().map(|&v| scalar_variable(v, starts)).collect() },
        model_structure: ModelStructure {
            outputs: Unknowns {
                unknowns: outputs::<M::Var>().into_iter().map(|v| unknown(v, v.spec().output_dependencies)).collect(),
            },
            derivatives: Unknowns {
                unknowns: continuous_states::<M::Var>()
                    .map(|(_, d)| unknown(d, d.spec().output_dependencies))
                    .collect(),
            },
            initial_unknowns: Unknowns {
                unknowns: initial_unknowns::<M::Var>()
                    .into_iter()
                    .map(|v| unknown(v, v.spec().initial_dependencies))
                    .collect(),
            },
        },
    }
}

/// The GUID of a model: a version-5 UUID of its description written with an empty GUID.
pub fn guid<M: Model>() -> String {
    guid_of::<M>().to_string()
}

/// [`guid`], rendered and hashed once per model and process (about 20 us: too much for every
/// fmi2Instantiate), then looked up by the model's type.
pub fn guid_of<M: Model>() -> &'static str {
    /// The key of FMI 2.0's GUIDs in the cache.
    struct Fmi2;
    cached::<(M, Fmi2)>(|| guid_with::<M>(&[]))
}

/// The GUID of the description with these start values in place of the table's.
pub fn guid_with<M: Model>(starts: Starts<M::Var>) -> String {
    shared::token_with::<M, _>(starts, document::<M>)
}

/// The complete modelDescription.xml of a model. Panics if the table breaks a rule of
/// [`check_table`](crate::model::check_table): that is a bug of the model, found by its tests.
pub fn model_description<M: Model>() -> String {
    model_description_with::<M>(&[])
}

/// The modelDescription.xml of a binary built with these start values (its own table then holds them,
/// so its GUID is this description's).
pub fn model_description_with<M: Model>(starts: Starts<M::Var>) -> String {
    shared::described_with::<M, _>(starts, document::<M>)
}
