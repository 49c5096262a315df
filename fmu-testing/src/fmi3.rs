//! The test importer of FMI 3.0: drives a model through the same C functions the exported fmi3 symbols
//! forward to, and records what the FMU logs. FMI 3.0's log-message callback is plain C (no variadic
//! arguments), so unlike FMI 2.0's (logger.c) it is written here.

use super::FmuState;
use fmu_runtime::fmi3 as ffi;
use fmu_runtime::fmi3::*;
use fmu_runtime::model::Model;
use std::ffi::{CStr, CString};
use std::sync::Mutex;

/// One message received by the log-message callback.
#[derive(Clone, Debug)]
pub struct LogLine3 {
    pub status: fmi3Status,
    pub category: String,
    pub message: String,
}

/// The instance environment of the harness's instances.
#[derive(Default)]
pub struct Log3 {
    lines: Mutex<Vec<LogLine3>>,
}

impl Log3 {
    fn lines(&self) -> std::sync::MutexGuard<'_, Vec<LogLine3>> {
        self.lines.lock().unwrap_or_else(|poisoned| poisoned.into_inner())
    }
}

unsafe extern "C" fn record(
    env: fmi3InstanceEnvironment,
    status: fmi3Status,
    category: fmi3String,
    message: fmi3String,
) {
    let text = |p: fmi3String| {
        // SAFETY: the FMU passes NUL-terminated strings valid for this call.
        unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
    };
    // SAFETY: `env` is the environment the harness made from a live `Box<Log3>`.
    let log = unsafe { &*(env as *const Log3) };
    log.lines().push(LogLine3 { status, category: text(category), message: text(message) });
}

/// The interface to instantiate.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    ModelExchange,
    CoSimulation,
}

fn request(name: &CStr, token: &CStr, log: &Log3) -> Request {
    Request {
        instance_name: name.as_ptr(),
        instantiation_token: token.as_ptr(),
        logging_on: fmi3False,
        environment: log as *const Log3 as fmi3InstanceEnvironment,
        log_message: Some(record),
    }
}

/// What an instantiation said when it refused (`None` if it made an instance). `event_mode_used` is
/// co-simulation's argument.
pub fn instantiate_refusal3<M: Model>(
    kind: Kind,
    name: &str,
    token: &str,
    event_mode_used: bool,
) -> Option<Vec<LogLine3>> {
    let log: Box<Log3> = Box::default();
    let (name, token) = (CString::new(name).unwrap(), CString::new(token).unwrap());
    let r = request(&name, &token, &log);
    let c = unsafe {
        match kind {
            Kind::ModelExchange => ffi::instantiate_model_exchange::<M>(r),
            Kind::CoSimulation => ffi::instantiate_co_simulation::<M>(r, boolean(event_mode_used), std::ptr::null(), 0),
        }
    };
    if c.is_null() {
        Some(log.lines().clone())
    } else {
        ffi::free_instance::<M>(c);
        None
    }
}

/// One FMI 3.0 instance of model `M` and its log.
pub struct Harness3<M: Model> {
    instance: fmi3Instance,
    log: Box<Log3>,
    _model: std::marker::PhantomData<M>,
}

impl<M: Model> Harness3<M> {
    /// Instantiates with the right token; panics if refused.
    pub fn new(kind: Kind, name: &str) -> Self {
        let log: Box<Log3> = Box::default();
        let name = CString::new(name).unwrap();
        let token = CString::new(fmu_runtime::description::token::<M>()).unwrap();
        let r = request(&name, &token, &log);
        let instance = unsafe {
            match kind {
                Kind::ModelExchange => ffi::instantiate_model_exchange::<M>(r),
                Kind::CoSimulation => ffi::instantiate_co_simulation::<M>(r, fmi3False, std::ptr::null(), 0),
            }
        };
        assert!(!instance.is_null(), "instantiation refused: {:?}", log.lines());
        Harness3 { instance, log, _model: std::marker::PhantomData }
    }

