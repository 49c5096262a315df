//! Co-simulation's step: the model advanced over one communication step (with the input derivatives set
//! for it, if the model takes them), its outputs checked, the state of the step's start kept if it fails.

use super::evaluate::invalid_output;
use super::instance::Instance;
use super::log::Sink;
use super::state::State;
use super::status::{error, Notice, Outcome, Status};
use super::time::{is_past_stop, TIME_TOLERANCE};
use crate::model::Model;

impl<M: Model, S: Sink> Instance<M, S> {
    /// FMI 2.0's step: a failed step leaves the instance in StepFailed with fmi2Terminated set (§4.2.3:
    /// after fmi2Discard the master may only inquire, terminate or reset).
    #[inline]
    pub fn do_step(&mut self, t: f64, h: f64) -> Outcome {
        let outcome = self.step(t, h);
        if outcome.as_ref().is_err_and(|notice| notice.status() == Status::Discard) {
            self.state = State::StepFailed;
            self.terminated = true;
        }
        outcome
    }

    /// The step itself, from `t` to `t + h`: refused (Error) for arguments the instance cannot take, or
    /// failed (Discard) with every value as it was at `t`, the instance still in its state. FMI 3.0's
    /// fmi3Discard means exactly that ("the FMU is in the same state as before the call"), so fmi3DoStep
    /// calls this; FMI 2.0's [`Instance::do_step`] adds its state change.
    #[inline]
    pub fn step(&mut self, t: f64, h: f64) -> Outcome {
        self.trace(|| format!("doStep t = {t:?}, h = {h:?}"));
        if !(h > 0.0 && h.is_finite()) {
            return Err(error(format!("communicationStepSize = {h:?} must be positive and finite")));
        }
        if !t.is_finite() || (t - self.time).abs() > TIME_TOLERANCE * self.time.abs() {
            return Err(error(format!(
                "currentCommunicationPoint = {t:?} does not match the FMU's time {:?} (a step was skipped or repeated)",
                self.time
            )));
        }
        // Below the resolution of t, t + h is t: time would stand still while the step reports success.
        if t + h <= self.time {
            return Err(error(format!(
                "communicationStepSize = {h:?} does not advance the time {:?}: it is below the resolution of t",
                self.time
            )));
        }
        if let Some(stop) = self.stop_time {
            if is_past_stop(t + h, stop) {
                return Err(error(format!("a step from {t:?} by {h:?} goes past stopTime = {stop:?}")));
            }
        }
        // No evaluation first: a step reads inputs, parameters and states, never the evaluated outputs, and
        // leaves the outputs due for evaluation at t + h anyway.
        if !M::STEP_WRITES_ONLY_ON_SUCCESS {
            self.saved.copy_calculated_from(&self.values);
        }
        let outcome = if M::INPUT_DERIVATIVES.any() && self.input_derivatives.any_set() {
            M::do_step_with_derivatives(&mut self.values, t, h, &self.input_derivatives)
        } else {
            M::do_step(&mut self.values, t, h)
        }
        .map_err(|failure| failure.0);
        // A model whose step writes only on success promises valid outputs when it succeeds (nothing could
        // be put back otherwise); every other model's outputs are checked here, as an evaluation's are.
        let checked = if M::STEP_WRITES_ONLY_ON_SUCCESS {
            outcome
        } else {
            outcome.and_then(|()| invalid_output(&self.values).map_or(Ok(()), Err))
        };
        match checked {
            Ok(()) => {
                self.time = t + h;
                self.dirty = true;
                // Set for this step only (core/time_derivatives.rs); a failed step keeps them with its start.
                if M::INPUT_DERIVATIVES.any() {
                    self.input_derivatives.clear();
                }
                Ok(())
            }
            Err(why) => {
                if !M::STEP_WRITES_ONLY_ON_SUCCESS {
                    self.values.copy_calculated_from(&self.saved);
                }
                Err(Notice::new(
                    Status::Discard,
                    format!("step from t = {t:?} by h = {h:?} failed: {why}; the state of t = {t:?} is kept"),
                ))
            }
        }
    }
}
