//! The plant through the C functions of the runtime and its integrators against tight references.
//! (fmpy against scipy, the independent reference, is in tests/ at the top level.)

use fmu_plant::ode::{dopri5, rk4};
use fmu_plant::{physics, UnifiedChaoticSystem as Plant, Var};
use fmu_runtime::fmi2::fmi2Status::*;
use fmu_runtime::model::Type;
use fmu_runtime::VariableSet;
use fmu_testing::Harness;

const STATE: [u32; 3] = [Var::X as u32, Var::Y as u32, Var::Z as u32];

fn reference(alpha: f64, x0: [f64; 3], t1: f64) -> [f64; 3] {
    // Dormand-Prince at a tolerance 1e4 below anything compared against it.
    let tol = dopri5::Tolerances { rel_tol: 1e-15, abs_tol: 1e-15 };
    dopri5::integrate(|_, s| physics::derivatives(alpha, s, &[0.0; 3]), 0.0, x0, t1, tol).unwrap().0
}

fn distance(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max)
}

fn run(alpha: f64, h: f64, steps: usize, configure: impl Fn(&Harness<Plant>)) -> Vec<f64> {
    let p = Harness::<Plant>::new("plant");
    p.setup(0.0, None);
    p.enter_initialization();
    configure(&p);
    assert_eq!(p.set_real(&[Var::Alpha as u32], &[alpha]), fmi2OK);
    p.exit_initialization();
    for i in 0..steps {
        assert_eq!(p.step(i as f64 * h, h), fmi2OK);
    }
    p.reals(&STATE)
}

#[test]
fn variable_table_is_consistent() {
    fmu_runtime::check_table::<Var>().unwrap();
}

#[test]
fn equations_and_step_write_only_calculated_variables() {
    let inputs = [(Var::Alpha, 0.4), (Var::U1, 1.5), (Var::U2, -2.0), (Var::U3, 0.25)];
    fmu_testing::check_writes_calculated_only::<Plant>(&inputs, 0.0, 1e-2).unwrap();
    let rk4 = [(Var::Solver, 1.0), (Var::Alpha, 1.0)];
    fmu_testing::check_writes_calculated_only::<Plant>(&rk4, 3.0, 1e-2).unwrap();
}

#[test]
fn starts_at_the_initial_value_parameters() {
    let p = Harness::<Plant>::new("plant");
    p.setup(0.0, None);
    p.enter_initialization();
    assert_eq!(p.reals(&STATE), vec![15.0, 20.0, 10.0]);
    p.set_real(&[Var::X0 as u32, Var::Y0 as u32, Var::Z0 as u32], &[25.0, -5.0, 15.0]);
    p.exit_initialization();
    assert_eq!(p.reals(&STATE), vec![25.0, -5.0, 15.0]);
}

#[test]
fn rk4_converges_with_order_four() {
    // Error after 0.2 s against the reference, substeps 2e-3 and 1e-3: ratio near 2^4 = 16.
    let exact = reference(1.0, [15.0, 20.0, 10.0], 0.2);
    let error = |substep: f64| {
        let x = rk4::integrate(|_, s| physics::derivatives(1.0, s, &[0.0; 3]), 0.0, [15.0, 20.0, 10.0], 0.2, substep);
        distance(&x.unwrap(), &exact)
    };
    let ratio = error(2e-3) / error(1e-3);
    assert!((14.0..18.0).contains(&ratio), "ratio {ratio}");
}

#[test]
fn adaptive_error_follows_its_tolerance() {
    // Over 1 s (one call, no communication steps), for each family member.
    for alpha in [0.0, 0.8, 1.0] {
        let exact = reference(alpha, [15.0, 20.0, 10.0], 1.0);
        for rel_tol in [1e-6, 1e-9, 1e-12] {
            let tol = dopri5::Tolerances { rel_tol, abs_tol: rel_tol };
            let f = |_: f64, s: &[f64; 3]| physics::derivatives(alpha, s, &[0.0; 3]);
            let (x, _) = dopri5::integrate(f, 0.0, [15.0, 20.0, 10.0], 1.0, tol).unwrap();
            // Local tolerance times the growth of errors along a chaotic orbit in 1 s (about 1e3).
            let error = distance(&x, &exact);
            assert!(error < 1e4 * rel_tol * 20.0, "alpha {alpha} rel_tol {rel_tol}: error {error}");
        }
    }
}

