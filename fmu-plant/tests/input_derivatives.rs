//! fmi2SetRealInputDerivatives on the plant, through the runtime's C functions: what a set derivative does
//! to the next step (the polynomial step of ode/input.rs, bit for bit), how long it lasts, what is refused
//! and that a refused call changes nothing. (The polynomial step against scipy's solve_ivp through fmpy is
//! tests/test_taylor_hold.py.)

use fmu_plant::ode::dopri5::Tolerances;
use fmu_plant::ode::input::{self, InputPolynomial, Solver, MAX_INPUT_ORDER};
use fmu_plant::{UnifiedChaoticSystem as Plant, Var};
use fmu_runtime::fmi2::fmi2Status::{self, *};
use fmu_testing::Harness;

const STATE: [u32; 3] = [Var::X as u32, Var::Y as u32, Var::Z as u32];
const U: [u32; 3] = [Var::U1 as u32, Var::U2 as u32, Var::U3 as u32];
const ALPHA: f64 = 0.3;
const U0: [f64; 3] = [40.0, -120.0, 75.0];
const X0: [f64; 3] = [15.0, 20.0, 10.0];
const DEFAULT_TOL: Tolerances = Tolerances { rel_tol: 1e-11, abs_tol: 1e-12 };

/// A plant after initialization at the default start, alpha and u set.
fn ready(solver: i32) -> Harness<Plant> {
    let p = Harness::<Plant>::new("plant");
    p.setup(0.0, None);
    p.enter_initialization();
    assert_eq!(p.set_integer(&[Var::Solver as u32], &[solver]), fmi2OK);
    p.exit_initialization();
    assert_eq!(p.set_real(&[Var::Alpha as u32], &[ALPHA]), fmi2OK);
    assert_eq!(p.set_real(&U, &U0), fmi2OK);
    p
}

/// Orders 1..=n of u1..u3, as FMI passes them: (value references, orders, values), and as rows.
fn derivatives(n: usize) -> (Vec<u32>, Vec<i32>, Vec<f64>, Vec<[f64; 3]>) {
    let rows: Vec<[f64; 3]> = (1..=n).map(|j| [1e3 / j as f64, -2e3 * j as f64, 5e2 * (j as f64).powi(2)]).collect();
    let (mut vrs, mut orders, mut values) = (vec![], vec![], vec![]);
    for (j, row) in rows.iter().enumerate() {
        for (i, &vr) in U.iter().enumerate() {
            vrs.push(vr);
            orders.push(j as i32 + 1);
            values.push(row[i]);
        }
    }
    (vrs, orders, values, rows)
}

fn expected(solver: Solver, rows: &[[f64; 3]], x0: [f64; 3], t: f64, h: f64) -> Vec<f64> {
    let u = InputPolynomial::from_derivatives(U0, rows).unwrap();
    input::step(solver, ALPHA, x0, t, h, &u).unwrap().to_vec()
}

fn bits(x: &[f64]) -> Vec<u64> {
    x.iter().map(|v| v.to_bits()).collect()
}

#[test]
fn each_order_is_the_polynomial_step_bit_for_bit_for_both_integrators() {
    for (code, solver) in [(0, Solver::DormandPrince(DEFAULT_TOL)), (1, Solver::Rk4 { substep: 1e-3 })] {
        for n in 0..=MAX_INPUT_ORDER {
            let p = ready(code);
            let (vrs, orders, values, rows) = derivatives(n);
            assert_eq!(p.set_input_derivatives(&vrs, &orders, &values), fmi2OK, "{:?}", p.take_log());
            assert_eq!(p.step(0.0, 0.02), fmi2OK);
            assert_eq!(bits(&p.reals(&STATE)), bits(&expected(solver, &rows, X0, 0.0, 0.02)), "{solver:?}, order {n}");
        }
    }
}

#[test]
fn derivatives_last_one_step_and_a_set_value_keeps_them() {
    let p = ready(0);
    let (vrs, orders, values, rows) = derivatives(2);
    assert_eq!(p.set_input_derivatives(&vrs, &orders, &values), fmi2OK);
    // The value after the derivatives: they stay (either order of the two calls is the same step).
    assert_eq!(p.set_real(&U, &U0), fmi2OK);
    p.step(0.0, 0.01);
    let after_one = expected(Solver::DormandPrince(DEFAULT_TOL), &rows, X0, 0.0, 0.01);
    assert_eq!(bits(&p.reals(&STATE)), bits(&after_one));
    // Not set again: the next step holds u.
    p.step(0.01, 0.01);
    let held = expected(Solver::DormandPrince(DEFAULT_TOL), &[], after_one.clone().try_into().unwrap(), 0.01, 0.01);
    assert_eq!(bits(&p.reals(&STATE)), bits(&held));
}

#[test]
fn alpha_takes_derivatives_and_stays_held() {
    let with = ready(0);
    assert_eq!(with.set_input_derivatives(&[Var::Alpha as u32], &[1], &[3.0]), fmi2OK);
    with.step(0.0, 0.02);
    let without = ready(0);
    without.step(0.0, 0.02);
    assert_eq!(bits(&with.reals(&STATE)), bits(&without.reals(&STATE)));
}

