//! What an integrator inside an importing tool needs from model exchange at its edges, on the toy model
//! (x' = -rate x): fmi2Discard where a trial step overflows and the calls to back off with (issue 23,
//! finding 6), FMU states past the stop time (finding 2), directional derivatives during initialization
//! (finding 5), and sets that change nothing in a state that forbids the change (issue 21, item 2). The
//! figures are the toy's equations worked by hand; each test was seen to fail before its fix.

use crate::toy;

use fmu_runtime::fmi2::fmi2Status::{self, *};
use fmu_runtime::fmi2::fmi2Type;
use fmu_testing::Harness;
use toy::{vr, Toy, Var};

fn continuous() -> Harness<Toy> {
    let h = Harness::<Toy>::model_exchange("toy");
    h.start_continuous_time();
    h
}

/// The messages logged since the last look at `status` or above.
fn logged_at_least(h: &Harness<Toy>, status: fmi2Status) -> Vec<String> {
    h.take_log().into_iter().filter(|l| l.status >= status).map(|l| l.message).collect()
}

/// Finding 6: states that overflow the derivatives are a trial step too large, fmi2Discard (FMI 2.0
/// §2.1.3, model exchange: "perform a smaller step size and evaluate the model equations again"), and the
/// calls an integrator backs off with still answer: the states it set, gets that need no evaluation.
#[test]
fn an_overflowing_trial_step_is_discarded_and_the_integrator_backs_off() {
    let h = continuous();
    assert_eq!(h.set_real(&[vr(Var::Rate)], &[10.0]), fmi2OK);
    assert_eq!(h.set_states(&[1.7e308]), fmi2OK);
    // der(x) = -rate x = -1.7e309: past the largest double.
    let (status, dx) = h.get_derivatives(1);
    assert_eq!(status, fmi2Discard, "handed out {dx:?}");
    let messages = logged_at_least(&h, fmi2Discard);
    assert_eq!(messages.len(), 1, "{messages:?}");
    assert!(messages[0].starts_with("fmi2GetDerivatives: der(x) = -inf is not a finite number"), "{messages:?}");
    assert_eq!(h.get_real(&[vr(Var::Y)]).0, fmi2Discard, "an output evaluates with the derivatives");
    assert_eq!(h.directional_derivative(&[vr(Var::DerX)], &[vr(Var::X)], &[1.0]).0, fmi2Discard);
    h.take_log();
    // What an integrator reads to back off needs no evaluation, and answers.
    assert_eq!(h.get_states(1), (fmi2OK, vec![1.7e308]), "the states it set");
    assert_eq!(h.get_real(&[]), (fmi2OK, vec![]), "a get of nothing");
    assert_eq!(h.get_event_indicators(0), (fmi2OK, vec![]), "no event indicators to compute");
    assert_eq!(h.get_real(&[vr(Var::Rate), vr(Var::Gain)]), (fmi2OK, vec![10.0, 2.0]), "inputs and parameters");
    assert_eq!(h.get_nominals(1), (fmi2OK, vec![1.0]));
    let (status, saved) = h.get_state();
    assert_eq!(status, fmi2OK);
    assert_eq!(logged_at_least(&h, fmi2Warning), Vec::<String>::new());
    // A smaller step: finite states, and everything answers again.
    assert_eq!(h.set_states(&[1.0]), fmi2OK);
    assert_eq!(h.get_derivatives(1), (fmi2OK, vec![-10.0]));
    // The state taken in between restores, and is as discarded as it was.
    assert_eq!(h.set_state(saved), fmi2OK);
    assert_eq!(h.get_states(1), (fmi2OK, vec![1.7e308]));
    assert_eq!(h.get_derivatives(1).0, fmi2Discard);
    // During initialization the same overflow is the importer's setting, not a step: fmi2Error.
    let init = Harness::<Toy>::model_exchange("init");
    init.setup(0.0, None);
    init.enter_initialization();
    assert_eq!(init.set_real(&[vr(Var::Start), vr(Var::Rate)], &[1.7e308, 10.0]), fmi2OK);
    assert_eq!(init.get_real(&[vr(Var::DerX)]).0, fmi2Error);
    assert_eq!(init.exit_initialization(), fmi2Error);
}

