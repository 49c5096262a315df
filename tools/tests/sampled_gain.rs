//! The gain designed for the held loop (tools/gains/sampled.json, `design --objective max-sampled-step`,
//! tools/src/design/sampled_synthesis.rs): designed again by the command its file records, its h*(c) table
//! checked again with nalgebra at every vertex of every level, and simulated (u held over each step, the
//! plant's own solver, alpha by the SwitchingLaw's laws at the communication points) on the paper's
//! scenarios at the steps the README claims for it: every scenario at the certified h*(1e-2) and at 15 ms,
//! S1 also at 20 ms (the aim for its S1 limit). At 20 ms S0 Chen-Lorenz-Lu diverges with this gain,
//! and S1 from 22.5 ms (measured; not asserted).

use syncfmu::cosim::scenario::Scenario;
use syncfmu::design::gain_file::GainFile;
use syncfmu::design::held_loop::error_norms_from;
use syncfmu::design::sampled_lkf::{check, Region};

use crate::common;
use common::shipped_gain as shipped;

fn h_star(file: &GainFile, c: f64) -> f64 {
    let table = file.sampled_certificate.as_ref().expect("the gain file carries its h*(c) table");
    table.levels.iter().find(|l| l.c == c).and_then(|l| l.h_star_s).expect("certified at that level")
}

#[test]
fn shipped_sampled_gain_comes_from_the_command_its_file_records() {
    let file = shipped("sampled");
    let path = std::env::temp_dir().join(format!("syncfmu-sampled-{}.json", std::process::id()));
    let words: Vec<&str> = file.command.split_whitespace().collect();
    let options = words.strip_prefix(&["cargo", "syncfmu"]).expect("a cargo syncfmu command");
    assert!(options.contains(&"max-sampled-step"), "{}", file.command);
    let out_at = options.iter().position(|&w| w == "--out").expect("the command names its output");
    let mut args = options.to_vec();
    args[out_at + 1] = path.to_str().unwrap();
    common::run_syncfmu(0, &args);
    let again = GainFile::read(&path).unwrap();
    std::fs::remove_file(&path).ok();
    // The search is deterministic (the same solves in the same order): only floating-point noise differs.
    for (a, b) in again.k.iter().zip(&file.k) {
        assert!((a - b).abs() <= 1e-6 * b.abs().max(1.0), "designed again {:?}, shipped {:?}", again.k, file.k);
    }
    for c in [1e-2, 1.0, 10.0] {
        assert!((h_star(&again, c) - h_star(&file, c)).abs() <= 1e-9, "h*({c}) differs");
    }
}

#[test]
fn its_certificate_holds_at_every_level_and_beats_the_other_gains() {
    let file = shipped("sampled");
    let table = file.sampled_certificate.as_ref().unwrap();
    let mut checked = 0;
    for level in &table.levels {
        let Some(cert) = &level.certificate else { continue };
        let worst = check(&file.k, &Region::held_loop(&file.k, level.c), cert);
        assert!(worst < 0.0, "c = {}: largest vertex eigenvalue {worst}", level.c);
        assert_eq!(Some(cert.h), level.h_star_s);
        // The same certificate does not survive a step 4 times longer: the check can fail.
        let mut longer = cert.clone();
        longer.h *= 4.0;
        assert!(check(&file.k, &Region::held_loop(&file.k, level.c), &longer) >= 0.0, "c = {}", level.c);
        checked += 1;
    }
    assert!(checked >= 9, "only {checked} levels certified");
    // What it was designed for: a longer certified step at small errors than either other shipped gain.
    let mine = h_star(&file, 1e-2);
    for other in ["default", "paper"] {
        let theirs = h_star(&shipped(other), 1e-2);
        assert!(mine > 1.3 * theirs, "h*(1e-2) {mine} against {other}'s {theirs}");
    }
    let norm = file.k.iter().map(|x| x * x).sum::<f64>().sqrt();
    let bound: f64 =
        file.command.split_whitespace().skip_while(|&w| w != "--max-gain").nth(1).unwrap().parse().unwrap();
    assert!(norm <= bound * (1.0 + 1e-6), "||K|| = {norm} above --max-gain {bound}");
}

/// alpha at communication time t as the SwitchingLaw gives it (laws 1 to 4; the law is evaluated at the
/// sampled instant, the random law by its sample index). None for a law this test does not evaluate.
fn alpha_of(s: &Scenario) -> Option<impl Fn(f64) -> f64> {
    use fmu_switching::laws;
    let real = |name: &str| {
        s.law.get(name).map(|v| v.as_float().or_else(|| v.as_integer().map(|i| i as f64)).expect("a number"))
    };
    let law = real("law")? as i64;
    let period = real("sample_period").unwrap_or(0.0);
    let held = move |t: f64| if period > 0.0 { laws::sample_index(t, period) * period } else { t };
    let at: Box<dyn Fn(f64) -> f64> = match law {
        1 => {
            let steps: Vec<(f64, f64)> = (1..=real("step_count")? as usize)
                .map(|i| (real(&format!("step_time{i}")).unwrap(), real(&format!("step_level{i}")).unwrap()))
                .collect();
            let a0 = real("alpha0")?;
            Box::new(move |t| laws::steps(t, a0, &steps))
        }
        2 => {
            let (w, a, b) = (real("sine_omega")?, real("amplitude")?, real("bias")?);
            Box::new(move |t| laws::sine(held(t), w, a, b))
        }
        3 => {
            let (f0, f1, d, a, b) =
                (real("chirp_f0")?, real("chirp_f1")?, real("chirp_duration")?, real("amplitude")?, real("bias")?);
            Box::new(move |t| laws::chirp(held(t), f0, f1, d, a, b))
        }
        4 => {
            let (seed, lo, hi) = (real("seed")? as u64, real("random_low")?, real("random_high")?);
            Box::new(move |t| {
                lo + (hi - lo) * laws::splitmix64_uniform(seed, laws::draw_index(laws::sample_index(t, period)))
            })
        }
        _ => return None,
    };
    Some(move |t: f64| at(t).clamp(0.0, 1.0))
}

#[test]
fn synchronizes_the_paper_scenarios_at_the_steps_it_claims() {
    let file = shipped("sampled");
    let steps = [h_star(&file, 1e-2), 0.015];
    let mut runs = 0;
    for scenario in Scenario::all().unwrap() {
        // S6 switches the controller off and on: the held-loop simulation here always controls.
        if scenario.switches_controller() {
            continue;
        }
        let alpha = alpha_of(&scenario).unwrap_or_else(|| panic!("{}: a law this test cannot evaluate", scenario.name));
        for h in steps {
            let norms = error_norms_from(&file.k, h, scenario.duration, &alpha, scenario.master_ic, scenario.slave_ic);
            let last = *norms.last().unwrap();
            assert!(last < 1e-9, "{} at {:.4} ms: final ||e|| {last:e}", scenario.name, h * 1e3);
            runs += 1;
        }
        if scenario.name == "S1" {
            let norms =
                error_norms_from(&file.k, 0.02, scenario.duration, &alpha, scenario.master_ic, scenario.slave_ic);
            assert!(*norms.last().unwrap() < 1e-9, "S1 at 20 ms: final ||e|| {:e}", norms.last().unwrap());
            runs += 1;
        }
    }
    assert!(runs >= 29, "{runs} runs");
}
