//! Issue 24, items 4 to 6: what a C importer can hand the FMU besides well-formed arguments, on the toy
//! model: arrays that overlap each other, misaligned or impossibly long arrays, components and FMU states
//! that are not this model's or no longer live, and a model whose code panics where no instance exists yet.

use crate::toy;

use fmu_runtime::fmi2 as ffi;
use fmu_runtime::fmi2::fmi2Status::{self, *};
use fmu_runtime::fmi2::{fmi2Boolean, fmi2Component, fmi2FMUstate, fmi2False, fmi2True};
use fmu_runtime::model::rules::{calculated, count_calculated, rules, Rule};
use fmu_runtime::model::table::VariableSet;
use fmu_runtime::model::variable::Variable;
use fmu_runtime::{Model, ModelInfo, StepFailure, Values};
use fmu_testing::{instantiate_refusal, Harness};
use toy::{vr, Toy, Var};

fn ready() -> Harness<Toy> {
    let h = Harness::<Toy>::new("toy");
    h.initialize();
    h
}

fn last_error(h: &Harness<Toy>) -> String {
    let log = h.take_log();
    let line = log.last().unwrap_or_else(|| panic!("nothing was logged"));
    assert_eq!(line.status, fmi2Error, "{log:?}");
    line.message.clone()
}

// ----------------------------------------------------------------------------------------------------
// Item 5: arrays that overlap

/// fmi2GetReal with the values written over the value references (one buffer, as an importer short of
/// memory might pass): the references are read before any value is written. The getter wrote value[0]
/// over vr[0] and vr[1] before it read vr[1] (and held a `&[u32]` and a `&mut [f64]` to one buffer).
#[test]
fn a_get_may_write_its_values_over_its_value_references() {
    let h = ready();
    h.set_real(&[vr(Var::Rate)], &[0.5]);
    let expected = h.reals(&[vr(Var::Y), vr(Var::X)]);
    let mut buffer = [0u64; 2];
    let references = buffer.as_mut_ptr() as *mut u32;
    unsafe {
        *references = vr(Var::Y);
        *references.add(1) = vr(Var::X);
    }
    let status = unsafe { ffi::get_real::<Toy>(h.component(), references, 2, buffer.as_mut_ptr() as *mut f64) };
    assert_eq!(status, fmi2OK, "{:?}", h.take_log());
    assert_eq!(buffer.map(f64::from_bits).to_vec(), expected);
    // The same for a type as wide as a value reference.
    let mut shared = [vr(Var::Mode), vr(Var::Flag)];
    let p = shared.as_mut_ptr();
    assert_eq!(unsafe { ffi::get_integer::<Toy>(h.component(), p, 1, p as *mut i32) }, fmi2OK);
    assert_eq!(unsafe { ffi::get_boolean::<Toy>(h.component(), p.add(1), 1, p.add(1) as *mut i32) }, fmi2OK);
    assert_eq!(shared, [0, fmi2True as u32]);
}

/// fmi2GetDirectionalDerivative in place (dvKnown and dvUnknown one array): every output is computed
/// from the seed as it was on entry.
#[test]
fn a_directional_derivative_may_be_computed_in_place() {
    let h = ready();
    h.set_real(&[vr(Var::Gain)], &[3.0]);
    // y = gain rate (flag on), x does not depend on rate: J = [[3, 3], [0, 0]] for knowns (rate, rate).
    let mut seed = [1.5, 0.25];
    let (unknowns, knowns) = ([vr(Var::Y), vr(Var::X)], [vr(Var::Rate), vr(Var::Rate)]);
    let status = unsafe {
        ffi::get_directional_derivative::<Toy>(
            h.component(),
            unknowns.as_ptr(),
            2,
            knowns.as_ptr(),
            2,
            seed.as_ptr(),
            seed.as_mut_ptr(),
        )
    };
    assert_eq!(status, fmi2OK, "{:?}", h.take_log());
    assert_eq!(seed, [3.0 * 1.75, 0.0]);
}

