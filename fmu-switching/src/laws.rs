//! Signals of time: the paper's switching laws for alpha (§4) and for the controller's enable (§4.6).
//! Every law is right-continuous: at a switching instant it already has its new value.

/// Communication points are sums or multiples of a step and may miss a switching instant by rounding:
/// an instant counts as reached within this tolerance relative to it (of 1 s below 1 s), and never
/// within more than half the time to its law's neighbouring instant (a sample period, a phase of a
/// square wave): however short the period, no instant is passed over as reached early.
const INSTANT_TOLERANCE: f64 = 1e-9;

/// The tolerance of [`reached`] at this instant, for instants `spacing` apart.
fn tolerance(instant: f64, spacing: f64) -> f64 {
    (INSTANT_TOLERANCE * instant.abs().max(1.0)).min(0.5 * spacing)
}

fn reached(t: f64, instant: f64) -> bool {
    reached_spaced(t, instant, f64::INFINITY)
}

/// Whether t has reached an instant of a law whose instants are at least `spacing` apart.
fn reached_spaced(t: f64, instant: f64, spacing: f64) -> bool {
    t >= instant - tolerance(instant, spacing)
}

/// The first double after t: the next instant where t / period is below the resolution of t.
fn after(t: f64) -> f64 {
    match t {
        _ if t > 0.0 => f64::from_bits(t.to_bits() + 1),
        _ if t < 0.0 => f64::from_bits(t.to_bits() - 1),
        _ => f64::from_bits(1),
    }
}

/// `next` if it lies after t; otherwise (rounded onto t, or before it, when the period is below the
/// resolution of t) the first double after t: a time event is never in the past.
fn not_before(next: f64, t: f64) -> f64 {
    if next > t {
        next
    } else {
        after(t)
    }
}

/// Up to three steps: `initial` before the first time, then each level from its time on.
pub fn steps(t: f64, initial: f64, steps: &[(f64, f64)]) -> f64 {
    steps.iter().rev().find(|(time, _)| reached(t, *time)).map_or(initial, |&(_, level)| level)
}

/// bias + amplitude sin(omega t), omega in rad/s. sin from the libm crate, not the platform's C library:
/// the same bits on linux64 and win64 (Cargo.toml, docs/windows.md).
pub fn sine(t: f64, omega: f64, amplitude: f64, bias: f64) -> f64 {
    bias + amplitude * libm::sin(omega * t)
}

/// bias + amplitude sin(phase(t)), the frequency rising linearly from f0 to f1 (Hz) over `duration`,
/// then staying at f1: phase = 2 pi (f0 t + (f1 - f0) t^2 / (2 duration)) up to `duration`.
pub fn chirp(t: f64, f0: f64, f1: f64, duration: f64, amplitude: f64, bias: f64) -> f64 {
    bias + amplitude * libm::sin(2.0 * std::f64::consts::PI * chirp_cycles(t, f0, f1, duration))
}

/// The chirp's phase in cycles: the integral of its instantaneous frequency.
pub fn chirp_cycles(t: f64, f0: f64, f1: f64, duration: f64) -> f64 {
    let tau = t.min(duration);
    let mut cycles = f0 * tau + (f1 - f0) * tau * tau / (2.0 * duration);
    if t > duration {
        cycles += f1 * (t - duration);
    }
    cycles
}

/// `high` on [delay + n period, delay + (n + duty) period) for n >= 0, `low` elsewhere (and before delay).
pub fn square(t: f64, period: f64, delay: f64, duty: f64, low: f64, high: f64) -> f64 {
    let spacing = square_spacing(period, duty);
    if !reached_spaced(t, delay, spacing) {
        return low;
    }
    let n = last_rise(t, period, delay, spacing);
    if reached_spaced(t, delay + (n + duty) * period, spacing) {
        low
    } else {
        high
    }
}

/// The shorter of a square wave's two phases: the least time between two of its edges.
fn square_spacing(period: f64, duty: f64) -> f64 {
    duty.min(1.0 - duty) * period
}

