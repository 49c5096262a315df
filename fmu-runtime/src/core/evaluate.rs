//! The one checked evaluation of both interfaces: every path that runs the model's equations outside a
//! step (a get after a set in either interface, leaving initialization, model exchange's event iteration)
//! goes through [`Instance::evaluate`], which checks every calculated value against its declaration and
//! puts all of them back if one fails. No output, derivative or discrete local the declarations do not
//! allow is ever handed out with an OK status.

use super::instance::Instance;
use super::log::Sink;
use super::state::{Interface, State};
use super::status::{Notice, Outcome, Status};
use crate::model::{Model, Values, VariableSet};

/// The first calculated value (an output, or a local such as a state derivative) whose value its
/// declaration does not allow (not finite, outside its range).
#[inline(always)]
pub(crate) fn invalid_output<V: VariableSet>(values: &Values<V>) -> Option<String> {
    let slots = values.as_slice();
    if V::CALCULATED.iter().all(|&i| V::RULES[i as usize].holds(slots[i as usize])) {
        return None;
    }
    explain_invalid_output(values)
}

/// The message for [`invalid_output`], from the declarations; off the hot path.
#[cold]
#[inline(never)]
fn explain_invalid_output<V: VariableSet>(values: &Values<V>) -> Option<String> {
    V::CALCULATED.iter().find_map(|&i| {
        let v = V::ALL[i as usize];
        v.spec().check_value(values.real(v))
    })
}

impl<M: Model, S: Sink> Instance<M, S> {
    /// Brings calculated values up to date before they are read, if an input, parameter, state or the
    /// time changed since the last evaluation. Discrete values are updated here during initialization
    /// and, in co-simulation, at every communication point; in model exchange only the event iteration
    /// (fmi2NewDiscreteStates, [`Instance::new_discrete_states`]) updates them.
    #[inline]
    pub(crate) fn refresh(&mut self) -> Outcome {
        if !self.dirty {
            return Ok(());
        }
        let discrete = self.state == State::InitializationMode || self.interface == Interface::CoSimulation;
        self.evaluate(discrete)
    }

    /// Runs the model's equations at the instance's time: initialization's in initialization mode, the
    /// discrete update if `update_discrete`, then [`Model::evaluate`]. If a calculated value comes out
    /// non-finite or outside its declared range, every calculated value is put back as it was (still due
    /// for evaluation if it was) and the call that needed them is refused: with fmi2Discard where model
    /// exchange's importer integrates (event and continuous-time mode: states or inputs its trial step
    /// chose, FMI 2.0 §2.1.3 "perform a smaller step size and evaluate the model equations again"), with
    /// fmi2Error everywhere else (the importer's settings, or a co-simulation get between steps).
    #[inline]
    pub(crate) fn evaluate(&mut self, update_discrete: bool) -> Outcome {
        self.saved.copy_calculated_from(&self.values);
        if self.state == State::InitializationMode {
            M::initialize(&mut self.values, self.time);
        }
        if update_discrete {
            M::update_discrete(&mut self.values, self.time);
        }
        M::evaluate(&mut self.values, self.time);
        if let Some(why) = invalid_output(&self.values) {
            self.values.copy_calculated_from(&self.saved);
            return Err(self.cannot_compute(why));
        }
        self.dirty = false;
        Ok(())
    }

    /// The refusal of an evaluation whose values its declarations do not allow; off the hot path.
    #[cold]
    #[inline(never)]
    fn cannot_compute(&self, why: String) -> Notice {
        let integrating = matches!(self.state, State::EventMode | State::ContinuousTimeMode);
        let status = if integrating { Status::Discard } else { Status::Error };
        let message = format!("{why}: the outputs at t = {:?} cannot be computed from these inputs", self.time);
        Notice::new(status, if integrating { format!("{message} (try a smaller step)") } else { message })
    }

    /// Puts back the calculated values of before the last [`Instance::evaluate`] and marks them due: for
    /// a call that evaluated and is then refused for another reason (a refused call changes nothing).
    pub(super) fn undo_evaluation(&mut self) {
        self.values.copy_calculated_from(&self.saved);
        self.dirty = true;
    }
}