/// fmi2CompletedIntegratorStep with one flag for both answers: both written, in the standard's order.
#[test]
fn completed_integrator_step_may_get_one_flag_twice() {
    let h = Harness::<Toy>::model_exchange("toy");
    h.start_continuous_time();
    let mut flag: fmi2Boolean = -1;
    let status = unsafe { ffi::completed_integrator_step::<Toy>(h.component(), fmi2True, &mut flag, &mut flag) };
    assert_eq!(status, fmi2OK, "{:?}", h.take_log());
    assert_eq!(flag, fmi2False, "terminateSimulation, written last, is false");
}

// ----------------------------------------------------------------------------------------------------
// Item 6: pointers that are not what they should be

/// A misaligned array was made into a slice (undefined; a debug build aborts on it). Now refused, named.
#[test]
fn misaligned_arrays_are_refused() {
    let h = ready();
    let mut bytes = [0u8; 64];
    let odd = unsafe { bytes.as_mut_ptr().add(1) };
    let status = unsafe { ffi::get_real::<Toy>(h.component(), &vr(Var::X), 1, odd as *mut f64) };
    assert_eq!(status, fmi2Error);
    let message = last_error(&h);
    assert!(message.starts_with("fmi2GetReal: value[] is not aligned: its address 0x"), "{message}");
    assert!(message.ends_with("1 is not a multiple of 8"), "{message}");
    let status = unsafe { ffi::set_real::<Toy>(h.component(), odd as *const u32, 1, &1.0) };
    assert_eq!(status, fmi2Error);
    assert!(last_error(&h).starts_with("fmi2SetReal: vr[] is not aligned"));
    assert_eq!(bytes, [0u8; 64], "nothing written");
}

/// n values of n * size > isize::MAX cannot be one array (undefined as a slice): refused, named.
#[test]
fn arrays_longer_than_memory_are_refused() {
    let h = ready();
    let n = isize::MAX as usize / 8 + 1;
    let status = unsafe { ffi::set_real::<Toy>(h.component(), &vr(Var::Rate), n, &1.0) };
    assert_eq!(status, fmi2Error);
    let expected = format!("fmi2SetReal: value[]: n = {n} values of 8 bytes do not fit in memory");
    assert_eq!(last_error(&h), expected);
    assert_eq!(h.reals(&[vr(Var::Rate)]), vec![1.0]);
}

/// Another model with the same variable table and so the same GUID: two types in one process.
struct Twin;

impl Model for Twin {
    type Var = Var;
    const INFO: ModelInfo = Toy::INFO;
    const PROVIDES_DIRECTIONAL_DERIVATIVE: bool = true;
    fn do_step(v: &mut Values<Var>, t: f64, h: f64) -> Result<(), StepFailure> {
        Toy::do_step(v, t, h)
    }
}

/// Any non-NULL pointer was taken for this model's component: another model's, or memory that is no
/// component at all, was read (and written) as one. Refused now, and the memory is not written.
#[test]
fn a_component_that_is_not_this_models_is_refused() {
    let h = ready();
    let mut x = f64::NAN;
    let status = unsafe { ffi::get_real::<Twin>(h.component(), &vr(Var::X), 1, &mut x) };
    assert_eq!(status, fmi2Error, "Toy's component given to Twin's fmi2GetReal");
    assert!(x.is_nan());
    let mut foreign = vec![0u64; 64];
    let c = foreign.as_mut_ptr() as fmi2Component;
    assert_eq!(unsafe { ffi::do_step::<Toy>(c, 0.0, 0.1, 0) }, fmi2Error);
    assert_eq!(unsafe { ffi::get_real::<Toy>(c, &vr(Var::X), 1, &mut x) }, fmi2Error);
    ffi::free_instance::<Toy>(c);
    assert!(foreign.iter().all(|&w| w == 0), "the foreign memory was written");
    assert!(h.take_log().is_empty());
    assert_eq!(h.step(0.0, 0.1), fmi2OK);
}

