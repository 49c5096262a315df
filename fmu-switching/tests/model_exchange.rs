//! The law under a hostile model exchange importer, at the far ends of time and of its periods: the
//! reproducers of issue 23 (findings 2, 3 and 7). References are the laws as documentation.html states
//! them: an instant counts as reached within a relative 1e-9; sample k is taken at k Ts and holds until
//! (k + 1) Ts; U_k is SplitMix64's draw k.

use crate::common;
use fmu_runtime::fmi2::fmi2EventInfo;

use fmu_runtime::fmi2::fmi2Status::*;
use fmu_switching::{laws, SwitchingLaw as L, Var};
use fmu_testing::Harness;

/// A law in continuous-time mode after initialization with these parameters and this stop time and the
/// first event iteration.
fn law(reals: &[(Var, f64)], ints: &[(Var, i32)], stop: Option<f64>) -> Harness<L> {
    let h = common::configured(Harness::<L>::model_exchange("law"), reals, ints, stop);
    assert_eq!(h.new_discrete_states().0, fmi2OK);
    assert_eq!(h.enter_continuous_time_mode(), fmi2OK);
    h
}

/// The event iteration an importer makes at t, back in continuous-time mode after it.
fn event_at(h: &Harness<L>, t: f64) -> fmi2EventInfo {
    assert_eq!(h.set_time(t), fmi2OK);
    assert_eq!(h.enter_event_mode(), fmi2OK);
    let (status, info) = h.new_discrete_states();
    assert_eq!(status, fmi2OK, "{:?}", h.take_log());
    assert_eq!(h.enter_continuous_time_mode(), fmi2OK);
    info
}

fn next_event(info: fmi2EventInfo) -> f64 {
    assert_eq!(info.nextEventTimeDefined, 1, "{info:?}");
    info.nextEventTime
}

/// Finding 3: t / sample_period past 2^64 (sample_period = 2^-30 s, a legal value, at t = 2^35 s) must
/// neither wrap the sample index nor announce an event in the past. Powers of two keep every figure
/// exact: sample k = 2^65 is taken at k Ts = t, its draw is U_(k mod 2^64) = U_0 (SplitMix64's state
/// repeats with period 2^64 in k), and (k + 1) Ts rounds to t, so the next event is the next double.
#[test]
fn the_sample_index_does_not_wrap_at_2_to_the_64() {
    let (period, t) = (2f64.powi(-30), 2f64.powi(35));
    let random = law(&[(Var::SamplePeriod, period)], &[(Var::Law, 4), (Var::Seed, 7)], None);
    let next = next_event(event_at(&random, t));
    assert!(next > t, "nextEventTime {next} is not after t = {t}");
    assert_eq!(next, f64::from_bits(t.to_bits() + 1));
    assert_eq!(random.reals(&[Var::Alpha as u32]), vec![laws::splitmix64_uniform(7, 0)]);
    // A sampled sine is taken at the sample instant k Ts = t, not at u64::MAX Ts = 1.7e10 s.
    let reals = [(Var::SamplePeriod, period), (Var::SineOmega, 1e-6)];
    let sine = law(&reals, &[(Var::Law, 2)], None);
    event_at(&sine, t);
    assert_eq!(sine.reals(&[Var::Alpha as u32]), vec![0.5 + 0.5 * (1e-6 * t).sin()]);
}

/// At the far end of time: t / sample_period past the largest double (t = 1e300, 1e-9 s samples), and t
/// the largest double itself, which has no later instant to announce.
#[test]
fn the_law_holds_at_the_largest_times() {
    let h = law(&[(Var::SamplePeriod, 1e-9)], &[(Var::Law, 4)], None);
    let next = next_event(event_at(&h, 1e300));
    assert_eq!(next, f64::from_bits(1e300f64.to_bits() + 1));
    let info = event_at(&h, f64::MAX);
    assert_eq!(info.nextEventTimeDefined, 0, "{info:?}");
}

/// Finding 7, samples: with sample_period below 1e-9 t the relative tolerance spans several samples
/// (1e-5 s at t = 1e4 s against samples every 1e-6 s); an event at sample k must announce k + 1, not
/// skip ten. The tolerance never exceeds half a period.
#[test]
fn no_sample_is_skipped_however_short_the_period() {
    let h = law(&[(Var::SamplePeriod, 1e-6)], &[(Var::Law, 4)], None);
    let t = 1e4;
    let next = next_event(event_at(&h, t));
    assert!((next - (t + 1e-6)).abs() < 1e-11, "next sample {next}, expected {}", t + 1e-6);
    // And the one after it, landing there a rounding error early.
    let next2 = next_event(event_at(&h, next - 1e-12));
    assert!((next2 - (t + 2e-6)).abs() < 1e-11, "{next2}");
}

/// Finding 7, edges: S6's enable falls at 20 s; landing 1e-8 s before it is within the documented
/// relative 1e-9 (2e-8 s at 20 s), so the edge is reached: enable off, and the next event the rise at
/// 25 s, not 20 s again.
#[test]
fn an_edge_within_the_documented_tolerance_is_reached() {
    let reals = [
        (Var::SquarePeriod, 20.0),
        (Var::SquareDelay, 5.0),
        (Var::SquareDuty, 0.5),
        (Var::EnablePeriod, 10.0),
        (Var::EnableDelay, 5.0),
        (Var::EnableDuty, 0.5),
    ];
    let h = law(&reals, &[(Var::Law, 5), (Var::EnableLaw, 1)], None);
    let info = event_at(&h, 15.0);
    assert_eq!((h.get_boolean(&[Var::Enable as u32]).1, next_event(info)), (vec![true], 20.0));
    let info = event_at(&h, 20.0 - 1e-8);
    assert_eq!(h.get_boolean(&[Var::Enable as u32]).1, vec![false], "the fall at 20 s is reached");
    assert_eq!(next_event(info), 25.0);
    // The alpha wave's fall at 15 s, landed on 1e-8 s late and early.
    for t in [15.0 - 1e-8, 15.0 + 1e-8] {
        let h = law(&reals, &[(Var::Law, 5)], None);
        event_at(&h, t);
        assert_eq!(h.reals(&[Var::Alpha as u32]), vec![0.0], "t = {t}");
    }
}

/// Finding 2: a state past stopTime (fmi2SetTime is not held to it) reads back.
#[test]
fn a_state_past_stop_time_reads_back() {
    let h = law(&[], &[], Some(1.0));
    assert_eq!(h.set_time(2.0), fmi2OK);
    assert_eq!(h.state_round_trip(), fmi2OK, "{:?}", h.take_log());
}
