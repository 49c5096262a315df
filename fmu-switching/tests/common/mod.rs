//! What the law's tests share: an instance configured through initialization.

use fmu_runtime::fmi2::fmi2Status::*;
use fmu_switching::{SwitchingLaw, Var};
use fmu_testing::Harness;

/// `h` set up (start 0, this stop time), its parameters set during initialization, initialized.
pub fn configured(
    h: Harness<SwitchingLaw>,
    reals: &[(Var, f64)],
    ints: &[(Var, i32)],
    stop: Option<f64>,
) -> Harness<SwitchingLaw> {
    assert_eq!(h.setup(0.0, stop), fmi2OK);
    h.enter_initialization();
    for &(v, x) in reals {
        assert_eq!(h.set_real(&[v as u32], &[x]), fmi2OK, "{v:?}");
    }
    for &(v, x) in ints {
        assert_eq!(h.set_integer(&[v as u32], &[x]), fmi2OK, "{v:?}");
    }
    assert_eq!(h.exit_initialization(), fmi2OK, "{:?}", h.take_log());
    h
}
