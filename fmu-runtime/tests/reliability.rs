//! What a hostile or careless importer can do, on the toy model: each test is one finding of issue 14
//! (docs/reliability.md) and fails without its fix.

use crate::toy;

use fmu_runtime::fmi2 as ffi;
use fmu_runtime::fmi2::fmi2Status::{self, *};
use fmu_testing::Harness;
use toy::{vr, Toy, Var};

fn ready() -> Harness<Toy> {
    let h = Harness::<Toy>::new("toy");
    h.initialize();
    h
}

/// The one message the last call logged, with its status.
fn only_message(h: &Harness<Toy>, status: fmi2Status) -> String {
    let log = h.take_log();
    let lines: Vec<_> = log.iter().filter(|l| l.status == status).collect();
    assert_eq!(lines.len(), 1, "expected one {status:?} message: {log:?}");
    lines[0].message.clone()
}

/// Finding 2: selecting categories (here only logAll) must not silence the messages of non-OK statuses.
#[test]
fn errors_are_logged_whatever_the_categories() {
    let h = ready();
    assert_eq!(h.set_debug_logging(true, &["logAll"]), fmi2OK);
    assert_eq!(h.set_real(&[vr(Var::Rate)], &[11.0]), fmi2Error);
    assert!(only_message(&h, fmi2Error).contains("rate = 11.0 is outside its range"));
    h.set_integer(&[vr(Var::Mode)], &[1]);
    assert_eq!(h.step(0.0, 0.1), fmi2Discard);
    assert!(only_message(&h, fmi2Discard).contains("x became NaN"));
    // Debug logging off and only logStatusError chosen: warnings and discards still come.
    let h = ready();
    assert_eq!(h.set_debug_logging(false, &["logStatusError"]), fmi2OK);
    h.set_integer(&[vr(Var::Mode)], &[1]);
    assert_eq!(h.step(0.0, 0.1), fmi2Discard);
    assert!(only_message(&h, fmi2Discard).contains("x became NaN"));
}

/// Finding 3: the tolerance on currentCommunicationPoint is relative to the FMU's time only; a large step
/// must not widen it (it was 1e-9 max(|time|, h): doStep(0.5, 1e9) at time 0 jumped to 1e9 + 0.5).
#[test]
fn communication_point_tolerance_does_not_grow_with_the_step() {
    let h = ready();
    for (t, step) in [(0.5, 1e9), (5e-6, 1e4), (1e-300, 1.0)] {
        assert_eq!(h.step(t, step), fmi2Error, "doStep({t}, {step}) at time 0");
        assert!(only_message(&h, fmi2Error).contains("does not match the FMU's time 0.0"));
        assert_eq!(h.last_successful_time(), (fmi2OK, 0.0));
    }
    // Rounding in an importer's sum of steps is still tolerated: 1e-9 relative to the time.
    assert_eq!(h.step(0.0, 1.0), fmi2OK);
    assert_eq!(h.step(1.0 + 9e-10, 1.0), fmi2OK);
    assert_eq!(h.step(2.0 + 3e-9, 1.0), fmi2Error, "3e-9 off at time 2: beyond 1e-9 * 2");
}

/// Finding 5: a step below the resolution of t leaves time where it is; it is refused, not accepted as OK.
#[test]
fn a_step_that_cannot_advance_time_is_refused() {
    for start in [1e15, 1e16, -1e17] {
        let h = Harness::<Toy>::new("toy");
        assert_eq!(h.setup(start, None), fmi2OK);
        h.enter_initialization();
        h.exit_initialization();
        let x = h.reals(&[vr(Var::X)]);
        assert_eq!(h.step(start, 1e-3), fmi2Error, "start {start}");
        let message = only_message(&h, fmi2Error);
        assert!(message.contains("does not advance"), "{message}");
        assert_eq!(h.reals(&[vr(Var::X)]), x);
        assert_eq!(h.last_successful_time(), (fmi2OK, start));
        // A step the time can resolve goes on.
        assert_eq!(h.step(start, 64.0), fmi2OK);
        assert_eq!(h.last_successful_time(), (fmi2OK, start + 64.0));
    }
}

