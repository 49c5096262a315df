//! [`export_fmi3_values!`]: the standard's C names for every fmi3Get and fmi3Set (values.rs), the three types
//! of the variable tables and the ten no variable has.

/// One get or set of a type no variable of this FMU has (values.rs `other_type`). Internal to
/// [`export_fmi3_values!`].
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi3_other_type {
    (get $name:ident, $call:ident, $t:ty, $type_name:literal) => {
        #[no_mangle]
        pub unsafe extern "C" fn $name(
            c: fmi3Instance,
            vr: *const fmi3ValueReference,
            n_vrs: usize,
            values: *mut $t,
            n_values: usize,
        ) -> fmi3Status {
            // SAFETY: the importer passes the standard's arguments, the contract of `ffi::other_type`.
            unsafe { ffi::other_type::<M, $t>(c, Call::$call, $type_name, vr, n_vrs, values as *const $t, n_values) }
        }
    };
    (set $name:ident, $call:ident, $t:ty, $type_name:literal) => {
        #[no_mangle]
        pub unsafe extern "C" fn $name(
            c: fmi3Instance,
            vr: *const fmi3ValueReference,
            n_vrs: usize,
            values: *const $t,
            n_values: usize,
        ) -> fmi3Status {
            // SAFETY: the importer passes the standard's arguments, the contract of `ffi::other_type`.
            unsafe { ffi::other_type::<M, $t>(c, Call::$call, $type_name, vr, n_vrs, values, n_values) }
        }
    };
}

