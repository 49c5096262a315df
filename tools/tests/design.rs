//! Gain design: each objective meets its own constraints, certificates survive the independent check,
//! the paper's figures are reproduced, and the command line answers bad requests clearly.

use crate::common;
use common::run_syncfmu;
use syncfmu::design::error_dynamics::{alpha_grid, Polytope};
use syncfmu::design::gain_file::GainFile;
use syncfmu::design::held_loop::{error_norms, settling_time, S1};
use syncfmu::design::lyapunov::check;
use syncfmu::design::sampled::{h_max, worst_radius};
use syncfmu::design::synthesis::{best_lyapunov, design, Objective, Request};

use syncfmu::design::paper::K as PAPER_K;

fn norm(k: &[f64; 3]) -> f64 {
    k.iter().map(|x| x * x).sum::<f64>().sqrt()
}

fn request(polytope: Polytope, objective: Objective) -> Request {
    Request { polytope, objective, kappa: 1e3, comm_step: None }
}

#[test]
fn papers_gain_has_a_box_certificate() {
    let (p, _) = best_lyapunov(&PAPER_K, Polytope::Box, 1e5);
    let c = check(&PAPER_K, &p.expect("the paper's gain is certifiable on the box"), Polytope::Box);
    assert!(c.is_valid(), "{:?}", c.failure());
    assert!(c.vertices.iter().all(|v| v.worst_lyapunov_eigenvalue < 0.0));
    // docs/reference-figures.md §2: box decay 1.77, segment decay 2.68 with the best P for this K.
    assert!((c.decay_rate - 1.77).abs() < 0.01, "{}", c.decay_rate);
    let (p, _) = best_lyapunov(&PAPER_K, Polytope::Segment, 1e5);
    let c = check(&PAPER_K, &p.unwrap(), Polytope::Segment);
    assert!((c.decay_rate - 2.68).abs() < 0.01, "{}", c.decay_rate);
}

#[test]
fn feasibility_designs_pass_the_independent_check() {
    for polytope in [Polytope::Box, Polytope::Segment] {
        let d = design(&request(polytope, Objective::Feasibility)).unwrap();
        let c = check(&d.k, &d.p, polytope);
        assert!(c.is_valid(), "{polytope:?}: {:?}", c.failure());
        assert_eq!(c.vertices.len(), if polytope == Polytope::Box { 32 } else { 2 });
    }
}

#[test]
fn min_gain_meets_its_decay_and_its_bound() {
    for polytope in [Polytope::Box, Polytope::Segment] {
        let d = design(&request(polytope, Objective::MinGain { decay: 2.0 })).unwrap();
        let c = check(&d.k, &d.p, polytope);
        assert!(c.decay_rate >= 2.0 - 1e-6, "{polytope:?}: certified {}", c.decay_rate);
        let bound = d.gain_bound.unwrap();
        assert!(norm(&d.k) <= bound * (1.0 + 1e-6), "{polytope:?}: ||K|| {} > mu {bound}", norm(&d.k));
        // A smaller bound must fail: mu is the optimum, not just some bound.
        let tighter = design(&request(polytope, Objective::MaxDecay { max_gain: bound * 0.9 }));
        let tighter_decay = tighter.map(|t| check(&t.k, &t.p, polytope).decay_rate).unwrap_or(0.0);
        assert!(tighter_decay < 2.0, "{polytope:?}: 0.9 mu still reaches decay {tighter_decay}");
    }
}

#[test]
fn max_decay_meets_its_bound_and_is_maximal() {
    let max_gain = 100.0;
    let d = design(&request(Polytope::Segment, Objective::MaxDecay { max_gain })).unwrap();
    let c = check(&d.k, &d.p, Polytope::Segment);
    assert!(c.is_valid());
    assert!(norm(&d.k) <= max_gain * (1.0 + 1e-6), "||K|| = {}", norm(&d.k));
    assert!(c.decay_rate >= d.posed_decay - 1e-6, "{} < {}", c.decay_rate, d.posed_decay);
    // 2% more decay under the same bound is infeasible (the bisection stops at 0.1%).
    let more = design(&request(Polytope::Segment, Objective::MinGain { decay: d.posed_decay * 1.02 })).unwrap();
    assert!(more.gain_bound.unwrap() > max_gain, "decay {} reachable under the bound", d.posed_decay * 1.02);
}