/// Finding 6 (the runtime's part): an output that is not finite, or outside its declared range, is never
/// returned with fmi2OK. y = gain rate overflows for gain = 1e308, rate = 10.
#[test]
fn a_non_finite_output_is_an_error_not_ok() {
    let h = ready();
    let y_before = h.reals(&[vr(Var::Y)]);
    assert_eq!(h.set_real(&[vr(Var::Gain), vr(Var::Rate)], &[1e308, 10.0]), fmi2OK);
    let (status, y) = h.get_real(&[vr(Var::Y)]);
    assert_eq!(status, fmi2Error, "y = {y:?}");
    assert!(y[0].is_nan(), "nothing written on error: {y:?}");
    let message = only_message(&h, fmi2Error);
    assert!(message.starts_with("fmi2GetReal: y = inf is not a finite number"), "{message}");
    // The refusal kept the last valid outputs: a state taken now restores, and sane inputs go on.
    let (_, state) = h.get_state();
    let (status, bytes) = h.serialize(state);
    assert_eq!(status, fmi2OK);
    assert_eq!(h.deserialize(&bytes).0, fmi2OK, "{:?}", h.take_log());
    assert_eq!(h.set_real(&[vr(Var::Gain)], &[2.0]), fmi2OK);
    assert_eq!(h.reals(&[vr(Var::Y)]), vec![20.0]);
    assert_ne!(y_before, vec![20.0]);
    assert_eq!(h.step(0.0, 0.1), fmi2OK);
    // A directional derivative that overflows is refused too: dy/drate = gain = 1e308, times 10.
    h.set_real(&[vr(Var::Gain), vr(Var::Rate)], &[1e308, 0.0]);
    let (status, d) = h.directional_derivative(&[vr(Var::Y)], &[vr(Var::Rate)], &[10.0]);
    assert_eq!(status, fmi2Error, "{d:?}");
    assert!(only_message(&h, fmi2Error).contains("dvUnknown for y = inf is not a finite number"));
}

/// Finding 7: fmi2Reset goes back to the instance as fmi2Instantiate made it, logging settings included.
#[test]
fn reset_restores_the_logging_settings() {
    let h = ready();
    assert_eq!(h.set_debug_logging(true, &[]), fmi2OK);
    h.step(0.0, 0.1);
    assert!(!h.take_log().is_empty(), "debug logging is on");
    assert_eq!(h.reset(), fmi2OK);
    h.take_log();
    h.initialize();
    h.step(0.0, 0.1);
    assert!(h.take_log().is_empty(), "after reset, debug logging is off again as at fmi2Instantiate");
}

/// Finding 8: a logger callback that calls back into the instance (here fmi2Terminate during the doStep
/// trace) is refused with a message; the step it interrupted finishes on an instance still stepping.
#[test]
fn a_call_from_inside_the_logger_is_refused() {
    let h = ready();
    h.set_debug_logging(true, &[]);
    let answers = std::sync::Arc::new(std::sync::Mutex::new(vec![]));
    let seen = answers.clone();
    h.on_log(move |c, line| {
        if line.message.starts_with("doStep") && seen.lock().unwrap().is_empty() {
            let status = unsafe { ffi::terminate::<Toy>(c) };
            seen.lock().unwrap().push(status);
        }
    });
    assert_eq!(h.step(0.0, 0.1), fmi2OK);
    assert_eq!(*answers.lock().unwrap(), vec![fmi2Error]);
    let message = only_message(&h, fmi2Error);
    assert!(message.starts_with("fmi2Terminate: refused while fmi2DoStep is running"), "{message}");
    assert_eq!(h.step(0.1, 0.1), fmi2OK, "the instance was not terminated");
}

/// Finding 8: a logger that answers every message with another call does not recurse without end.
#[test]
fn a_logger_that_calls_back_on_every_message_terminates() {
    let h = ready();
    h.on_log(|c, _| {
        unsafe { ffi::terminate::<Toy>(c) };
    });
    assert_eq!(h.set_real(&[vr(Var::Rate)], &[11.0]), fmi2Error);
    assert_eq!(h.step(0.0, 0.1), fmi2OK);
}

