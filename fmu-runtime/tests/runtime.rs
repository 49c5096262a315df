//! The runtime through its C functions, on the toy model: lifecycle, state machine, bad input,
//! failed steps, panics, FMU states and logging.

use crate::toy;

use fmu_runtime::fmi2::fmi2Status::{self, *};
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
    assert_eq!(line.category, "logStatusError");
    line.message.clone()
}

#[test]
fn step_integrates_and_time_advances() {
    let h = ready();
    assert_eq!(h.reals(&[vr(Var::X)]), vec![1.0]);
    for i in 0..10 {
        assert_eq!(h.step(i as f64 * 0.1, 0.1), fmi2OK);
    }
    let x = h.reals(&[vr(Var::X)])[0];
    assert!((x - (-1.0f64).exp()).abs() < 1e-14, "{x}");
    let (status, t) = h.last_successful_time();
    assert_eq!(status, fmi2OK);
    assert!((t - 1.0).abs() < 1e-12);
}

#[test]
fn initial_values_follow_parameters_during_initialization() {
    let h = Harness::<Toy>::new("toy");
    h.setup(0.0, None);
    h.enter_initialization();
    assert_eq!(h.set_real(&[vr(Var::Start)], &[3.0]), fmi2OK);
    assert_eq!(h.reals(&[vr(Var::X)]), vec![3.0]);
    h.exit_initialization();
    assert_eq!(h.reals(&[vr(Var::X)]), vec![3.0]);
}

#[test]
fn direct_feedthrough_is_seen_without_a_step() {
    let h = ready();
    assert_eq!(h.reals(&[vr(Var::Y)]), vec![2.0]);
    h.set_real(&[vr(Var::Rate)], &[-1.5]);
    assert_eq!(h.reals(&[vr(Var::Y)]), vec![-3.0]);
    h.set_boolean(&[vr(Var::Flag)], &[false]);
    assert_eq!(h.reals(&[vr(Var::Y)]), vec![0.0]);
    assert_eq!(h.get_boolean(&[vr(Var::Flag)]), (fmi2OK, vec![false]));
}

#[test]
fn calls_out_of_order_are_refused_and_named() {
    let h = Harness::<Toy>::new("toy");
    assert_eq!(h.step(0.0, 0.1), fmi2Error);
    assert_eq!(last_error(&h), "fmi2DoStep: not allowed in state Instantiated");
    assert_eq!(h.get_real(&[vr(Var::X)]).0, fmi2Error);
    assert!(last_error(&h).starts_with("fmi2GetReal: not allowed"));
    assert_eq!(h.exit_initialization(), fmi2Error);
    // The refused calls changed nothing: the normal sequence still works.
    h.initialize();
    assert_eq!(h.step(0.0, 0.1), fmi2OK);
    assert_eq!(h.setup(0.0, None), fmi2Error);
    assert_eq!(last_error(&h), "fmi2SetupExperiment: not allowed in state StepComplete");
}

