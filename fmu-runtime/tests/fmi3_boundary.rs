//! Issue 24's C boundary under FMI 3.0 (issue 20): the fmi3 functions on the same ffi/ checks as FMI 2.0's
//! (tests/boundary.rs), on the toy: arrays that overlap or are misaligned, out-parameters that share one
//! variable, components that are another standard's, freed twice or never ours, FMU states freed with
//! their instance or made by the other standard's instance of the same model.

mod toy;

use fmu_runtime::fmi3 as ffi;
use fmu_runtime::fmi3::fmi3Status::*;
use fmu_runtime::fmi3::UpdateOut;
use fmu_testing::fmi3::Harness3;
use fmu_testing::Harness;
use std::ffi::c_void;
use toy::{vr, Toy, Var};

fn ready() -> Harness3<Toy> {
    let h = Harness3::<Toy>::co_simulation("toy");
    h.initialize();
    h
}

fn last_error(h: &Harness3<Toy>) -> String {
    let log = h.take_log();
    let line = log.last().unwrap_or_else(|| panic!("nothing was logged"));
    assert_eq!(line.status, fmi3Error, "{log:?}");
    line.message.clone()
}

/// fmi3GetFloat64 with the values written over the value references (one buffer): each reference is read
/// before any value overwrites it (ffi/values.rs copies them first), as for fmi2GetReal.
#[test]
fn a_get_may_write_its_values_over_its_value_references() {
    let h = ready();
    let expected = h.reals(&[vr(Var::Y), vr(Var::X)]);
    let mut buffer = [0u64; 2];
    let references = buffer.as_mut_ptr() as *mut u32;
    unsafe {
        *references = vr(Var::Y);
        *references.add(1) = vr(Var::X);
    }
    let values = buffer.as_mut_ptr() as *mut f64;
    let status = unsafe { ffi::get_float64::<Toy>(h.instance(), references, 2, values, 2) };
    assert_eq!(status, fmi3OK, "{:?}", h.take_log());
    assert_eq!(buffer.map(f64::from_bits).to_vec(), expected);
}

/// A misaligned array is refused naming the argument, before any slice of it is made.
#[test]
fn misaligned_arrays_are_refused_by_name() {
    let h = ready();
    let mut bytes = [0u64; 3];
    let odd = unsafe { (bytes.as_mut_ptr() as *mut u8).add(1) };
    let vrs = [vr(Var::X), vr(Var::Y)];
    let status = unsafe { ffi::get_float64::<Toy>(h.instance(), vrs.as_ptr(), 2, odd as *mut f64, 2) };
    assert_eq!(status, fmi3Error);
    assert!(last_error(&h).starts_with("fmi3GetFloat64: values[] is not aligned"));
    let status = unsafe { ffi::set_float64::<Toy>(h.instance(), odd as *const u32, 1, [0.5].as_ptr(), 1) };
    assert_eq!(status, fmi3Error);
    assert!(last_error(&h).starts_with("fmi3SetFloat64: valueReferences[] is not aligned"));
}

/// fmi3UpdateDiscreteStates with every out-parameter in one variable (the Booleans and the Float64 at
/// one address): written through raw writers, in the standard's order, the last one (nextEventTime) left.
#[test]
fn the_out_parameters_of_one_call_may_share_one_variable() {
    let h = Harness3::<Toy>::model_exchange("toy");
    assert_eq!(h.enter_initialization(None, 0.0, None), fmi3OK);
    assert_eq!(h.exit_initialization(), fmi3OK);
    let mut shared = 0f64;
    let p = &mut shared as *mut f64;
    let flag = p as *mut u8;
    let to = UpdateOut {
        discrete_states_need_update: flag,
        terminate_simulation: flag,
        nominals_changed: flag,
        values_changed: flag,
        next_event_time_defined: flag,
        next_event_time: p,
    };
    assert_eq!(unsafe { ffi::update_discrete_states::<Toy>(h.instance(), to) }, fmi3OK, "{:?}", h.take_log());
    assert_eq!(shared, 0.5, "the toy's first tick, written last");
}

/// An FMI 2.0 component of the same model handed to an FMI 3.0 function is no FMI 3.0 instance (its
/// slot's tag is another type's): refused, nothing read beyond the tag.
#[test]
fn another_standards_component_is_refused() {
    let two = Harness::<Toy>::new("toy2");
    two.initialize();
    let mut out = [0.0];
    let vrs = [vr(Var::X)];
    let status = unsafe { ffi::get_float64::<Toy>(two.component(), vrs.as_ptr(), 1, out.as_mut_ptr(), 1) };
    assert_eq!(status, fmi3Error);
    assert_eq!(out, [0.0]);
    // Freeing it through FMI 3.0 leaves it alone: it still answers through FMI 2.0.
    ffi::free_instance::<Toy>(two.component());
    assert_eq!(two.reals(&[vr(Var::X)]), vec![1.0]);
}

/// fmi3FreeInstance is safe for any pointer: NULL, memory that is no instance, and an instance freed
/// already (the harness frees it once more when dropped).
#[test]
fn free_instance_twice_or_of_anything_else_does_nothing() {
    let h = ready();
    ffi::free_instance::<Toy>(std::ptr::null_mut());
    let mut not_ours = [0u64; 8];
    ffi::free_instance::<Toy>(not_ours.as_mut_ptr() as *mut c_void);
    assert_eq!(not_ours, [0; 8]);
    ffi::free_instance::<Toy>(h.instance());
    ffi::free_instance::<Toy>(h.instance());
}

/// The FMU states an instance made are freed with it: a handle of a freed instance's state is refused by
/// another instance, and so is a handle the other standard's instance made (its token differs).
#[test]
fn fmu_states_are_freed_with_their_instance_and_kept_to_their_standard() {
    let (h, other) = (ready(), ready());
    let mut state: *mut c_void = std::ptr::null_mut();
    assert_eq!(unsafe { ffi::get_fmu_state::<Toy>(other.instance(), &mut state) }, fmi3OK);
    assert_eq!(unsafe { ffi::set_fmu_state::<Toy>(h.instance(), state) }, fmi3OK, "a live state of this FMU");
    ffi::free_instance::<Toy>(other.instance());
    assert_eq!(unsafe { ffi::set_fmu_state::<Toy>(h.instance(), state) }, fmi3Error);
    let refusal = "FMUstate was not made by an instance of this FMU, or was freed";
    assert_eq!(last_error(&h), format!("fmi3SetFMUState: {refusal}"));
    assert_eq!(unsafe { ffi::free_fmu_state::<Toy>(h.instance(), &mut state) }, fmi3Error);
    assert_eq!(last_error(&h), format!("fmi3FreeFMUState: {refusal}"));
    let two = Harness::<Toy>::new("toy2");
    two.initialize();
    let (_, state2) = two.get_state();
    let mut size = 0usize;
    let status = unsafe { ffi::serialized_fmu_state_size::<Toy>(h.instance(), state2.as_ptr(), &mut size) };
    assert_eq!(status, fmi3Error);
    assert_eq!(last_error(&h), format!("fmi3SerializedFMUStateSize: {refusal}"));
    assert_eq!(two.free_state(state2), fmu_runtime::fmi2::fmi2Status::fmi2OK, "still the FMI 2.0 instance's");
}
