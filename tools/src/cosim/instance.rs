//! A co-simulation instance for the Rust master, on the `fmi` crate's import and raw FMI 2.0 binding. The
//! crate's own `InstanceCS` (0.8) has no fmi2SetRealInputDerivatives nor fmi2GetRealOutputDerivatives and
//! keeps its component pointer to itself, so the master calls the binding here: the same C functions, the
//! same callbacks (the crate's logger, which logs through the `log` crate), every other call as the crate
//! makes it. Model exchange stays on the crate's `InstanceME`.

use fmi::fmi2::binding::{self, Fmi2Binding};
use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::{CallbackFunctions, Fmi2Error, Fmi2Res, Fmi2Status};
use fmi::traits::{FmiImport, FmiStatus};
use std::ffi::CString;

type Outcome = Result<Fmi2Res, Fmi2Error>;

pub struct CsInstance {
    name: String,
    binding: Fmi2Binding,
    component: binding::fmi2Component,
    /// Passed to fmi2Instantiate by address: kept alive, and in place, as long as the instance.
    _callbacks: Box<CallbackFunctions>,
}

/// Every call goes through one of these: the status as the `fmi` crate reads it.
fn status(raw: binding::fmi2Status) -> Outcome {
    Fmi2Status::from(raw).ok()
}

impl CsInstance {
    /// fmi2Instantiate for co-simulation, not visible, logging off, as `Fmi2Import::instantiate_cs` does.
    pub fn new(import: &Fmi2Import, name: &str) -> anyhow::Result<Self> {
        let md = import.model_description();
        let identifier = &md
            .co_simulation
            .as_ref()
            .ok_or_else(|| anyhow::anyhow!("{}: no CoSimulation interface", md.model_name))?
            .model_identifier;
        let binding = import.binding(identifier)?;
        let callbacks = Box::<CallbackFunctions>::default();
        let instance_name = CString::new(name)?;
        let guid = CString::new(md.guid.as_bytes())?;
        let resources = CString::new(import.canonical_resource_path_string())?;
        // SAFETY: every string is NUL-terminated and outlives the call; the callbacks live as long as the
        // instance (the box is kept in it), as FMI 2.0 requires.
        let component = unsafe {
            binding.fmi2Instantiate(
                instance_name.as_ptr(),
                binding::fmi2Type_fmi2CoSimulation,
                guid.as_ptr(),
                resources.as_ptr(),
                &*callbacks as *const CallbackFunctions as _,
                binding::fmi2False as _,
                binding::fmi2False as _,
            )
        };
        if component.is_null() {
            anyhow::bail!("instantiating {name}: fmi2Instantiate returned NULL");
        }
        Ok(CsInstance { name: name.to_string(), binding, component, _callbacks: callbacks })
    }

    pub fn name(&self) -> &str {
        &self.name
    }

    pub fn setup_experiment(&mut self, tolerance: Option<f64>, start: f64, stop: Option<f64>) -> Outcome {
        // SAFETY: a live component of this binding (for all the calls below).
        status(unsafe {
            self.binding.fmi2SetupExperiment(
                self.component,
                tolerance.is_some() as _,
                tolerance.unwrap_or(0.0),
                start,
                stop.is_some() as _,
                stop.unwrap_or(0.0),
            )
        })
    }

    pub fn enter_initialization_mode(&mut self) -> Outcome {
        // SAFETY: a live component of this binding; each array is as long as the count passed.
        status(unsafe { self.binding.fmi2EnterInitializationMode(self.component) })
    }

    pub fn exit_initialization_mode(&mut self) -> Outcome {
        // SAFETY: a live component of this binding; each array is as long as the count passed.
        status(unsafe { self.binding.fmi2ExitInitializationMode(self.component) })
    }

    pub fn terminate(&mut self) -> Outcome {
        // SAFETY: a live component of this binding.
        status(unsafe { self.binding.fmi2Terminate(self.component) })
    }

    pub fn get_real(&mut self, vrs: &[u32], values: &mut [f64]) -> Outcome {
        assert_eq!(vrs.len(), values.len());
        // SAFETY: a live component of this binding; each array is as long as the count passed.
        status(unsafe { self.binding.fmi2GetReal(self.component, vrs.as_ptr(), vrs.len(), values.as_mut_ptr()) })
    }

    pub fn get_boolean(&mut self, vrs: &[u32], values: &mut [i32]) -> Outcome {
        assert_eq!(vrs.len(), values.len());
        // SAFETY: a live component of this binding; each array is as long as the count passed.
        status(unsafe { self.binding.fmi2GetBoolean(self.component, vrs.as_ptr(), vrs.len(), values.as_mut_ptr()) })
    }

    pub fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Outcome {
        assert_eq!(vrs.len(), values.len());
        // SAFETY: a live component of this binding; each array is as long as the count passed.
        status(unsafe { self.binding.fmi2SetReal(self.component, vrs.as_ptr(), vrs.len(), values.as_ptr()) })
    }

    pub fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> Outcome {
        assert_eq!(vrs.len(), values.len());
        // SAFETY: a live component of this binding; each array is as long as the count passed.
        status(unsafe { self.binding.fmi2SetInteger(self.component, vrs.as_ptr(), vrs.len(), values.as_ptr()) })
    }

    pub fn set_boolean(&mut self, vrs: &[u32], values: &[i32]) -> Outcome {
        assert_eq!(vrs.len(), values.len());
        // SAFETY: a live component of this binding; each array is as long as the count passed.
        status(unsafe { self.binding.fmi2SetBoolean(self.component, vrs.as_ptr(), vrs.len(), values.as_ptr()) })
    }

    /// fmi2GetRealOutputDerivatives: `values[i]` = the `orders[i]`-th derivative of output `vrs[i]`.
    pub fn get_output_derivatives(&mut self, vrs: &[u32], orders: &[i32], values: &mut [f64]) -> Outcome {
        assert!(vrs.len() == orders.len() && vrs.len() == values.len());
        // SAFETY: a live component of this binding; each array is as long as the count passed.
        status(unsafe {
            self.binding.fmi2GetRealOutputDerivatives(
                self.component,
                vrs.as_ptr(),
                vrs.len(),
                orders.as_ptr(),
                values.as_mut_ptr(),
            )
        })
    }

    /// fmi2SetRealInputDerivatives: `values[i]` is the `orders[i]`-th derivative of input `vrs[i]`.
    pub fn set_input_derivatives(&mut self, vrs: &[u32], orders: &[i32], values: &[f64]) -> Outcome {
        assert!(vrs.len() == orders.len() && vrs.len() == values.len());
        // SAFETY: a live component of this binding; each array is as long as the count passed.
        status(unsafe {
            self.binding.fmi2SetRealInputDerivatives(
                self.component,
                vrs.as_ptr(),
                vrs.len(),
                orders.as_ptr(),
                values.as_ptr(),
            )
        })
    }

    pub fn do_step(&mut self, t: f64, h: f64, no_set_fmu_state_prior: bool) -> Outcome {
        // SAFETY: a live component of this binding; each array is as long as the count passed.
        status(unsafe { self.binding.fmi2DoStep(self.component, t, h, no_set_fmu_state_prior as _) })
    }
}

impl Drop for CsInstance {
    fn drop(&mut self) {
        // SAFETY: the component is live and freed once, here.
        unsafe { self.binding.fmi2FreeInstance(self.component) }
    }
}