#[test]
fn default_solver_at_1ms_matches_the_reference() {
    // 2 s in communication steps of 1 ms; the scipy comparison in tests/ asks for 1e-6.
    for alpha in [0.0, 0.8, 1.0] {
        let x = run(alpha, 1e-3, 2000, |_| {});
        let error = distance(&x, &reference(alpha, [15.0, 20.0, 10.0], 2.0));
        assert!(error < 2e-7, "alpha {alpha}: {error}");
    }
}

#[test]
fn rk4_mode_is_the_plain_method_with_a_shortened_last_substep() {
    // A 2.5 ms communication step with fixed_step 1 ms: substeps 1, 1 and 0.5 ms, bit for bit.
    let x = run(0.8, 2.5e-3, 1, |p| {
        p.set_integer(&[Var::Solver as u32], &[1]);
    });
    let direct = rk4::integrate(|_, s| physics::derivatives(0.8, s, &[0.0; 3]), 0.0, [15.0, 20.0, 10.0], 2.5e-3, 1e-3);
    assert_eq!(x, direct.unwrap().to_vec());
}

#[test]
fn rk4_at_1ms_has_the_known_error_for_chen() {
    // docs/reference-figures.md §4: plain RK4 at 1 ms is off by about 1e-4 after 2 s for alpha = 1.
    let x = run(1.0, 1e-3, 2000, |p| {
        p.set_integer(&[Var::Solver as u32], &[1]);
    });
    let error = distance(&x, &reference(1.0, [15.0, 20.0, 10.0], 2.0));
    assert!((3e-5..3e-4).contains(&error), "{error}");
}

#[test]
fn inputs_are_held_over_the_step() {
    // One 10 ms step with u = (1, -2, 3) equals integrating with that constant u.
    let p = Harness::<Plant>::new("plant");
    p.initialize();
    p.set_real(&[Var::Alpha as u32, Var::U1 as u32, Var::U2 as u32, Var::U3 as u32], &[0.3, 1.0, -2.0, 3.0]);
    assert_eq!(p.step(0.0, 0.01), fmi2OK);
    let tol = dopri5::Tolerances { rel_tol: 1e-11, abs_tol: 1e-12 };
    let f = |_: f64, s: &[f64; 3]| physics::derivatives(0.3, s, &[1.0, -2.0, 3.0]);
    let (x, _) = dopri5::integrate(f, 0.0, [15.0, 20.0, 10.0], 0.01, tol).unwrap();
    assert_eq!(p.reals(&STATE), x.to_vec());
}

#[test]
fn steps_end_exactly_at_t_plus_h() {
    let p = Harness::<Plant>::new("plant");
    p.initialize();
    let mut t = 0.0;
    for h in [1e-3, 0.37, 2e-4, 0.05] {
        assert_eq!(p.step(t, h), fmi2OK);
        t += h;
        assert_eq!(p.last_successful_time(), (fmi2OK, t));
    }
}

#[test]
fn plant_bad_inputs() {
    let p = Harness::<Plant>::new("plant");
    p.initialize();
    let before = p.reals(&STATE);
    type Case<'a> = (&'a str, Box<dyn Fn() -> fmu_runtime::fmi2::fmi2Status + 'a>, &'a str);
    let cases: [Case; 5] = [
        (
            "alpha above 1",
            Box::new(|| p.set_real(&[Var::Alpha as u32], &[1.5])),
            "alpha = 1.5 is outside its range [0.0, 1.0]",
        ),
        ("alpha negative", Box::new(|| p.set_real(&[Var::Alpha as u32], &[-0.01])), "alpha = -0.01 is outside"),
        ("u NaN", Box::new(|| p.set_real(&[Var::U2 as u32], &[f64::NAN])), "u2 = NaN is not a finite number"),
        ("x0 after init", Box::new(|| p.set_real(&[Var::X0 as u32], &[1.0])), "x0 is a fixed parameter"),
        (
            "solver as Real",
            Box::new(|| p.set_real(&[Var::Solver as u32], &[1.0])),
            "value reference 10 is solver (Integer), not Real",
        ),
    ];
    for (case, call, expected) in cases {
        assert_eq!(call(), fmi2Error, "{case}");
        let log = p.take_log();
        assert!(log.last().is_some_and(|l| l.message.contains(expected)), "{case}: {log:?}");
    }
    assert_eq!(p.reals(&STATE), before);
    assert_eq!(p.step(0.0, 1e-3), fmi2OK, "still usable");
}

