#![deny(unsafe_op_in_unsafe_fn)]
//! An importer for tests and benchmarks: drives a model through the same C functions the exported
//! symbols forward to, and records what the FMU logs. A dev-dependency of fmu-runtime and of every model
//! (Cargo.toml says why it is a crate of its own). This file is FMI 2.0's importer, fmi3.rs FMI 3.0's.

pub mod fmi3;

use fmu_runtime::fmi2 as ffi;
use fmu_runtime::fmi2::*;
use fmu_runtime::model::Model;
use std::ffi::{c_int, CStr, CString};
use std::sync::Mutex;

mod model_exchange;

/// One message received by the logger callback, as a C importer would print it.
#[derive(Clone, Debug)]
pub struct LogLine {
    pub status: fmi2Status,
    pub category: String,
    /// The format the FMU passed; the runtime promises "%s", checked by [`Harness::take_log`].
    pub format: String,
    /// The text after C's vsnprintf of the format and its arguments.
    pub message: String,
}

type RecordFn = unsafe extern "C" fn(*const Log, fmi2Status, fmi2String, fmi2String, fmi2String);

/// What a test asks the logger callback to do on each message.
type LogHook = std::sync::Arc<dyn Fn(&LogLine) + Send + Sync>;

/// The componentEnvironment of the harness's instances: the C shim (logger.c) calls `record` with itself.
/// A test may also make the callback call back into the FMU (`on_message`), as a hostile or careless
/// importer's logger might.
#[repr(C)]
pub struct Log {
    record: RecordFn,
    lines: Mutex<Vec<LogLine>>,
    on_message: Mutex<Option<LogHook>>,
}

impl Default for Log {
    fn default() -> Self {
        Log { record: record_line, lines: Mutex::default(), on_message: Mutex::default() }
    }
}

impl Log {
    fn lines(&self) -> std::sync::MutexGuard<'_, Vec<LogLine>> {
        self.lines.lock().unwrap_or_else(|poisoned| poisoned.into_inner())
    }
}

extern "C" {
    /// src/logger.c: formats with vsnprintf and calls the environment's `record`.
    fn syncfmu_test_logger(
        env: fmi2ComponentEnvironment,
        instance: fmi2String,
        status: fmi2Status,
        category: fmi2String,
        format: fmi2String,
        ...
    );
}

unsafe extern "C" fn record_line(
    log: *const Log,
    status: fmi2Status,
    category: fmi2String,
    format: fmi2String,
    text: fmi2String,
) {
    let text_of = |p: fmi2String| {
        // SAFETY: the shim passes NUL-terminated strings it owns or got from the FMU, valid for this call.
        unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
    };
    let line = LogLine { status, category: text_of(category), format: text_of(format), message: text_of(text) };
    // SAFETY: `log` is the componentEnvironment the harness made from a live `Box<Log>`.
    let log = unsafe { &*log };
    log.lines().push(line.clone());
    // The hook may call into the FMU, which may log again and so run the hook again: no lock of ours is
    // held while it runs.
    let hook = log.on_message.lock().unwrap_or_else(|poisoned| poisoned.into_inner()).clone();
    if let Some(hook) = hook {
        hook(&line);
    }
}

pub fn callbacks(log: &Log) -> fmi2CallbackFunctions {
    fmi2CallbackFunctions {
        logger: Some(syncfmu_test_logger),
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: log as *const Log as fmi2ComponentEnvironment,
    }
}

/// An FMU state made by an instance (opaque: only the instance's own functions look inside).
#[derive(Clone, Copy, Debug)]
pub struct FmuState(fmi2FMUstate);

impl FmuState {
    pub fn is_null(&self) -> bool {
        self.0.is_null()
    }

    /// The handle itself, for a test that hands it to another standard's functions.
    pub fn as_ptr(&self) -> fmi2FMUstate {
        self.0
    }
}

/// One instance of model `M` and its log.
pub struct Harness<M: Model> {
    component: fmi2Component,
    log: Box<Log>,
    _model: std::marker::PhantomData<M>,
}

