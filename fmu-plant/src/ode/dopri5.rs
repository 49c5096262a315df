//! Dormand-Prince 5(4) with error control (Hairer, Nørsett & Wanner, Solving ODEs I, §II.4-5).
//!
//! Each call starts by trying the whole span and keeps no step size between calls: one call is a pure
//! function of its arguments, so a restored FMU state repeats a trajectory bit for bit.

use super::{all_finite, combine, Failure, MAX_SUBSTEPS};

const C2: f64 = 1.0 / 5.0;
const C3: f64 = 3.0 / 10.0;
const C4: f64 = 4.0 / 5.0;
const C5: f64 = 8.0 / 9.0;
const A21: f64 = 1.0 / 5.0;
const A31: f64 = 3.0 / 40.0;
const A32: f64 = 9.0 / 40.0;
const A41: f64 = 44.0 / 45.0;
const A42: f64 = -56.0 / 15.0;
const A43: f64 = 32.0 / 9.0;
const A51: f64 = 19372.0 / 6561.0;
const A52: f64 = -25360.0 / 2187.0;
const A53: f64 = 64448.0 / 6561.0;
const A54: f64 = -212.0 / 729.0;
const A61: f64 = 9017.0 / 3168.0;
const A62: f64 = -355.0 / 33.0;
const A63: f64 = 46732.0 / 5247.0;
const A64: f64 = 49.0 / 176.0;
const A65: f64 = -5103.0 / 18656.0;
// Fifth-order weights (also the last stage row: first same as last).
const B1: f64 = 35.0 / 384.0;
const B3: f64 = 500.0 / 1113.0;
const B4: f64 = 125.0 / 192.0;
const B5: f64 = -2187.0 / 6784.0;
const B6: f64 = 11.0 / 84.0;
// Fifth- minus fourth-order weights: the local error estimate.
const E1: f64 = 71.0 / 57600.0;
const E3: f64 = -71.0 / 16695.0;
const E4: f64 = 71.0 / 1920.0;
const E5: f64 = -17253.0 / 339200.0;
const E6: f64 = 22.0 / 525.0;
const E7: f64 = -1.0 / 40.0;

/// Tolerances of the error control: each component's local error is kept below
/// `abs_tol + rel_tol * |x|` in the root-mean-square sense.
#[derive(Clone, Copy, Debug)]
pub struct Tolerances {
    pub rel_tol: f64,
    pub abs_tol: f64,
}

/// Counters of one call, for tests and benchmarks.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Stats {
    pub accepted: usize,
    pub rejected: usize,
    pub evaluations: usize,
}