/// Each bad set is refused with fmi2Error, logged with the variable and the value, and leaves the
/// instance unchanged and usable.
#[test]
fn bad_input_table() {
    let h = ready();
    let before = h.reals(&[vr(Var::Rate), vr(Var::Gain), vr(Var::X)]);
    type Case<'a> = (&'a str, Box<dyn Fn() -> fmi2Status + 'a>, &'a str);
    let cases: Vec<Case> = vec![
        (
            "above max",
            Box::new(|| h.set_real(&[vr(Var::Rate)], &[10.5])),
            "rate = 10.5 is outside its range [-10.0, 10.0]",
        ),
        ("NaN", Box::new(|| h.set_real(&[vr(Var::Rate)], &[f64::NAN])), "rate = NaN is not a finite number"),
        ("infinite", Box::new(|| h.set_real(&[vr(Var::Gain)], &[f64::INFINITY])), "gain = inf is not a finite number"),
        ("unknown vr", Box::new(|| h.set_real(&[99], &[1.0])), "unknown value reference 99"),
        (
            "wrong type",
            Box::new(|| h.set_integer(&[vr(Var::Rate)], &[1])),
            "value reference 0 is rate (Real), not Integer",
        ),
        ("output", Box::new(|| h.set_real(&[vr(Var::X)], &[1.0])), "x cannot be set: its causality is output"),
        ("fixed", Box::new(|| h.set_real(&[vr(Var::Start)], &[2.0])), "x_start is a fixed parameter"),
        ("integer range", Box::new(|| h.set_integer(&[vr(Var::Mode)], &[7])), "mode = 7 is outside its range [0, 2]"),
        (
            "half bad",
            Box::new(|| h.set_real(&[vr(Var::Gain), vr(Var::Rate)], &[5.0, -11.0])),
            "rate = -11.0 is outside",
        ),
    ];
    for (case, call, expected) in cases {
        assert_eq!(call(), fmi2Error, "{case}");
        let message = last_error(&h);
        assert!(message.contains(expected), "{case}: {message:?} lacks {expected:?}");
        assert!(message.starts_with("fmi2Set"), "{case}: {message:?} names no function");
        assert_eq!(h.reals(&[vr(Var::Rate), vr(Var::Gain), vr(Var::X)]), before, "{case} changed a value");
    }
    assert_eq!(h.step(0.0, 0.1), fmi2OK, "still usable");
}

#[test]
fn null_arrays_are_refused() {
    let h = ready();
    let status = unsafe { fmu_runtime::fmi2::set_real::<Toy>(h.component(), std::ptr::null(), 1, [1.0].as_ptr()) };
    assert_eq!(status, fmi2Error);
    assert_eq!(last_error(&h), "fmi2SetReal: vr[] is NULL");
    let status = unsafe { fmu_runtime::fmi2::get_real::<Toy>(h.component(), [0].as_ptr(), 1, std::ptr::null_mut()) };
    assert_eq!(status, fmi2Error);
    assert_eq!(last_error(&h), "fmi2GetReal: value[] is NULL");
    // n = 0 with NULL is fine.
    let status =
        unsafe { fmu_runtime::fmi2::get_real::<Toy>(h.component(), std::ptr::null(), 0, std::ptr::null_mut()) };
    assert_eq!(status, fmi2OK);
    let status = unsafe { fmu_runtime::fmi2::set_real::<Toy>(std::ptr::null_mut(), [0].as_ptr(), 1, [1.0].as_ptr()) };
    assert_eq!(status, fmi2Error);
}

#[test]
fn tunable_parameter_changes_between_steps() {
    let h = ready();
    h.step(0.0, 0.1);
    assert_eq!(h.set_real(&[vr(Var::Gain)], &[4.0]), fmi2OK);
    assert_eq!(h.reals(&[vr(Var::Y)]), vec![4.0]);
}

#[test]
fn communication_point_and_step_size_are_checked() {
    let h = Harness::<Toy>::new("toy");
    h.setup(0.0, Some(0.25));
    h.enter_initialization();
    h.exit_initialization();
    assert_eq!(h.step(0.0, 0.0), fmi2Error);
    assert!(last_error(&h).contains("communicationStepSize = 0.0 must be positive"));
    assert_eq!(h.step(0.0, -0.1), fmi2Error);
    assert_eq!(h.step(0.05, 0.1), fmi2Error);
    assert!(last_error(&h).contains("does not match the FMU's time 0"));
    assert_eq!(h.step(0.0, 0.1), fmi2OK);
    assert_eq!(h.step(0.1 + 1e-13, 0.1), fmi2OK, "rounding in the importer's time is tolerated");
    assert_eq!(h.step(0.2, 0.1), fmi2Error);
    assert!(last_error(&h).contains("goes past stopTime = 0.25"));
    assert_eq!(h.step(0.2, 0.05), fmi2OK, "a step that ends at the stop time");
}

