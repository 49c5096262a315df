//! Model exchange (FMI 2.0 §3): the behaviour of the calls only model exchange has, in safe Rust, for
//! every model. The importer integrates; the instance holds time, states and inputs, and answers with
//! derivatives, event indicators and time events, all from the one checked evaluation (evaluate.rs).
//!
//! The continuous states are the table's variables that have a derivative (`Variable::derivative`), in
//! the order of their derivatives: nx = their number, `x[i]` and `der(x)[i]` are slots of the values.

use super::instance::Instance;
use super::log::Sink;
use super::state::State;
use super::status::{error, Notice, Outcome};
use super::time::check_time;
use crate::model::{continuous_states, number_of_states, Model, VariableSet};

/// What fmi2CompletedIntegratorStep tells the importer.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct StepEnd {
    pub enter_event_mode: bool,
    pub terminate_simulation: bool,
}

/// What an event iteration (fmi2NewDiscreteStates) tells the importer, in no standard's C layout.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EventInfo {
    pub new_discrete_states_needed: bool,
    pub terminate_simulation: bool,
    pub nominals_of_continuous_states_changed: bool,
    pub values_of_continuous_states_changed: bool,
    pub next_event_time: Option<f64>,
}

/// Refuses an array length that is not the model's.
fn check_length(what: &str, n: usize, expected: usize, of: &str) -> Outcome {
    if n != expected {
        return Err(error(format!("{what} = {n}, the model has {expected} {of}")));
    }
    Ok(())
}

/// Why `x[i]`, the value of continuous state `state`, cannot be taken, from its declaration; cold.
#[cold]
#[inline(never)]
fn state_refusal<V: VariableSet>(i: usize, state: V, value: f64) -> Notice {
    let spec = state.spec();
    match spec.check_value(value) {
        _ if !value.is_finite() => error(format!("x[{i}] ({}) = {value:?} is not finite", spec.name)),
        Some(why) => error(format!("x[{i}]: {why}")),
        None => error(format!("x[{i}] ({}) = {value:?} is refused", spec.name)),
    }
}

impl<M: Model, S: Sink> Instance<M, S> {
    fn nx(&self, n: usize) -> Outcome {
        check_length("nx", n, number_of_states::<M::Var>(), "continuous states")
    }

    /// The time of model exchange: finite and not before the start. Not held to stopTime: an integrator
    /// such as CVODE (fmpy's) evaluates derivatives past the end of its interval and interpolates back.
    pub fn set_time(&mut self, t: f64) -> Outcome {
        check_time(t, self.start_time).map_err(error)?;
        self.time = t;
        self.dirty = true;
        Ok(())
    }

    /// fmi2SetContinuousStates: all of x or, if any value is one its declaration does not allow (not
    /// finite, outside a declared range: the rule every set and every restored state is held to), none.
    pub fn set_continuous_states(&mut self, x: &[f64]) -> Outcome {
        self.nx(x.len())?;
        let rules = M::Var::RULES;
        for (i, ((state, _), &value)) in continuous_states::<M::Var>().zip(x).enumerate() {
            if !rules[state.index()].holds(value) {
                return Err(state_refusal(i, state, value));
            }
        }
        for ((state, _), &value) in continuous_states::<M::Var>().zip(x) {
            *self.values.slot_mut(state.index()) = value;
        }
        self.dirty = true;
        Ok(())
    }

    /// The states the importer set: nothing to evaluate, except during initialization, where the
    /// equations start them (x = x0). So they answer while the derivatives of a trial step overflow.
    pub fn get_continuous_states(&mut self, x: &mut [f64]) -> Outcome {
        self.nx(x.len())?;
        if self.state == State::InitializationMode {
            self.refresh()?;
        }
        for ((state, _), slot) in continuous_states::<M::Var>().zip(x) {
            *slot = self.values.as_slice()[state.index()];
        }
        Ok(())
    }

    pub fn get_derivatives(&mut self, dx: &mut [f64]) -> Outcome {
        self.nx(dx.len())?;
        self.refresh()?;
        for ((_, derivative), slot) in continuous_states::<M::Var>().zip(dx) {
            *slot = self.values.as_slice()[derivative.index()];
        }
        Ok(())
    }

