//! The plant under a hostile model exchange importer: the reproducers of issue 23 (findings 1, 2, 5 and
//! 6) through the runtime's C functions. References are the equations of docs/math.md restated here:
//! x' = (25 a + 10)(y - x) + u1, y' = (28 - 35 a) x + (29 a - 1) y - x z + u2, z' = x y - (a + 8)/3 z + u3.

use fmu_plant::{UnifiedChaoticSystem as Plant, Var};
use fmu_runtime::fmi2::fmi2Status::*;
use fmu_runtime::model::Type;
use fmu_runtime::VariableSet;
use fmu_testing::Harness;

const STATE: [u32; 3] = [Var::X as u32, Var::Y as u32, Var::Z as u32];

fn initialized(stop: Option<f64>) -> Harness<Plant> {
    let p = Harness::<Plant>::model_exchange("plant");
    p.initialize_until(stop);
    p
}

/// Finding 1 (with 6): states whose derivatives overflow (x z = 45.2 * 1.7e308) give no value with
/// fmi2OK, from the event iteration or any getter after it; the iteration is discarded, the states the
/// importer set still read back, and an FMU state taken afterwards serializes and reads back.
#[test]
fn overflowing_states_give_no_value_with_ok_after_the_event_iteration() {
    let p = initialized(None);
    assert_eq!(p.new_discrete_states().0, fmi2OK);
    assert_eq!(p.enter_continuous_time_mode(), fmi2OK);
    let x = [45.2, -4.96, 1.7e308];
    assert_eq!(p.set_states(&x), fmi2OK);
    assert_eq!(p.enter_event_mode(), fmi2OK);
    let (status, info) = p.new_discrete_states();
    assert_eq!(status, fmi2Discard, "{info:?}");
    let log = p.take_log();
    assert!(log.iter().any(|l| l.status == fmi2Discard && l.message.contains("is not a finite number")), "{log:?}");
    let every: Vec<u32> = Var::ALL.iter().filter(|v| v.spec().ty == Type::Real).map(|v| v.vr()).collect();
    let (status, values) = p.get_real(&every);
    assert_eq!(status, fmi2Discard, "handed out {values:?}");
    assert_eq!(p.get_derivatives(3).0, fmi2Discard);
    let (status, d) = p.directional_derivative(&[Var::DerY as u32], &[Var::Z as u32], &[1.0]);
    assert_eq!(status, fmi2Discard, "{d:?}");
    assert_eq!(p.get_event_indicators(0), (fmi2OK, vec![]));
    assert_eq!(p.get_states(3), (fmi2OK, x.to_vec()));
    // The FMU state of this instant is one the FMU made: it must read back.
    let (status, state) = p.get_state();
    assert_eq!(status, fmi2OK);
    let (status, bytes) = p.serialize(state);
    assert_eq!(status, fmi2OK);
    let (status, copy) = p.deserialize(&bytes);
    assert_eq!(status, fmi2OK, "{:?}", p.take_log());
    assert_eq!(p.set_state(copy), fmi2OK);
    assert_eq!(p.get_states(3), (fmi2OK, x.to_vec()));
    p.free_state(state);
    p.free_state(copy);
}

/// Finding 2: fmi2SetTime past stopTime is accepted (fmpy's CVODE evaluates past the end), so the state
/// taken there must deserialize.
#[test]
fn a_state_past_stop_time_reads_back() {
    let p = initialized(Some(1.0));
    p.new_discrete_states();
    p.enter_continuous_time_mode();
    assert_eq!(p.set_time(2.0), fmi2OK);
    assert_eq!(p.state_round_trip(), fmi2OK, "{:?}", p.take_log());
}

/// Finding 5: during initialization the states start from x0, y0, z0 (ModelStructure/InitialUnknowns:
/// x on x0, der(x) on alpha, u1, x0, y0, ...), so d x/d x0 = 1 and d der(.)/d x0 is the Jacobian's column
/// of x: at alpha = 0.3 and (x0, y0, z0) = (15, 20, 10), -(25 a + 10), 28 - 35 a - z0 and y0.
#[test]
fn directional_derivatives_in_initialization_mode_follow_the_initial_unknowns() {
    let p = Harness::<Plant>::model_exchange("plant");
    p.setup(0.0, None);
    p.enter_initialization();
    let a = 0.3;
    assert_eq!(p.set_real(&[Var::Alpha as u32], &[a]), fmi2OK);
    let unknowns = [Var::X, Var::Y, Var::DerX, Var::DerY, Var::DerZ].map(|v| v as u32);
    let (status, d) = p.directional_derivative(&unknowns, &[Var::X0 as u32], &[1.0]);
    assert_eq!(status, fmi2OK, "{:?}", p.take_log());
    assert_eq!(d, vec![1.0, 0.0, -(25.0 * a + 10.0), 28.0 - 35.0 * a - 10.0, 20.0]);
    // d der(z)/d z0 = -(a + 8)/3; a parameter no unknown depends on gives 0 (rel_tol).
    let (status, d) = p.directional_derivative(&[Var::DerZ as u32], &[Var::Z0 as u32, Var::RelTol as u32], &[1.0, 1.0]);
    assert_eq!((status, d), (fmi2OK, vec![-(a + 8.0) / 3.0]));
    // After initialization x0 is no known.
    assert_eq!(p.exit_initialization(), fmi2OK);
    assert_eq!(p.directional_derivative(&[Var::DerX as u32], &[Var::X0 as u32], &[1.0]).0, fmi2Error);
    // The continuous states as knowns: the same column.
    let (status, d) = p.directional_derivative(&unknowns[2..], &[STATE[0]], &[1.0]);
    assert_eq!((status, d), (fmi2OK, vec![-(25.0 * a + 10.0), 28.0 - 35.0 * a - 10.0, 20.0]));
}
