//! Model exchange through its C functions, on the toy model (x' = -rate x, time events every `tick`):
//! the state machine of FMI 2.0 §3.2.3, bad input, event iteration, FMU states, directional derivatives
//! and the XML. The figures are the toy's equations worked by hand.

use crate::toy;

use fmu_runtime::fmi2::fmi2Status::{self, *};
use fmu_runtime::fmi2::{fmi2False, fmi2True};
use fmu_testing::Harness;
use toy::{vr, Toy, Var};

fn last_error(h: &Harness<Toy>) -> String {
    let log = h.take_log();
    let line = log.last().unwrap_or_else(|| panic!("nothing was logged"));
    assert_eq!(line.category, "logStatusError");
    line.message.clone()
}

fn continuous() -> Harness<Toy> {
    let h = Harness::<Toy>::model_exchange("toy");
    h.start_continuous_time();
    h
}

#[test]
fn lifecycle_of_an_integrator() {
    let h = Harness::<Toy>::model_exchange("toy");
    assert_eq!(h.get_nominals(1), (fmi2OK, vec![1.0]), "nominals are known right after instantiation");
    h.initialize();
    // Initialization ends in event mode, where the first event iteration announces the first tick.
    let (status, info) = h.new_discrete_states();
    assert_eq!(status, fmi2OK);
    assert_eq!(info.newDiscreteStatesNeeded, fmi2False);
    assert_eq!(info.terminateSimulation, fmi2False);
    assert_eq!((info.nextEventTimeDefined, info.nextEventTime), (fmi2True, 0.5));
    assert_eq!(h.enter_continuous_time_mode(), fmi2OK);

    assert_eq!(h.get_states(1), (fmi2OK, vec![1.0]), "x starts at x_start");
    assert_eq!(h.get_derivatives(1), (fmi2OK, vec![-1.0]), "x' = -rate x with rate 1");
    assert_eq!(h.set_time(0.25), fmi2OK);
    assert_eq!(h.set_states(&[2.0]), fmi2OK);
    assert_eq!(h.set_real(&[vr(Var::Rate)], &[3.0]), fmi2OK, "a continuous input between events");
    assert_eq!(h.get_derivatives(1), (fmi2OK, vec![-6.0]));
    assert_eq!(h.reals(&[vr(Var::X), vr(Var::DerX)]), vec![2.0, -6.0], "the same values by fmi2GetReal");
    assert_eq!(h.get_event_indicators(0).0, fmi2OK);
    assert_eq!(h.completed_integrator_step(), (fmi2OK, false, false));

    // The time event: stop at it, iterate, go on to the next one.
    assert_eq!(h.set_time(0.5), fmi2OK);
    assert_eq!(h.enter_event_mode(), fmi2OK);
    let (status, info) = h.new_discrete_states();
    assert_eq!(status, fmi2OK);
    assert_eq!(info.nextEventTime, 1.0);
    assert_eq!(h.reals(&[vr(Var::Stamp)]), vec![0.5]);
    assert_eq!(h.enter_continuous_time_mode(), fmi2OK);
    assert_eq!(h.terminate(), fmi2OK);
    assert_eq!(h.get_states(1), (fmi2OK, vec![2.0]), "values stay readable after fmi2Terminate");
    assert_eq!(h.reset(), fmi2OK);
    h.initialize();
    assert_eq!(h.get_states(1), (fmi2OK, vec![1.0]), "reset returns to the start values");
}

/// Discrete values change at events only: continuous-time mode evaluates with the last event's.
#[test]
fn discrete_values_change_only_in_event_iterations() {
    let h = continuous();
    assert_eq!(h.reals(&[vr(Var::Stamp)]), vec![0.0]);
    assert_eq!(h.set_time(0.7), fmi2OK);
    assert_eq!(h.reals(&[vr(Var::Stamp)]), vec![0.0], "no event was iterated");
    assert_eq!(h.enter_event_mode(), fmi2OK);
    assert_eq!(h.reals(&[vr(Var::Stamp)]), vec![0.0], "entering event mode changes nothing yet");
    assert_eq!(h.new_discrete_states().0, fmi2OK);
    assert_eq!(h.reals(&[vr(Var::Stamp)]), vec![0.7]);
}