/// What fmi2Instantiate said when it refused.
pub fn instantiate_refusal<M: Model>(name: &str, guid: &str, fmu_type: c_int) -> Option<Vec<LogLine>> {
    let log: Box<Log> = Box::default();
    let functions = callbacks(&log);
    let (name, guid) = (CString::new(name).unwrap(), CString::new(guid).unwrap());
    let c = unsafe { ffi::instantiate::<M>(name.as_ptr(), fmu_type, guid.as_ptr(), c"".as_ptr(), &functions, 0, 0) };
    if c.is_null() {
        Some(log.lines().clone())
    } else {
        ffi::free_instance::<M>(c);
        None
    }
}

impl<M: Model> Harness<M> {
    /// fmi2Instantiate for co-simulation with the right GUID; panics if refused.
    pub fn new(name: &str) -> Self {
        Self::with_interface(name, fmi2Type::fmi2CoSimulation)
    }

    /// fmi2Instantiate for the given interface with the right GUID; panics if refused.
    pub fn with_interface(name: &str, interface: fmi2Type) -> Self {
        let log: Box<Log> = Box::default();
        let functions = callbacks(&log);
        let name = CString::new(name).unwrap();
        let guid = CString::new(fmu_runtime::description::guid::<M>()).unwrap();
        let c = unsafe {
            ffi::instantiate::<M>(
                name.as_ptr(),
                interface as c_int,
                guid.as_ptr(),
                c"file:///nowhere".as_ptr(),
                &functions,
                0,
                0,
            )
        };
        assert!(!c.is_null(), "fmi2Instantiate refused: {:?}", log.lines());
        Harness { component: c, log, _model: std::marker::PhantomData }
    }

    pub fn component(&self) -> fmi2Component {
        self.component
    }

    /// Runs `hook` with this instance's component on every message the FMU logs (from inside the
    /// logger callback); messages the hook causes run it again.
    pub fn on_log(&self, hook: impl Fn(fmi2Component, &LogLine) + Send + Sync + 'static) {
        let component = self.component as usize;
        *self.log.on_message.lock().unwrap() =
            Some(std::sync::Arc::new(move |line: &LogLine| hook(component as fmi2Component, line)));
    }

    /// Everything logged so far; the log is emptied. Fails the test if a message did not go through "%s".
    pub fn take_log(&self) -> Vec<LogLine> {
        let lines = std::mem::take(&mut *self.log.lines());
        for line in &lines {
            assert_eq!(line.format, "%s", "the runtime must pass its text through a \"%s\" format: {line:?}");
        }
        lines
    }

    /// fmi2SetupExperiment (start 0, no stop time), enter and exit initialization mode.
    pub fn initialize(&self) {
        self.initialize_until(None);
    }

    /// [`Harness::initialize`] with this stop time.
    pub fn initialize_until(&self, stop: Option<f64>) {
        assert_eq!(self.setup(0.0, stop), fmi2Status::fmi2OK);
        assert_eq!(self.enter_initialization(), fmi2Status::fmi2OK);
        assert_eq!(self.exit_initialization(), fmi2Status::fmi2OK);
    }

