//! One FMU instance as the masters drive it, whichever FMI version it speaks: the calls of a run (set up
//! and initialize, get and set values, step, input and output derivatives, model exchange's calls) on the
//! `fmi` crate's FMI 2.0 and FMI 3.0 instances (FMI 2.0 co-simulation on instance.rs's, which has the
//! derivatives the crate lacks), each failure named with the standard's function and the instance. The
//! masters (master.rs, continuous.rs) are written once against these traits.

use super::instance::CsInstance as Cs2;
use anyhow::{anyhow, bail, Result};
use fmi::fmi2::instance::{Common as Common2, InstanceME as Me2};
use fmi::fmi3::instance::{InstanceCS as Cs3, InstanceME as Me3};
use fmi::fmi3::{Common as Common3, GetSet as _};
use fmi::traits::FmiInstance;
use fmi::EventFlags;

/// A failed call as an error naming the function and the instance.
pub fn check<T, E: std::fmt::Debug>(what: &str, name: &str, r: std::result::Result<T, E>) -> Result<T> {
    r.map_err(|e| anyhow!("{name}: {what} failed: {e:?}"))
}

/// The calls of either interface of either version.
pub trait Slave {
    fn name(&self) -> &str;
    /// The standard's 32-bit integer type, for the refusal of a value that does not fit it.
    fn integer_type(&self) -> &'static str;
    /// The experiment (start 0, no tolerance, this stop time) and initialization mode.
    fn enter_initialization(&mut self, stop: f64) -> Result<()>;
    fn exit_initialization(&mut self) -> Result<()>;
    fn terminate(&mut self) -> Result<()>;
    fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Result<()>;
    fn get_real(&mut self, vrs: &[u32], values: &mut [f64]) -> Result<()>;
    fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> Result<()>;
    fn set_boolean(&mut self, vrs: &[u32], values: &[bool]) -> Result<()>;
    fn get_boolean(&mut self, vrs: &[u32], values: &mut [bool]) -> Result<()>;
}

/// Co-simulation's step.
pub trait CoSimulation: Slave {
    /// A failure reads "`<instance>: fmi2DoStep at t = <t> failed: <status>`" (the words the campaign's
    /// fmpy side writes too: tools/campaign/engine.py).
    fn do_step(&mut self, t: f64, h: f64) -> Result<()>;
    /// The output derivatives of `vrs` of the `orders` (FMI 2.0 §4.2.1, FMI 3.0 §4.2.1).
    fn get_output_derivatives(&mut self, vrs: &[u32], orders: &[i32], values: &mut [f64]) -> Result<()>;
    /// The input derivatives for the next step (FMI 2.0 only: FMI 3.0 has none).
    fn set_input_derivatives(&mut self, vrs: &[u32], orders: &[i32], values: &[f64]) -> Result<()>;
}

/// A failed step, as [`CoSimulation::do_step`] says it.
fn step_failed<E: std::fmt::Debug>(function: &'static str, name: &str, t: f64) -> impl FnOnce(E) -> anyhow::Error {
    let name = name.to_string();
    move |e| anyhow!("{name}: {function} at t = {t} failed: {e:?}")
}

/// Model exchange's calls, as the continuous master uses them.
pub trait ModelExchange: Slave {
    fn set_time(&mut self, t: f64) -> Result<()>;
    fn set_states(&mut self, x: &[f64]) -> Result<()>;
    fn get_derivatives(&mut self, dx: &mut [f64]) -> Result<()>;
    fn enter_event_mode(&mut self) -> Result<()>;
    /// One event iteration; the next time event, if the FMU announces one.
    fn update_discrete_states(&mut self) -> Result<Option<f64>>;
    fn enter_continuous_time_mode(&mut self) -> Result<()>;
}

/// FMI 2.0's Booleans are C ints: a handful at a time here (one per call in the loops), on the stack.
const BOOLEANS: usize = 8;

fn too_many(name: &str, n: usize) -> anyhow::Error {
    anyhow!("{name}: {n} Booleans in one call, the master passes at most {BOOLEANS}")
}

