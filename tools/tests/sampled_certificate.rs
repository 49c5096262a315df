//! The held loop's sampled-data certificate (tools/src/design/sampled_lkf/) against simulation: the
//! region it assumes (the master's box and speeds), and V falling at every communication point at the
//! certified step, from starts on the level set's boundary with alpha switching at random.

use fmu_controller::law;
use fmu_plant::physics;
use nalgebra::{Matrix3, Vector3};
use syncfmu::design::sampled_lkf::{largest_step, Region, MASTER_BOX, MASTER_RATES, MASTER_SPEED, TABLE_DECAY};

use crate::common;
use common::{advance, default_k, shipped_gain, visit_region, Uniform};

#[test]
fn master_stays_in_its_box_at_its_speeds() {
    // alpha fixed over the family, and alpha drawn anew every 0.1 s: 100 s each after a 20-s transient,
    // sampled every 1 ms. The certificate assumes this box, and at every state visited the rates of
    // (z, x, y) under the field at alpha = 0 and at alpha = 1 inside MASTER_RATES (MASTER_SPEED: the older
    // single box of speeds, kept for the comparison).
    let (mut lo, mut hi, mut speed) = ([f64::INFINITY; 3], [f64::NEG_INFINITY; 3], [0f64; 3]);
    let (mut rate_lo, mut rate_hi) = ([[f64::INFINITY; 3]; 2], [[f64::NEG_INFINITY; 3]; 2]);
    visit_region(|m, alpha| {
        let d = physics::derivatives(alpha, m, &[0.0; 3]);
        for i in 0..3 {
            lo[i] = lo[i].min(m[i]);
            hi[i] = hi[i].max(m[i]);
            speed[i] = speed[i].max(d[i].abs());
        }
        for (end, a) in [0.0, 1.0].into_iter().enumerate() {
            let [dx, dy, dz] = physics::derivatives(a, m, &[0.0; 3]);
            for (i, r) in [dz, dx, dy].into_iter().enumerate() {
                rate_lo[end][i] = rate_lo[end][i].min(r);
                rate_hi[end][i] = rate_hi[end][i].max(r);
            }
        }
    });
    println!("box [{lo:?}, {hi:?}], speeds {speed:?}, rates (z, x, y) at alpha 0 and 1 [{rate_lo:?}, {rate_hi:?}]");
    for end in 0..2 {
        for i in 0..3 {
            let (b_lo, b_hi) = MASTER_RATES[end][i];
            assert!(
                b_lo < rate_lo[end][i] && rate_hi[end][i] < b_hi,
                "rate {i} at alpha {end}: [{}, {}]",
                rate_lo[end][i],
                rate_hi[end][i]
            );
            // The margin is about 10% of the largest magnitude: not loose by more than 20% of it.
            let scale = rate_lo[end][i].abs().max(rate_hi[end][i].abs());
            assert!(
                rate_lo[end][i] - b_lo < 0.2 * scale && b_hi - rate_hi[end][i] < 0.2 * scale,
                "rate {i} at alpha {end}: box loose"
            );
        }
    }
    for i in 0..3 {
        assert!(MASTER_BOX[i].0 < lo[i] && hi[i] < MASTER_BOX[i].1, "component {i}: [{}, {}]", lo[i], hi[i]);
        assert!(speed[i] < MASTER_SPEED[i], "component {i}: speed {}", speed[i]);
        // The box is not loose by more than its margin of about 2 (measured 25.35, 29.95, 50.85).
        assert!(
            MASTER_BOX[i].1 - hi[i] < 4.0,
            "component {i}: {} above the largest value seen",
            MASTER_BOX[i].1 - hi[i]
        );
    }
}

#[test]
fn lyapunov_function_falls_at_every_communication_point_at_the_certified_step() {
    let k = default_k();
    let mut rng = Uniform(2024);
    for c in [1e-2, 1.0, 10.0] {
        let (h, cert) = largest_step(&k, &Region::held_loop(&k, c), TABLE_DECAY, 2e-3)
            .unwrap_or_else(|| panic!("level {c}: nothing certified"));
        let p = Matrix3::from_fn(|i, j| cert.p[i][j]);
        let v = |e: &[f64; 3]| {
            let e = Vector3::from_column_slice(e);
            (e.transpose() * p * e)[0]
        };
        let factor = (-2.0 * TABLE_DECAY * h).exp();
        for start in 0..4 {
            // The master on its attractor (after 20 s), the slave on the boundary e^T P e = c^2.
            let mut m = [15.0, 20.0, 10.0];
            for _ in 0..2000 {
                m = advance(0.0, m, [0.0; 3], 0.0, 0.01);
            }
            let dir = Vector3::from_fn(|_, _| rng.next() - 0.5);
            let e0 = dir * (c / v(&[dir[0], dir[1], dir[2]]).sqrt());
            let mut s = [m[0] + e0[0], m[1] + e0[1], m[2] + e0[2]];
            let mut worst: f64 = 0.0;
            for step in 0..(0.2 / h) as usize {
                let t = step as f64 * h;
                let alpha = rng.next();
                let before = v(&law::error(&m, &s));
                let u = law::control(&k, &m, &s);
                m = advance(alpha, m, [0.0; 3], t, h);
                s = advance(alpha, s, u, t, h);
                let after = v(&law::error(&m, &s));
                worst = worst.max(after / (factor * before));
                assert!(
                    after <= factor * before * (1.0 + 1e-9),
                    "c = {c}, h* = {h}, start {start}, step {step}: V {before:e} -> {after:e}"
                );
            }
            assert!(worst < 1.0, "c = {c}: largest V ratio {worst}");
        }
    }
}

/// `reproduce` takes a gain's h*(c) table from its shipped file when the table's certificates prove their
/// steps for the K it designed again (tools/src/cli/reproduce.rs): equal to the shipped K up to the solver's
/// tolerances, not digit for digit. A K moved by 1e-8 keeps every certificate; another gain keeps none.
#[test]
fn a_shipped_table_holds_for_its_gain_designed_again_and_not_for_another() {
    let default = shipped_gain("default");
    let table = default.sampled_certificate.as_ref().expect("default.json carries its h*(c) table");
    assert!(table.holds_for(&default.k));
    let moved = default.k.map(|x| x * (1.0 + 1e-8));
    assert!(table.holds_for(&moved), "K {:?}", moved);
    let paper = shipped_gain("paper").k;
    assert!(!table.holds_for(&paper), "the default's table proves nothing for the paper's K");
}