#[test]
fn reset_and_fmu_states_carry_the_derivatives_as_the_inputs() {
    let (vrs, orders, values, rows) = derivatives(3);
    let polynomial = expected(Solver::DormandPrince(DEFAULT_TOL), &rows, X0, 0.0, 0.02);
    let p = ready(0);
    assert_eq!(p.set_input_derivatives(&vrs, &orders, &values), fmi2OK);
    let (status, saved) = p.get_state();
    assert_eq!(status, fmi2OK);
    let (status, bytes) = p.serialize(saved);
    assert_eq!(status, fmi2OK);
    p.step(0.0, 0.02);
    assert_eq!(bits(&p.reals(&STATE)), bits(&polynomial));
    // Back to before the step: the same step again, derivatives included (in memory and from bytes).
    assert_eq!(p.set_state(saved), fmi2OK);
    p.step(0.0, 0.02);
    assert_eq!(bits(&p.reals(&STATE)), bits(&polynomial));
    let (status, restored) = p.deserialize(&bytes);
    assert_eq!(status, fmi2OK, "{:?}", p.take_log());
    assert_eq!(p.set_state(restored), fmi2OK);
    p.step(0.0, 0.02);
    assert_eq!(bits(&p.reals(&STATE)), bits(&polynomial));
    p.free_state(saved);
    p.free_state(restored);
    // fmi2Reset: none left.
    assert_eq!(p.set_input_derivatives(&vrs, &orders, &values), fmi2OK);
    assert_eq!(p.reset(), fmi2OK);
    p.setup(0.0, None);
    p.enter_initialization();
    p.exit_initialization();
    assert_eq!(p.set_real(&[Var::Alpha as u32], &[ALPHA]), fmi2OK);
    assert_eq!(p.set_real(&U, &U0), fmi2OK);
    p.step(0.0, 0.02);
    assert_eq!(bits(&p.reals(&STATE)), bits(&expected(Solver::DormandPrince(DEFAULT_TOL), &[], X0, 0.0, 0.02)));
}

/// A refused call: fmi2Error, one error line naming the call and the words given, nothing changed (the
/// step after it is the step of the derivatives set before it).
fn refused(p: &Harness<Plant>, vrs: &[u32], orders: &[i32], values: &[f64], words: &[&str]) {
    let status = p.set_input_derivatives(vrs, orders, values);
    let log = p.take_log();
    assert_eq!(status, fmi2Error, "{vrs:?} {orders:?} {values:?}: {log:?}");
    let line = log.iter().find(|l| l.status == fmi2Error).unwrap_or_else(|| panic!("no error line: {log:?}"));
    assert!(line.message.starts_with("fmi2SetRealInputDerivatives: "), "{}", line.message);
    for w in words {
        assert!(line.message.contains(w), "{:?} lacks {w:?}", line.message);
    }
}

#[test]
fn bad_input_derivatives_are_refused_and_change_nothing() {
    let p = ready(0);
    let (vrs, orders, values, rows) = derivatives(2);
    assert_eq!(p.set_input_derivatives(&vrs, &orders, &values), fmi2OK);
    let u1 = Var::U1 as u32;
    // One bad pair after a good one: the good one is not written either.
    type Case<'a> = (&'a [u32], &'a [i32], &'a [f64], &'a [&'a str]);
    let cases: &[Case] = &[
        (&[u1, u1], &[1, 0], &[5.0, 5.0], &["u1", "order 0"]),
        (&[u1, u1], &[1, 7], &[5.0, 5.0], &["u1", "order 7", "1..=6"]),
        (&[u1, u1], &[1, -1], &[5.0, 5.0], &["u1", "order -1"]),
        (&[u1, u1], &[1, 1], &[5.0, f64::NAN], &["u1", "order 1", "NaN"]),
        (&[u1, u1], &[1, 2], &[5.0, f64::INFINITY], &["u1", "order 2", "inf"]),
        (&[u1, 99], &[1, 1], &[5.0, 5.0], &["value reference 99", "order 1"]),
        (&[u1, Var::X as u32], &[1, 1], &[5.0, 5.0], &["x (value reference", "order 1", "u1, u2, u3, alpha"]),
        (&[u1, Var::X0 as u32], &[1, 3], &[5.0, 5.0], &["x0", "order 3"]),
    ];
    for (v, o, x, words) in cases {
        refused(&p, v, o, x, words);
    }
    p.step(0.0, 0.02);
    assert_eq!(bits(&p.reals(&STATE)), bits(&expected(Solver::DormandPrince(DEFAULT_TOL), &rows, X0, 0.0, 0.02)));
}

#[test]
fn input_derivatives_in_the_wrong_state_or_from_null_are_refused() {
    let null_vr: fmi2Status = {
        let p = ready(0);
        unsafe {
            fmu_runtime::fmi2::set_real_input_derivatives::<Plant>(
                p.component(),
                std::ptr::null(),
                1,
                [1].as_ptr(),
                [1.0].as_ptr(),
            )
        }
    };
    assert_eq!(null_vr, fmi2Error);
    let p = ready(0);
    assert_eq!(p.terminate(), fmi2OK);
    let status = p.set_input_derivatives(&[Var::U1 as u32], &[1], &[1.0]);
    assert_eq!(status, fmi2Error);
    assert!(p.take_log().iter().any(|l| l.message.contains("fmi2SetRealInputDerivatives")));
    // Before initialization they are taken, as inputs are.
    let early = Harness::<Plant>::new("early");
    assert_eq!(early.set_input_derivatives(&[Var::U2 as u32], &[6], &[1.0]), fmi2OK);
}
