//! [`export_fmi3_interfaces!`]: the standard's C names for model exchange's and co-simulation's own FMI 3.0
//! functions (me.rs, cs.rs) and for the clock functions this FMU declares absent.

/// One clock function (an interval or a shift, decimal or fraction): this FMU has no clocks, and the state
/// tables refuse the call everywhere. Internal to [`export_fmi3_interfaces!`].
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi3_no_clocks {
    ($name:ident, $call:ident, $($arg:ident: $t:ty),*) => {
        #[no_mangle]
        pub unsafe extern "C" fn $name(c: fmi3Instance, $($arg: $t),*) -> fmi3Status {
            $(let _ = $arg;)*
            // SAFETY: `c` is NULL or the importer's instance, the contract of `ffi::not_provided`.
            unsafe { ffi::not_provided::<M>(c, Call::$call, "") }
        }
    };
}

/// Exports model exchange's and co-simulation's own functions of one model (invoked by
/// [`export_fmi3!`](crate::export_fmi3)).
#[macro_export]
macro_rules! export_fmi3_interfaces {
    ($model:ty) => {
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        #[deny(unsafe_op_in_unsafe_fn)]
        pub mod fmi3_interface_exports {
            use super::*;
            use $crate::fmi3 as ffi;
            use $crate::fmi3::*;
            type M = $model;

            #[no_mangle]
            pub unsafe extern "C" fn fmi3EnterContinuousTimeMode(c: fmi3Instance) -> fmi3Status {
                // SAFETY: the importer passes the standard's arguments, the contract of `ffi::enter_continuous_time_mode`.
                unsafe { ffi::enter_continuous_time_mode::<M>(c) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3CompletedIntegratorStep(
                c: fmi3Instance,
                no_prior: fmi3Boolean,
                enter: *mut fmi3Boolean,
                terminate: *mut fmi3Boolean,
            ) -> fmi3Status {
                // SAFETY: the importer passes the standard's arguments, the contract of `ffi::completed_integrator_step`.
                unsafe { ffi::completed_integrator_step::<M>(c, no_prior, enter, terminate) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetTime(c: fmi3Instance, t: fmi3Float64) -> fmi3Status {
                // SAFETY: the importer passes the standard's arguments, the contract of `ffi::set_time`.
                unsafe { ffi::set_time::<M>(c, t) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetContinuousStates(c: fmi3Instance, x: *const fmi3Float64, n: usize) -> fmi3Status {
                // SAFETY: the importer passes the standard's arguments, the contract of `ffi::set_continuous_states`.
                unsafe { ffi::set_continuous_states::<M>(c, x, n) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetContinuousStates(c: fmi3Instance, x: *mut fmi3Float64, n: usize) -> fmi3Status {
                // SAFETY: the importer passes the standard's arguments, the contract of `ffi::get_continuous_states`.
                unsafe { ffi::get_continuous_states::<M>(c, x, n) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetContinuousStateDerivatives(
                c: fmi3Instance,
                dx: *mut fmi3Float64,
                n: usize,
            ) -> fmi3Status {
                // SAFETY: the importer passes the standard's arguments, the contract of `ffi::get_continuous_state_derivatives`.
                unsafe { ffi::get_continuous_state_derivatives::<M>(c, dx, n) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetEventIndicators(c: fmi3Instance, z: *mut fmi3Float64, n: usize) -> fmi3Status {
                // SAFETY: the importer passes the standard's arguments, the contract of `ffi::get_event_indicators`.
                unsafe { ffi::get_event_indicators::<M>(c, z, n) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetNominalsOfContinuousStates(
                c: fmi3Instance,
                nominals: *mut fmi3Float64,
                n: usize,
            ) -> fmi3Status {
                // SAFETY: the importer passes the standard's arguments, the contract of `ffi::get_nominals_of_continuous_states`.
                unsafe { ffi::get_nominals_of_continuous_states::<M>(c, nominals, n) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetNumberOfEventIndicators(c: fmi3Instance, n: *mut usize) -> fmi3Status {
                // SAFETY: the importer passes the standard's arguments, the contract of `ffi::get_number_of_event_indicators`.
                unsafe { ffi::get_number_of_event_indicators::<M>(c, n) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetNumberOfContinuousStates(c: fmi3Instance, n: *mut usize) -> fmi3Status {
                // SAFETY: the importer passes the standard's arguments, the contract of `ffi::get_number_of_continuous_states`.
                unsafe { ffi::get_number_of_continuous_states::<M>(c, n) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3UpdateDiscreteStates(
                c: fmi3Instance,
                discrete_states_need_update: *mut fmi3Boolean,
                terminate_simulation: *mut fmi3Boolean,
                nominals_changed: *mut fmi3Boolean,
                values_changed: *mut fmi3Boolean,
                next_event_time_defined: *mut fmi3Boolean,
                next_event_time: *mut fmi3Float64,
            ) -> fmi3Status {
                let to = UpdateOut {
                    discrete_states_need_update,
                    terminate_simulation,
                    nominals_changed,
                    values_changed,
                    next_event_time_defined,
                    next_event_time,
                };
                // SAFETY: the importer passes the standard's arguments, the contract of `ffi::update_discrete_states`.
                unsafe { ffi::update_discrete_states::<M>(c, to) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3EnterStepMode(c: fmi3Instance) -> fmi3Status {
                // SAFETY: `c` is NULL or the importer's instance (the state table refuses the call everywhere).
                unsafe { ffi::not_provided::<M>(c, Call::EnterStepMode, "") }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetOutputDerivatives(
                c: fmi3Instance,
                vr: *const fmi3ValueReference,
                n_vrs: usize,
                orders: *const fmi3Int32,
                values: *mut fmi3Float64,
                n_values: usize,
            ) -> fmi3Status {
                // SAFETY: the importer passes the standard's arguments, the contract of `ffi::get_output_derivatives`.
                unsafe { ffi::get_output_derivatives::<M>(c, vr, n_vrs, orders, values, n_values) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3DoStep(
                c: fmi3Instance,
                t: fmi3Float64,
                h: fmi3Float64,
                no_prior: fmi3Boolean,
                event_handling_needed: *mut fmi3Boolean,
                terminate_simulation: *mut fmi3Boolean,
                early_return: *mut fmi3Boolean,
                last_successful_time: *mut fmi3Float64,
            ) -> fmi3Status {
                let to = StepOut { event_handling_needed, terminate_simulation, early_return, last_successful_time };
                // SAFETY: the importer passes the standard's arguments, the contract of `ffi::do_step`.
                unsafe { ffi::do_step::<M>(c, t, h, no_prior, to) }
            }

            $crate::__fmi3_no_clocks!(fmi3GetIntervalDecimal, GetIntervalDecimal,
                vr: *const fmi3ValueReference, n: usize, intervals: *mut fmi3Float64,
                qualifiers: *mut fmi3IntervalQualifier);
            $crate::__fmi3_no_clocks!(fmi3GetIntervalFraction, GetIntervalFraction,
                vr: *const fmi3ValueReference, n: usize, counters: *mut fmi3UInt64, resolutions: *mut fmi3UInt64,
                qualifiers: *mut fmi3IntervalQualifier);
            $crate::__fmi3_no_clocks!(fmi3GetShiftDecimal, GetShiftDecimal,
                vr: *const fmi3ValueReference, n: usize, shifts: *mut fmi3Float64);
            $crate::__fmi3_no_clocks!(fmi3GetShiftFraction, GetShiftFraction,
                vr: *const fmi3ValueReference, n: usize, counters: *mut fmi3UInt64, resolutions: *mut fmi3UInt64);
            $crate::__fmi3_no_clocks!(fmi3SetIntervalDecimal, SetIntervalDecimal,
                vr: *const fmi3ValueReference, n: usize, intervals: *const fmi3Float64);
            $crate::__fmi3_no_clocks!(fmi3SetIntervalFraction, SetIntervalFraction,
                vr: *const fmi3ValueReference, n: usize, counters: *const fmi3UInt64,
                resolutions: *const fmi3UInt64);
            $crate::__fmi3_no_clocks!(fmi3SetShiftDecimal, SetShiftDecimal,
                vr: *const fmi3ValueReference, n: usize, shifts: *const fmi3Float64);
            $crate::__fmi3_no_clocks!(fmi3SetShiftFraction, SetShiftFraction,
                vr: *const fmi3ValueReference, n: usize, counters: *const fmi3UInt64,
                resolutions: *const fmi3UInt64);
        }
    };
}
