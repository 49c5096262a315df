//! The predicted step limit (the largest transverse Lyapunov exponent of the linearised held loop, see
//! tools/src/design/transverse_exponent.rs) against simulation of the nonlinear held loop.

use fmu_controller::jet::MAX_ORDER;
use syncfmu::design::held_loop::{error_norms, error_norms_from, error_norms_with_hold, S1};
use syncfmu::design::transverse_exponent::{largest_exponent, largest_exponent_with_hold};

use crate::common;
use common::default_k;

const PAPER_K: [f64; 3] = [-28.3433, -543.0217, 1.0950];

/// Synchronized: ||e|| below 1e-6 at the end of the run.
fn syncs(norms: &[f64]) -> bool {
    norms.last().is_some_and(|e| *e < 1e-6) && norms.iter().all(|e| e.is_finite())
}

#[test]
fn papers_gain_exponent_changes_sign_where_s1_stops_synchronizing() {
    // S1 (README, the sweep): syncs at 3.5 ms, diverges from 3.75 ms.
    assert!(syncs(&error_norms(&PAPER_K, 3.5e-3, 30.0, |t| S1::read().alpha(t))));
    assert!(!syncs(&error_norms(&PAPER_K, 3.75e-3, 30.0, |t| S1::read().alpha(t))));
    let (below, above) = (largest_exponent(&PAPER_K, 3.5e-3), largest_exponent(&PAPER_K, 3.75e-3));
    assert!(below < -0.5 && above > 0.5, "lambda_max(3.5 ms) = {below}, lambda_max(3.75 ms) = {above}");
}

#[test]
fn default_gain_exponent_predicts_the_small_error_limit_not_s1s() {
    let k = default_k();
    // S1 from its large initial error (||e0|| = 26) syncs at 30 ms and diverges at 35 ms, yet lambda_max is
    // still negative at 35 and 45 ms: the exponent is the limit of the loop linearised at e = 0. Started
    // 1e-3 from the master, the nonlinear loop indeed syncs at 45 ms; at 55 ms lambda_max > 0 (the Lorenz
    // system's exponent, measured +1.8 /s; Lü and Chen stay negative) and, alpha held at 0, it diverges.
    assert!(syncs(&error_norms(&k, 0.03, 30.0, |t| S1::read().alpha(t))));
    assert!(!syncs(&error_norms(&k, 0.035, 30.0, |t| S1::read().alpha(t))));
    for h in [0.03, 0.035, 0.045] {
        let l = largest_exponent(&k, h);
        assert!(l < -0.5, "lambda_max({h}) = {l}");
    }
    let s1 = S1::read();
    let near = [s1.master_ic[0] + 1e-3, s1.master_ic[1], s1.master_ic[2]];
    assert!(syncs(&error_norms_from(&k, 0.045, 30.0, |t| s1.alpha(t), s1.master_ic, near)));
    let l = largest_exponent(&k, 0.055);
    assert!(l > 0.5, "lambda_max(55 ms) = {l}");
    assert!(!syncs(&error_norms_from(&k, 0.055, 30.0, |_| 0.0, s1.master_ic, near)));
}

#[test]
fn taylor_hold_exponent_predicts_the_small_error_limit_per_order() {
    // Under a Taylor hold of order p the linearised loop's exponent crosses zero (default gain: 67 ms at
    // p = 1, 98 ms at p = 6), and the nonlinear loop started 1e-3 from the master under S1's law syncs below
    // the crossing and diverges above it (measured: up to 67.5 ms at p = 1, 100 ms at p = 6).
    let k = default_k();
    let s1 = S1::read();
    let near = [s1.master_ic[0] + 1e-3, s1.master_ic[1], s1.master_ic[2]];
    for (order, below, above) in [(1, 0.0625, 0.0725), (MAX_ORDER, 0.09, 0.105)] {
        let (l_below, l_above) =
            (largest_exponent_with_hold(&k, below, order), largest_exponent_with_hold(&k, above, order));
        assert!(l_below < -0.5 && l_above > 0.5, "p = {order}: lambda_max {l_below} at {below}, {l_above} at {above}");
        let run = |h: f64| error_norms_with_hold(&k, h, 30.0, |t| s1.alpha(t), s1.master_ic, near, order);
        assert!(syncs(&run(below)), "p = {order}: no sync at {below}");
        assert!(!syncs(&run(above)), "p = {order}: sync at {above}");
    }
}
