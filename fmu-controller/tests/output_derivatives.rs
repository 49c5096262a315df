//! fmi2GetRealOutputDerivatives on the controller, through the runtime's C functions: the jet's values
//! for every order and any order of request, zeros when off, the refusals; fmi3GetOutputDerivatives the
//! same values. (The jet against an
//! independent reference through fmpy is tests/test_taylor_hold.py.)

use fmu_controller::jet::{self, MAX_ORDER};
use fmu_controller::{gains, SyncController as C, Var};
use fmu_runtime::fmi2::fmi2Status::*;
use fmu_runtime::fmi3::fmi3Status::{fmi3Error, fmi3OK};
use fmu_testing::fmi3::Harness3;
use fmu_testing::Harness;

const STATES: [u32; 6] =
    [Var::Xm as u32, Var::Ym as u32, Var::Zm as u32, Var::Xs as u32, Var::Ys as u32, Var::Zs as u32];
const U: [u32; 3] = [Var::U1 as u32, Var::U2 as u32, Var::U3 as u32];
const M: [f64; 3] = [1.5, -2.0, 30.0];
const S: [f64; 3] = [4.0, 5.5, 21.0];
const ALPHA: f64 = 0.65;

fn ready() -> Harness<C> {
    let c = Harness::<C>::new("controller");
    c.initialize();
    assert_eq!(c.set_real(&STATES, &[M, S].concat()), fmi2OK);
    assert_eq!(c.set_real(&[Var::Alpha as u32], &[ALPHA]), fmi2OK);
    c
}

#[test]
fn every_order_is_the_jet_in_any_request_order() {
    let c = ready();
    let d = jet::control_derivatives(&gains::K, ALPHA, &M, &S);
    // All orders at once, highest first, u3 before u1: each value where it was asked.
    let mut vrs = vec![];
    let mut orders = vec![];
    for j in (1..=MAX_ORDER).rev() {
        for &u in U.iter().rev() {
            vrs.push(u);
            orders.push(j as i32);
        }
    }
    let (status, values) = c.get_output_derivatives(&vrs, &orders);
    assert_eq!(status, fmi2OK, "{:?}", c.take_log());
    for ((&vr, &j), value) in vrs.iter().zip(&orders).zip(values) {
        let i = U.iter().position(|&u| u == vr).unwrap();
        assert_eq!(value.to_bits(), d[j as usize - 1][i].to_bits(), "u{} order {j}", i + 1);
    }
    // One order alone, as OMSimulator asks: the same value.
    for j in 1..=MAX_ORDER {
        let (status, one) = c.get_output_derivatives(&[U[1]], &[j as i32]);
        assert_eq!(status, fmi2OK);
        assert_eq!(one[0].to_bits(), d[j - 1][1].to_bits());
    }
}

#[test]
fn derivatives_follow_alpha_and_are_zero_when_off() {
    let c = ready();
    let (_, at_065) = c.get_output_derivatives(&[U[0]], &[2]);
    assert_eq!(c.set_real(&[Var::Alpha as u32], &[0.1]), fmi2OK);
    let (_, at_01) = c.get_output_derivatives(&[U[0]], &[2]);
    assert_eq!(at_01[0], jet::control_derivatives(&gains::K, 0.1, &M, &S)[1][0]);
    assert_ne!(at_01, at_065);
    // u itself does not depend on alpha.
    assert_eq!(c.reals(&U), fmu_controller::law::control(&gains::K, &M, &S).to_vec());
    c.set_boolean(&[Var::Enable as u32], &[false]);
    let (status, off) = c.get_output_derivatives(&[U[0], U[1], U[2], U[2]], &[1, 3, 6, 1]);
    assert_eq!(status, fmi2OK);
    assert_eq!(off, vec![0.0; 4]);
}

/// A refused request: fmi2Error, an error line naming the call and the words given, nothing written.
fn refused(c: &Harness<C>, vrs: &[u32], orders: &[i32], words: &[&str]) {
    let (status, out) = c.get_output_derivatives(vrs, orders);
    let log = c.take_log();
    assert_eq!(status, fmi2Error, "{vrs:?} {orders:?}: {log:?}");
    assert!(out.iter().all(|x| x.is_nan()), "written on refusal: {out:?}");
    let line = log.iter().find(|l| l.status == fmi2Error).unwrap_or_else(|| panic!("no error line: {log:?}"));
    assert!(line.message.starts_with("fmi2GetRealOutputDerivatives: "), "{}", line.message);
    for w in words {
        assert!(line.message.contains(w), "{:?} lacks {w:?}", line.message);
    }
}

#[test]
fn bad_requests_are_refused() {
    let c = ready();
    let u1 = U[0];
    refused(&c, &[u1, u1], &[1, 0], &["u1", "order 0"]);
    refused(&c, &[u1, u1], &[1, 7], &["u1", "order 7", "1..=6"]);
    refused(&c, &[u1], &[-3], &["u1", "order -3"]);
    refused(&c, &[u1, 1000], &[1, 1], &["value reference 1000"]);
    refused(&c, &[Var::E1 as u32], &[1], &["e1", "no output derivatives", "u1, u2, u3"]);
    refused(&c, &[Var::Xm as u32], &[2], &["xm", "order 2"]);
    // Before initialization ends there is nothing to differentiate yet (the standard's state table).
    let early = Harness::<C>::new("early");
    let (status, _) = early.get_output_derivatives(&[u1], &[1]);
    assert_eq!(status, fmi2Error);
    assert!(early.take_log().iter().any(|l| l.message.contains("fmi2GetRealOutputDerivatives")));
}

#[test]
fn a_non_finite_derivative_is_an_error_not_ok() {
    // States near the largest f64: u is finite (it is checked on every get), its second derivative is not.
    let c = ready();
    assert_eq!(c.set_real(&STATES, &[1e150, 0.0, 0.0, -1e150, 0.0, 0.0]), fmi2OK);
    let (status, _) = c.get_output_derivatives(&[U[1]], &[6]);
    assert_eq!(status, fmi2Error);
    assert!(c.take_log().iter().any(|l| l.message.contains("u2, order 6") && l.message.contains("not a finite")));
}

/// FMI 3.0's fmi3GetOutputDerivatives from the same core: the jet's values bit for bit, every order, in
/// Step Mode (FMI 3.0 has no input derivatives, so the plant's side of the hold stays FMI 2.0's).
#[test]
fn fmi3_gives_the_same_derivatives() {
    let c = Harness3::<C>::co_simulation("controller");
    c.initialize();
    assert_eq!(c.set_float64(&STATES, &[M, S].concat()), fmi3OK);
    assert_eq!(c.set_float64(&[Var::Alpha as u32], &[ALPHA]), fmi3OK);
    let d = jet::control_derivatives(&gains::K, ALPHA, &M, &S);
    for j in 1..=MAX_ORDER {
        let (status, values) = c.get_output_derivatives(&U, &[j as i32; 3]);
        assert_eq!(status, fmi3OK, "{:?}", c.take_log());
        let bits: Vec<u64> = values.iter().map(|x| x.to_bits()).collect();
        assert_eq!(bits, d[j - 1].map(f64::to_bits).to_vec(), "order {j}");
    }
    let (status, _) = c.get_output_derivatives(&[U[0]], &[MAX_ORDER as i32 + 1]);
    assert_eq!(status, fmi3Error);
    let message = c.take_log().pop().unwrap().message;
    assert!(message.starts_with("fmi3GetOutputDerivatives: u1: order 7 is not in 1..=6"), "{message}");
}
