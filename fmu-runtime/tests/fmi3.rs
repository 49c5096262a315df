//! The FMI 3.0 C API through its functions, on the toy model: lifecycle, the state machines, bad input,
//! failed steps, panics, FMU states (and FMI 2.0's refused), model exchange, instantiation.

use crate::toy;

use fmu_runtime::fmi3::fmi3Status::{self, *};
use fmu_testing::fmi3::{instantiate_refusal3, Harness3, Kind};
use fmu_testing::Harness;
use toy::{vr, Toy, Var};

/// The value reference of `time`: the one after the table's last.
const TIME: u32 = 10;

fn ready() -> Harness3<Toy> {
    let h = Harness3::<Toy>::co_simulation("toy");
    h.initialize();
    h
}

fn last_error(h: &Harness3<Toy>) -> String {
    let log = h.take_log();
    let line = log.last().unwrap_or_else(|| panic!("nothing was logged"));
    assert_eq!((line.status, line.category.as_str()), (fmi3Error, "logStatusError"), "{line:?}");
    line.message.clone()
}

#[test]
fn step_integrates_and_reports_the_time_reached() {
    let h = ready();
    assert_eq!(h.reals(&[vr(Var::X), TIME]), vec![1.0, 0.0]);
    for i in 0..10 {
        let (status, last) = h.step(i as f64 * 0.1, 0.1);
        assert_eq!(status, fmi3OK);
        assert_eq!(last, i as f64 * 0.1 + 0.1, "lastSuccessfulTime");
    }
    let [x, t] = h.reals(&[vr(Var::X), TIME])[..] else { unreachable!() };
    assert!((x - (-1.0f64).exp()).abs() < 1e-14, "{x}");
    assert!((t - 1.0).abs() < 1e-12, "time {t}");
}

#[test]
fn time_is_read_but_not_set() {
    let h = ready();
    assert_eq!(h.set_float64(&[TIME], &[1.0]), fmi3Error);
    let message = last_error(&h);
    assert!(message.starts_with("fmi3SetFloat64: value reference 10 is time, the independent variable"), "{message}");
    assert_eq!(h.get_int32(&[TIME]).0, fmi3Error);
    assert_eq!(last_error(&h), "fmi3GetInt32: unknown value reference 10");
    assert_eq!(h.get_float64(&[TIME + 1]).0, fmi3Error);
    assert_eq!(last_error(&h), "fmi3GetFloat64: unknown value reference 11");
}

#[test]
fn calls_out_of_order_are_refused_with_fmi3_state_names() {
    let h = Harness3::<Toy>::co_simulation("toy");
    assert_eq!(h.step(0.0, 0.1).0, fmi3Error);
    assert_eq!(last_error(&h), "fmi3DoStep: not allowed in state Instantiated");
    assert_eq!(h.get_float64(&[vr(Var::X)]).0, fmi3Error);
    assert_eq!(last_error(&h), "fmi3GetFloat64: not allowed in state Instantiated");
    assert_eq!(h.exit_initialization(), fmi3Error);
    h.initialize();
    assert_eq!(h.enter_initialization(None, 0.0, None), fmi3Error);
    assert_eq!(last_error(&h), "fmi3EnterInitializationMode: not allowed in state StepMode");
    assert_eq!(h.enter_event_mode(), fmi3Error);
    assert!(last_error(&h).contains("hasEventMode = false"));
    assert_eq!(h.set_time(1.0), fmi3Error, "model exchange's own call");
    assert_eq!(h.step(0.0, 0.1).0, fmi3OK, "the refused calls changed nothing");
}