#[test]
fn variable_step_sizes() {
    let h = ready();
    let mut t: f64 = 0.0;
    for dt in [0.01, 0.2, 0.003, 0.5, 0.287] {
        assert_eq!(h.step(t, dt), fmi2OK);
        t += dt;
    }
    let x = h.reals(&[vr(Var::X)])[0];
    assert!((x - (-t).exp()).abs() < 1e-14);
}

#[test]
fn failed_step_keeps_last_good_state() {
    let h = ready();
    h.step(0.0, 0.1);
    let x = h.reals(&[vr(Var::X)]);
    h.set_integer(&[vr(Var::Mode)], &[1]);
    assert_eq!(h.step(0.1, 0.1), fmi2Discard);
    let log = h.take_log();
    assert_eq!(log.last().unwrap().category, "logStatusDiscard");
    assert!(log.last().unwrap().message.contains("x became NaN"), "{log:?}");
    assert_eq!(h.reals(&[vr(Var::X)]), x, "the half-done step was undone");
    assert_eq!(h.last_successful_time(), (fmi2OK, 0.1));
    assert_eq!(h.terminated(), (fmi2OK, true));
    assert_eq!(h.step(0.1, 0.1), fmi2Error, "no step after a failed one");
    assert_eq!(h.reset(), fmi2OK);
    h.initialize();
    assert_eq!(h.step(0.0, 0.1), fmi2OK);
    assert_eq!(h.terminated(), (fmi2OK, false));
}

#[test]
fn panic_becomes_fatal_not_abort() {
    let h = ready();
    h.set_integer(&[vr(Var::Mode)], &[2]);
    assert_eq!(h.step(0.0, 0.1), fmi2Fatal);
    let log = h.take_log();
    let line = log.iter().find(|l| l.status == fmi2Fatal).expect("a fatal message");
    assert!(line.message.contains("toy model asked to panic"), "{line:?}");
    assert_eq!(h.get_real(&[vr(Var::X)]).0, fmi2Error, "nothing is allowed after fmi2Fatal");
    assert_eq!(h.reset(), fmi2Error);
    // Dropping the harness frees the instance: allowed even after fmi2Fatal.
}

#[test]
fn reset_returns_to_start_values() {
    let h = ready();
    h.set_real(&[vr(Var::Rate)], &[3.0]);
    h.step(0.0, 0.5);
    assert_eq!(h.reset(), fmi2OK);
    h.initialize();
    assert_eq!(h.reals(&[vr(Var::Rate), vr(Var::X)]), vec![1.0, 1.0]);
    assert_eq!(h.last_successful_time(), (fmi2OK, 0.0));
}

#[test]
fn instantiate_refuses_bad_arguments() {
    let guid = fmu_runtime::description::guid::<Toy>();
    assert!(instantiate_refusal::<Toy>("a", &guid, 1).is_none(), "the right arguments are accepted");
    let log = instantiate_refusal::<Toy>("a", "{stale}", 1).expect("a wrong GUID is refused");
    assert!(log[0].message.contains("GUID \"{stale}\" does not match"), "{log:?}");
    assert!(instantiate_refusal::<Toy>("a", &guid, 0).is_none(), "model exchange is accepted");
    let log = instantiate_refusal::<Toy>("a", &guid, 2).expect("an unknown interface is refused");
    assert!(log[0].message.contains("fmuType = 2"), "{log:?}");
    let log = instantiate_refusal::<Toy>(" ", &guid, 1).expect("an empty name is refused");
    assert!(log[0].message.contains("instanceName"), "{log:?}");
}

