//! The switching law through the runtime's C functions: values at communication points.

use crate::common;

use fmu_runtime::fmi2::fmi2Status::*;
use fmu_switching::{laws, SwitchingLaw as L, Var};
use fmu_testing::Harness;

fn law(setup: &[(Var, f64)], ints: &[(Var, i32)]) -> Harness<L> {
    common::configured(Harness::<L>::new("law"), setup, ints, None)
}

/// alpha at every communication point k h, k = 0..n.
fn trace(h: &Harness<L>, step: f64, n: usize) -> Vec<f64> {
    let mut out = vec![h.reals(&[Var::Alpha as u32])[0]];
    for k in 0..n {
        h.step(k as f64 * step, step);
        out.push(h.reals(&[Var::Alpha as u32])[0]);
    }
    out
}

#[test]
fn default_is_the_papers_step_sequence() {
    let h = law(&[], &[]);
    let a = trace(&h, 1e-3, 30_000);
    assert_eq!((a[0], a[9_999], a[10_000], a[19_999], a[20_000], a[30_000]), (0.0, 0.0, 0.8, 0.8, 1.0, 1.0));
}

#[test]
fn sampled_sine_is_held_between_samples() {
    let h = law(&[(Var::SamplePeriod, 0.25)], &[(Var::Law, 2)]);
    let a = trace(&h, 1e-3, 1000);
    assert_eq!(a[249], 0.5, "held from t = 0");
    assert_eq!(a[250], 0.5 + 0.5 * 0.25f64.sin());
    assert_eq!(a[499], a[250]);
    assert_eq!(a[500], 0.5 + 0.5 * 0.5f64.sin());
}

#[test]
fn random_law_is_reproducible_and_seeded() {
    let run = |seed: i32| {
        let h = law(&[(Var::SamplePeriod, 0.1)], &[(Var::Law, 4), (Var::Seed, seed)]);
        trace(&h, 0.01, 300)
    };
    let a = run(42);
    assert_eq!(a, run(42));
    assert_ne!(a, run(43));
    assert_eq!(a[0], laws::splitmix64_uniform(42, 0));
    assert_eq!(a[10], laws::splitmix64_uniform(42, 1));
    assert_eq!(a[299], laws::splitmix64_uniform(42, 29));
    // A coarser communication step sees the same samples.
    let h = law(&[(Var::SamplePeriod, 0.1)], &[(Var::Law, 4), (Var::Seed, 42)]);
    let coarse = trace(&h, 0.05, 60);
    assert_eq!(coarse[2], a[10]);
}

#[test]
fn square_waves_of_the_on_off_scenario() {
    let h = law(&[], &[(Var::Law, 5), (Var::EnableLaw, 1)]);
    let mut samples = vec![];
    for k in 0..30_000usize {
        if k % 2500 == 0 {
            let (_, enable) = h.get_boolean(&[Var::Enable as u32]);
            samples.push((k as f64 * 1e-3, h.reals(&[Var::Alpha as u32])[0], enable[0]));
        }
        h.step(k as f64 * 1e-3, 1e-3);
    }
    let expected_alpha = [0.0, 0.0, 1.0, 1.0, 1.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 1.0];
    let expected_enable = [false, false, true, true, false, false, true, true, false, false, true, true];
    for (i, (t, alpha, enable)) in samples.iter().enumerate() {
        assert_eq!(*alpha, expected_alpha[i], "alpha at {t}");
        assert_eq!(*enable, expected_enable[i], "enable at {t}");
    }
}

#[test]
fn inconsistent_parameters_are_refused_at_the_end_of_initialization() {
    let h = Harness::<L>::new("law");
    h.setup(0.0, None);
    h.enter_initialization();
    h.set_integer(&[Var::Law as u32], &[4]);
    assert_eq!(h.exit_initialization(), fmi2Error);
    assert!(h.take_log()[0].message.contains("law = 4 (random) needs sample_period > 0"));
    h.set_real(&[Var::SamplePeriod as u32], &[0.1]);
    assert_eq!(h.exit_initialization(), fmi2OK, "fixed, it goes on");

    let h = Harness::<L>::new("law");
    h.setup(0.0, None);
    h.enter_initialization();
    h.set_integer(&[Var::Law as u32], &[2]);
    h.set_real(&[Var::Amplitude as u32, Var::Bias as u32], &[0.6, 0.5]);
    assert_eq!(h.exit_initialization(), fmi2Error);
    assert!(h.take_log()[0].message.contains("bias = 0.5 and amplitude = 0.6 take alpha outside [0, 1]"));
}

#[test]
fn variable_table_is_consistent() {
    fmu_runtime::check_table::<Var>().unwrap();
}

#[test]
fn equations_write_only_calculated_variables() {
    for law in 0..=5 {
        let inputs = [(Var::Law, f64::from(law)), (Var::SamplePeriod, 0.25), (Var::EnableLaw, 1.0)];
        fmu_testing::check_writes_calculated_only::<L>(&inputs, 1.3, 1e-3).unwrap();
    }
}

/// Issue 14, finding 6: alpha is never returned outside its declared [0, 1] (the sine at t = 1e303 with
/// omega = 1e6 gave NaN with fmi2OK): the FMU refuses to leave initialization at such a time, naming alpha.
#[test]
fn alpha_is_never_nan_with_ok() {
    let h = Harness::<L>::new("law");
    h.setup(1e303, None);
    h.enter_initialization();
    h.set_integer(&[Var::Law as u32], &[2]);
    h.set_real(&[Var::SineOmega as u32], &[1e6]);
    assert_eq!(h.exit_initialization(), fmi2Error);
    let log = h.take_log();
    assert!(log.last().unwrap().message.contains("alpha = NaN is not a finite number"), "{log:?}");
    let (status, alpha) = h.get_real(&[Var::Alpha as u32]);
    assert_eq!(status, fmi2Error, "{alpha:?}");
}