/// One checked evaluation for both interfaces (issue 23, finding 1): an event iteration whose outputs
/// come out non-finite is refused as a get is, with every calculated value put back (the discrete part
/// too), instead of marking them current and handing out der(x) = -inf with fmi2OK afterwards.
#[test]
fn the_event_iteration_refuses_what_it_cannot_compute() {
    let h = continuous();
    assert_eq!(h.set_real(&[vr(Var::Rate)], &[10.0]), fmi2OK);
    assert_eq!(h.set_time(0.7), fmi2OK);
    // der(x) = -rate x = -1.7e309: past the largest double.
    assert_eq!(h.set_states(&[1.7e308]), fmi2OK);
    assert_eq!(h.enter_event_mode(), fmi2OK);
    // fmi2Discard: the importer's integrator chose these states (issue 23, finding 6; tests/integrator.rs).
    assert_eq!(h.new_discrete_states().0, fmi2Discard);
    let log = h.take_log();
    let message = &log.last().unwrap().message;
    assert!(message.starts_with("fmi2NewDiscreteStates: der(x) = -inf is not a finite number"), "{message}");
    let (status, dx) = h.get_derivatives(1);
    assert_eq!(status, fmi2Discard, "handed out {dx:?}");
    h.take_log();
    // Back to finite states: the refused iteration left no stamp of t = 0.7 behind; a new one does.
    assert_eq!(h.enter_continuous_time_mode(), fmi2OK);
    assert_eq!(h.set_states(&[1.0]), fmi2OK);
    assert_eq!(h.reals(&[vr(Var::Stamp)]), vec![0.0]);
    assert_eq!(h.enter_event_mode(), fmi2OK);
    assert_eq!(h.new_discrete_states().0, fmi2OK);
    assert_eq!(h.reals(&[vr(Var::Stamp)]), vec![0.7]);
    assert_eq!(h.get_derivatives(1), (fmi2OK, vec![-10.0]));
}

/// Each call outside the states §3.2.3 allows it in is refused with fmi2Error, names the call and the
/// state, and leaves the instance where it was.
#[test]
fn wrong_state_matrix() {
    type Call<'a> = (&'a str, Box<dyn Fn(&Harness<Toy>) -> fmi2Status + 'a>);
    let calls: Vec<Call> = vec![
        ("fmi2SetTime", Box::new(|h| h.set_time(0.1))),
        ("fmi2SetContinuousStates", Box::new(|h| h.set_states(&[1.0]))),
        ("fmi2GetDerivatives", Box::new(|h| h.get_derivatives(1).0)),
        ("fmi2GetContinuousStates", Box::new(|h| h.get_states(1).0)),
        ("fmi2CompletedIntegratorStep", Box::new(|h| h.completed_integrator_step().0)),
        ("fmi2EnterEventMode", Box::new(|h| h.enter_event_mode())),
        ("fmi2NewDiscreteStates", Box::new(|h| h.new_discrete_states().0)),
        ("fmi2EnterContinuousTimeMode", Box::new(|h| h.enter_continuous_time_mode())),
        ("fmi2DoStep", Box::new(|h| h.step(0.0, 0.1))),
        // A set to the value flag holds: refused by the state table only where no set is allowed (a change
        // of flag in continuous-time mode is the variable rules' refusal: tests/integrator.rs).
        ("fmi2SetBoolean", Box::new(|h| h.set_boolean(&[vr(Var::Flag)], &[true]))),
        ("fmi2Terminate", Box::new(|h| h.terminate())),
    ];
    // (state, how to get there, the calls refused there)
    type Setup = fn(&Harness<Toy>);
    let states: [(&str, Setup, &[&str]); 4] = [
        (
            "Instantiated",
            |_| {},
            &[
                "fmi2SetTime",
                "fmi2SetContinuousStates",
                "fmi2GetDerivatives",
                "fmi2GetContinuousStates",
                "fmi2CompletedIntegratorStep",
                "fmi2EnterEventMode",
                "fmi2NewDiscreteStates",
                "fmi2EnterContinuousTimeMode",
                "fmi2DoStep",
                "fmi2Terminate",
            ],
        ),
        ("EventMode", |h| h.initialize(), &["fmi2SetContinuousStates", "fmi2CompletedIntegratorStep", "fmi2DoStep"]),
        (
            "ContinuousTimeMode",
            |h| {
                h.start_continuous_time();
            },
            &["fmi2NewDiscreteStates", "fmi2EnterContinuousTimeMode", "fmi2DoStep"],
        ),
        (
            "Terminated",
            |h| {
                h.start_continuous_time();
                h.terminate();
            },
            &[
                "fmi2SetTime",
                "fmi2SetContinuousStates",
                "fmi2CompletedIntegratorStep",
                "fmi2EnterEventMode",
                "fmi2NewDiscreteStates",
                "fmi2EnterContinuousTimeMode",
                "fmi2DoStep",
                "fmi2SetBoolean",
                "fmi2Terminate",
            ],
        ),
    ];
    for (state, setup, refused) in states {
        for (name, call) in &calls {
            let h = Harness::<Toy>::model_exchange("toy");
            setup(&h);
            h.take_log();
            let status = call(&h);
            if refused.contains(name) {
                assert_eq!(status, fmi2Error, "{name} in {state}");
                assert_eq!(last_error(&h), format!("{name}: not allowed in state {state}"));
            } else {
                assert_ne!(status, fmi2Error, "{name} in {state}: {:?}", h.take_log());
            }
        }
    }
    // A co-simulation instance has none of model exchange's calls.
    let cs = Harness::<Toy>::new("toy");
    cs.initialize();
    assert_eq!(cs.set_time(0.1), fmi2Error);
    assert_eq!(last_error(&cs), "fmi2SetTime: not allowed in state StepComplete");
    assert_eq!(cs.get_derivatives(1).0, fmi2Error);
}

