//! The calls of an instance's life that both interfaces share: the experiment's setup, initialization
//! mode, termination and reset.

use super::instance::Instance;
use super::log::Sink;
use super::state::{Interface, State};
use super::status::{error, Notice, Outcome, Status};
use super::time::check_experiment;
use crate::model::{Model, Values, VariableSet};

impl<M: Model, S: Sink> Instance<M, S> {
    /// The experiment's tolerance, start and stop time (FMI 2.0's fmi2SetupExperiment, the arguments of FMI
    /// 3.0's fmi3EnterInitializationMode); `call` names the standard's function in the logInfo message.
    pub fn setup_experiment(&mut self, call: &str, tolerance: Option<f64>, start: f64, stop: Option<f64>) -> Outcome {
        check_experiment(start, stop).map_err(error)?;
        self.start_time = start;
        self.time = start;
        self.stop_time = stop;
        self.trace(|| format!("startTime = {start:?}, stopTime = {stop:?}, tolerance = {tolerance:?}"));
        // FMI 2.0 and 3.0: a defined tolerance is for the FMU's error-controlled solver. It becomes the model's
        // tolerance variable (a value set for that variable afterwards still wins).
        if let (Some(tolerance), Some(v)) = (tolerance, M::TOLERANCE) {
            if let Some(why) = self.reject(v, tolerance) {
                return Err(Notice::new(Status::Warning, format!("tolerance = {tolerance:?} ignored: {why}")));
            }
            let before = self.values.real(v);
            *self.values.slot_mut(v.index()) = tolerance;
            self.dirty = true;
            // Visible to the user: the importer's tolerance replaces the FMU's own (OMSimulator always
            // passes one), which changes the solution at the level of that tolerance.
            let spec = v.spec();
            self.logger.info(&format!(
                "{call}: tolerance = {} adopted as {} (was {})",
                spec.format_value(tolerance),
                spec.name,
                spec.format_value(before)
            ));
        }
        Ok(())
    }

    pub fn enter_initialization_mode(&mut self) -> Outcome {
        self.state = State::InitializationMode;
        self.dirty = true;
        Ok(())
    }

    pub fn exit_initialization_mode(&mut self) -> Outcome {
        M::validate(&self.values).map_err(error)?;
        self.dirty = true;
        self.refresh()?;
        self.state = match self.interface {
            Interface::CoSimulation => State::StepComplete,
            Interface::ModelExchange => State::EventMode,
        };
        Ok(())
    }

    pub fn terminate(&mut self) -> Outcome {
        self.state = State::Terminated;
        Ok(())
    }

    /// Back to the state right after fmi2Instantiate: start values, time 0, no experiment set up, the
    /// logging settings of fmi2Instantiate.
    pub fn reset(&mut self) -> Outcome {
        self.logger.reset();
        self.values = Values::start();
        self.input_derivatives.clear();
        self.time = 0.0;
        self.start_time = 0.0;
        self.stop_time = None;
        self.terminated = false;
        self.dirty = true;
        self.state = State::Instantiated;
        Ok(())
    }
}
