//! modelDescription.xml in the FMI 3.0 schema, written from the same variable table as FMI 2.0's (and the
//! start values a binary was built with), and the instantiation token: a name-based UUID of that
//! description itself written with an empty token, so a binary and an XML from different tables disagree.
//!
//! What FMI 3.0 asks beyond FMI 2.0: a typed element per variable (Float64, Int32, Boolean), exactly one
//! independent variable (`time`, given the value reference after the table's last: fmi3/values.rs reads
//! it), ModelStructure entries and `derivative` naming value references rather than indices, and no
//! `numberOfEventIndicators` (event indicators are variables there: no model here has any, and one that
//! had would need them declared, so the writer refuses it).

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
    #[serde(rename = "@instantiationToken")]
    token: String,
    #[serde(rename = "@description")]
    description: &'static str,
    #[serde(rename = "@version")]
    version: &'static str,
    #[serde(rename = "@generationTool")]
    generation_tool: String,
    #[serde(rename = "@variableNamingConvention")]
    naming: &'static str,
    #[serde(rename = "ModelExchange")]
    model_exchange: ModelExchange,
    #[serde(rename = "CoSimulation")]
    co_simulation: CoSimulation,
    #[serde(rename = "UnitDefinitions", skip_serializing_if = "UnitDefinitions::is_empty")]
    units: UnitDefinitions,
    #[serde(rename = "TypeDefinitions", skip_serializing_if = "TypeDefinitions::is_empty")]
    types: TypeDefinitions,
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
    #[serde(rename = "@modelIdentifier")]
    model_identifier: &'static str,
    #[serde(rename = "@needsExecutionTool")]
    needs_execution_tool: bool,
    #[serde(rename = "@canBeInstantiatedOnlyOncePerProcess")]
    once_per_process: bool,
    #[serde(rename = "@canGetAndSetFMUState")]
    get_set_state: bool,
    #[serde(rename = "@canSerializeFMUState")]
    serialize_state: bool,
    #[serde(rename = "@providesDirectionalDerivatives")]
    directional_derivatives: bool,
    #[serde(rename = "@providesAdjointDerivatives")]
    adjoint_derivatives: bool,
    #[serde(rename = "@providesPerElementDependencies")]
    per_element_dependencies: bool,
}

impl Capabilities {
    fn of<M: Model>() -> Self {
        Capabilities {
            model_identifier: M::INFO.identifier,
            needs_execution_tool: false,
            once_per_process: false,
            get_set_state: true,
            serialize_state: true,
            directional_derivatives: M::PROVIDES_DIRECTIONAL_DERIVATIVE,
            adjoint_derivatives: false,
            per_element_dependencies: false,
        }
    }
}

/// The capability flags say exactly what the runtime implements (fmi3/me.rs).
#[derive(Serialize)]
struct ModelExchange {
    #[serde(flatten)]
    common: Capabilities,
    /// fmi3CompletedIntegratorStep does nothing here: no model has step events or delays.
    #[serde(rename = "@needsCompletedIntegratorStep")]
    needs_completed_integrator_step: bool,
    #[serde(rename = "@providesEvaluateDiscreteStates")]
    evaluate_discrete_states: bool,
}

/// The capability flags say exactly what the runtime implements (fmi3/cs.rs).
#[derive(Serialize)]
struct CoSimulation {
    #[serde(flatten)]
    common: Capabilities,
    #[serde(rename = "@canHandleVariableCommunicationStepSize")]
    variable_step: bool,
    #[serde(rename = "@maxOutputDerivativeOrder")]
    max_output_derivative_order: u32,
    #[serde(rename = "@providesIntermediateUpdate")]
    intermediate_update: bool,
    #[serde(rename = "@mightReturnEarlyFromDoStep")]
    early_return: bool,
    #[serde(rename = "@hasEventMode")]
    event_mode: bool,
    #[serde(rename = "@providesEvaluateDiscreteStates")]
    evaluate_discrete_states: bool,
}

/// One Float64 type per unit: a variable with a unit names its type (`declaredType`) rather than carrying
/// `unit` itself. Both are FMI 3.0; the `fmi` crate's reader (0.8, the Rust master's importer) refuses a
/// `unit` on a Float64 variable, and takes it on a type.
#[derive(Serialize)]
struct TypeDefinitions {
    #[serde(rename = "Float64Type")]
    types: Vec<Float64Type>,
}