/// Finding 2: fmi2SetTime is not held to stopTime (an integrator evaluates past the end and interpolates
/// back), so a state taken there is one the FMU reached; serialized, it must read back.
#[test]
fn a_state_past_the_stop_time_reads_back() {
    let h = Harness::<Toy>::model_exchange("toy");
    h.initialize_until(Some(1.0));
    h.new_discrete_states();
    h.enter_continuous_time_mode();
    assert_eq!(h.set_time(2.0), fmi2OK);
    assert_eq!(h.set_states(&[0.25]), fmi2OK);
    let (_, state) = h.get_state();
    let (status, bytes) = h.serialize(state);
    assert_eq!(status, fmi2OK);
    let (status, copy) = h.deserialize(&bytes);
    assert_eq!(status, fmi2OK, "{:?}", h.take_log());
    let other = Harness::<Toy>::model_exchange("other");
    let (status, moved) = other.deserialize(&bytes);
    assert_eq!(status, fmi2OK);
    assert_eq!(other.set_state(moved), fmi2OK);
    assert_eq!(other.get_states(1), (fmi2OK, vec![0.25]));
    // The time came back too: the next tick after t = 2 is 2.5.
    assert_eq!(other.enter_event_mode(), fmi2OK);
    assert_eq!(other.new_discrete_states().1.nextEventTime, 2.5);
    // A co-simulation state past its stop time is still refused: no fmi2DoStep ends there.
    let cs = Harness::<Toy>::new("cs");
    cs.initialize_until(Some(1.0));
    let (_, cs_state) = cs.get_state();
    let (_, mut blob) = cs.serialize(cs_state);
    let time_at = 16 + u32::from_le_bytes(blob[12..16].try_into().unwrap()) as usize + 3;
    blob[time_at..time_at + 8].copy_from_slice(&2.0f64.to_le_bytes());
    let body = blob.len() - 4;
    let crc = crc32fast::hash(&blob[..body]).to_le_bytes();
    blob[body..].copy_from_slice(&crc);
    assert_eq!(cs.deserialize(&blob).0, fmi2Error);
    let messages = logged_at_least(&cs, fmi2Error);
    assert!(messages[0].contains("time = 2.0 is past stopTime = 1.0"), "{messages:?}");
    for (harness, s) in [(&h, state), (&h, copy), (&other, moved), (&cs, cs_state)] {
        assert_eq!(harness.free_state(s), fmi2OK);
    }
}

/// Finding 5: during initialization the knowns of a directional derivative are what ModelStructure's
/// InitialUnknowns depend on (FMI 2.0 §2.1.9), the exact parameters included: x = x_start gives
/// d x/d x_start = 1 and d der(x)/d x_start = -rate; y = gain rate gives d y/d gain = rate. A pair the
/// declarations say is independent is 0; outside initialization a parameter is no known.
#[test]
fn directional_derivatives_during_initialization_take_the_initial_dependencies() {
    // der(x) is an unknown of model exchange only.
    for (interface, n) in [(fmi2Type::fmi2ModelExchange, 3), (fmi2Type::fmi2CoSimulation, 2)] {
        let h = Harness::<Toy>::with_interface("toy", interface);
        h.setup(0.0, None);
        h.enter_initialization();
        assert_eq!(h.set_real(&[vr(Var::Rate), vr(Var::Start)], &[3.0, 2.0]), fmi2OK);
        let u = &[vr(Var::X), vr(Var::Y), vr(Var::DerX)][..n];
        let k = [vr(Var::Start), vr(Var::Gain), vr(Var::Rate)];
        let (status, d) = h.directional_derivative(u, &k[..1], &[1.0]);
        assert_eq!(status, fmi2OK, "{interface:?}: {:?}", h.take_log());
        assert_eq!(d, [1.0, 0.0, -3.0][..n], "{interface:?}: d(x, y, der(x))/d x_start");
        assert_eq!(h.directional_derivative(u, &k[1..2], &[1.0]), (fmi2OK, [0.0, 3.0, 0.0][..n].to_vec()), "d/d gain");
        assert_eq!(h.directional_derivative(u, &k, &[1.0, 1.0, 1.0]), (fmi2OK, [1.0, 5.0, -5.0][..n].to_vec()));
        // No dependency on a local, and on no parameter once initialization is over.
        assert_eq!(h.directional_derivative(&u[..1], &[vr(Var::Stamp)], &[1.0]).0, fmi2Error);
        h.take_log();
        assert_eq!(h.exit_initialization(), fmi2OK);
        assert_eq!(h.directional_derivative(&u[..1], &k[..1], &[1.0]).0, fmi2Error);
        let messages = logged_at_least(&h, fmi2Error);
        assert!(messages[0].contains("x_start is not an input"), "{interface:?}: {messages:?}");
    }
}