/// n of the last rise delay + n period reached at t (t past the delay): the quotient, corrected by one
/// where it and the tolerance disagree.
fn last_rise(t: f64, period: f64, delay: f64, spacing: f64) -> f64 {
    let n = ((t - delay) / period).floor().max(0.0);
    if reached_spaced(t, delay + (n + 1.0) * period, spacing) {
        n + 1.0
    } else if n > 0.0 && !reached_spaced(t, delay + n * period, spacing) {
        n - 1.0
    } else {
        n
    }
}

/// The first of `instants` not reached at t (a time event of model exchange), if any.
pub fn next_instant(t: f64, instants: impl IntoIterator<Item = f64>) -> Option<f64> {
    instants.into_iter().filter(|&i| !reached(t, i)).min_by(f64::total_cmp)
}

/// The next edge of [`square`] after t: the first rise at `delay`, then each fall and rise.
pub fn next_square_edge(t: f64, period: f64, delay: f64, duty: f64) -> f64 {
    let spacing = square_spacing(period, duty);
    if !reached_spaced(t, delay, spacing) {
        return delay;
    }
    let n = last_rise(t, period, delay, spacing);
    let fall = delay + (n + duty) * period;
    let next = if reached_spaced(t, fall, spacing) { delay + (n + 1.0) * period } else { fall };
    not_before(next, t)
}

/// The next sample instant of sample and hold after t.
pub fn next_sample(t: f64, period: f64) -> f64 {
    let k = sample_index(t, period);
    not_before(if k.is_finite() { (k + 1.0) * period } else { t }, t)
}

/// The instant of the sample held at t: k period, or t itself where k is past the largest double (t /
/// period overflows; the samples are then far below the resolution of t).
pub fn held_instant(t: f64, period: f64) -> f64 {
    let k = sample_index(t, period);
    if k.is_finite() {
        k * period
    } else {
        t
    }
}

/// The k-th draw (k = 0, 1, ...) of SplitMix64 (Steele, Lea & Flood, 2014) seeded with `seed`, as a
/// number in [0, 1) from its top 53 bits: state_k = seed + (k + 1) * 0x9E3779B97F4A7C15 (mod 2^64), then
/// z = (z ^ z >> 30) * 0xBF58476D1CE4E5B9, z = (z ^ z >> 27) * 0x94D049BB133111EB, z ^= z >> 31.
/// Indexed by k, not by a running state: the value at any sample is known without the ones before it.
pub fn splitmix64_uniform(seed: u64, k: u64) -> f64 {
    let mut z = seed.wrapping_add(k.wrapping_add(1).wrapping_mul(0x9E37_79B9_7F4A_7C15));
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^= z >> 31;
    (z >> 11) as f64 / (1u64 << 53) as f64
}

/// The sample index of t for sample and hold with period `period`, the last k whose instant k period t
/// has reached: the law is evaluated at k period. A whole number held as a double, exact as far as t
/// resolves it (beyond 2^64 too, where an integer type would wrap or saturate).
pub fn sample_index(t: f64, period: f64) -> f64 {
    ((t + tolerance(t, period)) / period).floor().max(0.0)
}