#[inline]
pub fn integrate<const N: usize>(
    f: impl Fn(f64, &[f64; N]) -> [f64; N],
    t0: f64,
    x0: [f64; N],
    t1: f64,
    tol: Tolerances,
) -> Result<([f64; N], Stats), Failure> {
    let mut stats = Stats::default();
    let (mut t, mut x) = (t0, x0);
    let mut k1 = f(t, &x);
    stats.evaluations += 1;
    let mut h = t1 - t0;
    let mut rejected_last = false;
    while t < t1 {
        if stats.accepted + stats.rejected >= MAX_SUBSTEPS {
            return Err(Failure::TooManySteps { t, steps: MAX_SUBSTEPS });
        }
        // The last substep lands on t1 exactly, whatever rounding the sum of steps would give.
        let last = t + h >= t1 - 1e-12 * h;
        if last {
            h = t1 - t;
        }
        if h <= 16.0 * f64::EPSILON * t.abs().max(t1.abs()) {
            return Err(Failure::StepTooSmall { t, h });
        }
        let k2 = f(t + C2 * h, &combine(&x, h, &[(A21, &k1)]));
        let k3 = f(t + C3 * h, &combine(&x, h, &[(A31, &k1), (A32, &k2)]));
        let k4 = f(t + C4 * h, &combine(&x, h, &[(A41, &k1), (A42, &k2), (A43, &k3)]));
        let k5 = f(t + C5 * h, &combine(&x, h, &[(A51, &k1), (A52, &k2), (A53, &k3), (A54, &k4)]));
        let k6 = f(t + h, &combine(&x, h, &[(A61, &k1), (A62, &k2), (A63, &k3), (A64, &k4), (A65, &k5)]));
        let x_new = combine(&x, h, &[(B1, &k1), (B3, &k3), (B4, &k4), (B5, &k5), (B6, &k6)]);
        let t_new = if last { t1 } else { t + h };
        let k7 = f(t_new, &x_new);
        stats.evaluations += 6;

        let mut sum = 0.0;
        for i in 0..N {
            let estimate = h * (E1 * k1[i] + E3 * k3[i] + E4 * k4[i] + E5 * k5[i] + E6 * k6[i] + E7 * k7[i]);
            let scale = tol.abs_tol + tol.rel_tol * x[i].abs().max(x_new[i].abs());
            sum += (estimate / scale).powi(2);
        }
        let err = (sum / N as f64).sqrt();
        if !err.is_finite() || !all_finite(&x_new) {
            // Not finite: shrink hard. If the step shrinks to nothing, the solution has blown up.
            stats.rejected += 1;
            h *= 0.1;
            rejected_last = true;
            if h < 1e-12 * (t1 - t0) {
                return Err(Failure::NotFinite { t });
            }
            continue;
        }
        if err <= 1.0 {
            stats.accepted += 1;
            t = t_new;
            x = x_new;
            k1 = k7;
            if last {
                // The call keeps no step size: the next one's would be computed for nothing.
                break;
            }
        } else {
            stats.rejected += 1;
        }
        // Step-size factor: safety 0.9, bounded to [0.2, 5], no growth right after a rejection. powf is the
        // platform's pow (glibc's, msvcrt's), which rounds differently now and then: the step sequence, and
        // so a chaotic trajectory, then differs between platforms (docs/windows.md §3).
        let factor = (0.9 * err.powf(-0.2)).clamp(0.2, if rejected_last { 1.0 } else { 5.0 });
        rejected_last = err > 1.0;
        h *= factor;
    }
    Ok((x, stats))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tight(rel_tol: f64) -> Tolerances {
        Tolerances { rel_tol, abs_tol: rel_tol * 1e-2 }
    }

    #[test]
    fn harmonic_oscillator_to_tolerance() {
        // x'' = -x: after one period the state returns to (1, 0).
        let f = |_: f64, x: &[f64; 2]| [x[1], -x[0]];
        for rel_tol in [1e-6, 1e-9, 1e-12] {
            let (x, _) = integrate(f, 0.0, [1.0, 0.0], 2.0 * std::f64::consts::PI, tight(rel_tol)).unwrap();
            let error = (x[0] - 1.0).abs().max(x[1].abs());
            assert!(error < 100.0 * rel_tol, "rel_tol {rel_tol}: error {error}");
        }
    }

    #[test]
    fn fifth_order_with_fixed_steps() {
        // Steps of length h without control (a huge tolerance accepts every trial): the global error
        // of x' = -x over [0, 1] is O(h^5), so 10 against 20 steps gives a ratio near 2^5 = 32.
        let loose = Tolerances { rel_tol: 1e6, abs_tol: 1e6 };
        let run = |n: usize| {
            let mut x = [1.0];
            for i in 0..n {
                let (t0, t1) = (i as f64 / n as f64, (i + 1) as f64 / n as f64);
                x = integrate(|_, x: &[f64; 1]| [-x[0]], t0, x, t1, loose).unwrap().0;
            }
            (x[0] - (-1.0f64).exp()).abs()
        };
        let ratio = run(10) / run(20);
        assert!((ratio - 32.0).abs() < 3.0, "ratio {ratio}");
    }

    #[test]
    fn ends_exactly_at_t1_and_counts() {
        let (x, stats) = integrate(|_, _: &[f64; 1]| [1.0], 0.3, [0.0], 0.7, tight(1e-10)).unwrap();
        assert!((x[0] - 0.4).abs() < 1e-15, "{}", x[0]);
        assert_eq!(stats.accepted, 1);
    }

    #[test]
    fn blow_up_is_reported_not_returned() {
        // x' = x^2 from 1 explodes at t = 1.
        let result = integrate(|_, x: &[f64; 1]| [x[0] * x[0]], 0.0, [1.0], 2.0, tight(1e-8));
        assert!(result.is_err(), "{result:?}");
    }
}