impl TypeDefinitions {
    fn is_empty(&self) -> bool {
        self.types.is_empty()
    }
}

#[derive(Serialize)]
struct Float64Type {
    #[serde(rename = "@name")]
    name: String,
    #[serde(rename = "@unit")]
    unit: &'static str,
}

/// The name of the Float64 type of a unit.
fn type_of(unit: &str) -> String {
    format!("Float64 in {unit}")
}

/// The types of every unit a Float64 variable names (time's seconds included), sorted by unit.
fn types<V: VariableSet>() -> TypeDefinitions {
    let mut units: Vec<&'static str> =
        V::ALL.iter().filter(|v| v.spec().ty == Type::Real).filter_map(|v| v.spec().unit).chain(["s"]).collect();
    units.sort_unstable();
    units.dedup();
    TypeDefinitions { types: units.into_iter().map(|unit| Float64Type { name: type_of(unit), unit }).collect() }
}

#[derive(Serialize)]
struct ModelVariables {
    #[serde(rename = "$value")]
    variables: Vec<Variable>,
}

/// One variable: its element name is its type.
#[derive(Serialize)]
enum Variable {
    Float64(Float64),
    Int32(Int32),
    Boolean(Boolean),
}

/// What every variable element has.
#[derive(Serialize)]
struct Common {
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
    /// Calculated variables say so explicitly; for inputs and parameters `exact` is the default, and the
    /// independent variable has none.
    #[serde(rename = "@initial", skip_serializing_if = "Option::is_none")]
    initial: Option<&'static str>,
}

#[derive(Serialize)]
struct Float64 {
    #[serde(flatten)]
    common: Common,
    /// The type of its unit (see [`TypeDefinitions`]).
    #[serde(rename = "@declaredType", skip_serializing_if = "Option::is_none")]
    declared_type: Option<String>,
    #[serde(rename = "@min", skip_serializing_if = "Option::is_none")]
    min: Option<String>,
    #[serde(rename = "@max", skip_serializing_if = "Option::is_none")]
    max: Option<String>,
    #[serde(rename = "@start", skip_serializing_if = "Option::is_none")]
    start: Option<String>,
    /// The value reference of the state this variable is the derivative of.
    #[serde(rename = "@derivative", skip_serializing_if = "Option::is_none")]
    derivative: Option<u32>,
}

#[derive(Serialize)]
struct Int32 {
    #[serde(flatten)]
    common: Common,
    #[serde(rename = "@min", skip_serializing_if = "Option::is_none")]
    min: Option<i32>,
    #[serde(rename = "@max", skip_serializing_if = "Option::is_none")]
    max: Option<i32>,
    #[serde(rename = "@start", skip_serializing_if = "Option::is_none")]
    start: Option<i32>,
}

#[derive(Serialize)]
struct Boolean {
    #[serde(flatten)]
    common: Common,
    #[serde(rename = "@start", skip_serializing_if = "Option::is_none")]
    start: Option<bool>,
}

#[derive(Serialize)]
struct ModelStructure {
    #[serde(rename = "Output")]
    outputs: Vec<Unknown>,
    #[serde(rename = "ContinuousStateDerivative")]
    derivatives: Vec<Unknown>,
    #[serde(rename = "InitialUnknown")]
    initial_unknowns: Vec<Unknown>,
}

#[derive(Serialize)]
struct Unknown {
    #[serde(rename = "@valueReference")]
    value_reference: u32,
    /// Always written, empty included (shared.rs, `dependency_text`); value references in FMI 3.0.
    #[serde(rename = "@dependencies")]
    dependencies: String,
}

fn unknown<V: VariableSet>(v: V, deps: &[V]) -> Unknown {
    Unknown { value_reference: v.vr(), dependencies: dependency_text(deps.iter().map(|&d| d.vr() as usize).collect()) }
}