/// The index of sample k's draw of the random law: k mod 2^64, the period of SplitMix64's state in k
/// ([`splitmix64_uniform`]), so sample k takes draw k wherever k is past the integer types (draw 0 for
/// a k past the largest double).
pub fn draw_index(k: f64) -> u64 {
    k.rem_euclid(18_446_744_073_709_551_616.0) as u64
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn steps_are_right_continuous() {
        let s = [(10.0, 0.8), (20.0, 1.0)];
        assert_eq!(steps(9.999, 0.0, &s), 0.0);
        assert_eq!(steps(10.0, 0.0, &s), 0.8);
        assert_eq!(steps(10.0 - 1e-12, 0.0, &s), 0.8, "rounding below the instant counts as reached");
        assert_eq!(steps(25.0, 0.0, &s), 1.0);
    }

    #[test]
    fn square_wave_of_the_papers_on_off_scenario() {
        // Enable: period 10, delay 5, duty 50 %: on [5, 10), [15, 20), [25, 30).
        let on = |t| square(t, 10.0, 5.0, 0.5, 0.0, 1.0) == 1.0;
        assert!(!on(0.0) && !on(4.999) && on(5.0) && on(9.99) && !on(10.0) && on(15.0) && !on(20.0) && on(29.9));
        assert!(on(15.0 - 1e-12));
    }

    #[test]
    fn chirp_frequency_sweeps_linearly() {
        // The instantaneous frequency is the phase's slope: f0 at 0, (f0 + f1)/2 halfway, f1 at the end and
        // after it. A central difference is exact for a quadratic phase up to rounding (1e-9 here).
        let freq = |t: f64| {
            let d = 1e-4;
            (chirp_cycles(t + d, 0.1, 1.0, 30.0) - chirp_cycles(t - d, 0.1, 1.0, 30.0)) / (2.0 * d)
        };
        for (t, f) in [(1e-4, 0.1 + 0.9 * 1e-4 / 30.0), (15.0, 0.55), (29.0, 0.1 + 0.9 * 29.0 / 30.0), (40.0, 1.0)] {
            assert!((freq(t) - f).abs() < 1e-9, "f({t}) = {} instead of {f}", freq(t));
        }
        assert!((chirp(0.0, 0.1, 1.0, 30.0, 0.5, 0.5) - 0.5).abs() < 1e-15);
        assert!(
            (chirp(2.5, 0.1, 1.0, 30.0, 0.5, 0.5)
                - (0.5 + 0.5 * (2.0 * std::f64::consts::PI * (0.25 + 0.9 * 6.25 / 60.0)).sin()))
            .abs()
                < 1e-12
        );
    }

    #[test]
    fn splitmix64_known_values() {
        // The reference sequence for seed 0: 0xE220A8397B1DCDAF, 0x6E789E6AA1B965F4, ...
        assert_eq!(splitmix64_uniform(0, 0), (0xE220A8397B1DCDAFu64 >> 11) as f64 / (1u64 << 53) as f64);
        assert_eq!(splitmix64_uniform(0, 1), (0x6E789E6AA1B965F4u64 >> 11) as f64 / (1u64 << 53) as f64);
        let draws: Vec<f64> = (0..10_000).map(|k| splitmix64_uniform(7, k)).collect();
        let mean = draws.iter().sum::<f64>() / draws.len() as f64;
        assert!(draws.iter().all(|&x| (0.0..1.0).contains(&x)));
        assert!((mean - 0.5).abs() < 0.01, "{mean}");
    }

    #[test]
    fn next_events_are_the_instants_where_the_laws_jump() {
        // Square wave of S6: rises at 5, 15, 25, falls at 10, 20.
        let edges: Vec<f64> =
            std::iter::successors(Some(0.0), |&t| Some(next_square_edge(t, 10.0, 5.0, 0.5))).take(6).collect();
        assert_eq!(edges, [0.0, 5.0, 10.0, 15.0, 20.0, 25.0]);
        for w in edges.windows(2).skip(1) {
            let (before, at) = (square(w[1] - 1e-6, 10.0, 5.0, 0.5, 0.0, 1.0), square(w[1], 10.0, 5.0, 0.5, 0.0, 1.0));
            assert_ne!(before, at, "the law jumps at the announced edge {}", w[1]);
        }
        assert_eq!(next_instant(0.0, [10.0, 20.0]), Some(10.0));
        assert_eq!(next_instant(10.0, [10.0, 20.0]), Some(20.0), "an instant reached is past");
        assert_eq!(next_instant(20.0 - 1e-12, [10.0, 20.0]), None, "within the rounding tolerance");
        assert_eq!(next_sample(0.0, 0.25), 0.25);
        assert_eq!(next_sample(0.1 * 3.0, 0.1), 0.4);
    }

    #[test]
    fn sample_index_tolerates_rounding() {
        assert_eq!(sample_index(0.25 * 3.0, 0.25), 3.0);
        assert_eq!(sample_index(0.1 * 3.0, 0.1), 3.0, "0.30000000000000004 / 0.1 and 3 * 0.1");
        assert_eq!(sample_index(0.7 - 1e-13, 0.1), 7.0);
        assert_eq!(sample_index(0.0, 0.1), 0.0);
        assert_eq!(draw_index(2f64.powi(65) + 2f64.powi(20)), 1 << 20, "k mod 2^64");
        assert_eq!(draw_index(12345.0), 12345);
    }
}