    pub fn setup(&self, start: f64, stop: Option<f64>) -> fmi2Status {
        unsafe {
            ffi::setup_experiment::<M>(self.component, 0, 0.0, start, stop.is_some() as c_int, stop.unwrap_or(0.0))
        }
    }
    pub fn setup_with_tolerance(&self, tolerance: f64) -> fmi2Status {
        unsafe { ffi::setup_experiment::<M>(self.component, 1, tolerance, 0.0, 0, 0.0) }
    }
    pub fn enter_initialization(&self) -> fmi2Status {
        unsafe { ffi::enter_initialization_mode::<M>(self.component) }
    }
    pub fn exit_initialization(&self) -> fmi2Status {
        unsafe { ffi::exit_initialization_mode::<M>(self.component) }
    }
    pub fn step(&self, t: f64, h: f64) -> fmi2Status {
        unsafe { ffi::do_step::<M>(self.component, t, h, 0) }
    }
    pub fn reset(&self) -> fmi2Status {
        unsafe { ffi::reset::<M>(self.component) }
    }
    pub fn terminate(&self) -> fmi2Status {
        unsafe { ffi::terminate::<M>(self.component) }
    }
    pub fn set_real(&self, vrs: &[u32], values: &[f64]) -> fmi2Status {
        assert_eq!(vrs.len(), values.len());
        unsafe { ffi::set_real::<M>(self.component, vrs.as_ptr(), vrs.len(), values.as_ptr()) }
    }
    pub fn set_integer(&self, vrs: &[u32], values: &[i32]) -> fmi2Status {
        unsafe { ffi::set_integer::<M>(self.component, vrs.as_ptr(), vrs.len(), values.as_ptr()) }
    }
    pub fn set_boolean(&self, vrs: &[u32], values: &[bool]) -> fmi2Status {
        let values: Vec<fmi2Boolean> = values.iter().map(|&b| b as fmi2Boolean).collect();
        unsafe { ffi::set_boolean::<M>(self.component, vrs.as_ptr(), vrs.len(), values.as_ptr()) }
    }
    pub fn get_real(&self, vrs: &[u32]) -> (fmi2Status, Vec<f64>) {
        let mut out = vec![f64::NAN; vrs.len()];
        let status = unsafe { ffi::get_real::<M>(self.component, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) };
        (status, out)
    }
    pub fn get_integer(&self, vrs: &[u32]) -> (fmi2Status, Vec<i32>) {
        let mut out = vec![i32::MIN; vrs.len()];
        let status = unsafe { ffi::get_integer::<M>(self.component, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) };
        (status, out)
    }
    pub fn get_boolean(&self, vrs: &[u32]) -> (fmi2Status, Vec<bool>) {
        let mut out = vec![-1; vrs.len()];
        let status = unsafe { ffi::get_boolean::<M>(self.component, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) };
        (status, out.into_iter().map(|b| b != 0).collect())
    }
    /// Reals that must be readable: panics on any status but OK.
    pub fn reals(&self, vrs: &[u32]) -> Vec<f64> {
        let (status, values) = self.get_real(vrs);
        assert_eq!(status, fmi2Status::fmi2OK, "fmi2GetReal: {:?}", self.take_log());
        values
    }
    pub fn last_successful_time(&self) -> (fmi2Status, f64) {
        let mut t = f64::NAN;
        let status = unsafe { ffi::get_real_status::<M>(self.component, status_kind::LAST_SUCCESSFUL_TIME, &mut t) };
        (status, t)
    }
    pub fn terminated(&self) -> (fmi2Status, bool) {
        let mut b = -1;
        let status = unsafe { ffi::get_boolean_status::<M>(self.component, status_kind::TERMINATED, &mut b) };
        (status, b == fmi2True)
    }
    pub fn get_state(&self) -> (fmi2Status, FmuState) {
        let mut state: fmi2FMUstate = std::ptr::null_mut();
        let status = unsafe { ffi::get_fmu_state::<M>(self.component, &mut state) };
        (status, FmuState(state))
    }
    pub fn set_state(&self, state: FmuState) -> fmi2Status {
        unsafe { ffi::set_fmu_state::<M>(self.component, state.0) }
    }
    pub fn free_state(&self, state: FmuState) -> fmi2Status {
        let mut raw = state.0;
        unsafe { ffi::free_fmu_state::<M>(self.component, &mut raw) }
    }
    pub fn serialize(&self, state: FmuState) -> (fmi2Status, Vec<u8>) {
        let mut size = 0usize;
        let status = unsafe { ffi::serialized_fmu_state_size::<M>(self.component, state.0, &mut size) };
        if status != fmi2Status::fmi2OK {
            return (status, vec![]);
        }
        let mut bytes = vec![0u8; size];
        let status = unsafe {
            ffi::serialize_fmu_state::<M>(self.component, state.0, bytes.as_mut_ptr() as *mut fmi2Byte, size)
        };
        (status, bytes)
    }
    pub fn deserialize(&self, bytes: &[u8]) -> (fmi2Status, FmuState) {
        let mut state: fmi2FMUstate = std::ptr::null_mut();
        let status = unsafe {
            ffi::deserialize_fmu_state::<M>(self.component, bytes.as_ptr() as *const fmi2Byte, bytes.len(), &mut state)
        };
        (status, FmuState(state))
    }
    /// Takes the instance's FMU state, serializes it and deserializes the bytes: the status of each
    /// step (the first that is not fmi2OK), the FMU states freed. What the FMU wrote it must read back.
    pub fn state_round_trip(&self) -> fmi2Status {
        let (status, state) = self.get_state();
        if status != fmi2Status::fmi2OK {
            return status;
        }
        let (mut status, bytes) = self.serialize(state);
        if status == fmi2Status::fmi2OK {
            let (deserialized, copy) = self.deserialize(&bytes);
            status = deserialized;
            if !copy.is_null() {
                self.free_state(copy);
            }
        }
        self.free_state(state);
        status
    }
    /// The raw pointer, for calls the harness does not wrap.
    pub fn raw_state(state: FmuState) -> fmi2FMUstate {
        state.0
    }
    pub fn directional_derivative(&self, unknowns: &[u32], knowns: &[u32], dv_known: &[f64]) -> (fmi2Status, Vec<f64>) {
        let mut out = vec![f64::NAN; unknowns.len()];
        let status = unsafe {
            ffi::get_directional_derivative::<M>(
                self.component,
                unknowns.as_ptr(),
                unknowns.len(),
                knowns.as_ptr(),
                knowns.len(),
                dv_known.as_ptr(),
                out.as_mut_ptr(),
            )
        };
        (status, out)
    }
    pub fn set_input_derivatives(&self, vrs: &[u32], orders: &[i32], values: &[f64]) -> fmi2Status {
        assert!(vrs.len() == orders.len() && vrs.len() == values.len());
        let (v, o, x) = (vrs.as_ptr(), orders.as_ptr(), values.as_ptr());
        unsafe { ffi::set_real_input_derivatives::<M>(self.component, v, vrs.len(), o, x) }
    }
    pub fn get_output_derivatives(&self, vrs: &[u32], orders: &[i32]) -> (fmi2Status, Vec<f64>) {
        assert_eq!(vrs.len(), orders.len());
        let mut out = vec![f64::NAN; vrs.len()];
        let (v, o) = (vrs.as_ptr(), orders.as_ptr());
        let status =
            unsafe { ffi::get_real_output_derivatives::<M>(self.component, v, vrs.len(), o, out.as_mut_ptr()) };
        (status, out)
    }
    pub fn set_debug_logging(&self, on: bool, categories: &[&str]) -> fmi2Status {
        let owned: Vec<CString> = categories.iter().map(|c| CString::new(*c).unwrap()).collect();
        let pointers: Vec<fmi2String> = owned.iter().map(|c| c.as_ptr()).collect();
        unsafe { ffi::set_debug_logging::<M>(self.component, on as c_int, pointers.len(), pointers.as_ptr()) }
    }
}

