//! Model exchange's own calls on the test harness (fmu-runtime/src/fmi2/me.rs).

use super::Harness;
use fmu_runtime::fmi2::*;
use fmu_runtime::model::Model;

/// Model exchange's own calls (fmi2/me.rs). Arrays are sized by the caller, so wrong lengths can be tried.
impl<M: Model> Harness<M> {
    /// fmi2Instantiate for model exchange; panics if refused.
    pub fn model_exchange(name: &str) -> Self {
        Self::with_interface(name, fmi2Type::fmi2ModelExchange)
    }
    pub fn set_time(&self, t: f64) -> fmi2Status {
        unsafe { fmu_runtime::fmi2::set_time::<M>(self.component, t) }
    }
    pub fn set_states(&self, x: &[f64]) -> fmi2Status {
        unsafe { fmu_runtime::fmi2::set_continuous_states::<M>(self.component, x.as_ptr(), x.len()) }
    }
    pub fn get_states(&self, nx: usize) -> (fmi2Status, Vec<f64>) {
        let mut x = vec![f64::NAN; nx];
        let status = unsafe { fmu_runtime::fmi2::get_continuous_states::<M>(self.component, x.as_mut_ptr(), nx) };
        (status, x)
    }
    pub fn get_derivatives(&self, nx: usize) -> (fmi2Status, Vec<f64>) {
        let mut dx = vec![f64::NAN; nx];
        let status = unsafe { fmu_runtime::fmi2::get_derivatives::<M>(self.component, dx.as_mut_ptr(), nx) };
        (status, dx)
    }
    pub fn get_event_indicators(&self, ni: usize) -> (fmi2Status, Vec<f64>) {
        let mut z = vec![f64::NAN; ni];
        let status = unsafe { fmu_runtime::fmi2::get_event_indicators::<M>(self.component, z.as_mut_ptr(), ni) };
        (status, z)
    }
    pub fn get_nominals(&self, nx: usize) -> (fmi2Status, Vec<f64>) {
        let mut n = vec![f64::NAN; nx];
        let status =
            unsafe { fmu_runtime::fmi2::get_nominals_of_continuous_states::<M>(self.component, n.as_mut_ptr(), nx) };
        (status, n)
    }
    /// fmi2CompletedIntegratorStep: (status, enterEventMode, terminateSimulation).
    pub fn completed_integrator_step(&self) -> (fmi2Status, bool, bool) {
        let (mut enter, mut terminate) = (-1, -1);
        let status =
            unsafe { fmu_runtime::fmi2::completed_integrator_step::<M>(self.component, 1, &mut enter, &mut terminate) };
        (status, enter == fmi2True, terminate == fmi2True)
    }
    pub fn enter_event_mode(&self) -> fmi2Status {
        unsafe { fmu_runtime::fmi2::enter_event_mode::<M>(self.component) }
    }
    pub fn new_discrete_states(&self) -> (fmi2Status, fmi2EventInfo) {
        let mut info = fmi2EventInfo { nextEventTime: f64::NAN, ..Default::default() };
        let status = unsafe { fmu_runtime::fmi2::new_discrete_states::<M>(self.component, &mut info) };
        (status, info)
    }
    pub fn enter_continuous_time_mode(&self) -> fmi2Status {
        unsafe { fmu_runtime::fmi2::enter_continuous_time_mode::<M>(self.component) }
    }
    /// Initialization, one event iteration, continuous-time mode: where an ME integrator starts.
    pub fn start_continuous_time(&self) -> fmi2EventInfo {
        self.initialize();
        let (status, info) = self.new_discrete_states();
        assert_eq!(status, fmi2Status::fmi2OK, "fmi2NewDiscreteStates: {:?}", self.take_log());
        assert_eq!(self.enter_continuous_time_mode(), fmi2Status::fmi2OK);
        info
    }
}