/// Bad arguments: fmi2Error, a log line naming the call, the variable or array and the value, and
/// nothing changed.
#[test]
fn bad_input_matrix() {
    let h = continuous();
    h.set_time(0.2);
    h.set_states(&[3.0]);
    let snapshot = |h: &Harness<Toy>| (h.get_states(1), h.reals(&[vr(Var::Rate), vr(Var::Gain), vr(Var::Stamp)]));
    let before = snapshot(&h);
    type Case<'a> = (&'a str, Box<dyn Fn() -> fmi2Status + 'a>, &'a str);
    let cases: Vec<Case> = vec![
        (
            "states too long",
            Box::new(|| h.set_states(&[1.0, 2.0])),
            "fmi2SetContinuousStates: nx = 2, the model has 1 continuous states",
        ),
        ("NaN state", Box::new(|| h.set_states(&[f64::NAN])), "fmi2SetContinuousStates: x[0] (x) = NaN is not finite"),
        ("infinite state", Box::new(|| h.set_states(&[f64::NEG_INFINITY])), "x[0] (x) = -inf is not finite"),
        (
            "NULL states",
            Box::new(|| unsafe { fmu_runtime::fmi2::set_continuous_states::<Toy>(h.component(), std::ptr::null(), 1) }),
            "fmi2SetContinuousStates: x[] is NULL",
        ),
        (
            "NULL derivatives",
            Box::new(|| unsafe { fmu_runtime::fmi2::get_derivatives::<Toy>(h.component(), std::ptr::null_mut(), 1) }),
            "fmi2GetDerivatives: derivatives[] is NULL",
        ),
        (
            "NULL event info",
            Box::new(|| unsafe {
                h.enter_event_mode();
                fmu_runtime::fmi2::new_discrete_states::<Toy>(h.component(), std::ptr::null_mut())
            }),
            "fmi2NewDiscreteStates: fmi2EventInfo is NULL",
        ),
        ("derivatives too short", Box::new(|| h.get_derivatives(0).0), "fmi2GetDerivatives: nx = 0, the model has 1"),
        ("states read too long", Box::new(|| h.get_states(3).0), "fmi2GetContinuousStates: nx = 3"),
        (
            "indicators",
            Box::new(|| h.get_event_indicators(1).0),
            "fmi2GetEventIndicators: ni = 1, the model has 0 event indicators",
        ),
        ("nominals", Box::new(|| h.get_nominals(2).0), "fmi2GetNominalsOfContinuousStates: nx = 2"),
        ("NaN time", Box::new(|| h.set_time(f64::NAN)), "fmi2SetTime: time = NaN is not finite"),
        ("time before start", Box::new(|| h.set_time(-1.0)), "fmi2SetTime: time = -1.0 is before startTime = 0.0"),
        (
            "tunable between events",
            Box::new(|| {
                h.enter_continuous_time_mode();
                h.set_real(&[vr(Var::Gain)], &[3.0])
            }),
            "fmi2SetReal: gain = 3.0 cannot be set in continuous-time mode",
        ),
        (
            "fixed parameter",
            Box::new(|| h.set_real(&[vr(Var::Start)], &[2.0])),
            "fmi2SetReal: x_start is a fixed parameter",
        ),
        (
            "state as a variable",
            Box::new(|| h.set_real(&[vr(Var::X)], &[2.0])),
            "fmi2SetReal: x cannot be set: its causality is output",
        ),
        (
            "derivative",
            Box::new(|| h.set_real(&[vr(Var::DerX)], &[2.0])),
            "der(x) cannot be set: its causality is local",
        ),
        (
            "NaN input",
            Box::new(|| h.set_real(&[vr(Var::Rate)], &[f64::NAN])),
            "fmi2SetReal: rate = NaN is not a finite number",
        ),
    ];
    for (case, call, expected) in cases {
        assert_eq!(call(), fmi2Error, "{case}");
        let message = last_error(&h);
        assert!(message.contains(expected), "{case}: {message:?} lacks {expected:?}");
        assert_eq!(snapshot(&h), before, "{case} changed a value");
    }
    // Still usable: the tunable parameter goes in at the next event.
    assert_eq!(h.enter_event_mode(), fmi2OK);
    assert_eq!(h.set_real(&[vr(Var::Gain)], &[3.0]), fmi2OK);
    assert_eq!(h.reals(&[vr(Var::Y)]), vec![3.0]);
}