macro_rules! fmi2_slave {
    ($instance:ty, $calls:ident, $named:ident) => {
        impl Slave for $instance {
            fn name(&self) -> &str {
                $named::name(self)
            }
            fn integer_type(&self) -> &'static str {
                "an FMI 2.0 Integer (32 bits)"
            }
            fn enter_initialization(&mut self, stop: f64) -> Result<()> {
                let who = Slave::name(self).to_string();
                check("fmi2SetupExperiment", &who, self.setup_experiment(None, 0.0, Some(stop)))?;
                check("fmi2EnterInitializationMode", &who, $calls::enter_initialization_mode(self)).map(|_| ())
            }
            fn exit_initialization(&mut self) -> Result<()> {
                let r = $calls::exit_initialization_mode(self);
                check("fmi2ExitInitializationMode", Slave::name(self), r).map(|_| ())
            }
            fn terminate(&mut self) -> Result<()> {
                let r = $calls::terminate(self);
                check("fmi2Terminate", Slave::name(self), r).map(|_| ())
            }
            #[inline]
            fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Result<()> {
                let r = $calls::set_real(self, vrs, values);
                check("fmi2SetReal", Slave::name(self), r).map(|_| ())
            }
            #[inline]
            fn get_real(&mut self, vrs: &[u32], values: &mut [f64]) -> Result<()> {
                let r = $calls::get_real(self, vrs, values);
                check("fmi2GetReal", Slave::name(self), r).map(|_| ())
            }
            fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> Result<()> {
                let r = $calls::set_integer(self, vrs, values);
                check("fmi2SetInteger", Slave::name(self), r).map(|_| ())
            }
            #[inline]
            fn set_boolean(&mut self, vrs: &[u32], values: &[bool]) -> Result<()> {
                if values.len() > BOOLEANS {
                    return Err(too_many(Slave::name(self), values.len()));
                }
                let mut raw = [0; BOOLEANS];
                for (r, &b) in raw.iter_mut().zip(values) {
                    *r = b as i32;
                }
                let r = $calls::set_boolean(self, vrs, &raw[..values.len()]);
                check("fmi2SetBoolean", Slave::name(self), r).map(|_| ())
            }
            #[inline]
            fn get_boolean(&mut self, vrs: &[u32], values: &mut [bool]) -> Result<()> {
                if values.len() > BOOLEANS {
                    return Err(too_many(Slave::name(self), values.len()));
                }
                let mut raw = [0; BOOLEANS];
                let r = $calls::get_boolean(self, vrs, &mut raw[..values.len()]);
                check("fmi2GetBoolean", Slave::name(self), r)?;
                for (b, &r) in values.iter_mut().zip(&raw) {
                    *b = r != 0;
                }
                Ok(())
            }
        }
    };
}

// The crate's model exchange instance through its traits; instance.rs's co-simulation instance through its
// own methods of the same names.
fmi2_slave!(Me2, Common2, FmiInstance);
fmi2_slave!(Cs2, Cs2, Cs2);

impl CoSimulation for Cs2 {
    #[inline]
    fn do_step(&mut self, t: f64, h: f64) -> Result<()> {
        let r = Cs2::do_step(self, t, h, true);
        r.map(|_| ()).map_err(step_failed("fmi2DoStep", Slave::name(self), t))
    }
    fn get_output_derivatives(&mut self, vrs: &[u32], orders: &[i32], values: &mut [f64]) -> Result<()> {
        let r = Cs2::get_output_derivatives(self, vrs, orders, values);
        check("fmi2GetRealOutputDerivatives", Slave::name(self), r).map(|_| ())
    }
    fn set_input_derivatives(&mut self, vrs: &[u32], orders: &[i32], values: &[f64]) -> Result<()> {
        let r = Cs2::set_input_derivatives(self, vrs, orders, values);
        check("fmi2SetRealInputDerivatives", Slave::name(self), r).map(|_| ())
    }
}

impl ModelExchange for Me2 {
    fn set_time(&mut self, t: f64) -> Result<()> {
        let r = fmi::fmi2::instance::ModelExchange::set_time(self, t);
        check("fmi2SetTime", Slave::name(self), r).map(|_| ())
    }
    fn set_states(&mut self, x: &[f64]) -> Result<()> {
        let r = fmi::fmi2::instance::ModelExchange::set_continuous_states(self, x);
        check("fmi2SetContinuousStates", Slave::name(self), r).map(|_| ())
    }
    fn get_derivatives(&mut self, dx: &mut [f64]) -> Result<()> {
        let r = fmi::fmi2::instance::ModelExchange::get_derivatives(self, dx);
        check("fmi2GetDerivatives", Slave::name(self), r).map(|_| ())
    }
    fn enter_event_mode(&mut self) -> Result<()> {
        let r = fmi::fmi2::instance::ModelExchange::enter_event_mode(self);
        check("fmi2EnterEventMode", Slave::name(self), r).map(|_| ())
    }
    fn update_discrete_states(&mut self) -> Result<Option<f64>> {
        let mut flags = EventFlags::default();
        let r = fmi::fmi2::instance::ModelExchange::new_discrete_states(self, &mut flags);
        check("fmi2NewDiscreteStates", Slave::name(self), r)?;
        Ok(flags.next_event_time)
    }
    fn enter_continuous_time_mode(&mut self) -> Result<()> {
        let r = fmi::fmi2::instance::ModelExchange::enter_continuous_time_mode(self);
        check("fmi2EnterContinuousTimeMode", Slave::name(self), r).map(|_| ())
    }
}

