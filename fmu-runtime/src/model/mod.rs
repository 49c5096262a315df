//! What models write against: the [`Model`] trait, the variable declarations ([`Variable`]) and their
//! table ([`VariableSet`], [`variables!`](crate::variables)), the values ([`Values`]) and the table
//! compiled for the hot path ([`rules`]). Imports std only: no FMI state, status or C type. The rules
//! speak of [`Phase`]s of an instance's life, which each standard's states map to (core/state.rs).
//!
//! | file | holds | imports |
//! |---|---|---|
//! | mod.rs | [`Model`], [`ModelInfo`], [`StepFailure`], the paper's DefaultExperiment | values, table |
//! | variable.rs | [`Variable`] and its enums, [`Phase`], the check of a value and of a set | - |
//! | rules.rs | [`Rule`](rules::Rule): a declaration compiled to 24 bytes; the calculated variables | variable |
//! | table.rs | [`VariableSet`], `variables!`, the continuous states | variable, rules |
//! | values.rs | [`Values`] | table |
//! | check.rs | [`check_table`], the rules' agreement with the declarations | variable, rules, table |
//! | derivatives.rs | [`Derivatives`] (which inputs and outputs have time derivatives), [`InputDerivatives`], [`Requests`] | variable, table |

mod check;
pub mod derivatives;
pub mod rules;
pub mod table;
mod values;
pub mod variable;

pub use check::{check_table, disagreement};
pub use derivatives::{Derivatives, InputDerivatives, Requests};
pub use table::{continuous_states, is_continuous_state, number_of_states, VariableSet};
pub use values::Values;
pub use variable::*;

/// Why a step could not be completed. The runtime restores the values as they were before the step.
#[derive(Clone, Debug, PartialEq)]
pub struct StepFailure(pub String);

/// The DefaultExperiment this project's models declare: the paper's runs, 30 s at a 1-ms communication step.
/// The runs themselves are the scenario files (tests/scenarios/); tools/tests/golden.rs holds S1 to these.
pub const PAPER_STOP_TIME: f64 = 30.0;
pub const PAPER_STEP_SIZE: f64 = 1e-3;

/// Descriptive metadata that goes into modelDescription.xml and documentation/index.html.
pub struct ModelInfo {
    /// modelName and modelIdentifier: the binary is `binaries/<platform>/<IDENTIFIER>.so`.
    pub identifier: &'static str,
    pub description: &'static str,
    /// An HTML fragment: the equations and how to wire the model; the runtime adds the variable table.
    pub documentation_html: &'static str,
    /// DefaultExperiment: stop time and communication step size.
    pub default_stop_time: f64,
    pub default_step_size: f64,
}

