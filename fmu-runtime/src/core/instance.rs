//! One FMU instance: what it holds. Its calls are in the files beside this one, one subject each, in
//! safe Rust; the C functions of each standard (fmi2/) turn C arguments into these calls, and this folder
//! never sees a raw pointer.

use super::log::{Logger, Sink};
use super::state::{Interface, State};
use super::status::Status;
use crate::model::{InputDerivatives, Model, Values};

pub struct Instance<M: Model, S: Sink> {
    pub(crate) logger: Logger<S>,
    pub(crate) interface: Interface,
    pub(crate) state: State,
    /// fmi2Instantiate's GUID: FMU states are exchanged between instances with the same one.
    pub(crate) guid: String,
    pub(crate) values: Values<M::Var>,
    /// The calculated values before a step or an evaluation, put back if it fails: no state is lost or
    /// half-changed. Only those slots are kept (`Values::copy_calculated_from`); the rest are stale.
    pub(super) saved: Values<M::Var>,
    pub(crate) time: f64,
    pub(crate) start_time: f64,
    pub(crate) stop_time: Option<f64>,
    /// fmi2Terminated: set when a step failed and the FMU cannot go on from its state.
    pub(crate) terminated: bool,
    /// Inputs or parameters changed since the calculated values were last brought up to date.
    pub(crate) dirty: bool,
    /// The input derivatives set for the next step (core/time_derivatives.rs).
    pub(crate) input_derivatives: InputDerivatives<M::Var>,
}

impl<M: Model, S: Sink> Instance<M, S> {
    pub fn new(logger: Logger<S>, interface: Interface, guid: String) -> Self {
        Instance {
            logger,
            interface,
            state: State::Instantiated,
            guid,
            values: Values::start(),
            saved: Values::start(),
            time: 0.0,
            start_time: 0.0,
            stop_time: None,
            terminated: false,
            dirty: true,
            input_derivatives: InputDerivatives::none(M::INPUT_DERIVATIVES),
        }
    }

    pub fn time(&self) -> f64 {
        self.time
    }

    pub fn state(&self) -> State {
        self.state
    }

    pub fn interface(&self) -> Interface {
        self.interface
    }

    /// fmi2Terminated of fmi2GetBooleanStatus.
    pub fn is_terminated(&self) -> bool {
        self.terminated
    }

    /// A debug message (OK status), built only if debug logging wants it.
    #[inline]
    pub(super) fn trace(&self, message: impl FnOnce() -> String) {
        if self.logger.wants(Status::Ok) {
            self.logger.log(Status::Ok, &message());
        }
    }
}