fn variable<V: VariableSet>(v: V, starts: Starts<V>) -> Variable {
    let spec = declared(v, starts);
    let s = &spec;
    let common = Common {
        name: s.name,
        value_reference: v.vr(),
        description: s.description,
        causality: s.causality.fmi_name(),
        variability: s.variability.fmi_name(),
        initial: (s.initial == Initial::Calculated).then_some("calculated"),
    };
    let int = |x: Option<f64>| x.map(|x| x as i32);
    match s.ty {
        Type::Real => Variable::Float64(Float64 {
            common,
            declared_type: s.unit.map(type_of),
            min: real_text(s.min),
            max: real_text(s.max),
            start: real_text(s.start),
            derivative: s.derivative_of.map(VariableSet::vr),
        }),
        Type::Integer => Variable::Int32(Int32 { common, min: int(s.min), max: int(s.max), start: int(s.start) }),
        Type::Boolean => Variable::Boolean(Boolean { common, start: s.start.map(|x| x != 0.0) }),
    }
}

/// The independent variable FMI 3.0 requires (§2.4.7), after the table's variables.
fn time<V: VariableSet>() -> Variable {
    Variable::Float64(Float64 {
        common: Common {
            name: "time",
            value_reference: V::ALL.len() as u32,
            description: "Simulation time",
            causality: "independent",
            variability: "continuous",
            initial: None,
        },
        declared_type: Some(type_of("s")),
        min: None,
        max: None,
        start: None,
        derivative: None,
    })
}

fn document<M: Model>(token: String, starts: Starts<M::Var>) -> FmiModelDescription {
    assert!(
        M::NUMBER_OF_EVENT_INDICATORS == 0,
        "{}: FMI 3.0 declares event indicators as variables, which this writer does not yet make",
        M::INFO.identifier
    );
    let mut variables: Vec<Variable> = M::Var::ALL.iter().map(|&v| variable(v, starts)).collect();
    variables.push(time::<M::Var>());
    let mut units = UnitDefinitions::of::<M::Var>();
    units.add("s");
    FmiModelDescription {
        fmi_version: "3.0",
        model_name: M::INFO.identifier,
        token,
        description: M::INFO.description,
        version: env!("CARGO_PKG_VERSION"),
        generation_tool: format!("syncfmu fmu-runtime {}", env!("CARGO_PKG_VERSION")),
        naming: "flat",
        model_exchange: ModelExchange {
            common: Capabilities::of::<M>(),
            needs_completed_integrator_step: false,
            evaluate_discrete_states: false,
        },
        co_simulation: CoSimulation {
            common: Capabilities::of::<M>(),
            variable_step: true,
            max_output_derivative_order: M::OUTPUT_DERIVATIVES.max_order as u32,
            intermediate_update: false,
            early_return: false,
            event_mode: false,
            evaluate_discrete_states: false,
        },
        units,
        types: types::<M::Var>(),
        log_categories: LogCategories::all(),
        default_experiment: DefaultExperiment::of::<M>(),
        model_variables: ModelVariables { variables },
        model_structure: ModelStructure {
            outputs: outputs::<M::Var>().into_iter().map(|v| unknown(v, v.spec().output_dependencies)).collect(),
            derivatives: continuous_states::<M::Var>().map(|(_, d)| unknown(d, d.spec().output_dependencies)).collect(),
            initial_unknowns: initial_unknowns::<M::Var>()
                .into_iter()
                .map(|v| unknown(v, v.spec().initial_dependencies))
                .collect(),
        },
    }
}

/// The instantiation token of a model: a version-5 UUID of its FMI 3.0 description written with an
/// empty token.
pub fn token<M: Model>() -> String {
    token_of::<M>().to_string()
}

/// [`token`], rendered and hashed once per model and process, then looked up by the model's type.
pub fn token_of<M: Model>() -> &'static str {
    /// The key of FMI 3.0's tokens in the cache.
    struct Fmi3;
    cached::<(M, Fmi3)>(|| token_with::<M>(&[]))
}

/// The token of the description with these start values in place of the table's.
pub fn token_with<M: Model>(starts: Starts<M::Var>) -> String {
    shared::token_with::<M, _>(starts, document::<M>)
}

/// The complete FMI 3.0 modelDescription.xml of a model. Panics if the table breaks a rule of
/// [`check_table`](crate::model::check_table): that is a bug of the model, found by its tests.
pub fn model_description3<M: Model>() -> String {
    model_description3_with::<M>(&[])
}

/// The FMI 3.0 modelDescription.xml of a binary built with these start values.
pub fn model_description3_with<M: Model>(starts: Starts<M::Var>) -> String {
    shared::described_with::<M, _>(starts, document::<M>)
}