macro_rules! fmi3_slave {
    ($instance:ty) => {
        impl Slave for $instance {
            fn name(&self) -> &str {
                FmiInstance::name(self)
            }
            fn integer_type(&self) -> &'static str {
                "an FMI 3.0 Int32"
            }
            fn enter_initialization(&mut self, stop: f64) -> Result<()> {
                let r = Common3::enter_initialization_mode(self, None, 0.0, Some(stop));
                check("fmi3EnterInitializationMode", Slave::name(self), r).map(|_| ())
            }
            fn exit_initialization(&mut self) -> Result<()> {
                let r = Common3::exit_initialization_mode(self);
                check("fmi3ExitInitializationMode", Slave::name(self), r).map(|_| ())
            }
            fn terminate(&mut self) -> Result<()> {
                let r = Common3::terminate(self);
                check("fmi3Terminate", Slave::name(self), r).map(|_| ())
            }
            #[inline]
            fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Result<()> {
                let r = self.set_float64(vrs, values);
                check("fmi3SetFloat64", Slave::name(self), r).map(|_| ())
            }
            #[inline]
            fn get_real(&mut self, vrs: &[u32], values: &mut [f64]) -> Result<()> {
                let r = self.get_float64(vrs, values);
                check("fmi3GetFloat64", Slave::name(self), r).map(|_| ())
            }
            fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> Result<()> {
                let r = self.set_int32(vrs, values);
                check("fmi3SetInt32", Slave::name(self), r).map(|_| ())
            }
            #[inline]
            fn set_boolean(&mut self, vrs: &[u32], values: &[bool]) -> Result<()> {
                let r = fmi::fmi3::GetSet::set_boolean(self, vrs, values);
                check("fmi3SetBoolean", Slave::name(self), r).map(|_| ())
            }
            #[inline]
            fn get_boolean(&mut self, vrs: &[u32], values: &mut [bool]) -> Result<()> {
                let r = fmi::fmi3::GetSet::get_boolean(self, vrs, values);
                check("fmi3GetBoolean", Slave::name(self), r).map(|_| ())
            }
        }
    };
}

fmi3_slave!(Cs3);
fmi3_slave!(Me3);

impl CoSimulation for Cs3 {
    /// No Event Mode (the FMUs declare hasEventMode = false and the master does not ask for it): a step that
    /// asks for event handling, to terminate, or returns early is refused here, as a step of the FMI 2.0
    /// loop could not be either.
    #[inline]
    fn do_step(&mut self, t: f64, h: f64) -> Result<()> {
        let (mut event, mut terminate, mut early, mut last) = (false, false, false, f64::NAN);
        let r = fmi::fmi3::CoSimulation::do_step(self, t, h, true, &mut event, &mut terminate, &mut early, &mut last);
        r.map_err(step_failed("fmi3DoStep", Slave::name(self), t))?;
        if event || terminate || early {
            bail!(
                "{}: fmi3DoStep from t = {t} by {h}: eventHandlingNeeded = {event}, terminateSimulation = {terminate}, \
                 earlyReturn = {early} (lastSuccessfulTime {last}), which this master does not handle",
                Slave::name(self)
            );
        }
        Ok(())
    }
    fn get_output_derivatives(&mut self, vrs: &[u32], orders: &[i32], values: &mut [f64]) -> Result<()> {
        let r = fmi::fmi3::CoSimulation::get_output_derivatives(self, vrs, orders, values);
        check("fmi3GetOutputDerivatives", Slave::name(self), r).map(|_| ())
    }
    /// FMI 3.0 has no input derivatives (no fmi3SetRealInputDerivatives, no canInterpolateInputs): the
    /// hold refuses any order above 0 before the run (hold.rs), so this is never reached in a run.
    fn set_input_derivatives(&mut self, _vrs: &[u32], _orders: &[i32], _values: &[f64]) -> Result<()> {
        bail!("{}: FMI 3.0 has no input derivatives: a Taylor hold needs the FMI 2.0 FMUs", Slave::name(self))
    }
}

impl ModelExchange for Me3 {
    fn set_time(&mut self, t: f64) -> Result<()> {
        let r = fmi::fmi3::ModelExchange::set_time(self, t);
        check("fmi3SetTime", Slave::name(self), r).map(|_| ())
    }
    fn set_states(&mut self, x: &[f64]) -> Result<()> {
        let r = fmi::fmi3::ModelExchange::set_continuous_states(self, x);
        check("fmi3SetContinuousStates", Slave::name(self), r).map(|_| ())
    }
    fn get_derivatives(&mut self, dx: &mut [f64]) -> Result<()> {
        let r = fmi::fmi3::ModelExchange::get_continuous_state_derivatives(self, dx);
        check("fmi3GetContinuousStateDerivatives", Slave::name(self), r).map(|_| ())
    }
    fn enter_event_mode(&mut self) -> Result<()> {
        let r = Common3::enter_event_mode(self);
        check("fmi3EnterEventMode", Slave::name(self), r).map(|_| ())
    }
    fn update_discrete_states(&mut self) -> Result<Option<f64>> {
        let mut flags = EventFlags::default();
        let r = Common3::update_discrete_states(self, &mut flags);
        check("fmi3UpdateDiscreteStates", Slave::name(self), r)?;
        Ok(flags.next_event_time)
    }
    fn enter_continuous_time_mode(&mut self) -> Result<()> {
        let r = fmi::fmi3::ModelExchange::enter_continuous_time_mode(self);
        check("fmi3EnterContinuousTimeMode", Slave::name(self), r).map(|_| ())
    }
}