/// A model on the shared FMI 2.0 runtime, for co-simulation and model exchange alike. All methods are
/// plain Rust on [`Values`]: the runtime does the FMI state machines, checking, logging and memory.
///
/// A model writes only the variables it calculates (outputs and locals: states, derivatives, discrete
/// locals); inputs and parameters are the importer's. The runtime relies on it to put back no more than
/// those after a failed evaluation or step, and `fmu_testing::check_writes_calculated_only` tests it.
///
/// Model exchange needs no more than this: the continuous states and their derivatives are variables of
/// the table (`Variable::derivative`), [`Model::evaluate`] computes the derivatives, and a model whose
/// outputs jump at known instants says so in [`Model::update_discrete`] and [`Model::next_time_event`].
pub trait Model: 'static {
    type Var: VariableSet;
    const INFO: ModelInfo;
    /// `providesDirectionalDerivative` in the XML: the model implements [`Model::partial_derivative`].
    const PROVIDES_DIRECTIONAL_DERIVATIVE: bool = false;

    /// Derives the calculated values from start values and parameters during initialization
    /// (e.g. a state from its initial-value parameter). Called before any get in initialization mode
    /// that follows a set, and on leaving initialization mode.
    fn initialize(_values: &mut Values<Self::Var>, _t: f64) {}

    /// The variable that takes the `tolerance` of fmi2SetupExperiment when the importer defines one (the
    /// relative tolerance of an error-controlled solver); None: the model has no use for it.
    const TOLERANCE: Option<Self::Var> = None;

    /// Checks the parameters together, on leaving initialization mode (ranges of single values are
    /// checked from the table on every set). An `Err` names the parameters and values; the call then
    /// returns fmi2Error and the instance stays in initialization mode.
    fn validate(_values: &Values<Self::Var>) -> Result<(), String> {
        Ok(())
    }

    /// Recomputes outputs at time t: those with direct feedthrough from the current inputs, those that
    /// are functions of time, the derivatives of the continuous states. Called before a get that follows
    /// a set, a step or a change of time or states. Between events (model exchange) it may use only
    /// the discrete values [`Model::update_discrete`] stored at the last one.
    fn evaluate(_values: &mut Values<Self::Var>, _t: f64) {}

    /// Updates the discrete part of the model at an event instant t: in model exchange at
    /// fmi2NewDiscreteStates and during initialization, in co-simulation at every communication point
    /// (each one is such an instant there), always before [`Model::evaluate`].
    fn update_discrete(_values: &mut Values<Self::Var>, _t: f64) {}

    /// The next instant after t at which the model's discrete part changes (a time event of model
    /// exchange, reported as fmi2EventInfo.nextEventTime), if there is one.
    fn next_time_event(_values: &Values<Self::Var>, _t: f64) -> Option<f64> {
        None
    }

    /// numberOfEventIndicators: zero crossings the importer watches (state events).
    const NUMBER_OF_EVENT_INDICATORS: usize = 0;

    /// The event indicators at the current values, `out.len() == NUMBER_OF_EVENT_INDICATORS`.
    fn event_indicators(_values: &Values<Self::Var>, _t: f64, _out: &mut [f64]) {}

    /// True if [`Model::do_step`] changes no value when it returns `Err` (it computes first and writes only
    /// once it has succeeded): the runtime then keeps no copy of the values to put back after a failed step.
    /// The model's tests must show it (a failed step leaves every value as it was). Such a model must also
    /// succeed only with outputs its declarations allow (finite, in range): the runtime checks the outputs
    /// after the step of every other model, but here it would have nothing to put back.
    const STEP_WRITES_ONLY_ON_SUCCESS: bool = false;

    /// Co-simulation: advances the model from `t` to `t + h`, inputs held. On `Err`, the runtime keeps
    /// the values of `t`.
    fn do_step(values: &mut Values<Self::Var>, t: f64, h: f64) -> Result<(), StepFailure>;

    /// `canInterpolateInputs` (co-simulation): the inputs whose time derivatives at the step's start
    /// fmi2SetRealInputDerivatives takes, and the highest order. The runtime checks every call against it,
    /// keeps what was set for the next step (docs/taylor-hold.md, "What the plant takes") and calls
    /// [`Model::do_step_with_derivatives`] instead of [`Model::do_step`].
    const INPUT_DERIVATIVES: Derivatives<Self::Var> = Derivatives::NONE;

    /// The step of a model that declares [`Model::INPUT_DERIVATIVES`]: as [`Model::do_step`], each declared
    /// input following the Taylor polynomial of `derivatives` about `t` (those not set are 0, so with none
    /// set it is the held step). Only called for such a model; the default is the held step.
    fn do_step_with_derivatives(
        values: &mut Values<Self::Var>,
        t: f64,
        h: f64,
        _derivatives: &InputDerivatives<Self::Var>,
    ) -> Result<(), StepFailure> {
        Self::do_step(values, t, h)
    }

    /// `maxOutputDerivativeOrder` (co-simulation): the outputs whose time derivatives
    /// fmi2GetRealOutputDerivatives gives, and the highest order.
    const OUTPUT_DERIVATIVES: Derivatives<Self::Var> = Derivatives::NONE;

    /// The time derivatives of outputs at the current values and time (outputs up to date): `out[i]` for
    /// the i-th request. The runtime has checked the requests against [`Model::OUTPUT_DERIVATIVES`] and
    /// checks that every value is finite. `Err` names why these derivatives cannot be given here.
    fn output_derivatives(
        _values: &Values<Self::Var>,
        _t: f64,
        _requests: Requests<'_, Self::Var>,
        _out: &mut [f64],
    ) -> Result<(), String> {
        Err("this model gives no output derivatives".into())
    }

    /// d(unknown)/d(known) at the current values, for outputs (and, in model exchange, state
    /// derivatives) with respect to inputs (and continuous states); during initialization also with
    /// respect to an exact parameter the unknown's `initially` list names (FMI 2.0 §2.1.9: a state with
    /// respect to its start value). Only called when `PROVIDES_DIRECTIONAL_DERIVATIVE` is true; `None`
    /// means this pair is not differentiable here.
    fn partial_derivative(_values: &Values<Self::Var>, _unknown: Self::Var, _known: Self::Var) -> Option<f64> {
        None
    }
}