/// Issue 21, item 2: a set that the state forbids but that changes nothing (the value the variable
/// already holds) is fmi2OK, silent, and changes nothing: OMSimulator sets every connected input after
/// the event iteration, the Boolean ones included. A different value is refused as before, naming the
/// rule.
#[test]
fn a_set_that_changes_nothing_is_accepted_where_a_change_is_not() {
    let h = continuous();
    h.take_log();
    // flag (a Boolean input), gain (a tunable parameter) and mode (a tunable Integer) change only at
    // events; x_start (a fixed parameter) never after initialization.
    assert_eq!(h.set_boolean(&[vr(Var::Flag)], &[true]), fmi2OK);
    assert_eq!(h.set_real(&[vr(Var::Gain), vr(Var::Start)], &[2.0, 1.0]), fmi2OK);
    assert_eq!(h.set_integer(&[vr(Var::Mode)], &[0]), fmi2OK);
    assert_eq!(h.set_real(&[vr(Var::Rate), vr(Var::Gain)], &[3.0, 2.0]), fmi2OK, "with a continuous input");
    assert_eq!(logged_at_least(&h, fmi2Warning), Vec::<String>::new());
    assert_eq!(h.get_derivatives(1), (fmi2OK, vec![-3.0]));
    type Case<'a> = (&'a str, Box<dyn Fn() -> fmi2Status + 'a>, &'a str);
    let refused: [Case; 5] = [
        (
            "a Boolean input",
            Box::new(|| h.set_boolean(&[vr(Var::Flag)], &[false])),
            "fmi2SetBoolean: flag = false cannot be set in continuous-time mode",
        ),
        ("a tunable Integer", Box::new(|| h.set_integer(&[vr(Var::Mode)], &[1])), "fmi2SetInteger: mode = 1 cannot"),
        (
            "a fixed parameter",
            Box::new(|| h.set_real(&[vr(Var::Start)], &[1.5])),
            "fmi2SetReal: x_start is a fixed parameter",
        ),
        (
            "one changed among unchanged",
            Box::new(|| h.set_real(&[vr(Var::Rate), vr(Var::Gain)], &[4.0, 2.5])),
            "fmi2SetReal: gain = 2.5 cannot be set in continuous-time mode",
        ),
        (
            "an output, even unchanged",
            Box::new(|| h.set_real(&[vr(Var::Y)], &[6.0])),
            "fmi2SetReal: y cannot be set: its causality is output",
        ),
    ];
    for (case, call, expected) in refused {
        assert_eq!(call(), fmi2Error, "{case}");
        let messages = logged_at_least(&h, fmi2Error);
        assert!(messages.len() == 1 && messages[0].starts_with(expected), "{case}: {messages:?}");
    }
    assert_eq!(h.reals(&[vr(Var::Rate), vr(Var::Gain), vr(Var::Y)]), vec![3.0, 2.0, 6.0], "nothing changed");
    // After initialization, in event mode and in co-simulation, a fixed parameter is held the same way.
    assert_eq!(h.enter_event_mode(), fmi2OK);
    assert_eq!(h.set_real(&[vr(Var::Start)], &[1.0]), fmi2OK);
    assert_eq!(h.set_real(&[vr(Var::Start)], &[3.0]), fmi2Error);
    let cs = Harness::<Toy>::new("cs");
    cs.initialize();
    assert_eq!(cs.set_real(&[vr(Var::Start)], &[1.0]), fmi2OK);
    assert_eq!(cs.set_real(&[vr(Var::Start)], &[-1.0]), fmi2Error);
    assert_eq!(cs.reals(&[vr(Var::Start)]), vec![1.0]);
}