/// Each bad set is refused with fmi3Error, logged naming the function, the variable and the value (in FMI
/// 3.0's type names), and leaves the instance unchanged and usable.
#[test]
fn bad_input_table() {
    let h = ready();
    let before = h.reals(&[vr(Var::Rate), vr(Var::Gain), vr(Var::X)]);
    type Case<'a> = (&'a str, Box<dyn Fn() -> fmi3Status + 'a>, &'a str);
    let cases: Vec<Case> = vec![
        ("above max", Box::new(|| h.set_float64(&[vr(Var::Rate)], &[10.5])), "rate = 10.5 is outside its range"),
        ("NaN", Box::new(|| h.set_float64(&[vr(Var::Rate)], &[f64::NAN])), "rate = NaN is not a finite number"),
        ("unknown vr", Box::new(|| h.set_float64(&[99], &[1.0])), "unknown value reference 99"),
        (
            "wrong type",
            Box::new(|| h.set_int32(&[vr(Var::Rate)], &[1])),
            "value reference 0 is rate (Float64), not Int32",
        ),
        ("output", Box::new(|| h.set_float64(&[vr(Var::X)], &[1.0])), "x cannot be set: its causality is output"),
        ("fixed", Box::new(|| h.set_float64(&[vr(Var::Start)], &[2.0])), "x_start is a fixed parameter"),
        ("integer range", Box::new(|| h.set_int32(&[vr(Var::Mode)], &[7])), "mode = 7 is outside its range [0, 2]"),
        (
            "nValues",
            Box::new(|| unsafe {
                fmu_runtime::fmi3::set_float64::<Toy>(h.instance(), [0u32].as_ptr(), 1, [1.0, 2.0].as_ptr(), 2)
            }),
            "nValues = 2, nValueReferences = 1: every variable of this FMU is a scalar",
        ),
        (
            "Float32",
            Box::new(|| unsafe {
                fmu_runtime::fmi3::other_type::<Toy, f32>(
                    h.instance(),
                    fmu_runtime::fmi3::Call::SetFloat32,
                    "Float32",
                    [0u32].as_ptr(),
                    1,
                    [1.0f32].as_ptr(),
                    1,
                )
            }),
            "value reference 0 is rate (Float64), not Float32: this FMU has no Float32 variables",
        ),
        (
            "half bad",
            Box::new(|| h.set_float64(&[vr(Var::Gain), vr(Var::Rate)], &[5.0, -11.0])),
            "rate = -11.0 is outside",
        ),
    ];
    for (case, call, expected) in cases {
        assert_eq!(call(), fmi3Error, "{case}");
        let message = last_error(&h);
        assert!(message.contains(expected), "{case}: {message:?} lacks {expected:?}");
        assert!(message.starts_with("fmi3Set"), "{case}: {message:?} names no function");
        assert_eq!(h.reals(&[vr(Var::Rate), vr(Var::Gain), vr(Var::X)]), before, "{case} changed a value");
    }
    assert_eq!(h.step(0.0, 0.1).0, fmi3OK, "still usable");
}

#[test]
fn null_pointers_are_refused_before_anything_changes() {
    let h = ready();
    let status = unsafe { fmu_runtime::fmi3::set_float64::<Toy>(h.instance(), std::ptr::null(), 1, [1.0].as_ptr(), 1) };
    assert_eq!(status, fmi3Error);
    assert_eq!(last_error(&h), "fmi3SetFloat64: valueReferences[] is NULL");
    let (mut a, mut b, mut c) = (0u8, 0u8, 0u8);
    let to = fmu_runtime::fmi3::StepOut {
        event_handling_needed: &mut a,
        terminate_simulation: &mut b,
        early_return: &mut c,
        last_successful_time: std::ptr::null_mut(),
    };
    assert_eq!(unsafe { fmu_runtime::fmi3::do_step::<Toy>(h.instance(), 0.0, 0.1, 0, to) }, fmi3Error);
    assert_eq!(last_error(&h), "fmi3DoStep: lastSuccessfulTime is NULL");
    assert_eq!(h.reals(&[TIME]), vec![0.0], "no step was taken");
    assert_eq!(unsafe { fmu_runtime::fmi3::terminate::<Toy>(std::ptr::null_mut()) }, fmi3Error);
}