#[test]
fn fmu_state_in_continuous_time_mode() {
    let h = continuous();
    h.set_time(0.3);
    h.set_states(&[0.75]);
    let (status, saved) = h.get_state();
    assert_eq!(status, fmi2OK);
    let (_, bytes) = h.serialize(saved);
    // Go on past an event, then come back.
    h.set_time(0.5);
    h.enter_event_mode();
    h.new_discrete_states();
    h.enter_continuous_time_mode();
    h.set_states(&[0.1]);
    assert_eq!(h.set_state(saved), fmi2OK);
    assert_eq!(h.get_states(1), (fmi2OK, vec![0.75]));
    assert_eq!(h.get_derivatives(1), (fmi2OK, vec![-0.75]));
    assert_eq!(h.reals(&[vr(Var::Stamp)]), vec![0.0], "the discrete values of the saved instant");
    assert_eq!(h.set_states(&[0.5]), fmi2OK, "restored in continuous-time mode");
    assert_eq!(h.completed_integrator_step().0, fmi2OK);
    // The time comes back too: the next event iteration reports the tick after 0.3.
    h.enter_event_mode();
    assert_eq!(h.new_discrete_states().1.nextEventTime, 0.5);

    // Serialized, and into another model exchange instance.
    let other = Harness::<Toy>::model_exchange("other");
    let (status, copy) = other.deserialize(&bytes);
    assert_eq!(status, fmi2OK);
    assert_eq!(other.set_state(copy), fmi2OK);
    assert_eq!(other.get_states(1), (fmi2OK, vec![0.75]));
    assert_eq!(other.set_states(&[1.0]), fmi2OK, "in continuous-time mode like the original");

    // A co-simulation instance's state does not fit a model exchange instance, nor the reverse.
    let cs = Harness::<Toy>::new("cs");
    cs.initialize();
    let (_, cs_state) = cs.get_state();
    let (_, cs_bytes) = cs.serialize(cs_state);
    let (status, foreign) = other.deserialize(&cs_bytes);
    assert_eq!(status, fmi2OK, "the blob itself is sound");
    assert_eq!(other.set_state(foreign), fmi2Error);
    assert!(last_error(&other).contains("FMUstate is in state StepComplete"));
    assert_eq!(other.get_states(1), (fmi2OK, vec![1.0]), "the refused restore changed nothing");
    let (_, me_in_cs) = cs.deserialize(&bytes);
    assert_eq!(cs.set_state(me_in_cs), fmi2Error);
    for (harness, state) in [(&h, saved), (&other, copy), (&other, foreign), (&cs, cs_state), (&cs, me_in_cs)] {
        assert_eq!(harness.free_state(state), fmi2OK);
    }
}