    pub fn get_event_indicators(&mut self, indicators: &mut [f64]) -> Outcome {
        check_length("ni", indicators.len(), M::NUMBER_OF_EVENT_INDICATORS, "event indicators")?;
        if M::NUMBER_OF_EVENT_INDICATORS > 0 {
            self.refresh()?;
        }
        M::event_indicators(&self.values, self.time, indicators);
        Ok(())
    }

    /// The states are of order one (the attractor spans tens): a nominal of 1 for each.
    pub fn get_nominals(&mut self, nominals: &mut [f64]) -> Outcome {
        self.nx(nominals.len())?;
        nominals.fill(1.0);
        Ok(())
    }

    /// No model here has step events: the integrator goes on.
    pub fn completed_integrator_step(&mut self) -> Result<StepEnd, Notice> {
        Ok(StepEnd { enter_event_mode: false, terminate_simulation: false })
    }

    pub fn enter_event_mode(&mut self) -> Outcome {
        self.state = State::EventMode;
        Ok(())
    }

    /// One event iteration at the current time: the discrete part takes its values at t (time
    /// events, sample instants), the outputs follow through the checked evaluation (refused, with every
    /// calculated value put back, if one is not allowed), and the next time event is announced.
    pub fn new_discrete_states(&mut self) -> Result<EventInfo, Notice> {
        self.evaluate(true)?;
        let next = M::next_time_event(&self.values, self.time);
        self.trace(|| format!("event at t = {:?}, next time event {next:?}", self.time));
        Ok(EventInfo {
            new_discrete_states_needed: false,
            terminate_simulation: false,
            nominals_of_continuous_states_changed: false,
            values_of_continuous_states_changed: false,
            next_event_time: next,
        })
    }

    pub fn enter_continuous_time_mode(&mut self) -> Outcome {
        self.state = State::ContinuousTimeMode;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::core::log::Logger;
    use crate::core::state::Interface;
    use crate::core::status::Status;
    use crate::model::{ModelInfo, StepFailure, Values, Variable};

    #[derive(Clone)]
    struct Silent;
    impl Sink for Silent {
        fn send(&self, _: Status, _: &'static str, _: &str) {}
        fn type_name(ty: crate::model::Type) -> &'static str {
            ty.fmi_name()
        }
    }

    crate::variables! {
        enum Var {
            Q => Variable::real("q").output(&[], &[]).range(0.0, 1.0),
            DerQ => Variable::real("der(q)").derivative(Var::Q, &[Var::Q], &[]),
        }
    }

    struct Ranged;
    impl Model for Ranged {
        type Var = Var;
        const INFO: ModelInfo = ModelInfo {
            identifier: "Ranged",
            description: "",
            documentation_html: "",
            default_stop_time: 1.0,
            default_step_size: 0.1,
        };
        fn evaluate(v: &mut Values<Var>, _t: f64) {
            v.set_real(Var::DerQ, -v.real(Var::Q));
        }
        fn do_step(_: &mut Values<Var>, _: f64, _: f64) -> Result<(), StepFailure> {
            Ok(())
        }
    }

    #[test]
    fn a_continuous_state_is_held_to_its_declared_range() {
        let mut inst =
            Instance::<Ranged, Silent>::new(Logger::new(Silent, false), Interface::ModelExchange, "g".into());
        inst.state = State::ContinuousTimeMode;
        assert!(inst.set_continuous_states(&[0.5]).is_ok());
        let (status, message) = inst.set_continuous_states(&[2.0]).unwrap_err().into_parts();
        assert_eq!(status, Status::Error);
        assert_eq!(message, "x[0]: q = 2.0 is outside its range [0.0, 1.0]");
        let (_, message) = inst.set_continuous_states(&[f64::NAN]).unwrap_err().into_parts();
        assert_eq!(message, "x[0] (q) = NaN is not finite");
        assert_eq!(inst.values.real(Var::Q), 0.5, "a refused set changes nothing");
    }
}