/// A freed FMU state's address was given to the next state, so the stale handle was accepted (and
/// fmi2FreeFMUstate of it freed the new state). Handles are never reused now.
#[test]
fn a_freed_fmu_state_stays_refused_when_another_is_made() {
    let h = ready();
    let (_, first) = h.get_state();
    assert_eq!(h.free_state(first), fmi2OK);
    let (_, second) = h.get_state();
    assert_eq!(h.set_state(first), fmi2Error);
    assert!(last_error(&h).contains("or was freed"));
    assert_eq!(h.free_state(first), fmi2Error);
    h.take_log();
    assert_eq!(h.set_state(second), fmi2OK, "the new state is untouched");
    assert_eq!(h.free_state(second), fmi2OK);
}

/// The registry cast a state to the asking model's snapshot type on GUID equality alone.
#[test]
fn fmu_states_are_keyed_by_model_type() {
    assert_eq!(fmu_runtime::description::guid::<Twin>(), fmu_runtime::description::guid::<Toy>());
    let h = ready();
    let twin = Harness::<Twin>::new("twin");
    twin.initialize();
    let (_, state) = h.get_state();
    assert_eq!(twin.set_state(state), fmi2Error);
    assert!(twin.take_log().last().is_some_and(|l| l.message.contains("not made by an instance of this FMU")));
    assert_eq!(h.free_state(state), fmi2OK);
}

/// fmi2FreeInstance frees the FMU states the instance made (FMI 2.0 §2.1.8: the FMU's memory goes with
/// it); another instance holding one of them is then refused, not handed freed memory.
#[test]
fn free_instance_frees_the_states_it_made() {
    let mut a = ready();
    let b = ready();
    let (_, state) = a.get_state();
    let raw: fmi2FMUstate = Harness::<Toy>::raw_state(state);
    assert_eq!(unsafe { ffi::set_fmu_state::<Toy>(b.component(), raw) }, fmi2OK, "states move between instances");
    a.free_instance();
    assert_eq!(unsafe { ffi::set_fmu_state::<Toy>(b.component(), raw) }, fmi2Error);
    assert!(b.take_log().last().is_some_and(|l| l.message.contains("or was freed")));
}

// ----------------------------------------------------------------------------------------------------
// Item 6, the panic in fmi2Instantiate: a model whose table panics when it is read

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum BadVar {
    Y,
}

const BAD_TABLE: &[Variable<BadVar>; 1] = &[Variable::real("y").output(&[], &[])];

impl VariableSet for BadVar {
    const ALL: &'static [Self] = &[BadVar::Y];
    type Slots = [f64; 1];
    fn zeroed() -> [f64; 1] {
        [0.0]
    }
    const RULES: &'static [Rule] = &rules(BAD_TABLE);
    const CALCULATED: &'static [u32] = &calculated::<BadVar, 1, { count_calculated(BAD_TABLE) }>(BAD_TABLE);
    fn vr(self) -> u32 {
        0
    }
    fn spec(self) -> &'static Variable<Self> {
        panic!("the table of this model cannot be read")
    }
}

struct Broken;

impl Model for Broken {
    type Var = BadVar;
    const INFO: ModelInfo = ModelInfo { identifier: "Broken", ..Toy::INFO };
    fn do_step(_: &mut Values<BadVar>, _: f64, _: f64) -> Result<(), StepFailure> {
        Ok(())
    }
}

/// A panic inside fmi2Instantiate (here: rendering the description for the GUID) returned NULL and told
/// the importer nothing. Now it is logged through the callback it passed, as any other refusal.
#[test]
fn a_panic_in_instantiate_is_logged() {
    let log = instantiate_refusal::<Broken>("broken", "{00000000-0000-0000-0000-000000000000}", 1)
        .expect("fmi2Instantiate returns NULL");
    assert_eq!(log.len(), 1, "{log:?}");
    assert_eq!(log[0].status, fmi2Status::fmi2Fatal);
    assert!(
        log[0].message.starts_with("fmi2Instantiate: internal error: the table of this model cannot be read"),
        "{log:?}"
    );
}
