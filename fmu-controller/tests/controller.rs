//! The controller through the runtime's C functions.

use fmu_controller::{gains, SyncController as C, Var};
use fmu_runtime::fmi2::fmi2Status::*;
use fmu_testing::Harness;

const STATES: [u32; 6] =
    [Var::Xm as u32, Var::Ym as u32, Var::Zm as u32, Var::Xs as u32, Var::Ys as u32, Var::Zs as u32];
const U: [u32; 3] = [Var::U1 as u32, Var::U2 as u32, Var::U3 as u32];
const M: [f64; 3] = [1.5, -2.0, 30.0];
const S: [f64; 3] = [4.0, 5.5, 21.0];

fn ready() -> Harness<C> {
    let c = Harness::<C>::new("controller");
    c.initialize();
    c.set_real(&STATES, &[M, S].concat());
    c
}

#[test]
fn outputs_follow_inputs_without_a_step() {
    let c = ready();
    let expected = fmu_controller::law::control(&gains::K, &M, &S);
    assert_eq!(c.reals(&U), expected.to_vec());
    let e = c.reals(&[Var::E1 as u32, Var::E2 as u32, Var::E3 as u32, Var::ENorm as u32]);
    assert_eq!(e[..3], [2.5, 7.5, -9.0]);
    assert!((e[3] - (2.5f64 * 2.5 + 7.5 * 7.5 + 81.0).sqrt()).abs() < 1e-14);
}

#[test]
fn gains_start_at_the_baked_in_values_and_are_tunable() {
    let c = ready();
    assert_eq!(c.reals(&[Var::K1 as u32, Var::K2 as u32, Var::K3 as u32]), gains::K.to_vec());
    c.step(0.0, 1e-3);
    assert_eq!(c.set_real(&[Var::K1 as u32, Var::K2 as u32, Var::K3 as u32], &[1.0, 0.0, 0.0]), fmi2OK);
    assert_eq!(c.reals(&U)[0], S[0] - M[0]);
}

#[test]
fn disabled_controller_gives_zero_but_keeps_the_error() {
    let c = ready();
    c.set_boolean(&[Var::Enable as u32], &[false]);
    assert_eq!(c.reals(&U), vec![0.0; 3]);
    assert_eq!(c.reals(&[Var::E1 as u32])[0], 2.5);
    c.set_boolean(&[Var::Enable as u32], &[true]);
    assert_ne!(c.reals(&U), vec![0.0; 3]);
}

#[test]
fn directional_derivatives_match_finite_differences() {
    let c = ready();
    let outputs = [U.to_vec(), vec![Var::E1 as u32, Var::E2 as u32, Var::E3 as u32, Var::ENorm as u32]].concat();
    for (j, &known) in STATES.iter().enumerate() {
        let (status, analytic) = c.directional_derivative(&outputs, &[known], &[1.0]);
        assert_eq!(status, fmi2OK);
        let d = 1e-6;
        let base = [M, S].concat();
        let mut plus = base.clone();
        plus[j] += d;
        let mut minus = base.clone();
        minus[j] -= d;
        c.set_real(&STATES, &plus);
        let up = c.reals(&outputs);
        c.set_real(&STATES, &minus);
        let down = c.reals(&outputs);
        c.set_real(&STATES, &base);
        for (i, a) in analytic.iter().enumerate() {
            let fd = (up[i] - down[i]) / (2.0 * d);
            assert!((fd - a).abs() < 1e-5 * (1.0 + a.abs()), "d output {i} / d input {j}: fd {fd}, analytic {a}");
        }
    }
}

#[test]
fn directional_derivative_combines_directions() {
    let c = ready();
    let (_, d) = c.directional_derivative(&U, &STATES, &[1.0, 2.0, 3.0, -1.0, 0.5, 0.25]);
    let j = fmu_controller::law::control_jacobian(&gains::K, &M, &S);
    for r in 0..3 {
        let expected: f64 = j[r].iter().zip([1.0, 2.0, 3.0, -1.0, 0.5, 0.25]).map(|(a, b)| a * b).sum();
        assert!((d[r] - expected).abs() < 1e-12);
    }
}