#[test]
fn directional_derivatives_of_the_derivatives() {
    let h = continuous();
    h.set_real(&[vr(Var::Rate)], &[2.0]);
    h.set_states(&[3.0]);
    // d der(x) = -rate dx - x drate.
    let (status, d) = h.directional_derivative(&[vr(Var::DerX)], &[vr(Var::X), vr(Var::Rate)], &[1.0, 0.5]);
    assert_eq!((status, d), (fmi2OK, vec![-2.0 - 3.0 * 0.5]));
    let (status, d) = h.directional_derivative(&[vr(Var::X)], &[vr(Var::X)], &[1.0]);
    assert_eq!((status, d), (fmi2OK, vec![1.0]));
    let (status, _) = h.directional_derivative(&[vr(Var::Stamp)], &[vr(Var::X)], &[1.0]);
    assert_eq!(status, fmi2Error);
    assert!(last_error(&h).contains("stamp is not an output or a state derivative"));
    // Co-simulation has no states among its knowns.
    let cs = Harness::<Toy>::new("cs");
    cs.initialize();
    assert_eq!(cs.directional_derivative(&[vr(Var::Y)], &[vr(Var::X)], &[1.0]).0, fmi2Error);
    assert!(last_error(&cs).contains("x is not an input"));
    assert_eq!(cs.directional_derivative(&[vr(Var::DerX)], &[vr(Var::Rate)], &[1.0]).0, fmi2Error);
}

/// An explicit Euler integrator through the C functions reproduces x(t) = exp(-rate t) to its order,
/// stopping at every announced time event: what an importer does.
#[test]
fn an_integrator_loop_over_time_events() {
    let h = continuous();
    let (mut t, dt, stop) = (0.0f64, 1e-4f64, 2.0);
    let mut next_event = 0.5;
    let mut events = vec![];
    while t < stop {
        // Land on the event exactly, as an integrator that stops at it does.
        let t_next = (t + dt).min(next_event);
        let step = t_next - t;
        let (_, x) = h.get_states(1);
        let (_, dx) = h.get_derivatives(1);
        t = t_next;
        assert_eq!(h.set_time(t), fmi2OK);
        assert_eq!(h.set_states(&[x[0] + step * dx[0]]), fmi2OK);
        assert_eq!(h.completed_integrator_step(), (fmi2OK, false, false));
        if t == next_event {
            h.enter_event_mode();
            let (_, info) = h.new_discrete_states();
            events.push(h.reals(&[vr(Var::Stamp)])[0]);
            next_event = info.nextEventTime;
            h.enter_continuous_time_mode();
        }
    }
    let x = h.get_states(1).1[0];
    // Euler's global error for x' = -x: about t exp(-t) dt / 2 = 2.7e-5 at t = 2.
    assert!((x - (-2.0f64).exp()).abs() < 3e-5, "{x}");
    assert!((x - (-2.0f64).exp()).abs() > 1e-6, "Euler is not exact: the loop ran");
    assert_eq!(events.len(), 4);
    for (e, expected) in events.iter().zip([0.5, 1.0, 1.5, 2.0]) {
        assert!((e - expected).abs() < 1e-12, "{events:?}");
    }
}

#[test]
fn description_declares_both_interfaces() {
    let xml = fmu_runtime::description::model_description::<Toy>();
    assert!(xml.contains(r#"<ModelExchange modelIdentifier="Toy""#), "{xml}");
    assert!(xml.contains(r#"<CoSimulation modelIdentifier="Toy""#));
    // der(x) is variable 8, the derivative of x (6); it depends on rate (1) and x, initially on x_start (3).
    assert!(xml.contains(r#"<ScalarVariable name="der(x)" valueReference="7" causality="local" variability="continuous" initial="calculated">"#), "{xml}");
    assert!(xml.contains(r#"<Real derivative="6"/>"#));
    assert!(
        xml.contains("<Derivatives>\n      <Unknown index=\"8\" dependencies=\"1 6\"/>\n    </Derivatives>"),
        "{xml}"
    );
    assert!(xml.contains(r#"<Unknown index="8" dependencies="1 3"/>"#), "initially on rate and x_start");
    assert!(xml.contains(r#"numberOfEventIndicators="0""#));
}
