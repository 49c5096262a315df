//! [`export_fmi3!`]: the standard's C names for one model's FMI 3.0 functions: the common ones here (common.rs,
//! fmu_state.rs, the calls this FMU declares absent), the gets and sets through
//! [`export_fmi3_values!`](crate::export_fmi3_values), each interface's own through
//! [`export_fmi3_interfaces!`](crate::export_fmi3_interfaces).
//!
//! Compiled into a model's cdylib behind the crate's `fmi-export` feature, beside `export_fmi2!`: one binary
//! exports both standards (docs/fmi3.md says why and what it costs).

/// Exports the FMI 3.0 API of one model, model exchange and co-simulation, under the standard's function
/// names, and the binary's own FMI 3.0 description (`syncfmuModelDescription3`, `syncfmuDocumentation3`)
/// for the packager. Use it once, in the model's cdylib, behind the crate's `fmi-export` feature.
///
/// Refuses to compile without `panic = "unwind"`, as [`export_fmi2!`](crate::export_fmi2) does: the
/// runtime turns a model's panic into fmi3Fatal with `catch_unwind`, which `panic = "abort"` disables.
#[macro_export]
macro_rules! export_fmi3 {
    ($model:ty) => {
        #[cfg(panic = "abort")]
        compile_error!(
            "export_fmi3!: this FMU must be built with panic = \"unwind\": the runtime turns a model's panic into fmi3Fatal with catch_unwind, which panic = \"abort\" disables (the host would be killed instead); set panic = \"unwind\" in the profile that builds the cdylib"
        );
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        #[deny(unsafe_op_in_unsafe_fn)]
        pub mod fmi3_exports {
            use super::*;
            use std::ffi::c_char;
            use $crate::fmi3 as ffi;
            use $crate::fmi3::*;
            type M = $model;

            #[no_mangle]
            pub extern "C" fn fmi3GetVersion() -> *const c_char {
                ffi::get_version()
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetDebugLogging(
                c: fmi3Instance,
                on: fmi3Boolean,
                n: usize,
                categories: *const fmi3String,
            ) -> fmi3Status {
                // SAFETY: the importer passes the standard's arguments, the contract of `ffi::set_debug_logging`.
                unsafe { ffi::set_debug_logging::<M>(c, on, n, categories) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3InstantiateModelExchange(
                instance_name: fmi3String,
                instantiation_token: fmi3String,
                _resource_path: fmi3String,
                _visible: fmi3Boolean,
                logging_on: fmi3Boolean,
                environment: fmi3InstanceEnvironment,
                log_message: Option<fmi3LogMessageCallback>,
            ) -> fmi3Instance {
                $crate::ffi::install_panic_hook();
                let request = Request { instance_name, instantiation_token, logging_on, environment, log_message };
                // SAFETY: the importer passes the standard's arguments, the contract of `ffi::instantiate_model_exchange`.
                unsafe { ffi::instantiate_model_exchange::<M>(request) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3InstantiateCoSimulation(
                instance_name: fmi3String,
                instantiation_token: fmi3String,
                _resource_path: fmi3String,
                _visible: fmi3Boolean,
                logging_on: fmi3Boolean,
                event_mode_used: fmi3Boolean,
                _early_return_allowed: fmi3Boolean,
                required: *const fmi3ValueReference,
                n_required: usize,
                environment: fmi3InstanceEnvironment,
                log_message: Option<fmi3LogMessageCallback>,
                _intermediate_update: Option<fmi3IntermediateUpdateCallback>,
            ) -> fmi3Instance {
                $crate::ffi::install_panic_hook();
                let request = Request { instance_name, instantiation_token, logging_on, environment, log_message };
                // SAFETY: the importer passes the standard's arguments, the contract of `ffi::instantiate_co_simulation`.
                unsafe { ffi::instantiate_co_simulation::<M>(request, event_mode_used, required, n_required) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3InstantiateScheduledExecution(
                instance_name: fmi3String,
                instantiation_token: fmi3String,
                _resource_path: fmi3String,
                _visible: fmi3Boolean,
                logging_on: fmi3Boolean,
                environment: fmi3InstanceEnvironment,
                log_message: Option<fmi3LogMessageCallback>,
                _clock_update: Option<fmi3ClockUpdateCallback>,
                _lock_preemption: Option<fmi3LockPreemptionCallback>,
                _unlock_preemption: Option<fmi3UnlockPreemptionCallback>,
            ) -> fmi3Instance {
                let request = Request { instance_name, instantiation_token, logging_on, environment, log_message };
                // SAFETY: the importer passes the standard's arguments, the contract of `ffi::instantiate_scheduled_execution`.
                unsafe { ffi::instantiate_scheduled_execution::<M>(request) }
            }
            #[no_mangle]
            pub extern "C" fn fmi3FreeInstance(c: fmi3Instance) {
                ffi::free_instance::<M>(c)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3EnterInitializationMode(
                c: fmi3Instance,
                tolerance_defined: fmi3Boolean,
                tolerance: fmi3Float64,
                start: fmi3Float64,
                stop_defined: fmi3Boolean,
                stop: fmi3Float64,
            ) -> fmi3Status {
                // SAFETY: the importer passes the standard's arguments, the contract of `ffi::enter_initialization_mode`.
                unsafe {
                    ffi::enter_initialization_mode::<M>(c, tolerance_defined, tolerance, start, stop_defined, stop)
                }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3ExitInitializationMode(c: fmi3Instance) -> fmi3Status {
                // SAFETY: the importer passes the standard's arguments, the contract of `ffi::exit_initialization_mode`.
                unsafe { ffi::exit_initialization_mode::<M>(c) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3EnterEventMode(c: fmi3Instance) -> fmi3Status {
                // SAFETY: the importer passes the standard's arguments, the contract of `ffi::enter_event_mode`.
                unsafe { ffi::enter_event_mode::<M>(c) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3Terminate(c: fmi3Instance) -> fmi3Status {
                // SAFETY: the importer passes the standard's arguments, the contract of `ffi::terminate`.
                unsafe { ffi::terminate::<M>(c) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3Reset(c: fmi3Instance) -> fmi3Status {
                // SAFETY: the importer passes the standard's arguments, the contract of `ffi::reset`.
                unsafe { ffi::reset::<M>(c) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetFMUState(c: fmi3Instance, s: *mut fmi3FMUState) -> fmi3Status {
                // SAFETY: the importer passes the standard's arguments, the contract of `ffi::get_fmu_state`.
                unsafe { ffi::get_fmu_state::<M>(c, s) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetFMUState(c: fmi3Instance, s: fmi3FMUState) -> fmi3Status {
                // SAFETY: the importer passes the standard's arguments, the contract of `ffi::set_fmu_state`.
                unsafe { ffi::set_fmu_state::<M>(c, s) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3FreeFMUState(c: fmi3Instance, s: *mut fmi3FMUState) -> fmi3Status {
                // SAFETY: the importer passes the standard's arguments, the contract of `ffi::free_fmu_state`.
                unsafe { ffi::free_fmu_state::<M>(c, s) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SerializedFMUStateSize(
                c: fmi3Instance,
                s: fmi3FMUState,
                size: *mut usize,
            ) -> fmi3Status {
                // SAFETY: the importer passes the standard's arguments, the contract of `ffi::serialized_fmu_state_size`.
                unsafe { ffi::serialized_fmu_state_size::<M>(c, s, size) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SerializeFMUState(
                c: fmi3Instance,
                s: fmi3FMUState,
                bytes: *mut fmi3Byte,
                size: usize,
            ) -> fmi3Status {
                // SAFETY: the importer passes the standard's arguments, the contract of `ffi::serialize_fmu_state`.
                unsafe { ffi::serialize_fmu_state::<M>(c, s, bytes, size) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3DeserializeFMUState(
                c: fmi3Instance,
                bytes: *const fmi3Byte,
                size: usize,
                s: *mut fmi3FMUState,
            ) -> fmi3Status {
                // SAFETY: the importer passes the standard's arguments, the contract of `ffi::deserialize_fmu_state`.
                unsafe { ffi::deserialize_fmu_state::<M>(c, bytes, size, s) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetDirectionalDerivative(
                c: fmi3Instance,
                unknowns: *const fmi3ValueReference,
                n_unknowns: usize,
                knowns: *const fmi3ValueReference,
                n_knowns: usize,
                seed: *const fmi3Float64,
                n_seed: usize,
                sensitivity: *mut fmi3Float64,
                n_sensitivity: usize,
            ) -> fmi3Status {
                let a = Seeded { unknowns, n_unknowns, knowns, n_knowns, seed, n_seed, sensitivity, n_sensitivity };
                // SAFETY: the importer passes the standard's arguments, the contract of `ffi::get_directional_derivative`.
                unsafe { ffi::get_directional_derivative::<M>(c, a) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetAdjointDerivative(
                c: fmi3Instance,
                unknowns: *const fmi3ValueReference,
                n_unknowns: usize,
                knowns: *const fmi3ValueReference,
                n_knowns: usize,
                seed: *const fmi3Float64,
                n_seed: usize,
                sensitivity: *mut fmi3Float64,
                n_sensitivity: usize,
            ) -> fmi3Status {
                let a = Seeded { unknowns, n_unknowns, knowns, n_knowns, seed, n_seed, sensitivity, n_sensitivity };
                // SAFETY: the importer passes the standard's arguments, the contract of `ffi::get_adjoint_derivative`.
                unsafe { ffi::get_adjoint_derivative::<M>(c, a) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetNumberOfVariableDependencies(
                c: fmi3Instance,
                _vr: fmi3ValueReference,
                _n: *mut usize,
            ) -> fmi3Status {
                // SAFETY: `c` is NULL or the importer's instance, the contract of `ffi::not_provided`.
                unsafe { ffi::not_provided::<M>(c, Call::GetNumberOfVariableDependencies, NO_PER_ELEMENT_DEPENDENCIES) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetVariableDependencies(
                c: fmi3Instance,
                _dependent: fmi3ValueReference,
                _element_indices_of_dependent: *mut usize,
                _independents: *mut fmi3ValueReference,
                _element_indices_of_independents: *mut usize,
                _kinds: *mut fmi3DependencyKind,
                _n: usize,
            ) -> fmi3Status {
                // SAFETY: `c` is NULL or the importer's instance, the contract of `ffi::not_provided`.
                unsafe { ffi::not_provided::<M>(c, Call::GetVariableDependencies, NO_PER_ELEMENT_DEPENDENCIES) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3EnterConfigurationMode(c: fmi3Instance) -> fmi3Status {
                // SAFETY: `c` is NULL or the importer's instance (the state table refuses the call everywhere).
                unsafe { ffi::not_provided::<M>(c, Call::EnterConfigurationMode, "") }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3ExitConfigurationMode(c: fmi3Instance) -> fmi3Status {
                // SAFETY: `c` is NULL or the importer's instance (the state table refuses the call everywhere).
                unsafe { ffi::not_provided::<M>(c, Call::ExitConfigurationMode, "") }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3EvaluateDiscreteStates(c: fmi3Instance) -> fmi3Status {
                // SAFETY: `c` is NULL or the importer's instance (the state table refuses the call everywhere).
                unsafe { ffi::not_provided::<M>(c, Call::EvaluateDiscreteStates, "") }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3ActivateModelPartition(
                c: fmi3Instance,
                _clock: fmi3ValueReference,
                _time: fmi3Float64,
            ) -> fmi3Status {
                // SAFETY: `c` is NULL or the importer's instance (the state table refuses the call everywhere).
                unsafe { ffi::not_provided::<M>(c, Call::ActivateModelPartition, "") }
            }

            /// Not FMI: this binary's own FMI 3.0 modelDescription.xml, for the packager (tools/src/package.rs),
            /// so that the XML, its token and the code come from one compilation. NULL if it cannot be made.
            #[no_mangle]
            pub extern "C" fn syncfmuModelDescription3() -> *const c_char {
                static TEXT: std::sync::OnceLock<Option<std::ffi::CString>> = std::sync::OnceLock::new();
                $crate::ffi::text::once(&TEXT, $crate::description::model_description3::<M>)
            }
            /// Not FMI: this binary's FMI 3.0 documentation/index.html, as [`syncfmuModelDescription3`].
            #[no_mangle]
            pub extern "C" fn syncfmuDocumentation3() -> *const c_char {
                static TEXT: std::sync::OnceLock<Option<std::ffi::CString>> = std::sync::OnceLock::new();
                $crate::ffi::text::once(&TEXT, $crate::description::index_html3::<M>)
            }
        }
        $crate::export_fmi3_values!($model);
        $crate::export_fmi3_interfaces!($model);
    };
}
