//! The step policies (tools/src/cosim/step_policy.rs) from far-away starts: slaves at R = 1e2, 1e3, 1e4 from
//! the master (random directions, random alpha held 0.25 s, u held over each step, 12 s), with the shipped
//! default gain and its h*(c) table at a scenario step of 20 ms. Wherever the fixed 20-ms step fails, the
//! certified and the adaptive policies synchronize. (At R = 1e4 the table certifies nothing: the policy takes
//! its smallest certified step there, and synchronizes, but that start is not covered by the proof.)

use fmu_controller::law;
use fmu_plant::ode::dopri5::{self, Tolerances};
use fmu_plant::physics;
use syncfmu::cosim::step_policy::{StepPolicy, StepRule};

use crate::common;
use common::{shipped_gain, Uniform};

const TOL: Tolerances = Tolerances { rel_tol: 1e-11, abs_tol: 1e-12 };
const BASE: f64 = 0.02;
const DURATION: f64 = 12.0;

fn advance(alpha: f64, x: [f64; 3], u: [f64; 3], t: f64, h: f64) -> Option<[f64; 3]> {
    let r = dopri5::integrate(|_, x| physics::derivatives(alpha, x, &u), t, x, t + h, TOL).ok()?.0;
    r.iter().all(|v| v.is_finite() && v.abs() < 1e8).then_some(r)
}

/// (synchronized: ||e|| < 1e-6 at the end, steps taken). Once ||e|| < 1e-8 the rest of the run is skipped
/// for the certified and the adaptive policies (the linear loop at attractor-scale steps: nothing left).
fn run(rule: &StepRule, k: &[f64; 3], master: [f64; 3], slave: [f64; 3], alphas: &[f64]) -> (bool, usize) {
    let (mut m, mut s, mut t, mut steps) = (master, slave, 0.0, 0);
    while t < DURATION * (1.0 - 1e-12) {
        let e = law::error(&m, &s);
        let e_norm = law::norm(&e);
        if e_norm < 1e-8 && rule.policy() != StepPolicy::Fixed {
            return (true, steps);
        }
        let h = rule.step(&e, e_norm).min(DURATION - t);
        let alpha = alphas[(t / 0.25) as usize];
        let u = law::control(k, &m, &s);
        match (advance(alpha, m, [0.0; 3], t, h), advance(alpha, s, u, t, h)) {
            (Some(m1), Some(s1)) => (m, s) = (m1, s1),
            _ => return (false, steps),
        }
        t += h;
        steps += 1;
    }
    (law::norm(&law::error(&m, &s)) < 1e-6, steps)
}

#[test]
fn certified_and_adaptive_synchronize_where_the_fixed_step_fails() {
    let file = shipped_gain("default");
    let table = file.sampled_certificate.as_ref().expect("tools/gains/default.json carries the h*(c) table");
    let rule = |p| StepRule::new(p, BASE, Some(table)).unwrap();
    let mut rng = Uniform(11);
    let mut fixed_failures = 0;
    for (r, cases) in [(1e2, 2), (1e3, 2), (1e4, 1)] {
        for case in 0..cases {
            let alphas: Vec<f64> = (0..=(DURATION / 0.25) as usize).map(|_| rng.next()).collect();
            let mut master = [15.0, 20.0, 10.0];
            for i in 0..1000 {
                master = advance(0.0, master, [0.0; 3], i as f64 * 0.01, 0.01).unwrap();
            }
            let d: [f64; 3] = std::array::from_fn(|_| rng.next() - 0.5);
            let n = law::norm(&d);
            let slave: [f64; 3] = std::array::from_fn(|i| master[i] + r * d[i] / n);
            let (fixed, _) = run(&rule(StepPolicy::Fixed), &file.k, master, slave, &alphas);
            if fixed {
                continue;
            }
            fixed_failures += 1;
            for policy in [StepPolicy::Certified, StepPolicy::Adaptive] {
                let (synced, steps) = run(&rule(policy), &file.k, master, slave, &alphas);
                assert!(synced, "R = {r}, case {case}: {} does not synchronize ({steps} steps)", policy.name());
                println!("R = {r}, case {case}: fixed fails, {} synchronizes in {steps} steps", policy.name());
            }
        }
    }
    // The fixed step does fail from these starts (the table: 0/8 at R = 1e3).
    assert!(fixed_failures >= 3, "the fixed 20-ms step failed in {fixed_failures} cases only");
}