#[test]
fn sampled_design_at_20_ms_is_stable_on_the_fine_grid() {
    let mut r = request(Polytope::Segment, Objective::MinGain { decay: 2.0 });
    r.comm_step = Some(0.02);
    let d = design(&r).unwrap();
    let (radius, alpha) = worst_radius(&d.k, 0.02, &alpha_grid(1001));
    assert!(radius < 1.0, "spectral radius {radius} at alpha {alpha}");
    assert!(h_max(&d.k).unwrap() > 0.02);
}

#[test]
fn shipped_default_gain_meets_its_requirements() {
    let root = syncfmu::models::workspace_root();
    let file = GainFile::read(&root.join("tools/gains/default.json")).unwrap();
    let c = check(&file.k, &file.p_matrix(), file.certificate.polytope);
    assert!(c.is_valid(), "{:?}", c.failure());
    assert_eq!(c.polytope, Polytope::Segment);
    assert!(c.decay_rate >= 2.0 - 1e-6, "segment decay {}", c.decay_rate);
    assert!(norm(&file.k) <= 100.0);
    let h = h_max(&file.k).unwrap();
    assert!(h >= 0.02, "h_max {h}");
    assert!((file.h_max_s.unwrap() - h).abs() < 1e-9 * h, "the file's h_max is current");
    // Synchronization of the nonlinear loop with u held for 20 ms (S1: 0 -> 0.8 -> 1).
    let norms = error_norms(&file.k, 0.02, 30.0, |t| S1::read().alpha(t));
    let t = settling_time(&norms, 0.02, 1e-6).expect("synchronizes at 20 ms");
    assert!(t < 10.0, "below 1e-6 only from {t} s");
    assert!(*norms.last().unwrap() < 1e-9);
}

#[test]
fn papers_gain_file_holds_the_published_gain() {
    let root = syncfmu::models::workspace_root();
    let file = GainFile::read(&root.join("tools/gains/paper.json")).unwrap();
    assert_eq!(file.k, PAPER_K);
    assert!(check(&file.k, &file.p_matrix(), Polytope::Box).is_valid());
    assert!((file.h_max_s.unwrap() - 3.507e-3).abs() < 0.01 * 3.507e-3);
}

#[test]
fn communication_step_limit_is_real_for_the_papers_gain() {
    // Linear h_max 3.507 ms: synchronizes with u held 3 ms, diverges at 4 ms.
    let at = |h: f64| *error_norms(&PAPER_K, h, 10.0, |t| S1::read().alpha(t)).last().unwrap();
    assert!(at(3e-3) < 1e-9, "{}", at(3e-3));
    let diverged = at(4e-3);
    assert!(diverged.is_nan() || diverged >= 1.0, "{diverged}");
}

