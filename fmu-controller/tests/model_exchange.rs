//! The controller under a hostile model exchange importer and far from the attractor: the reproducers of
//! issue 23 (findings 1, 2, 4 and 5) and issue 21 (item 2). The references restate the law of
//! docs/math.md: e = s - m, u = [0, zm e1 + xs e3, -ym e1 - xs e2] + (k . e) [1, 1, 1].

use fmu_controller::{gains, SyncController as C, Var};
use fmu_runtime::fmi2::fmi2Status::*;
use fmu_testing::Harness;

const STATES: [Var; 6] = [Var::Xm, Var::Ym, Var::Zm, Var::Xs, Var::Ys, Var::Zs];
const U: [u32; 3] = [Var::U1 as u32, Var::U2 as u32, Var::U3 as u32];

fn vrs<const N: usize>(vars: [Var; N]) -> [u32; N] {
    vars.map(|v| v as u32)
}

fn event_mode(stop: Option<f64>) -> Harness<C> {
    let c = Harness::<C>::model_exchange("controller");
    c.initialize_until(stop);
    c
}

/// Finding 1: xm = -1.7e308 makes u1 = k1 e1 overflow; the event iteration is discarded and no getter
/// hands out [inf, nan, nan, -inf] with fmi2OK. An FMU state taken afterwards reads back.
#[test]
fn an_overflowing_input_gives_no_output_with_ok_after_the_event_iteration() {
    let c = event_mode(None);
    assert_eq!(c.set_real(&[Var::Xm as u32], &[-1.7e308]), fmi2OK);
    assert_eq!(c.new_discrete_states().0, fmi2Discard);
    let (status, u) = c.get_real(&[U[0], U[1], U[2], Var::ENorm as u32]);
    assert_eq!(status, fmi2Discard, "handed out {u:?}");
    assert_eq!(c.get_real(&[Var::Xm as u32]), (fmi2OK, vec![-1.7e308]), "the input as set");
    assert_eq!(c.state_round_trip(), fmi2OK, "{:?}", c.take_log());
    // Back to sane inputs, the iteration goes through.
    assert_eq!(c.set_real(&[Var::Xm as u32], &[1.0]), fmi2OK);
    assert_eq!(c.new_discrete_states().0, fmi2OK);
    assert_eq!(c.get_real(&[Var::E1 as u32]), (fmi2OK, vec![-1.0]));
}

/// Finding 2: a state past stopTime (fmi2SetTime is not held to it) reads back.
#[test]
fn a_state_past_stop_time_reads_back() {
    let c = event_mode(Some(1.0));
    c.new_discrete_states();
    c.enter_continuous_time_mode();
    assert_eq!(c.set_time(2.0), fmi2OK);
    assert_eq!(c.state_round_trip(), fmi2OK, "{:?}", c.take_log());
}

/// Finding 4: far from the attractor the Jacobian must not be computed by cancellation. With zm = 1e17
/// and zs = 3, d u2/d xs = k1 + zs = -5.365 (it was -8.365: zm + (zs - zm) = 0); likewise d u2/d zm =
/// -k3 - xm, d u3/d ym = -k2 + xm and d u3/d xs = k1 - ys with the cancelled operand huge.
#[test]
fn the_jacobian_is_exact_far_from_the_attractor() {
    let k = gains::K;
    let cases = [
        ([0.5, -2.0, 1e17, 1.5, 4.0, 3.0], Var::U2, Var::Xs, k[0] + 3.0),
        ([0.5, -2.0, 1.0, 1e17, 4.0, 3.0], Var::U2, Var::Zm, -k[2] - 0.5),
        ([0.5, -2.0, 1.0, 1e17, 4.0, 3.0], Var::U3, Var::Ym, -k[1] + 0.5),
        ([0.5, 1e17, 1.0, 1.5, 4.0, 3.0], Var::U3, Var::Xs, k[0] - 4.0),
    ];
    let c = Harness::<C>::new("controller");
    c.initialize();
    for (x, unknown, known, exact) in cases {
        assert_eq!(c.set_real(&vrs(STATES), &x), fmi2OK);
        let (status, d) = c.directional_derivative(&[unknown as u32], &[known as u32], &[1.0]);
        assert_eq!(status, fmi2OK, "{:?}", c.take_log());
        assert!((d[0] - exact).abs() <= 1e-15 * exact.abs(), "d{unknown:?}/d{known:?} at {x:?}: {} vs {exact}", d[0]);
    }
}

/// Finding 5: during initialization the knowns include the gains u depends on (InitialUnknowns: u on the
/// states, enable and k1..k3): d u_i/d k_j = e_j for every i while enabled, 0 when disabled; e does not
/// depend on k (0).
#[test]
fn directional_derivatives_in_initialization_mode_take_the_gains() {
    let c = Harness::<C>::model_exchange("controller");
    c.setup(0.0, None);
    c.enter_initialization();
    let (m, s) = ([1.5, -2.0, 30.0], [4.0, 5.5, 21.0]);
    assert_eq!(c.set_real(&vrs(STATES), &[m, s].concat()), fmi2OK);
    let e = [s[0] - m[0], s[1] - m[1], s[2] - m[2]];
    let unknowns = [U[0], U[1], U[2], Var::E1 as u32];
    for (j, kj) in [Var::K1, Var::K2, Var::K3].into_iter().enumerate() {
        let (status, d) = c.directional_derivative(&unknowns, &[kj as u32], &[1.0]);
        assert_eq!(status, fmi2OK, "{:?}", c.take_log());
        assert_eq!(d, vec![e[j], e[j], e[j], 0.0], "d(u, e1)/d k{}", j + 1);
    }
    assert_eq!(c.set_boolean(&[Var::Enable as u32], &[false]), fmi2OK);
    assert_eq!(c.directional_derivative(&U, &[Var::K2 as u32], &[1.0]), (fmi2OK, vec![0.0; 3]));
}

/// Issue 21, item 2, as OMSimulator calls it: after the event iteration, back in continuous-time mode,
/// every connected input is set again, enable included. Unchanged, that is fmi2OK and silent; a change
/// of enable between events is refused, naming the rule.
#[test]
fn an_unchanged_enable_is_accepted_between_events() {
    let c = event_mode(None);
    c.new_discrete_states();
    assert_eq!(c.enter_continuous_time_mode(), fmi2OK);
    c.take_log();
    for _ in 0..2 {
        assert_eq!(c.set_real(&vrs(STATES), &[1.0, 2.0, 3.0, 4.0, 5.0, 6.0]), fmi2OK);
        assert_eq!(c.set_boolean(&[Var::Enable as u32], &[true]), fmi2OK);
    }
    let loud: Vec<_> = c.take_log().into_iter().filter(|l| l.status != fmi2OK).collect();
    assert!(loud.is_empty(), "{loud:?}");
    assert_eq!(c.set_boolean(&[Var::Enable as u32], &[false]), fmi2Error);
    let message = c.take_log().pop().unwrap().message;
    assert_eq!(
        message,
        "fmi2SetBoolean: enable = false cannot be set in continuous-time mode: only continuous inputs can, the rest at events"
    );
    assert_ne!(c.reals(&U), vec![0.0; 3], "still enabled");
}