    pub fn co_simulation(name: &str) -> Self {
        Self::new(Kind::CoSimulation, name)
    }

    pub fn model_exchange(name: &str) -> Self {
        Self::new(Kind::ModelExchange, name)
    }

    pub fn instance(&self) -> fmi3Instance {
        self.instance
    }

    /// Everything logged so far; the log is emptied.
    pub fn take_log(&self) -> Vec<LogLine3> {
        std::mem::take(&mut *self.log.lines())
    }

    pub fn enter_initialization(&self, tolerance: Option<f64>, start: f64, stop: Option<f64>) -> fmi3Status {
        unsafe {
            ffi::enter_initialization_mode::<M>(
                self.instance,
                boolean(tolerance.is_some()),
                tolerance.unwrap_or(0.0),
                start,
                boolean(stop.is_some()),
                stop.unwrap_or(0.0),
            )
        }
    }
    pub fn exit_initialization(&self) -> fmi3Status {
        unsafe { ffi::exit_initialization_mode::<M>(self.instance) }
    }
    /// Enter (start 0, no stop time) and exit initialization mode.
    pub fn initialize(&self) {
        assert_eq!(self.enter_initialization(None, 0.0, None), fmi3Status::fmi3OK, "{:?}", self.take_log());
        assert_eq!(self.exit_initialization(), fmi3Status::fmi3OK, "{:?}", self.take_log());
    }
    pub fn terminate(&self) -> fmi3Status {
        unsafe { ffi::terminate::<M>(self.instance) }
    }
    pub fn reset(&self) -> fmi3Status {
        unsafe { ffi::reset::<M>(self.instance) }
    }
    /// fmi3DoStep: (status, lastSuccessfulTime).
    pub fn step(&self, t: f64, h: f64) -> (fmi3Status, f64) {
        let (mut event, mut terminate, mut early, mut last) = (9, 9, 9, f64::NAN);
        let to = StepOut {
            event_handling_needed: &mut event,
            terminate_simulation: &mut terminate,
            early_return: &mut early,
            last_successful_time: &mut last,
        };
        let status = unsafe { ffi::do_step::<M>(self.instance, t, h, fmi3False, to) };
        if status == fmi3Status::fmi3OK {
            assert_eq!((event, terminate, early), (fmi3False, fmi3False, fmi3False), "fmi3DoStep's flags");
        }
        (status, last)
    }
    pub fn set_float64(&self, vrs: &[u32], values: &[f64]) -> fmi3Status {
        unsafe { ffi::set_float64::<M>(self.instance, vrs.as_ptr(), vrs.len(), values.as_ptr(), values.len()) }
    }
    pub fn set_int32(&self, vrs: &[u32], values: &[i32]) -> fmi3Status {
        unsafe { ffi::set_int32::<M>(self.instance, vrs.as_ptr(), vrs.len(), values.as_ptr(), values.len()) }
    }
    pub fn set_boolean(&self, vrs: &[u32], values: &[bool]) -> fmi3Status {
        let values: Vec<fmi3Boolean> = values.iter().map(|&b| boolean(b)).collect();
        unsafe { ffi::set_boolean::<M>(self.instance, vrs.as_ptr(), vrs.len(), values.as_ptr(), values.len()) }
    }
    pub fn get_float64(&self, vrs: &[u32]) -> (fmi3Status, Vec<f64>) {
        let mut out = vec![f64::NAN; vrs.len()];
        let status =
            unsafe { ffi::get_float64::<M>(self.instance, vrs.as_ptr(), vrs.len(), out.as_mut_ptr(), out.len()) };
        (status, out)
    }
    pub fn get_int32(&self, vrs: &[u32]) -> (fmi3Status, Vec<i32>) {
        let mut out = vec![i32::MIN; vrs.len()];
        let status =
            unsafe { ffi::get_int32::<M>(self.instance, vrs.as_ptr(), vrs.len(), out.as_mut_ptr(), out.len()) };
        (status, out)
    }
    pub fn get_boolean(&self, vrs: &[u32]) -> (fmi3Status, Vec<bool>) {
        let mut out = vec![7u8; vrs.len()];
        let status =
            unsafe { ffi::get_boolean::<M>(self.instance, vrs.as_ptr(), vrs.len(), out.as_mut_ptr(), out.len()) };
        (status, out.into_iter().map(|b| b != 0).collect())
    }
    /// Float64 values that must be readable: panics on any status but OK.
    pub fn reals(&self, vrs: &[u32]) -> Vec<f64> {
        let (status, values) = self.get_float64(vrs);
        assert_eq!(status, fmi3Status::fmi3OK, "fmi3GetFloat64: {:?}", self.take_log());
        values
    }
    /// An FMU state, opaque as FMI 2.0's harness hands them out (so a test can try one standard's state
    /// on the other's instance).
    pub fn get_state(&self) -> (fmi3Status, FmuState) {
        let mut state: fmi3FMUState = std::ptr::null_mut();
        let status = unsafe { ffi::get_fmu_state::<M>(self.instance, &mut state) };
        (status, FmuState(state))
    }
    pub fn set_state(&self, state: FmuState) -> fmi3Status {
        unsafe { ffi::set_fmu_state::<M>(self.instance, state.0) }
    }
    pub fn free_state(&self, state: FmuState) -> fmi3Status {
        let mut raw = state.0;
        unsafe { ffi::free_fmu_state::<M>(self.instance, &mut raw) }
    }
    pub fn serialize(&self, state: FmuState) -> (fmi3Status, Vec<u8>) {
        let mut size = 0usize;
        let status = unsafe { ffi::serialized_fmu_state_size::<M>(self.instance, state.0, &mut size) };
        if status != fmi3Status::fmi3OK {
            return (status, vec![]);
        }
        let mut bytes = vec![0u8; size];
        let status = unsafe { ffi::serialize_fmu_state::<M>(self.instance, state.0, bytes.as_mut_ptr(), size) };
        (status, bytes)
    }
    pub fn deserialize(&self, bytes: &[u8]) -> (fmi3Status, FmuState) {
        let mut state: fmi3FMUState = std::ptr::null_mut();
        let status = unsafe { ffi::deserialize_fmu_state::<M>(self.instance, bytes.as_ptr(), bytes.len(), &mut state) };
        (status, FmuState(state))
    }
    pub fn directional_derivative(&self, unknowns: &[u32], knowns: &[u32], seed: &[f64]) -> (fmi3Status, Vec<f64>) {
        let mut out = vec![f64::NAN; unknowns.len()];
        let a = Seeded {
            unknowns: unknowns.as_ptr(),
            n_unknowns: unknowns.len(),
            knowns: knowns.as_ptr(),
            n_knowns: knowns.len(),
            seed: seed.as_ptr(),
            n_seed: seed.len(),
            sensitivity: out.as_mut_ptr(),
            n_sensitivity: out.len(),
        };
        let status = unsafe { ffi::get_directional_derivative::<M>(self.instance, a) };
        (status, out)
    }
    pub fn get_output_derivatives(&self, vrs: &[u32], orders: &[i32]) -> (fmi3Status, Vec<f64>) {
        assert_eq!(vrs.len(), orders.len());
        let mut out = vec![f64::NAN; vrs.len()];
        let (v, o, n) = (vrs.as_ptr(), orders.as_ptr(), vrs.len());
        let status = unsafe { ffi::get_output_derivatives::<M>(self.instance, v, n, o, out.as_mut_ptr(), n) };
        (status, out)
    }
    pub fn set_debug_logging(&self, on: bool, categories: &[&str]) -> fmi3Status {
        let owned: Vec<CString> = categories.iter().map(|c| CString::new(*c).unwrap()).collect();
        let pointers: Vec<fmi3String> = owned.iter().map(|c| c.as_ptr()).collect();
        unsafe { ffi::set_debug_logging::<M>(self.instance, boolean(on), pointers.len(), pointers.as_ptr()) }
    }
}