#[test]
fn bad_inputs_are_refused() {
    let c = ready();
    assert_eq!(c.set_real(&[Var::Xs as u32], &[f64::NAN]), fmi2Error);
    assert!(c.take_log()[0].message.contains("xs = NaN is not a finite number"));
    assert_eq!(c.set_real(&[Var::U1 as u32], &[1.0]), fmi2Error);
    let (status, _) = c.directional_derivative(&U, &[Var::Enable as u32], &[1.0]);
    assert_eq!(status, fmi2Error, "enable is Boolean");
    assert!(c.take_log().last().unwrap().message.contains("enable (Boolean), not Real"));
}

#[test]
fn two_controllers_are_independent() {
    let a = ready();
    let b = ready();
    b.set_real(&[Var::K1 as u32], &[5.0]);
    b.set_boolean(&[Var::Enable as u32], &[false]);
    assert_eq!(a.reals(&U), fmu_controller::law::control(&gains::K, &M, &S).to_vec());
    assert_eq!(b.reals(&U), vec![0.0; 3]);
}

#[test]
fn variable_table_is_consistent() {
    fmu_runtime::check_table::<Var>().unwrap();
}

#[test]
fn equations_write_only_calculated_variables() {
    let inputs = [(Var::Xm, M[0]), (Var::Ym, M[1]), (Var::Zm, M[2]), (Var::Xs, S[0]), (Var::Ys, S[1]), (Var::Zs, S[2])];
    fmu_testing::check_writes_calculated_only::<C>(&inputs, 0.0, 1e-3).unwrap();
}

/// Issue 14, finding 6: e_norm is computed without overflow (it was inf once |e| > 1.3e154) and its
/// directional derivative stays right (it was 0 where it is -1).
#[test]
fn e_norm_of_a_huge_error_is_finite_and_differentiable() {
    let c = ready();
    c.set_real(&STATES, &[0.0, 0.0, 0.0, 1e200, 0.0, 0.0]);
    let (status, e_norm) = c.get_real(&[Var::ENorm as u32]);
    assert_eq!(status, fmi2OK);
    assert_eq!(e_norm, vec![1e200]);
    let (status, d) = c.directional_derivative(&[Var::ENorm as u32], &[Var::Xm as u32], &[1.0]);
    assert_eq!((status, d), (fmi2OK, vec![-1.0]));
    // (Not in x: u3 = -xs e2 would overflow, and then no output is returned; see below.)
    c.set_real(&STATES, &[0.0, 0.0, 0.0, 0.0, 3e300, 4e300]);
    assert_eq!(c.get_real(&[Var::ENorm as u32]), (fmi2OK, vec![5e300]));
    // Tiny errors neither underflow: |(3, 4) 1e-200| = 5e-200.
    c.set_real(&STATES, &[0.0, 0.0, 0.0, 3e-200, 4e-200, 0.0]);
    let e_norm = c.reals(&[Var::ENorm as u32])[0];
    assert!((e_norm / 5e-200 - 1.0).abs() < 1e-15, "{e_norm}");
}

/// Issue 14, finding 6: u is never returned non-finite with fmi2OK (u2 = zm e1 + xs e3 = 1e300 1e300 -
/// 1e300 1e300 is inf - inf); the refusal names the output, and sane inputs go on.
#[test]
fn a_control_that_overflows_is_refused() {
    let c = ready();
    c.set_real(&STATES, &[0.0, 0.0, 1e300, 1e300, 0.0, -1e300]);
    let (status, u) = c.get_real(&U);
    assert_eq!(status, fmi2Error, "{u:?} {:?}", c.take_log());
    let log = c.take_log();
    assert!(log.last().unwrap().message.starts_with("fmi2GetReal: u2 = NaN is not a finite number"), "{log:?}");
    c.set_real(&STATES, &[M, S].concat());
    assert_eq!(c.reals(&U), fmu_controller::law::control(&gains::K, &M, &S).to_vec());
}