#[test]
fn gain_file_json_round_trip() {
    let (p, record) = best_lyapunov(&PAPER_K, Polytope::Box, 1e5);
    let file = GainFile::new(PAPER_K, &p.unwrap(), Polytope::Box, vec![], Some(0.001), record, "test".into());
    let dir = std::env::temp_dir().join(format!("syncfmu-json-{}", std::process::id()));
    let path = dir.join("g.json");
    file.write(&path).unwrap();
    let back = GainFile::read(&path).unwrap();
    assert_eq!(serde_json::to_value(&back).unwrap(), serde_json::to_value(&file).unwrap());
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn shipped_default_comes_from_the_command_its_file_records() {
    let root = syncfmu::models::workspace_root();
    let shipped = GainFile::read(&root.join("tools/gains/default.json")).unwrap();
    let path = std::env::temp_dir().join(format!("syncfmu-default-{}.json", std::process::id()));
    let words: Vec<&str> = shipped.command.split_whitespace().collect();
    let options = words.strip_prefix(&["cargo", "syncfmu"]).expect("a cargo syncfmu command");
    let out_at = options.iter().position(|&w| w == "--out").expect("the command names its output");
    let mut args = options.to_vec();
    args[out_at + 1] = path.to_str().unwrap();
    run_syncfmu(0, &args);
    let again = GainFile::read(&path).unwrap();
    std::fs::remove_file(&path).ok();
    for (a, b) in again.k.iter().zip(&shipped.k) {
        assert!((a - b).abs() <= 1e-6 * b.abs().max(1.0), "designed again {:?}, shipped {:?}", again.k, shipped.k);
    }
}

/// The design's numbers do not depend on how many BLAS threads the environment asks for: clarabel's BLAS
/// runs on one thread (design/lmi.rs). Before, OPENBLAS_NUM_THREADS=1 (which Dask's nanny leaves in the
/// process that starts a campaign, as the suite's campaign tests did before test_reproduce) moved the default
/// K by 1.3e-9 against the default's two threads, and `reproduce` then found no h*(c) table for it.
#[test]
fn the_design_is_the_same_whatever_blas_threads_the_environment_asks_for() {
    let shipped = common::shipped_gain("default");
    let words: Vec<&str> = shipped.command.split_whitespace().collect();
    let options = words.strip_prefix(&["cargo", "syncfmu"]).expect("a cargo syncfmu command");
    let out_at = options.iter().position(|&w| w == "--out").expect("the command names its output");
    let mut ks = vec![];
    for threads in ["1", "2", "4"] {
        let path = std::env::temp_dir().join(format!("syncfmu-threads-{}-{threads}.json", std::process::id()));
        let mut args = options.to_vec();
        args[out_at + 1] = path.to_str().unwrap();
        common::run_syncfmu_with(0, &args, &[("OPENBLAS_NUM_THREADS", threads)]);
        ks.push(GainFile::read(&path).unwrap().k);
        std::fs::remove_file(&path).ok();
    }
    assert!(ks.iter().all(|k| k == &ks[0]), "K by OPENBLAS_NUM_THREADS = 1, 2, 4: {ks:?}");
}

#[test]
fn infeasible_request_exits_3_and_writes_nothing() {
    let path = std::env::temp_dir().join(format!("syncfmu-infeasible-{}.json", std::process::id()));
    let err = run_syncfmu(3, &["design", "--comm-step", "0.1", "--out", path.to_str().unwrap()]).stderr;
    assert!(err.contains("infeasible"), "{err}");
    assert!(err.contains("nothing was written"));
    assert!(!path.exists());
}

#[test]
fn bad_command_line_values_are_named() {
    let cases: [(&[&str], i32, &str); 6] = [
        (&["design", "--decay", "-1"], 1, "--decay = -1 must be a non-negative number"),
        (&["design", "--polytope", "sphere"], 2, "invalid value 'sphere' for '--polytope"),
        (&["design", "--comm-step", "0"], 1, "--comm-step = 0 must be a positive number"),
        (&["verify-gains", "--k", "1,2"], 2, "expected three numbers K1,K2,K3, got 2"),
        (&["verify-gains", "--k", "1,x,3"], 2, "K2 = \"x\" is not a number"),
        (&["verify-gains", "/no/such/gains.json"], 1, "reading gain file /no/such/gains.json"),
    ];
    for (args, expected_code, expected) in cases {
        let err = run_syncfmu(expected_code, args).stderr;
        assert!(err.contains(expected), "{args:?}: {err}");
    }
}

#[test]
fn verify_gains_reports_the_papers_figures() {
    let out = run_syncfmu(0, &["verify-gains", "--k", &format!("{},{},{}", PAPER_K[0], PAPER_K[1], PAPER_K[2])]).stdout;
    assert!(out.contains("certificate (box)          valid"), "{out}");
    assert!(out.contains("h_max (linear, ZOH)        3.507"), "{out}");
}

#[test]
fn verify_gains_refuses_an_unstable_gain() {
    let err = run_syncfmu(4, &["verify-gains", "--k", "0,0,0"]).stderr;
    assert!(err.contains("no Lyapunov matrix certifies"), "{err}");
}