#[test]
fn parameter_ranges_are_checked_before_initialization() {
    let p = Harness::<Plant>::new("plant");
    for (vr, value, expected) in [
        (Var::RelTol, 0.0, "rel_tol = 0.0 is outside its range [1e-14, 0.01]"),
        (Var::FixedStep, -1e-3, "fixed_step = -0.001 is outside"),
        (Var::AbsTol, f64::INFINITY, "abs_tol = inf is not a finite number"),
    ] {
        assert_eq!(p.set_real(&[vr as u32], &[value]), fmi2Error);
        assert!(p.take_log()[0].message.contains(expected));
    }
    assert_eq!(p.set_integer(&[Var::Solver as u32], &[2]), fmi2Error);
    assert!(p.take_log()[0].message.contains("solver = 2 is outside its range [0, 1]"));
}

#[test]
fn setup_experiment_tolerance_becomes_rel_tol() {
    let p = Harness::<Plant>::new("plant");
    assert_eq!(p.setup_with_tolerance(1e-8), fmi2OK);
    p.enter_initialization();
    assert_eq!(p.reals(&[Var::RelTol as u32]), vec![1e-8]);
    // A value set afterwards wins.
    p.set_real(&[Var::RelTol as u32], &[1e-9]);
    assert_eq!(p.reals(&[Var::RelTol as u32]), vec![1e-9]);

    let q = Harness::<Plant>::new("plant");
    assert_eq!(q.setup_with_tolerance(0.5), fmu_runtime::fmi2::fmi2Status::fmi2Warning);
    let log = q.take_log();
    assert!(log[0].message.contains("tolerance = 0.5 ignored: rel_tol = 0.5 is outside its range"), "{log:?}");
    q.enter_initialization();
    assert_eq!(q.reals(&[Var::RelTol as u32]), vec![1e-11], "the default stays");

    // The adoption is logged (category logInfo) with debug logging on, and only then.
    assert!(p.take_log().iter().all(|l| l.category != "logInfo"), "debug logging was off");
    let r = Harness::<Plant>::new("plant");
    r.set_debug_logging(true, &["logInfo"]);
    assert_eq!(r.setup_with_tolerance(1e-4), fmi2OK);
    let log = r.take_log();
    assert_eq!(log.len(), 1, "{log:?}");
    assert_eq!(log[0].category, "logInfo");
    assert_eq!(log[0].message, "fmi2SetupExperiment: tolerance = 0.0001 adopted as rel_tol (was 1e-11)");
}

#[test]
fn blow_up_is_discarded_and_the_last_good_state_kept() {
    // Finite but enormous initial values overflow within the first step. (Not 1e200: there der(y), with
    // x z = -1e400, is already infinite at t = 0, and fmi2ExitInitializationMode refuses: no value is
    // ever readable non-finite with fmi2OK.)
    for solver in [0, 1] {
        let p = Harness::<Plant>::new("plant");
        p.setup(0.0, None);
        p.enter_initialization();
        p.set_real(&[Var::X0 as u32, Var::Z0 as u32], &[1e150, -1e150]);
        p.set_integer(&[Var::Solver as u32], &[solver]);
        p.exit_initialization();
        // Every Real value, not only the state: the step writes only on success, so the runtime keeps no copy.
        let reals: Vec<u32> = Var::ALL.iter().filter(|v| v.spec().ty == Type::Real).map(|&v| v as u32).collect();
        let start = p.reals(&reals);
        assert_eq!(p.step(0.0, 0.1), fmi2Discard, "solver {solver}");
        assert_eq!(p.reals(&reals), start);
        assert_eq!(p.last_successful_time(), (fmi2OK, 0.0));
        assert_eq!(p.terminated(), (fmi2OK, true));
        assert!(p.take_log().iter().any(|l| l.category == "logStatusDiscard"));
    }
}