/// Model exchange's own calls (fmi3/me.rs). Arrays are sized by the caller, so wrong lengths can be tried.
impl<M: Model> Harness3<M> {
    pub fn set_time(&self, t: f64) -> fmi3Status {
        unsafe { ffi::set_time::<M>(self.instance, t) }
    }
    pub fn set_states(&self, x: &[f64]) -> fmi3Status {
        unsafe { ffi::set_continuous_states::<M>(self.instance, x.as_ptr(), x.len()) }
    }
    pub fn get_states(&self, nx: usize) -> (fmi3Status, Vec<f64>) {
        let mut x = vec![f64::NAN; nx];
        let status = unsafe { ffi::get_continuous_states::<M>(self.instance, x.as_mut_ptr(), nx) };
        (status, x)
    }
    pub fn get_derivatives(&self, nx: usize) -> (fmi3Status, Vec<f64>) {
        let mut dx = vec![f64::NAN; nx];
        let status = unsafe { ffi::get_continuous_state_derivatives::<M>(self.instance, dx.as_mut_ptr(), nx) };
        (status, dx)
    }
    pub fn get_nominals(&self, nx: usize) -> (fmi3Status, Vec<f64>) {
        let mut n = vec![f64::NAN; nx];
        let status = unsafe { ffi::get_nominals_of_continuous_states::<M>(self.instance, n.as_mut_ptr(), nx) };
        (status, n)
    }
    pub fn number_of_states(&self) -> (fmi3Status, usize) {
        let mut n = usize::MAX;
        let status = unsafe { ffi::get_number_of_continuous_states::<M>(self.instance, &mut n) };
        (status, n)
    }
    pub fn enter_event_mode(&self) -> fmi3Status {
        unsafe { ffi::enter_event_mode::<M>(self.instance) }
    }
    pub fn enter_continuous_time_mode(&self) -> fmi3Status {
        unsafe { ffi::enter_continuous_time_mode::<M>(self.instance) }
    }
    /// fmi3CompletedIntegratorStep: (status, enterEventMode, terminateSimulation).
    pub fn completed_integrator_step(&self) -> (fmi3Status, bool, bool) {
        let (mut enter, mut terminate) = (9, 9);
        let status =
            unsafe { ffi::completed_integrator_step::<M>(self.instance, fmi3True, &mut enter, &mut terminate) };
        (status, enter == fmi3True, terminate == fmi3True)
    }
    /// fmi3UpdateDiscreteStates: (status, discreteStatesNeedUpdate, nextEventTime if defined).
    pub fn update_discrete_states(&self) -> (fmi3Status, bool, Option<f64>) {
        let (mut need, mut terminate, mut nominals, mut values, mut defined, mut next) = (9, 9, 9, 9, 9, f64::NAN);
        let to = UpdateOut {
            discrete_states_need_update: &mut need,
            terminate_simulation: &mut terminate,
            nominals_changed: &mut nominals,
            values_changed: &mut values,
            next_event_time_defined: &mut defined,
            next_event_time: &mut next,
        };
        let status = unsafe { ffi::update_discrete_states::<M>(self.instance, to) };
        (status, need == fmi3True, (defined == fmi3True).then_some(next))
    }
    /// Initialization, one event iteration, continuous-time mode: where an ME integrator starts.
    pub fn start_continuous_time(&self) -> Option<f64> {
        self.initialize();
        let (status, _, next) = self.update_discrete_states();
        assert_eq!(status, fmi3Status::fmi3OK, "fmi3UpdateDiscreteStates: {:?}", self.take_log());
        assert_eq!(self.enter_continuous_time_mode(), fmi3Status::fmi3OK);
        next
    }
}

impl<M: Model> Drop for Harness3<M> {
    fn drop(&mut self) {
        ffi::free_instance::<M>(self.instance);
    }
}

// The instance and its log move to another thread together; FMI allows one thread at a time.
unsafe impl<M: Model> Send for Harness3<M> {}