/// Exports every fmi3Get and fmi3Set of one model (invoked by [`export_fmi3!`](crate::export_fmi3)).
#[macro_export]
macro_rules! export_fmi3_values {
    ($model:ty) => {
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        #[deny(unsafe_op_in_unsafe_fn)]
        pub mod fmi3_value_exports {
            use super::*;
            use $crate::fmi3 as ffi;
            use $crate::fmi3::*;
            type M = $model;

            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetFloat64(
                c: fmi3Instance,
                vr: *const fmi3ValueReference,
                n_vrs: usize,
                values: *mut fmi3Float64,
                n_values: usize,
            ) -> fmi3Status {
                // SAFETY: the importer passes the standard's arguments, the contract of `ffi::get_float64`.
                unsafe { ffi::get_float64::<M>(c, vr, n_vrs, values, n_values) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetInt32(
                c: fmi3Instance,
                vr: *const fmi3ValueReference,
                n_vrs: usize,
                values: *mut fmi3Int32,
                n_values: usize,
            ) -> fmi3Status {
                // SAFETY: the importer passes the standard's arguments, the contract of `ffi::get_int32`.
                unsafe { ffi::get_int32::<M>(c, vr, n_vrs, values, n_values) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetBoolean(
                c: fmi3Instance,
                vr: *const fmi3ValueReference,
                n_vrs: usize,
                values: *mut fmi3Boolean,
                n_values: usize,
            ) -> fmi3Status {
                // SAFETY: the importer passes the standard's arguments, the contract of `ffi::get_boolean`.
                unsafe { ffi::get_boolean::<M>(c, vr, n_vrs, values, n_values) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetFloat64(
                c: fmi3Instance,
                vr: *const fmi3ValueReference,
                n_vrs: usize,
                values: *const fmi3Float64,
                n_values: usize,
            ) -> fmi3Status {
                // SAFETY: the importer passes the standard's arguments, the contract of `ffi::set_float64`.
                unsafe { ffi::set_float64::<M>(c, vr, n_vrs, values, n_values) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetInt32(
                c: fmi3Instance,
                vr: *const fmi3ValueReference,
                n_vrs: usize,
                values: *const fmi3Int32,
                n_values: usize,
            ) -> fmi3Status {
                // SAFETY: the importer passes the standard's arguments, the contract of `ffi::set_int32`.
                unsafe { ffi::set_int32::<M>(c, vr, n_vrs, values, n_values) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetBoolean(
                c: fmi3Instance,
                vr: *const fmi3ValueReference,
                n_vrs: usize,
                values: *const fmi3Boolean,
                n_values: usize,
            ) -> fmi3Status {
                // SAFETY: the importer passes the standard's arguments, the contract of `ffi::set_boolean`.
                unsafe { ffi::set_boolean::<M>(c, vr, n_vrs, values, n_values) }
            }

            $crate::__fmi3_other_type!(get fmi3GetFloat32, GetFloat32, fmi3Float32, "Float32");
            $crate::__fmi3_other_type!(get fmi3GetInt8, GetInt8, fmi3Int8, "Int8");
            $crate::__fmi3_other_type!(get fmi3GetUInt8, GetUInt8, fmi3UInt8, "UInt8");
            $crate::__fmi3_other_type!(get fmi3GetInt16, GetInt16, fmi3Int16, "Int16");
            $crate::__fmi3_other_type!(get fmi3GetUInt16, GetUInt16, fmi3UInt16, "UInt16");
            $crate::__fmi3_other_type!(get fmi3GetUInt32, GetUInt32, fmi3UInt32, "UInt32");
            $crate::__fmi3_other_type!(get fmi3GetInt64, GetInt64, fmi3Int64, "Int64");
            $crate::__fmi3_other_type!(get fmi3GetUInt64, GetUInt64, fmi3UInt64, "UInt64");
            $crate::__fmi3_other_type!(get fmi3GetString, GetString, fmi3String, "String");
            $crate::__fmi3_other_type!(set fmi3SetFloat32, SetFloat32, fmi3Float32, "Float32");
            $crate::__fmi3_other_type!(set fmi3SetInt8, SetInt8, fmi3Int8, "Int8");
            $crate::__fmi3_other_type!(set fmi3SetUInt8, SetUInt8, fmi3UInt8, "UInt8");
            $crate::__fmi3_other_type!(set fmi3SetInt16, SetInt16, fmi3Int16, "Int16");
            $crate::__fmi3_other_type!(set fmi3SetUInt16, SetUInt16, fmi3UInt16, "UInt16");
            $crate::__fmi3_other_type!(set fmi3SetUInt32, SetUInt32, fmi3UInt32, "UInt32");
            $crate::__fmi3_other_type!(set fmi3SetInt64, SetInt64, fmi3Int64, "Int64");
            $crate::__fmi3_other_type!(set fmi3SetUInt64, SetUInt64, fmi3UInt64, "UInt64");
            $crate::__fmi3_other_type!(set fmi3SetString, SetString, fmi3String, "String");

            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetBinary(
                c: fmi3Instance,
                vr: *const fmi3ValueReference,
                n_vrs: usize,
                _sizes: *mut usize,
                values: *mut fmi3Binary,
                n_values: usize,
            ) -> fmi3Status {
                // SAFETY: the importer passes the standard's arguments, the contract of `ffi::other_type`.
                unsafe { ffi::other_type::<M, _>(c, Call::GetBinary, "Binary", vr, n_vrs, values as *const _, n_values) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetBinary(
                c: fmi3Instance,
                vr: *const fmi3ValueReference,
                n_vrs: usize,
                _sizes: *const usize,
                values: *const fmi3Binary,
                n_values: usize,
            ) -> fmi3Status {
                // SAFETY: the importer passes the standard's arguments, the contract of `ffi::other_type`.
                unsafe { ffi::other_type::<M, _>(c, Call::SetBinary, "Binary", vr, n_vrs, values, n_values) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetClock(
                c: fmi3Instance,
                _vr: *const fmi3ValueReference,
                _n_vrs: usize,
                _values: *mut fmi3Clock,
            ) -> fmi3Status {
                // SAFETY: `c` is NULL or the importer's instance (the state table refuses the call everywhere).
                unsafe { ffi::not_provided::<M>(c, Call::GetClock, "") }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetClock(
                c: fmi3Instance,
                _vr: *const fmi3ValueReference,
                _n_vrs: usize,
                _values: *const fmi3Clock,
            ) -> fmi3Status {
                // SAFETY: `c` is NULL or the importer's instance (the state table refuses the call everywhere).
                unsafe { ffi::not_provided::<M>(c, Call::SetClock, "") }
            }
        }
    };
}
