//! The Taylor hold (tools/src/design/taylor_hold.rs, fmu_controller::jet, fmu_plant::ode::input) against
//! simulation: the master's derivative bounds the certificate assumes, ||e||_P falling at every
//! communication point at the certified step, and far starts synchronizing at a fixed 20 ms where the
//! zero-order hold loses them.

use fmu_controller::jet::{self, MAX_ORDER};
use fmu_controller::law;
use fmu_plant::ode::input::{self, InputPolynomial, Solver};
use nalgebra::{Matrix3, Vector3};
use syncfmu::design::held_loop::error_norms_with_hold;
use syncfmu::design::sampled_lkf::TABLE_DECAY;
use syncfmu::design::taylor_hold::{bounds, contraction, largest_step, TaylorCertificate, MASTER_DERIVATIVES};

use crate::common;
use common::{advance, shipped_gain, visit_region, Uniform, TIGHT};

/// The master's step (no control).
fn free(alpha: f64, x: [f64; 3], t: f64, h: f64) -> [f64; 3] {
    advance(alpha, x, [0.0; 3], t, h)
}

/// The default gain, and its continuous-time P scaled to P >= I with the norm ||e||_P.
fn default_gain() -> ([f64; 3], Matrix3<f64>, impl Fn(&[f64; 3]) -> f64) {
    let gain = shipped_gain("default");
    let p = gain.p_matrix() / nalgebra::SymmetricEigen::new(gain.p_matrix()).eigenvalues.min();
    let norm = move |e: &[f64; 3]| {
        let e = Vector3::from_column_slice(e);
        (e.transpose() * p * e)[0].sqrt()
    };
    (gain.k, p, norm)
}

#[test]
fn master_derivatives_stay_within_their_bounds() {
    // The trajectories that measured MASTER_BOX (tools/tests/sampled_certificate.rs): alpha fixed over the
    // family and alpha drawn anew every 0.1 s, 100 s each after a 20-s transient, every 1 ms; at each state
    // the derivatives of orders 1..=MAX_ORDER + 1 under alpha on 11 values (any alpha may follow a switch).
    let factorials: Vec<f64> = (0..=MAX_ORDER + 1).map(|j| (1..=j).map(|i| i as f64).product()).collect();
    let mut seen = [[0f64; 3]; MAX_ORDER + 1];
    visit_region(|m, _| {
        for a in (0..=10).map(|i| i as f64 / 10.0) {
            let series = jet::taylor::<{ MAX_ORDER + 2 }>(&[0.0; 3], a, m, m).master;
            for (order, row) in seen.iter_mut().enumerate() {
                for (i, s) in row.iter_mut().enumerate() {
                    *s = s.max(series[order + 1][i].abs() * factorials[order + 1]);
                }
            }
        }
    });
    for (order, s) in seen.iter().enumerate() {
        println!("order {}: |x|, |y|, |z| up to {:.4e} {:.4e} {:.4e}", order + 1, s[0], s[1], s[2]);
    }
    for (order, (seen, bound)) in seen.iter().zip(&MASTER_DERIVATIVES).enumerate() {
        for i in 0..3 {
            assert!(seen[i] < bound[i], "order {}, component {i}: {} above {}", order + 1, seen[i], bound[i]);
            // A margin of 10%, rounded up: not loose by more than a quarter.
            assert!(
                bound[i] < 1.25 * seen[i],
                "order {}, component {i}: {} loose for {}",
                order + 1,
                bound[i],
                seen[i]
            );
        }
    }
}

/// One step of the loop under a Taylor hold of `order`: master and slave after it.
fn taylor_step(
    k: &[f64; 3],
    order: usize,
    alpha: f64,
    m: [f64; 3],
    s: [f64; 3],
    t: f64,
    h: f64,
) -> ([f64; 3], [f64; 3]) {
    let solver = Solver::DormandPrince(TIGHT);
    let d = jet::control_derivatives(k, alpha, &m, &s);
    let u = InputPolynomial::from_derivatives(law::control(k, &m, &s), &d[..order]).unwrap();
    let free = InputPolynomial::held([0.0; 3]);
    (input::step(solver, alpha, m, t, h, &free).unwrap(), input::step(solver, alpha, s, t, h, &u).unwrap())
}

#[test]
fn the_p_norm_falls_at_every_communication_point_at_the_certified_step() {
    let (k, p, norm) = default_gain();
    let mut rng = Uniform(19);
    for order in [1, 2, 4, MAX_ORDER] {
        for c in [1e-2, 1.0, 100.0] {
            let b = bounds(&k, &p, order, c);
            let h = largest_step(&b, order, TABLE_DECAY).unwrap_or_else(|| panic!("order {order}, c {c}: none"));
            assert!(contraction(&b, order, h) <= (-TABLE_DECAY * h).exp());
            let factor = (-TABLE_DECAY * h).exp();
            for start in 0..3 {
                let mut m = [15.0, 20.0, 10.0];
                for _ in 0..2000 {
                    m = free(0.0, m, 0.0, 0.01);
                }
                // The slave on the level set's boundary ||e||_P = c, in a random direction.
                let dir = [rng.next() - 0.5, rng.next() - 0.5, rng.next() - 0.5];
                let scale = c / norm(&dir);
                let mut s = [0, 1, 2].map(|i| m[i] + scale * dir[i]);
                for step in 0..((0.5 / h) as usize).max(10) {
                    let t = step as f64 * h;
                    let before = norm(&law::error(&m, &s));
                    (m, s) = taylor_step(&k, order, rng.next(), m, s, t, h);
                    let after = norm(&law::error(&m, &s));
                    assert!(
                        after <= factor * before * (1.0 + 1e-6),
                        "order {order}, c = {c}, h* = {h}, start {start}, step {step}: {before:e} -> {after:e}"
                    );
                }
            }
        }
    }
}