#[test]
fn a_failed_step_keeps_step_mode_and_the_state_of_its_start() {
    let h = ready();
    assert_eq!(h.step(0.0, 0.1).0, fmi3OK);
    let x = h.reals(&[vr(Var::X)]);
    h.set_int32(&[vr(Var::Mode)], &[1]);
    let (status, last) = h.step(0.1, 0.1);
    assert_eq!(status, fmi3Discard);
    assert_eq!(last, 0.1, "lastSuccessfulTime is the step's start");
    let log = h.take_log();
    assert_eq!(log.last().unwrap().category, "logStatusDiscard");
    assert!(log.last().unwrap().message.starts_with("fmi3DoStep: step from t = 0.1 by h = 0.1 failed: x became NaN"));
    assert_eq!(h.reals(&[vr(Var::X)]), x, "the values of the step's start");
    // FMI 3.0: the FMU is in the state it was in before the call, so the master may go on.
    h.set_int32(&[vr(Var::Mode)], &[0]);
    assert_eq!(h.step(0.1, 0.05).0, fmi3OK);
}

#[test]
fn a_panic_is_fatal_for_the_instance_only() {
    let h = ready();
    h.set_int32(&[vr(Var::Mode)], &[2]);
    assert_eq!(h.step(0.0, 0.1).0, fmi3Fatal);
    let log = h.take_log();
    assert!(log.last().unwrap().message.starts_with("fmi3DoStep: internal error: toy model asked to panic"), "{log:?}");
    assert_eq!(h.get_float64(&[vr(Var::X)]).0, fmi3Error);
    assert_eq!(last_error(&h), "fmi3GetFloat64: not allowed in state Fatal");
    assert_eq!(h.reset(), fmi3Error);
    let other = ready();
    assert_eq!(other.step(0.0, 0.1).0, fmi3OK, "another instance goes on");
}

#[test]
fn fmu_states_round_trip_and_refuse_foreign_blobs() {
    let h = ready();
    h.step(0.0, 0.1);
    let (status, state) = h.get_state();
    assert_eq!(status, fmi3OK);
    let at = h.reals(&[vr(Var::X), TIME]);
    h.step(0.1, 0.1);
    assert_ne!(h.reals(&[vr(Var::X)])[0], at[0]);
    assert_eq!(h.set_state(state), fmi3OK);
    assert_eq!(h.reals(&[vr(Var::X), TIME]), at);
    let (status, blob) = h.serialize(state);
    assert_eq!(status, fmi3OK);
    let (status, copy) = h.deserialize(&blob);
    assert_eq!(status, fmi3OK);
    h.step(0.1, 0.1);
    assert_eq!(h.set_state(copy), fmi3OK);
    assert_eq!(h.reals(&[vr(Var::X), TIME]), at);
    let mut corrupt = blob.clone();
    corrupt[20] ^= 1;
    assert_eq!(h.deserialize(&corrupt).0, fmi3Error);
    assert!(last_error(&h).contains("checksum mismatch"));
    // An FMI 2.0 instance of the same model has another token: its states are not this FMU's.
    let two = Harness::<Toy>::new("toy2");
    two.initialize();
    let (_, state2) = two.get_state();
    let (_, blob2) = two.serialize(state2);
    assert_eq!(h.deserialize(&blob2).0, fmi3Error);
    assert!(last_error(&h).contains("made by GUID"), "the GUID of the FMI 2.0 description");
    assert_eq!(h.set_state(state2), fmi3Error);
    assert_eq!(last_error(&h), "fmi3SetFMUState: FMUstate was not made by an instance of this FMU, or was freed");
    assert_eq!(h.free_state(state), fmi3OK);
    assert_eq!(h.free_state(copy), fmi3OK);
    assert_eq!(h.set_state(state), fmi3Error, "freed");
}