impl<M: Model> Harness<M> {
    /// fmi2FreeInstance now; the log stays until the harness is dropped (a call still running on another
    /// thread may log into it), and the drop frees nothing more.
    pub fn free_instance(&mut self) {
        ffi::free_instance::<M>(std::mem::replace(&mut self.component, std::ptr::null_mut()));
    }
}

impl<M: Model> Drop for Harness<M> {
    fn drop(&mut self) {
        self.free_instance();
    }
}

// The instance and its log move to another thread together; FMI allows one thread at a time.
unsafe impl<M: Model> Send for Harness<M> {}

/// Checks a model's half of the [`Model`] contract the runtime relies on to put back only the calculated
/// values after a failed evaluation or step: its equations and its step write no input and no parameter.
/// Runs initialize, update_discrete, evaluate and a step of `h` from `t` on the start values with
/// `inputs` set; `Err` names the first variable written that should not have been.
pub fn check_writes_calculated_only<M: Model>(inputs: &[(M::Var, f64)], t: f64, h: f64) -> Result<(), String> {
    use fmu_runtime::model::VariableSet;
    let mut values = fmu_runtime::model::Values::<M::Var>::start();
    for &(v, x) in inputs {
        values.set_real(v, x);
    }
    let before = values.clone();
    M::initialize(&mut values, t);
    M::update_discrete(&mut values, t);
    M::evaluate(&mut values, t);
    let _ = M::do_step(&mut values, t, h);
    M::update_discrete(&mut values, t + h);
    M::evaluate(&mut values, t + h);
    let calculated = <M::Var as VariableSet>::CALCULATED;
    for (i, &v) in <M::Var as VariableSet>::ALL.iter().enumerate() {
        let (was, is) = (before.as_slice()[i], values.as_slice()[i]);
        if !calculated.contains(&(i as u32)) && was.to_bits() != is.to_bits() {
            return Err(format!("{v:?} is not calculated but was written: {was:?} -> {is:?}"));
        }
    }
    Ok(())
}