#[test]
fn fmu_state_restores_exactly() {
    let h = ready();
    h.step(0.0, 0.1);
    let (status, saved) = h.get_state();
    assert_eq!(status, fmi2OK);
    let run = || {
        let mut out = vec![];
        for i in 1..5 {
            assert_eq!(h.step(i as f64 * 0.1, 0.1), fmi2OK);
            out.push(h.reals(&[vr(Var::X)])[0].to_bits());
        }
        out
    };
    let first = run();
    assert_eq!(h.set_state(saved), fmi2OK);
    assert_eq!(h.last_successful_time(), (fmi2OK, 0.1));
    assert_eq!(run(), first, "bit for bit");

    let (status, bytes) = h.serialize(saved);
    assert_eq!(status, fmi2OK);
    let (status, restored) = h.deserialize(&bytes);
    assert_eq!(status, fmi2OK);
    assert_eq!(h.set_state(restored), fmi2OK);
    assert_eq!(run(), first, "bit for bit after serialization");
    assert_eq!(h.free_state(saved), fmi2OK);
    assert_eq!(h.free_state(restored), fmi2OK);
}

#[test]
fn fmu_state_also_moves_to_another_instance() {
    let a = ready();
    let b = ready();
    a.set_real(&[vr(Var::Rate)], &[2.0]);
    a.step(0.0, 0.3);
    let (_, state) = a.get_state();
    let (_, bytes) = a.serialize(state);
    let (status, copy) = b.deserialize(&bytes);
    assert_eq!(status, fmi2OK);
    assert_eq!(b.set_state(copy), fmi2OK);
    assert_eq!(b.reals(&[vr(Var::X), vr(Var::Rate)]), a.reals(&[vr(Var::X), vr(Var::Rate)]));
    a.free_state(state);
    b.free_state(copy);
}

#[test]
fn corrupted_serialized_states_are_refused() {
    let h = ready();
    h.step(0.0, 0.1);
    let (_, state) = h.get_state();
    let (_, bytes) = h.serialize(state);
    let x = h.reals(&[vr(Var::X)]);
    let mut flipped = bytes.clone();
    flipped[30] ^= 0x10;
    let cases = [
        ("truncated", bytes[..bytes.len() - 9].to_vec(), "checksum"),
        ("flipped bit", flipped, "checksum"),
        ("empty", vec![], "too short"),
        ("garbage", vec![7u8; 64], "checksum"),
    ];
    for (case, blob, expected) in cases {
        let (status, restored) = h.deserialize(&blob);
        assert_eq!(status, fmi2Error, "{case}");
        assert!(restored.is_null(), "{case}");
        let message = last_error(&h);
        assert!(message.contains(expected), "{case}: {message}");
    }
    assert_eq!(h.reals(&[vr(Var::X)]), x);
    // A blob with a valid checksum but another GUID (another model or table) is refused too.
    let mut other = bytes.clone();
    let guid_start = 16;
    other[guid_start + 1] ^= 1;
    let body = other.len() - 4;
    let crc = crc32fast::hash(&other[..body]).to_le_bytes();
    other[body..].copy_from_slice(&crc);
    assert_eq!(h.deserialize(&other).0, fmi2Error);
    assert!(last_error(&h).contains("made by GUID"));
    h.free_state(state);
}

#[test]
fn serialized_size_must_match() {
    let h = ready();
    let (_, state) = h.get_state();
    let mut small = vec![0u8; 10];
    let status = unsafe {
        fmu_runtime::fmi2::serialize_fmu_state::<Toy>(
            h.component(),
            Harness::<Toy>::raw_state(state),
            small.as_mut_ptr() as *mut _,
            small.len(),
        )
    };
    assert_eq!(status, fmi2Error);
    assert!(last_error(&h).contains("size = 10"));
    h.free_state(state);
}

#[test]
fn directional_derivatives() {
    let h = ready();
    let (status, d) = h.directional_derivative(&[vr(Var::Y), vr(Var::X)], &[vr(Var::Rate)], &[0.5]);
    assert_eq!(status, fmi2OK);
    assert_eq!(d, vec![1.0, 0.0]);
    let (status, _) = h.directional_derivative(&[vr(Var::Rate)], &[vr(Var::Rate)], &[1.0]);
    assert_eq!(status, fmi2Error);
    assert!(last_error(&h).contains("rate is not an output"));
}