/// Finding 8: a refused fmi2GetDirectionalDerivative changes nothing, not even the cached outputs.
#[test]
fn a_refused_directional_derivative_changes_nothing() {
    let h = Harness::<Toy>::new("toy");
    h.setup(0.0, None);
    h.enter_initialization();
    h.set_real(&[vr(Var::Start)], &[3.0]);
    let blob = |h: &Harness<Toy>| {
        let (_, state) = h.get_state();
        let bytes = h.serialize(state).1;
        h.free_state(state);
        bytes
    };
    h.set_boolean(&[vr(Var::Flag)], &[false]);
    let before = blob(&h);
    // dx/drate is available, dy/drate is not while flag is off: the refusal comes after the outputs were
    // brought up to date (x from x_start).
    let (status, _) = h.directional_derivative(&[vr(Var::X), vr(Var::Y)], &[vr(Var::Rate)], &[1.0]);
    assert_eq!(status, fmi2Error);
    assert!(only_message(&h, fmi2Error).contains("dy/drate is not available"));
    assert_eq!(blob(&h), before, "the refused call refreshed the cached outputs");
}

/// Finding 8: huge numbers are shown in their short form (1e300, not 301 digits).
#[test]
fn huge_numbers_are_short_in_messages() {
    let h = Harness::<Toy>::new("toy");
    h.setup(0.0, Some(1.0));
    h.enter_initialization();
    h.exit_initialization();
    assert_eq!(h.step(0.0, 1e300), fmi2Error);
    let message = only_message(&h, fmi2Error);
    assert!(message.contains("by 1e300 goes past stopTime = 1.0"), "{message}");
    assert!(message.len() < 120, "{message}");
}

/// fmi2CancelStep: the standard allows it only while an asynchronous fmi2DoStep is pending; this FMU's
/// steps are synchronous and bounded, so it is refused, and the message says why.
#[test]
fn cancel_step_is_refused_and_explained() {
    let h = ready();
    assert_eq!(unsafe { ffi::cancel_step::<Toy>(h.component()) }, fmi2Error);
    let message = only_message(&h, fmi2Error);
    assert!(message.contains("no asynchronous step is pending"), "{message}");
}

/// Finding 8: a freed instance's slot is not reachable from its logger mid-call (fmi2FreeInstance from the
/// logger callback is refused, the call it interrupted finishes).
#[test]
fn free_instance_from_inside_the_logger_is_refused() {
    let h = ready();
    h.on_log(|c, _| ffi::free_instance::<Toy>(c));
    assert_eq!(h.set_real(&[vr(Var::Rate)], &[11.0]), fmi2Error);
    let log = h.take_log();
    assert!(log.iter().any(|l| l.message.starts_with("fmi2FreeInstance: refused while fmi2SetReal")), "{log:?}");
    assert_eq!(h.step(0.0, 0.1), fmi2OK);
}

mod restored_states {
    //! Finding 4: a serialized state is checked for its content as the setters check values, and refused
    //! as a whole otherwise.
    use super::*;

    /// Field offsets of the version-1 format (snapshot.rs).
    struct Layout {
        flags: usize,
        times: usize,
        values: usize,
    }

    fn layout(bytes: &[u8]) -> Layout {
        let guid = u32::from_le_bytes(bytes[12..16].try_into().unwrap()) as usize;
        let flags = 16 + guid;
        Layout { flags, times: flags + 3, values: flags + 3 + 24 + 4 }
    }

    fn seal(mut bytes: Vec<u8>) -> Vec<u8> {
        let body = bytes.len() - 4;
        let crc = crc32fast::hash(&bytes[..body]).to_le_bytes();
        bytes[body..].copy_from_slice(&crc);
        bytes
    }

    fn with_value(bytes: &[u8], var: Var, x: f64) -> Vec<u8> {
        let mut b = bytes.to_vec();
        let at = layout(bytes).values + 8 * vr(var) as usize;
        b[at..at + 8].copy_from_slice(&x.to_le_bytes());
        seal(b)
    }

    fn with_time(bytes: &[u8], which: usize, x: f64) -> Vec<u8> {
        let mut b = bytes.to_vec();
        let at = layout(bytes).times + 8 * which;
        b[at..at + 8].copy_from_slice(&x.to_le_bytes());
        seal(b)
    }