#[test]
fn model_exchange_runs_the_event_iteration_and_continuous_time() {
    let h = Harness3::<Toy>::model_exchange("toy");
    assert_eq!(h.number_of_states(), (fmi3OK, 1));
    assert_eq!(h.start_continuous_time(), Some(0.5), "the first tick");
    assert_eq!(h.get_derivatives(1), (fmi3OK, vec![-1.0]));
    assert_eq!(h.set_states(&[2.0]), fmi3OK);
    assert_eq!(h.set_time(0.25), fmi3OK);
    assert_eq!(h.get_derivatives(1), (fmi3OK, vec![-2.0]));
    assert_eq!(h.reals(&[TIME]), vec![0.25]);
    assert_eq!(h.get_nominals(1), (fmi3OK, vec![1.0]));
    assert_eq!(h.completed_integrator_step(), (fmi3OK, false, false));
    assert_eq!(h.set_boolean(&[vr(Var::Flag)], &[false]), fmi3Error, "a discrete input changed between events");
    assert_eq!(
        last_error(&h),
        "fmi3SetBoolean: flag = false cannot be set in continuous-time mode: only continuous inputs can, the rest at events"
    );
    assert_eq!(h.set_boolean(&[vr(Var::Flag)], &[true]), fmi3OK, "set to what it holds: changes nothing");
    assert_eq!(h.get_derivatives(2).0, fmi3Error);
    assert_eq!(last_error(&h), "fmi3GetContinuousStateDerivatives: nx = 2, the model has 1 continuous states");
    assert_eq!(h.set_time(0.5), fmi3OK);
    assert_eq!(h.enter_event_mode(), fmi3OK);
    assert_eq!(h.enter_event_mode(), fmi3Error, "FMI 3.0 enters Event Mode from continuous time only");
    h.take_log();
    assert_eq!(h.set_boolean(&[vr(Var::Flag)], &[false]), fmi3OK);
    let (status, need, next) = h.update_discrete_states();
    assert_eq!((status, need, next), (fmi3OK, false, Some(1.0)));
    assert_eq!(h.reals(&[vr(Var::Stamp)]), vec![0.5]);
    assert_eq!(h.enter_continuous_time_mode(), fmi3OK);
    assert_eq!(h.step(0.5, 0.1).0, fmi3Error, "co-simulation's own call");
    assert_eq!(h.terminate(), fmi3OK);
}

#[test]
fn instantiation_checks_name_token_and_event_mode() {
    let token = fmu_runtime::description::token::<Toy>();
    assert!(instantiate_refusal3::<Toy>(Kind::CoSimulation, "a", &token, false).is_none());
    assert!(instantiate_refusal3::<Toy>(Kind::ModelExchange, "a", &token, false).is_none());
    let refusal = |kind, name: &str, token: &str, event| {
        let log = instantiate_refusal3::<Toy>(kind, name, token, event).expect("refused");
        assert_eq!(log.len(), 1, "{log:?}");
        log[0].message.clone()
    };
    let m = refusal(Kind::CoSimulation, "a", "{wrong}", false);
    assert!(m.starts_with("fmi3InstantiateCoSimulation: instantiationToken \"{wrong}\" does not match"), "{m}");
    let m = refusal(Kind::ModelExchange, " ", &token, false);
    assert_eq!(m, "fmi3InstantiateModelExchange: instanceName must not be NULL or empty");
    let m = refusal(Kind::CoSimulation, "a", &token, true);
    assert!(m.contains("eventModeUsed = true, but this FMU has no Event Mode"), "{m}");
    assert_ne!(token, fmu_runtime::description::guid::<Toy>(), "the two standards' descriptions differ");
}

#[test]
fn directional_derivatives_check_the_seed_length() {
    let h = ready();
    let (status, d) = h.directional_derivative(&[vr(Var::Y)], &[vr(Var::Rate)], &[1.0]);
    assert_eq!((status, d), (fmi3OK, vec![2.0]));
    assert_eq!(h.directional_derivative(&[vr(Var::Y)], &[vr(Var::Rate)], &[1.0, 1.0]).0, fmi3Error);
    assert_eq!(
        last_error(&h),
        "fmi3GetDirectionalDerivative: nSeed = 2, nKnowns = 1: every variable of this FMU is a scalar"
    );
}