#[test]
fn debug_logging_is_honoured() {
    let h = Harness::<Toy>::new("toy");
    h.initialize();
    h.step(0.0, 0.1);
    assert!(h.take_log().is_empty(), "no debug messages while logging is off");
    assert_eq!(h.set_debug_logging(true, &[]), fmi2OK);
    h.step(0.1, 0.1);
    let log = h.take_log();
    assert_eq!(log.len(), 1);
    assert_eq!((log[0].category.as_str(), log[0].message.as_str()), ("logAll", "doStep t = 0.1, h = 0.1"));
    assert_eq!(h.set_debug_logging(true, &["logStatusError"]), fmi2OK);
    h.step(0.2, 0.1);
    assert!(h.take_log().is_empty(), "logAll not selected");
    assert_eq!(h.set_debug_logging(true, &["noSuchCategory"]), fmi2Error);
    assert!(last_error(&h).contains("unknown log category \"noSuchCategory\""));
}

#[test]
fn percent_signs_reach_the_log_verbatim() {
    let h = ready();
    let _ = h.take_log();
    // The category name comes back inside the error message. The harness's logger formats like a C importer
    // (vsnprintf): had the runtime passed the text as the format, "%d" would print a number and "%%" a
    // single percent sign.
    assert_eq!(h.set_debug_logging(true, &["100%d%%s"]), fmi2Error);
    let message = last_error(&h);
    assert!(message.contains("unknown log category \"100%d%%s\""), "{message:?}");
}

#[test]
fn instances_are_independent_across_threads() {
    let threads: Vec<_> = (1..=4)
        .map(|k| {
            std::thread::spawn(move || {
                let h = ready();
                h.set_real(&[vr(Var::Rate)], &[k as f64]);
                for i in 0..100 {
                    assert_eq!(h.step(i as f64 * 0.01, 0.01), fmi2OK);
                }
                h.reals(&[vr(Var::X)])[0]
            })
        })
        .collect();
    for (k, t) in (1..=4).zip(threads) {
        let x = t.join().unwrap();
        assert!((x - (-(k as f64)).exp()).abs() < 1e-13, "instance {k}: {x}");
    }
}

#[test]
fn status_queries() {
    let h = ready();
    let mut s = fmi2Status::fmi2OK;
    let status = unsafe { fmu_runtime::fmi2::get_status::<Toy>(h.component(), 0, &mut s) };
    assert_eq!(status, fmi2Error, "no asynchronous step is ever pending");
    let mut i = 0;
    assert_eq!(unsafe { fmu_runtime::fmi2::get_integer_status::<Toy>(h.component(), 0, &mut i) }, fmi2Error);
    assert_eq!(unsafe { fmu_runtime::fmi2::cancel_step::<Toy>(h.component()) }, fmi2Error);
    assert_eq!(h.terminate(), fmi2OK);
    assert_eq!(h.last_successful_time(), (fmi2OK, 0.0));
    assert_eq!(h.step(0.0, 0.1), fmi2Error);
}

#[test]
fn variable_table_is_consistent() {
    fmu_runtime::check_table::<Var>().unwrap();
    let xml = fmu_runtime::description::model_description::<Toy>();
    assert!(xml.contains(r#"<Unknown index="6" dependencies=""/>"#), "x has no direct feedthrough");
    assert!(xml.contains(r#"<Unknown index="7" dependencies="1 5"/>"#), "y depends on rate and flag");
    assert!(xml.contains(r#"<Unknown index="7" dependencies="1 2 5"/>"#), "initially also on gain");
    assert!(xml.contains(r#"providesDirectionalDerivative="true""#));
}