    fn with_flag(bytes: &[u8], which: usize, x: u8) -> Vec<u8> {
        let mut b = bytes.to_vec();
        b[layout(bytes).flags + which] = x;
        seal(b)
    }

    /// A stepped instance with a stop time, and its state's bytes.
    fn blob() -> (Harness<Toy>, Vec<u8>) {
        let h = Harness::<Toy>::new("toy");
        h.setup(0.0, Some(10.0));
        h.enter_initialization();
        h.exit_initialization();
        h.step(0.0, 0.5);
        let (_, state) = h.get_state();
        let (_, bytes) = h.serialize(state);
        h.free_state(state);
        (h, bytes)
    }

    #[test]
    fn a_blob_with_a_valid_checksum_and_bad_content_is_refused() {
        let (h, bytes) = blob();
        assert_eq!(h.deserialize(&seal(bytes.clone())).0, fmi2OK, "the untouched blob is accepted");
        h.take_log();
        let cases = [
            ("input out of range", with_value(&bytes, Var::Rate, 11.0), "rate = 11.0 is outside its range"),
            ("input infinite", with_value(&bytes, Var::Rate, f64::INFINITY), "rate = inf is not a finite number"),
            ("parameter NaN", with_value(&bytes, Var::Gain, f64::NAN), "gain = NaN is not a finite number"),
            ("integer out of range", with_value(&bytes, Var::Mode, 5.0), "mode = 5 is outside its range [0, 2]"),
            ("integer not whole", with_value(&bytes, Var::Mode, 0.5), "mode = 0.5 is not an Integer"),
            ("boolean not 0/1", with_value(&bytes, Var::Flag, 2.0), "flag = 2.0 is not a Boolean"),
            ("output NaN", with_value(&bytes, Var::X, f64::NAN), "x = NaN is not a finite number"),
            ("time NaN", with_time(&bytes, 0, f64::NAN), "time = NaN"),
            ("time infinite", with_time(&bytes, 0, f64::INFINITY), "time = inf"),
            ("time before start", with_time(&bytes, 0, -1.0), "time = -1.0 is before startTime = 0.0"),
            ("time past stop", with_time(&bytes, 0, 11.0), "time = 11.0 is past stopTime = 10.0"),
            ("stop before start", with_time(&bytes, 1, 20.0), "stopTime = 10.0 must be finite and not before"),
            ("start NaN", with_time(&bytes, 1, f64::NAN), "startTime = NaN is not finite"),
            ("state Error", with_flag(&bytes, 0, fmu_runtime::core::State::Error as u8), "state Error"),
            ("state Fatal", with_flag(&bytes, 0, fmu_runtime::core::State::Fatal as u8), "state Fatal"),
            ("state code 99", with_flag(&bytes, 0, 99), "state code 99"),
            ("terminated flag 7", with_flag(&bytes, 1, 7), "terminated flag 7"),
            ("terminated while stepping", with_flag(&bytes, 1, 1), "terminated = true in state StepComplete"),
        ];
        for (case, blob, expected) in cases {
            let (status, state) = h.deserialize(&blob);
            assert_eq!(status, fmi2Error, "{case}");
            assert!(state.is_null(), "{case}");
            let message = only_message(&h, fmi2Error);
            assert!(message.contains("serialized FMU state refused"), "{case}: {message}");
            assert!(message.contains(expected), "{case}: {message:?} lacks {expected:?}");
        }
        assert_eq!(h.step(0.5, 0.5), fmi2OK, "the refusals changed nothing");
    }

    #[test]
    fn a_state_before_initialization_keeps_its_time_at_the_start() {
        let h = Harness::<Toy>::new("toy");
        h.setup(2.0, None);
        let (_, state) = h.get_state();
        let (_, bytes) = h.serialize(state);
        h.free_state(state);
        assert_eq!(h.deserialize(&bytes).0, fmi2OK);
        let (status, _) = h.deserialize(&with_time(&bytes, 0, 3.0));
        assert_eq!(status, fmi2Error);
        assert!(only_message(&h, fmi2Error).contains("time = 3.0 differs from startTime = 2.0 before"));
    }
}