#[test]
fn two_instances_stay_independent() {
    let master = Harness::<Plant>::new("master");
    let slave = Harness::<Plant>::new("slave");
    master.initialize();
    slave.setup(0.0, None);
    slave.enter_initialization();
    slave.set_real(&[Var::X0 as u32, Var::Y0 as u32, Var::Z0 as u32], &[25.0, -5.0, 15.0]);
    slave.exit_initialization();
    for i in 0..500 {
        master.step(i as f64 * 1e-3, 1e-3);
        slave.step(i as f64 * 1e-3, 1e-3);
    }
    let alone = run(0.0, 1e-3, 500, |_| {});
    assert_eq!(master.reals(&STATE), alone, "the slave did not disturb the master");
    assert_ne!(slave.reals(&STATE), alone);
}

#[test]
fn fmu_state_round_trip_reproduces_the_trajectory() {
    let p = Harness::<Plant>::new("plant");
    p.initialize();
    p.set_real(&[Var::Alpha as u32], &[0.8]);
    for i in 0..100 {
        p.step(i as f64 * 1e-3, 1e-3);
    }
    let (_, state) = p.get_state();
    let (_, bytes) = p.serialize(state);
    let trajectory = |p: &Harness<Plant>| -> Vec<u64> {
        (100..600)
            .flat_map(|i| {
                p.step(i as f64 * 1e-3, 1e-3);
                p.reals(&STATE).into_iter().map(f64::to_bits)
            })
            .collect()
    };
    let first = trajectory(&p);
    p.set_state(state);
    assert_eq!(trajectory(&p), first);
    let other = Harness::<Plant>::new("other");
    let (status, copy) = other.deserialize(&bytes);
    assert_eq!(status, fmi2OK);
    other.set_state(copy);
    assert_eq!(trajectory(&other), first);
    p.free_state(state);
    other.free_state(copy);
}

/// Runs `f` on another thread and fails if it takes longer than `limit` (a hang fails, not blocks, the run).
fn within<T: Send + 'static>(limit: std::time::Duration, f: impl FnOnce() -> T + Send + 'static) -> T {
    let (tx, rx) = std::sync::mpsc::channel();
    std::thread::spawn(move || tx.send(f()));
    rx.recv_timeout(limit).unwrap_or_else(|_| panic!("no answer within {limit:?}"))
}

/// Issue 14, finding 1: every solver has a bound on the work of one step. A step that needs more substeps
/// than ode::MAX_SUBSTEPS returns fmi2Discard at once, with a message naming the limit; the state of t is
/// kept. (RK4 had no limit: doStep(0, 1e300) never returned.)
#[test]
fn the_work_of_one_step_is_bounded_for_every_solver() {
    let limit = fmu_plant::ode::MAX_SUBSTEPS.to_string();
    for (solver, fixed_step, h) in [(1, 1e-3, 1e300), (1, 1e-3, 1e6), (1, 1e-9, 1.0), (0, 1e-3, 1e300), (0, 1e-3, 1e6)]
    {
        let (status, log, x) = within(std::time::Duration::from_secs(20), move || {
            let p = Harness::<Plant>::new("plant");
            p.setup(0.0, None);
            p.enter_initialization();
            p.set_integer(&[Var::Solver as u32], &[solver]);
            p.set_real(&[Var::FixedStep as u32], &[fixed_step]);
            p.exit_initialization();
            let status = p.step(0.0, h);
            (status, p.take_log(), p.reals(&STATE))
        });
        let case = format!("solver {solver}, fixed_step {fixed_step}, h {h}");
        assert_eq!(status, fmi2Discard, "{case}");
        assert_eq!(x, vec![15.0, 20.0, 10.0], "{case}: the state of t is kept");
        let message = &log.last().unwrap().message;
        if solver == 1 {
            assert!(message.contains(&limit), "{case}: {message}");
        }
        assert!(message.len() < 250, "{case}: {message}");
    }
}

/// The limit does not touch a step within it: RK4 at the limit, 1e-4 s in substeps of 1e-9 s.
#[test]
fn a_step_within_the_substep_limit_runs() {
    let x = run(0.0, 1e-4, 1, |p| {
        p.set_integer(&[Var::Solver as u32], &[1]);
        p.set_real(&[Var::FixedStep as u32], &[1e-9]);
    });
    assert!(x.iter().all(|v| v.is_finite()));
}
