//! [`export_fmi2!`]: the standard's C names for one model's FMI 2.0 functions (common.rs, values.rs,
//! fmu_state.rs, cs.rs; model exchange's own through [`export_fmi2_model_exchange!`](crate::export_fmi2_model_exchange)).
//!
//! Compiled into a model's cdylib behind the crate's `fmi-export` feature; `cargo clippy --all-features`
//! lints it.

/// Exports the FMI 2.0 API of one model, co-simulation and model exchange, under the standard's function
/// names, and the binary's own description (`syncfmuModelDescription`, `syncfmuDocumentation`) for the
/// packager. Use it once, in the model's cdylib, behind the crate's `fmi-export` feature.
///
/// Refuses to compile without `panic = "unwind"`: with `panic = "abort"` every `catch_unwind` of the
/// runtime does nothing, and a model's panic would abort the host instead of answering fmi2Fatal.
#[macro_export]
macro_rules! export_fmi2 {
    ($model:ty) => {
        #[cfg(panic = "abort")]
        compile_error!(
            "export_fmi2!: this FMU must be built with panic = \"unwind\": the runtime turns a model's panic into fmi2Fatal with catch_unwind, which panic = \"abort\" disables (the host would be killed instead); set panic = \"unwind\" in the profile that builds the cdylib"
        );
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        #[deny(unsafe_op_in_unsafe_fn)]
        pub mod fmi2_exports {
            use super::*;
            use std::ffi::{c_char, c_int};
            use $crate::fmi2 as ffi;
            use $crate::fmi2::*;
            type M = $model;

            #[no_mangle]
            pub extern "C" fn fmi2GetTypesPlatform() -> *const c_char {
                ffi::get_types_platform()
            }
            #[no_mangle]
            pub extern "C" fn fmi2GetVersion() -> *const c_char {
                ffi::get_version()
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetDebugLogging(
                c: fmi2Component,
                on: fmi2Boolean,
                n: usize,
                cat: *const fmi2String,
            ) -> fmi2Status {
                // SAFETY: the importer passes the standard's arguments, the contract of `ffi::set_debug_logging`.
                unsafe { ffi::set_debug_logging::<M>(c, on, n, cat) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2Instantiate(
                name: fmi2String,
                ty: c_int,
                guid: fmi2String,
                res: fmi2String,
                f: *const fmi2CallbackFunctions,
                visible: fmi2Boolean,
                on: fmi2Boolean,
            ) -> fmi2Component {
                $crate::ffi::install_panic_hook();
                // SAFETY: the importer passes the standard's arguments, the contract of `ffi::instantiate`.
                unsafe { ffi::instantiate::<M>(name, ty, guid, res, f, visible, on) }
            }
            #[no_mangle]
            pub extern "C" fn fmi2FreeInstance(c: fmi2Component) {
                ffi::free_instance::<M>(c)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetupExperiment(
                c: fmi2Component,
                td: fmi2Boolean,
                tol: fmi2Real,
                start: fmi2Real,
                sd: fmi2Boolean,
                stop: fmi2Real,
            ) -> fmi2Status {
                // SAFETY: the importer passes the standard's arguments, the contract of `ffi::setup_experiment`.
                unsafe { ffi::setup_experiment::<M>(c, td, tol, start, sd, stop) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2EnterInitializationMode(c: fmi2Component) -> fmi2Status {
                // SAFETY: the importer passes the standard's arguments, the contract of `ffi::enter_initialization_mode`.
                unsafe { ffi::enter_initialization_mode::<M>(c) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2ExitInitializationMode(c: fmi2Component) -> fmi2Status {
                // SAFETY: the importer passes the standard's arguments, the contract of `ffi::exit_initialization_mode`.
                unsafe { ffi::exit_initialization_mode::<M>(c) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2Terminate(c: fmi2Component) -> fmi2Status {
                // SAFETY: the importer passes the standard's arguments, the contract of `ffi::terminate`.
                unsafe { ffi::terminate::<M>(c) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2Reset(c: fmi2Component) -> fmi2Status {
                // SAFETY: the importer passes the standard's arguments, the contract of `ffi::reset`.
                unsafe { ffi::reset::<M>(c) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetReal(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                v: *mut fmi2Real,
            ) -> fmi2Status {
                // SAFETY: the importer passes the standard's arguments, the contract of `ffi::get_real`.
                unsafe { ffi::get_real::<M>(c, vr, n, v) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetInteger(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                v: *mut fmi2Integer,
            ) -> fmi2Status {
                // SAFETY: the importer passes the standard's arguments, the contract of `ffi::get_integer`.
                unsafe { ffi::get_integer::<M>(c, vr, n, v) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetBoolean(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                v: *mut fmi2Boolean,
            ) -> fmi2Status {
                // SAFETY: the importer passes the standard's arguments, the contract of `ffi::get_boolean`.
                unsafe { ffi::get_boolean::<M>(c, vr, n, v) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetString(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                v: *mut fmi2String,
            ) -> fmi2Status {
                // SAFETY: the importer passes the standard's arguments, the contract of `ffi::get_string`.
                unsafe { ffi::get_string::<M>(c, vr, n, v) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetReal(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                v: *const fmi2Real,
            ) -> fmi2Status {
                // SAFETY: the importer passes the standard's arguments, the contract of `ffi::set_real`.
                unsafe { ffi::set_real::<M>(c, vr, n, v) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetInteger(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                v: *const fmi2Integer,
            ) -> fmi2Status {
                // SAFETY: the importer passes the standard's arguments, the contract of `ffi::set_integer`.
                unsafe { ffi::set_integer::<M>(c, vr, n, v) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetBoolean(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                v: *const fmi2Boolean,
            ) -> fmi2Status {
                // SAFETY: the importer passes the standard's arguments, the contract of `ffi::set_boolean`.
                unsafe { ffi::set_boolean::<M>(c, vr, n, v) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetString(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                v: *const fmi2String,
            ) -> fmi2Status {
                // SAFETY: the importer passes the standard's arguments, the contract of `ffi::set_string`.
                unsafe { ffi::set_string::<M>(c, vr, n, v) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetFMUstate(c: fmi2Component, s: *mut fmi2FMUstate) -> fmi2Status {
                // SAFETY: the importer passes the standard's arguments, the contract of `ffi::get_fmu_state`.
                unsafe { ffi::get_fmu_state::<M>(c, s) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetFMUstate(c: fmi2Component, s: fmi2FMUstate) -> fmi2Status {
                // SAFETY: the importer passes the standard's arguments, the contract of `ffi::set_fmu_state`.
                unsafe { ffi::set_fmu_state::<M>(c, s) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2FreeFMUstate(c: fmi2Component, s: *mut fmi2FMUstate) -> fmi2Status {
                // SAFETY: the importer passes the standard's arguments, the contract of `ffi::free_fmu_state`.
                unsafe { ffi::free_fmu_state::<M>(c, s) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
                c: fmi2Component,
                s: fmi2FMUstate,
                size: *mut usize,
            ) -> fmi2Status {
                // SAFETY: the importer passes the standard's arguments, the contract of `ffi::serialized_fmu_state_size`.
                unsafe { ffi::serialized_fmu_state_size::<M>(c, s, size) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SerializeFMUstate(
                c: fmi2Component,
                s: fmi2FMUstate,
                b: *mut fmi2Byte,
                size: usize,
            ) -> fmi2Status {
                // SAFETY: the importer passes the standard's arguments, the contract of `ffi::serialize_fmu_state`.
                unsafe { ffi::serialize_fmu_state::<M>(c, s, b, size) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
                c: fmi2Component,
                b: *const fmi2Byte,
                size: usize,
                s: *mut fmi2FMUstate,
            ) -> fmi2Status {
                // SAFETY: the importer passes the standard's arguments, the contract of `ffi::deserialize_fmu_state`.
                unsafe { ffi::deserialize_fmu_state::<M>(c, b, size, s) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
                c: fmi2Component,
                u: *const fmi2ValueReference,
                nu: usize,
                k: *const fmi2ValueReference,
                nk: usize,
                dk: *const fmi2Real,
                du: *mut fmi2Real,
            ) -> fmi2Status {
                // SAFETY: the importer passes the standard's arguments, the contract of `ffi::get_directional_derivative`.
                unsafe { ffi::get_directional_derivative::<M>(c, u, nu, k, nk, dk, du) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                o: *const fmi2Integer,
                v: *const fmi2Real,
            ) -> fmi2Status {
                // SAFETY: the importer passes the standard's arguments, the contract of `ffi::set_real_input_derivatives`.
                unsafe { ffi::set_real_input_derivatives::<M>(c, vr, n, o, v) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                o: *const fmi2Integer,
                v: *mut fmi2Real,
            ) -> fmi2Status {
                // SAFETY: the importer passes the standard's arguments, the contract of `ffi::get_real_output_derivatives`.
                unsafe { ffi::get_real_output_derivatives::<M>(c, vr, n, o, v) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2DoStep(
                c: fmi2Component,
                t: fmi2Real,
                h: fmi2Real,
                no_prior: fmi2Boolean,
            ) -> fmi2Status {
                // SAFETY: the importer passes the standard's arguments, the contract of `ffi::do_step`.
                unsafe { ffi::do_step::<M>(c, t, h, no_prior) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2CancelStep(c: fmi2Component) -> fmi2Status {
                // SAFETY: the importer passes the standard's arguments, the contract of `ffi::cancel_step`.
                unsafe { ffi::cancel_step::<M>(c) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetStatus(c: fmi2Component, k: c_int, v: *mut fmi2Status) -> fmi2Status {
                // SAFETY: the importer passes the standard's arguments, the contract of `ffi::get_status`.
                unsafe { ffi::get_status::<M>(c, k, v) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetRealStatus(c: fmi2Component, k: c_int, v: *mut fmi2Real) -> fmi2Status {
                // SAFETY: the importer passes the standard's arguments, the contract of `ffi::get_real_status`.
                unsafe { ffi::get_real_status::<M>(c, k, v) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetIntegerStatus(
                c: fmi2Component,
                k: c_int,
                v: *mut fmi2Integer,
            ) -> fmi2Status {
                // SAFETY: the importer passes the standard's arguments, the contract of `ffi::get_integer_status`.
                unsafe { ffi::get_integer_status::<M>(c, k, v) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetBooleanStatus(
                c: fmi2Component,
                k: c_int,
                v: *mut fmi2Boolean,
            ) -> fmi2Status {
                // SAFETY: the importer passes the standard's arguments, the contract of `ffi::get_boolean_status`.
                unsafe { ffi::get_boolean_status::<M>(c, k, v) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetStringStatus(c: fmi2Component, k: c_int, v: *mut fmi2String) -> fmi2Status {
                // SAFETY: the importer passes the standard's arguments, the contract of `ffi::get_string_status`.
                unsafe { ffi::get_string_status::<M>(c, k, v) }
            }

            /// Not FMI: this binary's own modelDescription.xml, for the packager (tools/src/package.rs), so
            /// that the XML, its GUID and the code come from one compilation. NULL if it cannot be made.
            #[no_mangle]
            pub extern "C" fn syncfmuModelDescription() -> *const c_char {
                static TEXT: std::sync::OnceLock<Option<std::ffi::CString>> = std::sync::OnceLock::new();
                $crate::ffi::text::once(&TEXT, $crate::description::model_description::<M>)
            }
            /// Not FMI: this binary's documentation/index.html, as [`syncfmuModelDescription`].
            #[no_mangle]
            pub extern "C" fn syncfmuDocumentation() -> *const c_char {
                static TEXT: std::sync::OnceLock<Option<std::ffi::CString>> = std::sync::OnceLock::new();
                $crate::ffi::text::once(&TEXT, $crate::description::index_html::<M>)
            }
        }
        $crate::export_fmi2_model_exchange!($model);
    };
}