#[test]
fn a_shipped_gain_certifies_a_taylor_hold_above_the_zero_order_holds_step() {
    // The aim of issue 19: h*(1e-2) certified under a Taylor hold above sampled.json's zero-order-hold 3.6 ms.
    for name in ["sampled", "default"] {
        let gain = shipped_gain(name);
        let zoh = gain.sampled_certificate.as_ref().and_then(|s| s.step_at(1e-2)).expect("a ZOH table");
        let taylor: Vec<f64> = (1..=MAX_ORDER)
            .map(|p| TaylorCertificate::of(&gain.k, &gain.p_matrix(), p, TABLE_DECAY).step_at(1e-2).unwrap_or(0.0))
            .collect();
        println!("{name}: ZOH h*(1e-2) {:.3} ms, Taylor p = 1..{MAX_ORDER}: {taylor:.4?} s", zoh * 1e3);
        assert!(taylor[3] > 3.6e-3 && taylor[3] > zoh, "{name}: p = 4 certifies {} s", taylor[3]);
        // Higher orders certify longer steps (the remainder's power wins over its constant here).
        assert!(taylor.windows(2).all(|w| w[1] > w[0]), "{name}: {taylor:?}");
    }
}

#[test]
fn the_remainder_bound_holds_at_states_of_the_attractor() {
    // Lambda bounds ||u_c^(p+1)||_P / ||e||_P wherever the loop can be: the jet computes u_c^(p+1) itself, at
    // master states along a switching trajectory, alpha at random, e on the level set's boundary. Prints how
    // close the bound comes (the ratio measured / bound).
    let (k, p, norm) = default_gain();
    let mut rng = Uniform(5);
    for c in [1e-2, 100.0] {
        for order in [1, 4, MAX_ORDER] {
            let bound = bounds(&k, &p, order, c).remainder;
            let n = order + 1;
            let factorial: f64 = (1..=n).map(|i| i as f64).product();
            let (mut m, mut worst) = ([15.0, 20.0, 10.0], 0f64);
            for step in 0..4000 {
                let alpha = rng.next();
                m = free(alpha, m, 0.0, 0.01);
                if step < 1000 {
                    continue;
                }
                let dir = [rng.next() - 0.5, rng.next() - 0.5, rng.next() - 0.5];
                let scale = c / norm(&dir);
                let s = [0, 1, 2].map(|i| m[i] + scale * dir[i]);
                let series = jet::taylor::<{ MAX_ORDER + 2 }>(&k, alpha, &m, &s).control;
                let derivative = series[n].map(|x| x * factorial);
                worst = worst.max(norm(&derivative) / c);
            }
            println!(
                "c = {c}, p = {order}: ||u_c^(p+1)||_P / ||e||_P up to {worst:.3e}, bound {bound:.3e} ({:.2})",
                worst / bound
            );
            assert!(worst < bound, "c = {c}, p = {order}: {worst:e} above the bound {bound:e}");
        }
    }
}

fn far_start(rng: &mut Uniform, radius: f64) -> ([f64; 3], [f64; 3], Vec<f64>) {
    let master = [15.0, 20.0, 10.0];
    let d = Vector3::from_fn(|_, _| {
        // Box-Muller: a direction uniform on the sphere.
        let (u, v) = (rng.next().max(1e-300), rng.next());
        (-2.0 * u.ln()).sqrt() * (2.0 * std::f64::consts::PI * v).cos()
    })
    .normalize();
    let slave = [0, 1, 2].map(|i| master[i] + radius * d[i]);
    // alpha drawn anew every 0.25 s.
    let levels = (0..200).map(|_| rng.next()).collect();
    (master, slave, levels)
}

#[test]
fn far_starts_synchronize_at_20_ms_under_the_taylor_hold() {
    let k = shipped_gain("default").k;
    let h = 0.02;
    for (order, expected) in [(0, None), (MAX_ORDER, Some(8))] {
        let mut line = format!("order {order}:");
        for radius in [1e2, 1e3, 1e4] {
            let mut rng = Uniform(radius as u64);
            let synced = (0..8)
                .filter(|_| {
                    let (m, s, levels) = far_start(&mut rng, radius);
                    let alpha = |t: f64| levels[((t / 0.25) as usize).min(199)];
                    let norms = error_norms_with_hold(&k, h, 30.0, alpha, m, s, order);
                    norms.len() == 1501 && norms.last().unwrap() < &1e-6
                })
                .count();
            line += &format!(" R = {radius:e}: {synced}/8");
            match expected {
                Some(n) => assert_eq!(synced, n, "order {order}, R = {radius}"),
                // The zero-order hold loses the far starts at 20 ms.
                None if radius >= 1e3 => assert!(synced <= 1, "order 0, R = {radius}: {synced}/8"),
                None => {}
            }
        }
        println!("{line}");
    }
}
